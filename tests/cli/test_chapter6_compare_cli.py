"""`vtolkit reproduce chapter6` in small (--runs 2: still air from rest, and the headwind from 3 m
off): the printed comparison table is recomputed here from the campaign's runs.csv (means over the
runs that ended ok, the not-converged counts summed), and the per-run inversion quantities of
runs.csv (the registry's generic run quantities) are recomputed from the diagnostic columns of the
same run made with `vtolkit run` and written to a CSV. Also: the aero-aware cascade tracks every
reference closer than the drag-free one, and the new reference keys are validated."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from cli_support import REPO, read_csv, run_cli

CH6 = REPO / "scenarios" / "chapter6"


def read_runs(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x: str) -> float:
    return float(x) if x != "" else math.nan


def fmt(v: float, prec: int = 4) -> str:
    """The table's %.4g (C printf) formatting; '-' for NaN."""
    return "-" if not math.isfinite(v) else f"{v:.{prec}g}"


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("ch6")
    r = run_cli("reproduce", "chapter6", "--runs", "2", "--output-dir", out, timeout=600)
    assert r.returncode == 0, r.stderr
    return out, r.stdout


def table_rows(stdout: str):
    """{(reference, method): [cells]} of the comparison blocks."""
    rows, ref = {}, None
    for line in stdout.splitlines():
        if line.startswith("reference "):
            ref = line.split()[1]
        elif ref and line and not line.startswith("controller") and not line.startswith("|e|"):
            cells = line.split()
            if len(cells) >= 12 and "/" in cells[1]:
                rows[(ref, cells[0])] = cells
        if line.startswith("Hard starts"):
            break
    return rows


def test_the_table_is_the_runs_csv_recomputed(reproduced):
    out, stdout = reproduced
    runs = read_runs(out / "compare" / "runs.csv")
    rows = table_rows(stdout)
    assert len(rows) == 24, stdout
    for (ref, method), cells in rows.items():
        mine = [r for r in runs if r["controller"] == f"{ref}/{method}"]
        assert len(mine) == 2
        ok = [r for r in mine if r["status"] == "ok"]
        assert cells[1] == f"{len(ok)}/{len(mine)}"
        mean = lambda k: float(np.mean([num(r[k]) for r in ok])) if ok else math.nan  # noqa: E731
        assert cells[2] == fmt(mean("cost_mu")), (ref, method)
        assert cells[3] == fmt(mean("peak_mu"))
        finals = sorted(num(r["final_mu"]) for r in ok)
        assert cells[4] == fmt(float(np.median(finals)), 3) and cells[6] == fmt(max(finals), 3)
        assert cells[9] == fmt(mean("cost_thrust"))
        iters = cells[10].split("/")
        assert iters[0] == fmt(mean("inversion_iterations_mean"), 3)
        assert iters[1] == fmt(max(num(r["inversion_iterations_max"]) for r in ok))
        assert cells[11] == fmt(sum(num(r["inversion_failures"]) for r in mine))


def test_aero_inverse_tracks_closer_than_the_drag_free_cascade(reproduced):
    out, _ = reproduced
    runs = read_runs(out / "compare" / "runs.csv")
    by = {(r["controller"], r["run"]): r for r in runs}
    for ref in ("velocity", "helix", "figure-eight", "speed-step"):
        for run in ("0", "1"):
            num_, free = by[(f"{ref}/numerical", run)], by[(f"{ref}/drag-free", run)]
            assert num_["status"] == "ok"
            # at the end of 40 s: the numerical inverse tracks to centimetres, the drag-free cascade
            # lags by metres (at 10 m/s the drag is of the order of the weight)
            assert num(num_["final_mu"]) < 0.1, (ref, run)
            assert num(free["final_mu"]) > 10 * num(num_["final_mu"]), (ref, run)
            assert num(num_["inversion_failures"]) == 0
            # the drag-free row has no model: no iterations
            assert num(free["inversion_iterations_max"]) == 0
        # the RBF row inverts the noisy network, not the plant's model: a standing error appears
        # where the exact model leaves none (constant velocity: 1e-8)
        for run in ("0", "1"):
            if ref == "velocity":
                assert num(by[("velocity/numerical-RBF", run)]["final_mu"]) > 1e3 * num(by[("velocity/numerical", run)]["final_mu"])


def test_run_quantities_are_the_diagnostic_columns_reduced(reproduced, tmp_path):
    """Run 1 of figure-eight/numerical (headwind -6 m/s, state 1) again with `vtolkit run`: the
    campaign's inversion_* quantities are the mean / max / count of the CSV's diagnostic columns."""
    out, _ = reproduced
    runs = read_runs(out / "compare" / "runs.csv")
    row = next(r for r in runs if r["controller"] == "figure-eight/numerical" and r["run"] == "1")
    csv_path = tmp_path / "eight.csv"
    sets = ["controller.reference.type=figure-eight", "controller.reference.radius=30", "controller.reference.rate=0.3",
            "model.aero.wind.x=-6", "initial_state.lambda_x=3", "initial_state.lambda_y=-2", "initial_state.lambda_z=1",
            "initial_state.sigma_x=1", "initial_state.sigma_y=1", "initial_state.roll=0.5"]
    args = ["run", CH6 / "compare_template.yaml", "-o", csv_path, "-q"]
    for s in sets:
        args += ["--set", s]
    r = run_cli(*args, timeout=300)
    assert r.returncode == 0, r.stderr
    d = read_csv(csv_path)
    np.testing.assert_allclose(num(row["inversion_iterations_mean"]), np.mean(d["inversion_iterations"]), rtol=1e-12)
    assert num(row["inversion_iterations_max"]) == np.max(d["inversion_iterations"])
    assert num(row["inversion_failures"]) == np.sum(d["inversion_converged"] < 0.5)
    np.testing.assert_allclose(num(row["inversion_residual_max"]), np.max(d["inversion_residual"]), rtol=1e-12)
    assert np.mean(d["inversion_iterations"]) > 1  # Newton did work: the drag is on


def test_hard_starts_are_reported_run_by_run(reproduced):
    out, stdout = reproduced
    runs = read_runs(out / "hard_starts" / "runs.csv")
    assert {r["controller"] for r in runs} == {"numerical", "approximate", "drag-free"}
    text = stdout[stdout.index("Hard starts"):]
    assert "nearly inverted" in text and "inverted at rest" in text
    for r in runs:
        assert r["status"] == "ok"
        if r["controller"] == "numerical":
            assert num(r["final_mu"]) < 1e-6
        if r["controller"] == "drag-free":
            assert num(r["final_mu"]) > 1  # the downwind equilibrium, 7.96 m


@pytest.mark.parametrize("key, value, message", [
    ("controller.reference.radius", "2", "does not apply to reference.type speed-step"),
    ("controller.reference.ramp", "0", "reference.ramp"),
    ("controller.aero_model_scale", "-1", "aero_model_scale"),
    ("controller.aero_model_file", "nope.yaml", "cannot open the aero model file"),
])
def test_bad_reference_and_model_keys_are_refused(key, value, message, tmp_path):
    out = tmp_path / "x.csv"
    r = run_cli("run", CH6 / "compare_template.yaml", "--set", "controller.reference.type=speed-step",
                "--set", f"{key}={value}", "-o", out)
    assert r.returncode == 2, r.stdout
    assert message in r.stderr and "<command line --set>" in r.stderr, r.stderr
    assert not out.exists()
