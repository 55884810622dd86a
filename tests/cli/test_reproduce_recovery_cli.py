"""`vtolkit reproduce recovery` in small (--runs 6 of each benchmark): the printed table is
recomputed here from each campaign's runs.csv, with ideal actuators and under the realistic
conditions (recovered = status ok and recovery_time <= 20 s;
the Wilson 95% interval evaluated here by its formula; medians over the recovered / ok runs), every
controller of the campaign files has a row, and the starts cover what the benchmark claims
(inverted starts included, body rates up to the bound)."""

from __future__ import annotations

import csv
import math

import pytest

from cli_support import run_cli

DEADLINE = 20.0


def read_runs(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x: str) -> float:
    return float(x) if x != "" else math.nan


def g3(v: float) -> str:
    return "-" if not math.isfinite(v) else f"{v:.3g}"


def wilson(k: int, n: int) -> tuple[float, float]:
    z = 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    lo, hi = centre - half, centre + half
    return (0.0 if lo < 1e-12 else lo), (1.0 if 1 - hi < 1e-12 else hi)


def median(v):
    v = sorted(v)
    if not v:
        return math.nan
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("recovery")
    r = run_cli("reproduce", "recovery", "--runs", "6", "--output-dir", out, timeout=600)
    assert r.returncode == 0, r.stderr
    return out, r.stdout


@pytest.mark.parametrize("bench", ["symmetric_vtol_recovery", "pvtol_recovery"])
@pytest.mark.parametrize("realistic", [False, True])
def test_the_table_is_the_runs_csv_recomputed(reproduced, bench, realistic):
    out, stdout = reproduced
    runs = read_runs(out / (bench + ("_realistic" if realistic else "")) / "runs.csv")
    labels = list(dict.fromkeys(r["controller"] for r in runs))
    assert len(labels) >= 6
    # the benchmark's own block: from its heading to the next blank line
    heading = "symmetric ducted fan" if bench.startswith("symmetric") else "normalised PVTOL"
    starts = [i for i in range(len(stdout)) if stdout.startswith(heading, i)]
    assert len(starts) == 2, "an ideal and a realistic block"
    block = stdout[starts[1 if realistic else 0]:].split("\n\n")[0]
    assert ("REALISTIC" in block.splitlines()[0]) == realistic
    lines = {ln.split()[0]: ln for ln in block.splitlines() if ln.split() and ln.split()[0] in labels}
    assert set(lines) == set(labels), "every controller has a row"
    for label in labels:
        mine = [r for r in runs if r["controller"] == label]
        assert len(mine) == 6
        ok = [r for r in mine if r["status"] == "ok"]
        rec = [num(r["recovery_time"]) for r in ok if num(r["recovery_time"]) <= DEADLINE]
        lo, hi = wilson(len(rec), len(mine))
        cells = lines[label].split()
        assert cells[1] == g3(100 * len(rec) / len(mine)) + "%", (label, lines[label])
        assert cells[2] == "[" + g3(100 * lo) + "," and cells[3] == g3(100 * hi) + "]%", (label, lines[label])
        assert cells[4] == g3(median(rec)), (label, lines[label])
        assert cells[7] == g3(median([num(r["altitude_loss"]) for r in ok])), (label, lines[label])
        sat = median([num(r["time_saturated"]) for r in ok])
        assert cells[12] == g3(sat), (label, lines[label])
        assert (sat > 0) if realistic and label == "lqr-hover" else True, "LQR's demand exceeds the limits"
        if not realistic:
            assert sat == 0


def test_the_starts_cover_the_sphere_and_the_rates(reproduced):
    out, _ = reproduced
    runs = read_runs(out / "symmetric_vtol_recovery" / "runs.csv")
    first = [r for r in runs if r["controller"] == runs[0]["controller"]]
    # thrust-axis tilt arccos(R33), R33 = 1 - 2 (qx^2 + qy^2)
    tilts = [math.acos(max(-1.0, min(1.0, 1 - 2 * (num(r["initial_state.qx"]) ** 2 + num(r["initial_state.qy"]) ** 2))))
             for r in first]
    rates = [math.hypot(num(r["initial_state.omega_x"]), num(r["initial_state.omega_y"])) for r in first]
    assert max(tilts) > math.pi / 2, "some start is upside down"
    assert max(rates) <= 10 + 1e-12 and max(rates) > 2
    pv = read_runs(out / "pvtol_recovery" / "runs.csv")
    thetas = [abs(num(r["initial_state.theta"])) for r in pv if r["controller"] == pv[0]["controller"]]
    assert max(thetas) <= math.pi + 1e-12 and max(thetas) > math.pi / 2
