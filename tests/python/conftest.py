"""Shared fixtures of the Python tests (run by ctest as `python_tests`, see python/CMakeLists.txt).

Environment (set by ctest): PYTHONPATH = the build tree's python/ directory, VTOLKIT_BIN = the CLI
binary, VTOLKIT_SOURCE_DIR = the repository, VTOLKIT_PYTHON_DIR = where the module was built.
Run by hand:  source scripts/env.sh && /usr/bin/python3 -m pytest -q tests/python
"""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("VTOLKIT_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
SCENARIOS = SOURCE_DIR / "scenarios" / "thesis"


def _default_bin():
    return str(SOURCE_DIR / "build" / "release" / "vtolkit")


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def vtolkit_bin():
    path = os.environ.get("VTOLKIT_BIN", _default_bin())
    if not os.access(path, os.X_OK):
        pytest.fail(f"the vtolkit CLI is not at {path} (set VTOLKIT_BIN)")
    return path


@pytest.fixture(scope="session")
def fig3_6():
    return SCENARIOS / "fig3_6.yaml"


@pytest.fixture(scope="session")
def fig3_4():
    return SCENARIOS / "fig3_4.yaml"


@pytest.fixture
def run_cli(vtolkit_bin, tmp_path):
    """Run `vtolkit run SCENARIO [--set ...]` writing CSV and summary; returns
    (completed process, csv path, summary path)."""
    def run(scenario, *sets, csv=True, summary=True):
        out_csv = tmp_path / f"cli-{len(list(tmp_path.iterdir()))}.csv"
        out_json = out_csv.with_suffix(".json")
        cmd = [vtolkit_bin, "run", str(scenario), "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        if csv:
            cmd += ["-o", str(out_csv)]
        if summary:
            cmd += ["--summary", str(out_json)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        return proc, out_csv, out_json
    return run
