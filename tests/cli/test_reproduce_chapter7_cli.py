"""`vtolkit reproduce chapter7` in small (--runs 12: every (eps, k) cell twice, in each of the three
blocks of conditions): the per-cell means and the paired win counts against full backstepping are
recomputed here from each block's runs.csv, every controller of the campaign ended ok, the parameter
error is sampled in the second and third blocks only; and the realistic block's campaign is
byte-identical on 1 and 2 threads. About 5 s of CPU in all."""

from __future__ import annotations

import csv
import math

import pytest

from cli_support import REPO, run_cli


def g3(v: float) -> str:
    return "-" if not math.isfinite(v) else f"{v:.3g}"


BLOCKS = ("robustness", "robustness_parameters", "robustness_realistic")


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("ch7")
    r = run_cli("reproduce", "chapter7", "--runs", "12", "--output-dir", out, timeout=600)
    assert r.returncode == 0, r.stderr
    sections = r.stdout.split("== Chapter 7 robustness, ")[1:]
    assert len(sections) == len(BLOCKS)
    blocks = {}
    for name, text in zip(BLOCKS, sections):
        assert f"({name}/runs.csv)" in text
        with open(out / name / "runs.csv", newline="") as f:
            blocks[name] = (list(csv.DictReader(f)), text)
    return blocks


@pytest.mark.parametrize("block", BLOCKS)
def test_cell_means_and_win_counts_are_the_runs_csv_recomputed(reproduced, block):
    runs, stdout = reproduced[block]
    labels = list(dict.fromkeys(r["controller"] for r in runs))
    assert {"full-backstepping", "filter-wn20", "filter-wn80", "aero-cascade"} <= set(labels)
    assert all(r["status"] == "ok" for r in runs)
    masses = {float(r["model.plant_error.mass"]) for r in runs}
    assert masses == {1.0} if block == "robustness" else (len(masses) == 12 and min(masses) >= 0.9 and max(masses) <= 1.1)
    eps_k = lambda r: (float(r["model.aero.cn_error.epsilon"]), float(r["model.aero.cn_error.k"]))
    # the cell eps = 0.3, k = 50: its block of the table
    cell = stdout[stdout.index("eps = 0.3, k = 50"):].split("\n\n")[0].splitlines()
    for label in labels:
        mine = [r for r in runs if r["controller"] == label and eps_k(r) == (0.3, 50.0)]
        assert len(mine) == 2
        row = next(ln for ln in cell if ln.split()[0] == label).split()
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


# the third block's conditions (src/reproduce/chapter7.cpp): parameter error, 200 Hz sampled control
# with a delay, actuator lag and sensor noise, on top of the CN error
REALISTIC = ["sampling.5.low=0.9", "sampling.5.high=1.1", "sampling.6.low=0.9", "sampling.6.high=1.1",
             "sampling.7.low=0.9", "sampling.7.high=1.1", "set.actuators.time_constant=0.03",
             "set.simulation.control_rate=200", "set.simulation.control_delay=0.002",
             "set.sensors.position_std=0.02", "set.sensors.velocity_std=0.05", "set.sensors.attitude_std=0.005",
             "set.sensors.rate_std=0.01"]


def test_robustness_campaign_is_byte_identical_on_1_and_2_threads(tmp_path):
    """12 runs of the realistic block, 3 s each: runs.csv byte for byte on 1 and 2 threads."""
    campaign = REPO / "scenarios" / "chapter7" / "robustness.yaml"
    sets = [a for s in ["runs=12", "horizon=3", *REALISTIC] for a in ("--set", s)]
    outs = []
    for threads in (1, 2):
        out = tmp_path / f"t{threads}"
        r = run_cli("mc", campaign, *sets, "--output-dir", out, "--threads", threads, timeout=300)
        assert r.returncode == 0, r.stderr
        outs.append((out / "runs.csv").read_bytes())
    assert outs[0] == outs[1]
    with open(tmp_path / "t1" / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 12 * 4
    # the parameter error was sampled (not 1) and differs between runs; every run ended ok
    masses = {r["model.plant_error.mass"] for r in rows}
    assert len(masses) == 12 and all(0.9 <= float(m) <= 1.1 for m in masses)
    assert all(r["status"] == "ok" for r in rows), [r["status"] for r in rows]
