"""`vtolkit reproduce chapter7` in small (--runs 12: every (eps, k) cell twice): the per-cell means
and the paired win counts against full backstepping are recomputed here from runs.csv, and every
controller of the campaign ended ok."""

from __future__ import annotations

import csv
import math

import pytest

from cli_support import run_cli


def g3(v: float) -> str:
    return "-" if not math.isfinite(v) else f"{v:.3g}"


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("ch7")
    r = run_cli("reproduce", "chapter7", "--runs", "12", "--output-dir", out, timeout=600)
    assert r.returncode == 0, r.stderr
    with open(out / "robustness" / "runs.csv", newline="") as f:
        return list(csv.DictReader(f)), r.stdout


def test_cell_means_and_win_counts_are_the_runs_csv_recomputed(reproduced):
    runs, stdout = reproduced
    labels = list(dict.fromkeys(r["controller"] for r in runs))
    assert {"full-backstepping", "filter-wn20", "filter-wn80", "aero-cascade"} <= set(labels)
    assert all(r["status"] == "ok" for r in runs)
    eps_k = lambda r: (float(r["model.aero.cn_error.epsilon"]), float(r["model.aero.cn_error.k"]))
    # the cell eps = 0.3, k = 50: its block of the table
    block = stdout[stdout.index("eps = 0.3, k = 50"):].split("\n\n")[0].splitlines()
    for label in labels:
        mine = [r for r in runs if r["controller"] == label and eps_k(r) == (0.3, 50.0)]
        assert len(mine) == 2
        row = next(ln for ln in block if ln.split()[0] == label).split()
        mean = lambda m: sum(float(r[m]) for r in mine) / len(mine)
        assert row[2:6] == [g3(mean("final_mu")), g3(mean("cost_mu")), g3(mean("cost_thrust")), g3(mean("cost_u2"))]
    # paired wins against full backstepping over eps > 0, all k
    base = {r["run"]: r for r in runs if r["controller"] == "full-backstepping"}
    for label in labels:
        if label == "full-backstepping":
            continue
        mine = [r for r in runs if r["controller"] == label and eps_k(r)[0] > 0]
        wins = [sum(float(r[m]) < float(base[r["run"]][m]) for r in mine) for m in ("cost_mu", "cost_thrust", "cost_u2")]
        line = next(ln for ln in stdout.splitlines() if ln.startswith(label) and ln.split()[1] == "all")
        counts = [c for c in line.split() if "/" in c and not c.startswith("[")]
        assert counts == [f"{w}/{len(mine)}" for w in wins], line
