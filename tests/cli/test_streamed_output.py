"""`vtolkit run -o` streams its CSV (issue: a tiny sample period used to buffer every row in memory
before writing): the rows go to the file as the run computes them, so the process's memory does
not grow with the number of samples, and the file is the one the buffered path writes."""

from __future__ import annotations

import subprocess
import sys

import pytest

from cli_support import REPO, run_cli, vtolkit_bin

FIG36 = REPO / "scenarios" / "thesis" / "fig3_6.yaml"


def peak_rss_mb(args) -> float:
    """Peak resident memory [MB] of one CLI process, measured in a fresh interpreter (so no earlier
    child of this test process is counted)."""
    code = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, capture_output=True); "
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024)")
    out = subprocess.run([sys.executable, "-c", code, vtolkit_bin(), *map(str, args)], check=True,
                         capture_output=True, text=True, timeout=300)
    return float(out.stdout)


def test_a_long_csv_is_written_row_by_row(tmp_path):
    csv = tmp_path / "long.csv"
    rows = 200_000  # 25 columns: 40 MB of doubles if the series were held (80 MB with vector growth)
    mb = peak_rss_mb(["run", FIG36, "--set", "simulation.duration=200", "--set", "simulation.sample_period=0.001",
                      "-o", csv, "-q"])
    with open(csv) as f:
        n = sum(1 for _ in f)
    assert n == rows + 2  # header, t = 0 .. 200 s
    if "sanitize" in vtolkit_bin():  # AddressSanitizer's shadow and quarantine dominate the RSS there
        pytest.skip("peak RSS is not meaningful under AddressSanitizer")
    assert mb < 30, f"peak RSS {mb:.1f} MB"


def test_the_streamed_csv_equals_the_buffered_one(tmp_path):
    a = tmp_path / "a.csv"
    r = run_cli("run", FIG36, "-o", a, "-q")
    assert r.returncode == 0, r.stderr
    code = ("import sys, vtolkit; r = vtolkit.simulate(sys.argv[1]); sys.stdout.write(r._run.csv())")
    env_path = REPO / "build" / "release" / "python"
    if not (env_path / "vtolkit").is_dir():
        pytest.skip("the Python module of the release build is not built")
    b = subprocess.run([sys.executable, "-c", code, str(FIG36)], capture_output=True, text=True, check=True,
                       env={"PYTHONPATH": str(env_path)}, timeout=120)
    assert a.read_text() == b.stdout
