"""The module imports from the build tree, with its compiled part, and installs with cmake."""

import os
import pathlib
import subprocess
import sys

import pytest

import vtolkit


def test_imports_with_compiled_core():
    assert vtolkit._core is not None, vtolkit._core_import_error
    for name in ("simulate", "Result", "Controller", "Model", "ScenarioError", "components",
                 "resolve", "columns"):
        assert hasattr(vtolkit, name), name
    assert issubclass(vtolkit.ScenarioError, ValueError)
    import vtolkit.plot as vp
    assert vtolkit.plot is vp


def test_imported_from_the_build_tree():
    built = os.environ.get("VTOLKIT_PYTHON_DIR")
    if not built:
        pytest.skip("VTOLKIT_PYTHON_DIR not set (not run by ctest)")
    package = pathlib.Path(vtolkit.__file__).resolve().parent
    assert package == (pathlib.Path(built) / "vtolkit").resolve()
    assert pathlib.Path(vtolkit._core.__file__).resolve().parent == package
    # the build tree holds the current sources (copied at build time)
    source = pathlib.Path(os.environ["VTOLKIT_SOURCE_DIR"]) / "python" / "vtolkit"
    for f in source.glob("*.py"):
        assert (package / f.name).read_bytes() == f.read_bytes(), f"{f.name} is stale: rebuild"


def test_components_are_the_cli_list():
    comps = vtolkit.components()
    sections = [c["section"] for c in comps]
    assert sections[:2] == ["scenario", "model"] and "simulation" in sections
    cascade = next(c for c in comps if c["section"] == "controller")
    law = next(p for p in cascade["params"] if p["key"] == "thrust_law")
    assert law["kind"] == "choice" and "conventional" in law["choices"]
    assert law["default"] == "modified-nonnegative"


def test_plot_imports_without_the_compiled_core(tmp_path, source_dir):
    """The pure-Python parts work from a source checkout (scripts/plot_run.py relies on it)."""
    code = ("import vtolkit, vtolkit.plot as p; assert vtolkit._core is None\n"
            "try:\n    vtolkit.simulate('x.yaml')\nexcept ImportError as e:\n"
            "    assert 'vtolkit._core' in str(e)\nelse:\n    raise SystemExit('no ImportError')\n")
    env = dict(os.environ, PYTHONPATH=str(source_dir / "python"))
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr


def test_cmake_install_into_a_prefix(tmp_path, fig3_6):
    built = os.environ.get("VTOLKIT_PYTHON_DIR")
    if not built:
        pytest.skip("VTOLKIT_PYTHON_DIR not set (not run by ctest)")
    build_dir = pathlib.Path(built).parent
    prefix = tmp_path / "prefix"
    proc = subprocess.run(["cmake", "--install", str(build_dir), "--prefix", str(prefix)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "vtolkit" / "plot.py").is_file()
    code = ("import vtolkit, sys; r = vtolkit.simulate(sys.argv[1]); "
            "assert vtolkit.__file__.startswith(sys.argv[2]), vtolkit.__file__; print(r.status)")
    env = dict(os.environ, PYTHONPATH=str(site))
    proc = subprocess.run([sys.executable, "-c", code, str(fig3_6), str(site)], env=env,
                          capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "ok"
