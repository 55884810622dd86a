"""`pip install --no-build-isolation .` (pyproject.toml, the in-tree backend
python/build_backend/vtolkit_build.py): offline, into a temporary prefix, reusing the ctest build
tree (VTOLKIT_BUILD_DIR), so the extension is not compiled again. The installed module is then
imported from the prefix alone (an empty environment, a working directory outside the trees) and
runs a scenario given as text; its CSV must equal the build tree's module's, to the byte."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]
PYTHON = "/usr/bin/python3"

SCENARIO = """model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
controller: {type: cascade, thrust_law: modified-nonnegative}
initial_state: {lambda_x: 1.0, sigma_x: 0.0, lambda_y: -1.0, sigma_y: 0.0, theta: 3.0, omega: 0.0}
simulation: {duration: 2.0, sample_period: 0.1}
"""
RUN = f"import sys, vtolkit; r = vtolkit.simulate({SCENARIO!r}); print(vtolkit.__file__); sys.stdout.write(r.to_csv())"


def _build_dir() -> Path:
    value = os.environ.get("VTOLKIT_BUILD_DIR")
    if not value:
        pytest.skip("VTOLKIT_BUILD_DIR not set (run by ctest)")
    build = Path(value).resolve()
    if not list((build / "python" / "vtolkit").glob("_core*.so")):
        pytest.skip(f"{build}: the Python module is not built (VTOLKIT_BUILD_PYTHON=OFF)")
    return build


def test_pip_install_into_a_prefix_reuses_the_build(tmp_path):
    build = _build_dir()
    core = next((build / "python" / "vtolkit").glob("_core*.so"))
    built_at = core.stat().st_mtime_ns
    prefix, wheels = tmp_path / "prefix", tmp_path / "wheels"
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": str(tmp_path), "LC_ALL": "C.UTF-8",
           "VTOLKIT_BUILD_DIR": str(build), "PIP_NO_INDEX": "1", "PIP_DISABLE_PIP_VERSION_CHECK": "1",
           "PYTHONDONTWRITEBYTECODE": "1"}
    if os.environ.get("VTOLKIT_CMAKE"):
        env["VTOLKIT_CMAKE"] = os.environ["VTOLKIT_CMAKE"]
    r = subprocess.run([PYTHON, "-m", "pip", "wheel", "--no-build-isolation", "--no-deps", "-w", wheels, SOURCE],
                       env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    (wheel,) = wheels.glob("vtolkit-0.1.0-cp*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "vtolkit/__init__.py" in names and "vtolkit/plot.py" in names and "vtolkit/_progress.py" in names
    assert any(n.startswith("vtolkit/_core") and n.endswith(".so") for n in names)
    assert "vtolkit-0.1.0.dist-info/METADATA" in names and "vtolkit-0.1.0.dist-info/RECORD" in names
    r = subprocess.run([PYTHON, "-m", "pip", "install", "--no-build-isolation", "--no-deps",
                        "--prefix", prefix, SOURCE], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert core.stat().st_mtime_ns == built_at, "pip rebuilt the extension instead of reusing the build"
    (installed,) = prefix.rglob("vtolkit/__init__.py")
    site = installed.parent.parent
    clean = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "LC_ALL": "C.UTF-8", "PYTHONPATH": str(site),
             "MPLBACKEND": "Agg", "PYTHONDONTWRITEBYTECODE": "1"}
    mine = subprocess.run([PYTHON, "-c", RUN], env=clean, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert mine.returncode == 0, mine.stderr
    where, csv_text = mine.stdout.split("\n", 1)
    assert Path(where).resolve() == installed.resolve()
    theirs = subprocess.run([PYTHON, "-c", RUN], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                            env=dict(clean, PYTHONPATH=str(build / "python")))
    assert theirs.returncode == 0, theirs.stderr
    assert csv_text == theirs.stdout.split("\n", 1)[1]
    assert csv_text.startswith("t,") and len(csv_text.splitlines()) == 22   # 0, 0.1, ..., 2.0
