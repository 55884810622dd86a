"""A paired campaign of two different controllers on one vehicle (the Chapter 5 cascade against
feedback linearisation on the symmetric vehicle) is measured by one set of metrics: the plant's,
with the same definition and unit for both, stated in the summary (docs/metrics.md)."""

from __future__ import annotations

import csv
import json

import numpy as np

from cli_support import REPO, run_cli

CAMPAIGN = REPO / "scenarios" / "comparisons" / "cascade_vs_feedback_linearisation.yaml"


def test_both_controllers_are_measured_by_the_plants_metrics(tmp_path):
    out = tmp_path / "cmp"
    r = run_cli("mc", CAMPAIGN, "--output-dir", out, "--set", "runs=16", "--threads", "2", timeout=120)
    assert r.returncode == 0, r.stderr
    # the summary states each metric's definition and unit, once, for the model
    assert "metrics (model symmetric-vtol, the same definition for every controller)" in r.stdout
    assert "cost_thrust [N s]: int |Tz - m g| dt" in r.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["campaign"]["model"] == "symmetric-vtol"
    assert s["metric_definitions"]["cost_mu"]["unit"] == "(m + m/s) s"
    assert s["metric_definitions"]["cost_torque"]["unit"] == "N m s"
    assert set(s["metric_definitions"]) == set(s["campaign"]["metrics"])
    with open(out / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    by = {c: [r for r in rows if r["controller"] == c] for c in ("cascade", "feedback-linearisation")}
    assert len(by["cascade"]) == len(by["feedback-linearisation"]) == 16
    assert all(r["status"] == "ok" for r in rows), {r["status"] for r in rows}

    def col(c, m):
        return np.array([float(r[m]) for r in by[c]])

    # what the definitions say, visible in the numbers: feedback linearisation regulates the CG,
    # the cascade its control point c = Ixx/(m l) = 0.2 m up the thrust axis, so at 10 s the CG
    # error is tiny for the first and at least the offset minus the remaining control-point error
    # for the second; feedback linearisation leaves the control point off (offset and the attitude
    # drifting on its unstable zero dynamics)
    c = 0.02 / (1.0 * 0.1)
    assert np.all(col("feedback-linearisation", "final_error_cg") < 1e-2)
    assert np.all(col("cascade", "final_error_cg") >= c - col("cascade", "final_mu") - 1e-9)
    assert np.all(col("feedback-linearisation", "final_mu") > 0.1)
    # the torque effort is one quantity for both (|tau| of the applied input, N m s)
    assert np.all(col("cascade", "cost_torque") > 0) and np.all(col("feedback-linearisation", "cost_torque") > 0)
