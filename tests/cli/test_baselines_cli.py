"""The baseline controllers' example scenarios (scenarios/baselines/, docs/baselines.md) run from
the command line, end with status ok on their set-point or reference, and `vtolkit list` names
the three types."""

import pytest

from cli_support import REPO, read_json, run_cli

BASELINES = sorted((REPO / "scenarios" / "baselines").glob("*.yaml"))


def test_every_baseline_is_listed():
    r = run_cli("list")
    assert r.returncode == 0, r.stderr
    for name in ("se3-geometric", "lqr-hover", "approximate-linearisation"):
        assert name in r.stdout, name


@pytest.mark.parametrize("scenario", BASELINES, ids=lambda p: p.stem)
def test_baseline_scenario_runs_and_settles(scenario, tmp_path):
    summary = tmp_path / "s.json"
    r = run_cli("run", scenario, "--summary", summary, "-q")
    assert r.returncode == 0, r.stderr
    s = read_json(summary)
    assert s["status"] == "ok"
    assert s["metrics"]["final_error_cg"] < 1e-2, s["metrics"]["final_error_cg"]
