"""vtolkit as an installed package: find_package from another project, and the CLI with its data.

Run by ctest (tests/CMakeLists.txt, test `package_tests`) after the build, with
  VTOLKIT_BUILD_DIR  the build tree to install from
  VTOLKIT_CMAKE      the cmake executable, VTOLKIT_GENERATOR its generator,
  VTOLKIT_CXX        the C++ compiler of the build (the consumer is built with the same one).
One session fixture installs the `development` and `runtime` components into a fresh prefix under
the temporary directory; the tests then use only that prefix, from a working directory outside the
source tree and with an empty environment, so nothing of the source or build tree can be found.
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]
CONSUMER = Path(__file__).resolve().parent / "consumer"


def env_or_skip(name: str) -> str:
    value = os.environ.get(name)
    if not value:
        pytest.skip(f"{name} not set (run by ctest)")
    return value


def run(cmd, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=240, **kw)


def clean_env(**extra) -> dict[str, str]:
    """An environment with nothing that could point at the source or build tree."""
    return {"PATH": "/usr/bin:/bin", "HOME": extra.pop("HOME", "/nonexistent"), "LC_ALL": "C.UTF-8",
            **extra}


@pytest.fixture(scope="session")
def prefix(tmp_path_factory) -> Path:
    build = env_or_skip("VTOLKIT_BUILD_DIR")
    cmake = env_or_skip("VTOLKIT_CMAKE")
    p = tmp_path_factory.mktemp("install") / "prefix"
    for component in ("development", "runtime"):
        r = run([cmake, "--install", build, "--prefix", p, "--component", component])
        assert r.returncode == 0, r.stdout + r.stderr
    return p


def test_the_install_has_the_package_headers_cli_and_data(prefix):
    for f in ("share/cmake/vtolkit/vtolkitConfig.cmake", "share/cmake/vtolkit/vtolkitConfigVersion.cmake",
              "share/cmake/vtolkit/vtolkitCoreTargets.cmake", "share/cmake/vtolkit/vtolkitSimTargets.cmake",
              "include/vtolkit/math/autodiff.hpp", "include/vtolkit/control/cascade_controller.hpp",
              "include/vtolkit/sim/simulate.hpp", "bin/vtolkit",
              "share/vtolkit/scenarios/thesis/fig3_6.yaml", "share/vtolkit/scenarios/chapter5/table5_1.yaml",
              "share/vtolkit/scripts/plot_reproduction.py", "share/vtolkit/python/vtolkit/plot.py"):
        assert (prefix / f).is_file(), f
    # Nothing of the build: no marker naming the source tree, no tests.
    assert not list(prefix.rglob("vtolkit-data-dir.txt"))
    text = "\n".join(f.read_text() for f in (prefix / "share/cmake/vtolkit").glob("*.cmake"))
    assert str(SOURCE) not in text
    # No path of the source tree is compiled into the CLI. Debug information and AddressSanitizer's
    # instrumentation record source file names for debuggers and reports, so the check applies to
    # builds without either (the release preset).
    binary = (prefix / "bin/vtolkit").read_bytes()
    if b".debug_info" not in binary and b"__asan" not in binary:
        assert str(SOURCE).encode() not in binary


def test_a_consumer_project_builds_against_the_install(prefix, tmp_path):
    cmake = env_or_skip("VTOLKIT_CMAKE")
    build = tmp_path / "consumer-build"
    configure = [cmake, "-S", CONSUMER, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                 f"-DCMAKE_PREFIX_PATH={prefix}", f"-DCMAKE_CXX_COMPILER={env_or_skip('VTOLKIT_CXX')}"]
    if os.environ.get("VTOLKIT_GENERATOR"):
        configure += ["-G", os.environ["VTOLKIT_GENERATOR"]]
    r = run(configure)
    assert r.returncode == 0, r.stdout + r.stderr
    cache = (build / "CMakeCache.txt").read_text()
    assert f"vtolkit_DIR:PATH={prefix}/share/cmake/vtolkit" in cache
    r = run([cmake, "--build", build])
    assert r.returncode == 0, r.stdout + r.stderr
    r = run([build / "vtolkit_consumer"], cwd=tmp_path, env=clean_env())
    assert r.returncode == 0, r.stdout + r.stderr
    assert "u1 = 1.9106" in r.stdout  # 2 cos(0.3) = 1.910672978251212


def test_a_version_or_component_the_install_cannot_satisfy_is_refused(prefix, tmp_path):
    cmake = env_or_skip("VTOLKIT_CMAKE")
    (tmp_path / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.22)\nproject(p LANGUAGES NONE)\n"
        "find_package(vtolkit 9.0 CONFIG REQUIRED)\n")
    r = run([cmake, "-S", tmp_path, "-B", tmp_path / "b", f"-DCMAKE_PREFIX_PATH={prefix}"])
    assert r.returncode != 0
    assert "vtolkit" in r.stderr and "9.0" in r.stderr
    (tmp_path / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.22)\nproject(p LANGUAGES NONE)\n"
        "find_package(vtolkit CONFIG REQUIRED COMPONENTS quaternion)\n")
    r = run([cmake, "-S", tmp_path, "-B", tmp_path / "c", f"-DCMAKE_PREFIX_PATH={prefix}"])
    assert r.returncode != 0 and "quaternion" in r.stderr, r.stderr


@pytest.mark.parametrize("components, targets", [
    ("COMPONENTS core", {"vtolkit::core": "Eigen3::Eigen"}),
    ("COMPONENTS sim", {"vtolkit::core": "Eigen3::Eigen", "vtolkit::sim": "vtolkit::core;Boost::boost"}),
    ("", {"vtolkit::core": "Eigen3::Eigen", "vtolkit::sim": "vtolkit::core;Boost::boost"}),
])
def test_components_define_their_targets_and_dependencies(prefix, tmp_path, components, targets):
    cmake = env_or_skip("VTOLKIT_CMAKE")
    (tmp_path / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.22)\nproject(p LANGUAGES NONE)\n"
        f"find_package(vtolkit 0.1 CONFIG REQUIRED {components})\n"
        "foreach(t vtolkit::core vtolkit::sim)\n  if(TARGET ${t})\n"
        "    get_target_property(l ${t} INTERFACE_LINK_LIBRARIES)\n"
        "    message(STATUS \"target ${t}: ${l}\")\n  endif()\nendforeach()\n")
    r = run([cmake, "-S", tmp_path, "-B", tmp_path / "b", f"-DCMAKE_PREFIX_PATH={prefix}"])
    assert r.returncode == 0, r.stdout + r.stderr
    found = dict(line.split("target ", 1)[1].split(": ", 1) for line in r.stdout.splitlines()
                 if line.startswith("-- target "))
    assert found == targets


def read_rows(path: Path) -> list[list[str]]:
    with open(path, newline="") as f:
        return list(csv.reader(f))


def test_the_installed_cli_reproduces_fig3_6_with_the_source_tree_hidden(prefix, tmp_path):
    work = tmp_path / "elsewhere"
    work.mkdir()
    r = run([prefix / "bin/vtolkit", "reproduce", "fig3.6", "--output-dir", "out"], cwd=work,
            env=clean_env(HOME=str(tmp_path)))
    assert r.returncode == 0, r.stdout + r.stderr
    out = work / "out"
    csvs = sorted(out.glob("*.csv"))
    assert len(csvs) >= 2, list(out.iterdir())
    assert str(SOURCE) not in r.stdout + r.stderr
    # The same numbers as the build tree's binary (same scenario, same code).
    built = os.environ.get("VTOLKIT_BIN")
    if built:
        ref = tmp_path / "ref"
        rr = run([built, "reproduce", "fig3.6", "--output-dir", ref])
        assert rr.returncode == 0, rr.stderr
        for f in csvs:
            assert read_rows(f) == read_rows(ref / f.name), f.name


def test_the_installed_cli_writes_a_report_page_with_the_source_tree_hidden(prefix, tmp_path):
    """`vtolkit report` runs the installed scripts/report.py with the installed web/ (docs/report.md),
    for a 2D page (the page's own script) and a 6DOF one (three.js, installed from web/node_modules)."""
    work = tmp_path / "elsewhere"
    work.mkdir()
    data = prefix / "share/vtolkit"
    for scenario, page in (("scenarios/thesis/fig3_6.yaml", "pvtol.html"), ("scenarios/chapter5/helix.yaml", "helix.html")):
        r = run([prefix / "bin/vtolkit", "report", data / scenario, "-o", page], cwd=work, env=clean_env(HOME=str(tmp_path)))
        assert r.returncode == 0, r.stdout + r.stderr
        text = (work / page).read_text()
        assert 'id="vtolkit-data"' in text and str(SOURCE) not in r.stdout + r.stderr
    assert "data:text/javascript;base64," in (work / "helix.html").read_text()


def test_without_its_data_the_cli_says_where_it_looked_and_writes_nothing(prefix, tmp_path):
    bare = tmp_path / "bare"
    (bare / "bin").mkdir(parents=True)
    shutil.copy2(prefix / "bin/vtolkit", bare / "bin/vtolkit")
    r = run([bare / "bin/vtolkit", "reproduce", "fig3.6", "--output-dir", tmp_path / "out"],
            cwd=tmp_path, env=clean_env())
    assert r.returncode == 2, r.stdout + r.stderr
    assert "cannot find the vtolkit data directory" in r.stderr
    assert f"{bare}/share/vtolkit" in r.stderr and "VTOLKIT_DATA_DIR" in r.stderr
    assert not (tmp_path / "out").exists()
    # VTOLKIT_DATA_DIR points the same binary at the installed data.
    r = run([bare / "bin/vtolkit", "reproduce", "fig3.6", "--output-dir", tmp_path / "out"],
            cwd=tmp_path, env=clean_env(VTOLKIT_DATA_DIR=str(prefix / "share/vtolkit")))
    assert r.returncode == 0, r.stdout + r.stderr
    assert list((tmp_path / "out").glob("*.csv"))
    r = run([bare / "bin/vtolkit", "reproduce", "fig3.6", "--output-dir", tmp_path / "out2"],
            cwd=tmp_path, env=clean_env(VTOLKIT_DATA_DIR=str(tmp_path)))
    assert r.returncode == 2 and "has no scenarios/" in r.stderr, r.stderr
    assert not (tmp_path / "out2").exists()


def test_the_installed_python_module_reproduces_with_the_installed_data(prefix, tmp_path):
    build = Path(env_or_skip("VTOLKIT_BUILD_DIR"))
    if not list((build / "python" / "vtolkit").glob("_core*.so")):
        pytest.skip("the Python module is not built (VTOLKIT_BUILD_PYTHON=OFF)")
    r = run([env_or_skip("VTOLKIT_CMAKE"), "--install", build, "--prefix", prefix, "--component", "python"])
    assert r.returncode == 0, r.stdout + r.stderr
    site = prefix / "lib/python3/dist-packages"
    code = ("import vtolkit; r = vtolkit.reproduce('fig3.6', 'out', plot=False); "
            "print(len(r['files']), r['output_dir'])")
    r = run(["/usr/bin/python3", "-c", code], cwd=tmp_path, env=clean_env(PYTHONPATH=str(site)))
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.split()[0] == "4" and list((tmp_path / "out").glob("*.csv"))


def test_the_installed_cli_plots_with_the_installed_scripts(prefix, tmp_path):
    python = "/usr/bin/python3"
    if run([python, "-c", "import matplotlib, numpy"]).returncode != 0:
        pytest.skip("Debian's python3 lacks matplotlib/numpy")
    r = run([prefix / "bin/vtolkit", "reproduce", "fig3.6", "--plot", "--output-dir", "out"],
            cwd=tmp_path, env=clean_env(HOME=str(tmp_path), MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stdout + r.stderr
    pngs = list((tmp_path / "out").glob("*.png"))
    assert pngs and all(p.stat().st_size > 10_000 for p in pngs)


def test_core_headers_include_only_eigen_and_the_standard_library():
    """vtolkit::core promises Eigen only: outside sim/ no header includes anything else (Boost is on
    the compiler's default path here, so a build alone would not notice)."""
    import re
    root = SOURCE / "include" / "vtolkit"
    include = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.MULTILINE)
    checked, bad = 0, []
    for h in sorted(root.rglob("*.hpp")):
        if h.relative_to(root).parts[0] == "sim":
            continue
        for kind, name in include.findall(h.read_text()):
            checked += 1
            ours = kind == '"' and name.startswith("vtolkit/") and not name.startswith("vtolkit/sim/")
            eigen = kind == "<" and (name.startswith("Eigen/") or name.startswith("unsupported/Eigen/"))
            std = kind == "<" and re.fullmatch(r"[a-z_]+", name) is not None
            if not (ours or eigen or std):
                bad.append(f"{h.relative_to(SOURCE)}: {name}")
    assert checked > 100
    assert not bad, bad
