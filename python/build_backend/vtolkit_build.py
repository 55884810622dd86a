"""The in-tree PEP 517 build backend of pyproject.toml: the wheel is what the project's CMake builds
and `cmake --install --component python` installs (the extension vtolkit._core and the package's
.py files), so `pip install --no-build-isolation .` works offline with Debian's tools only
(scikit-build-core is not in Debian 12).

Environment:
  VTOLKIT_BUILD_DIR   an already configured CMake build tree (e.g. build/release) to reuse: only
                      `cmake --build DIR --target vtolkit_python` runs (a no-op when it is up to
                      date), so the extension is not compiled a second time
  VTOLKIT_CMAKE       the cmake program (default: cmake on PATH)
Without VTOLKIT_BUILD_DIR the backend configures build/pip (Release, no tests or benchmarks) and
builds the module there.
"""

import base64
import hashlib
import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
NAME = "vtolkit"
VERSION = "0.1.0"
SUMMARY = "Lyapunov-based control of VTOL aircraft (Wood, 2007): the Python module of vtolkit"
REQUIRES = ["numpy", "matplotlib", "PyYAML"]
EXTRAS = {"pandas": ["pandas"], "progress": ["tqdm"]}


def _cmake():
    return os.environ.get("VTOLKIT_CMAKE", "cmake")


def _run(cmd):
    print("vtolkit_build:", " ".join(map(str, cmd)), file=sys.stderr, flush=True)
    subprocess.run([str(c) for c in cmd], check=True)


def _build_tree():
    given = os.environ.get("VTOLKIT_BUILD_DIR")
    if given:
        build = pathlib.Path(given).resolve()
        if not (build / "CMakeCache.txt").is_file():
            raise RuntimeError(f"VTOLKIT_BUILD_DIR={given}: not a configured CMake build tree (no CMakeCache.txt)")
    else:
        build = ROOT / "build" / "pip"
        if not (build / "CMakeCache.txt").is_file():
            _run([_cmake(), "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                  "-DVTOLKIT_BUILD_TESTS=OFF", "-DVTOLKIT_BUILD_BENCH=OFF", "-DVTOLKIT_BUILD_PYTHON=ON",
                  f"-DPython3_EXECUTABLE={sys.executable}"]
                 + (["-G", "Ninja"] if shutil.which("ninja") else []))
    _run([_cmake(), "--build", build, "--target", "vtolkit_python", "-j", os.environ.get("JOBS", "2")])
    return build


def _tag():
    impl = f"cp{sys.version_info.major}{sys.version_info.minor}"
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{impl}-{impl}-{plat}"


def _metadata():
    lines = ["Metadata-Version: 2.1", f"Name: {NAME}", f"Version: {VERSION}", f"Summary: {SUMMARY}",
             "Requires-Python: >=3.9"]
    lines += [f"Requires-Dist: {r}" for r in REQUIRES]
    for extra, reqs in EXTRAS.items():
        lines.append(f"Provides-Extra: {extra}")
        lines += [f'Requires-Dist: {r}; extra == "{extra}"' for r in reqs]
    return "\n".join(lines) + "\n"


def _wheel_text():
    return (f"Wheel-Version: 1.0\nGenerator: vtolkit_build {VERSION}\nRoot-Is-Purelib: false\n"
            f"Tag: {_tag()}\n")


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{arcname},sha256={digest},{len(data)}"


# -- PEP 517 ----------------------------------------------------------------------------------
def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    dist_info = pathlib.Path(metadata_directory) / f"{NAME}-{VERSION}.dist-info"
    dist_info.mkdir(parents=True, exist_ok=True)
    (dist_info / "METADATA").write_text(_metadata())
    (dist_info / "WHEEL").write_text(_wheel_text())
    return dist_info.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    build = _build_tree()
    with tempfile.TemporaryDirectory(prefix="vtolkit-wheel-") as stage:
        _run([_cmake(), "--install", build, "--component", "python", "--prefix", stage])
        packages = list(pathlib.Path(stage).rglob(f"{NAME}/__init__.py"))
        if len(packages) != 1:
            raise RuntimeError(f"cmake --install --component python installed {len(packages)} packages")
        package = packages[0].parent
        if not list(package.glob("_core*.so")):
            raise RuntimeError(f"{build}: the extension vtolkit._core was not installed")
        wheel = pathlib.Path(wheel_directory) / f"{NAME}-{VERSION}-{_tag()}.whl"
        dist_info = f"{NAME}-{VERSION}.dist-info"
        records = []
        tmp = wheel.with_suffix(".whl.part")
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            for f in sorted(package.rglob("*")):
                if f.is_file() and "__pycache__" not in f.parts:
                    arc = f"{NAME}/{f.relative_to(package).as_posix()}"
                    data = f.read_bytes()
                    z.writestr(arc, data)
                    records.append(_record_line(arc, data))
            for name, text in (("METADATA", _metadata()), ("WHEEL", _wheel_text()),
                               ("top_level.txt", NAME + "\n")):
                arc = f"{dist_info}/{name}"
                z.writestr(arc, text)
                records.append(_record_line(arc, text.encode()))
            records.append(f"{dist_info}/RECORD,,")
            z.writestr(f"{dist_info}/RECORD", "\n".join(records) + "\n")
        os.replace(tmp, wheel)
    return wheel.name
