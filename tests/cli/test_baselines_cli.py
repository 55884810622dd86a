"""The baseline controllers' example scenarios (scenarios/baselines/, docs/baselines.md) run from
the command line, end with status ok on their set-point or reference, and `vtolkit list` names
the three types."""

import pytest

from cli_support import REPO, read_json, run_cli

BASELINES = sorted((REPO / "scenarios" / "baselines").glob("*.yaml"))


def test_every_baseline_is_listed():
    r = run_cli("list")
    assert r.returncode == 0, r.stderr
    for name in ("se3-geometric", "lqr-hover", "approximate-linearisation", "px4-cascade"):
        assert name in r.stdout, name


@pytest.mark.parametrize("scenario", BASELINES, ids=lambda p: p.stem)
def test_baseline_scenario_runs_and_settles(scenario, tmp_path):
    summary = tmp_path / "s.json"
    r = run_cli("run", scenario, "--summary", summary, "-q")
    assert r.returncode == 0, r.stderr
    s = read_json(summary)
    assert s["status"] == "ok"
    assert s["metrics"]["final_error_cg"] < 1e-2, s["metrics"]["final_error_cg"]


def test_se3_heading_key_is_accepted_with_every_reference_type(tmp_path):
    # reference.yaw (the heading b1d) is not one of the path keys of a reference type
    summary = tmp_path / "s.json"
    r = run_cli("run", REPO / "scenarios" / "baselines" / "se3_symmetric_step.yaml",
                "--set", "controller.reference.yaw=0.5", "--summary", summary, "-q")
    assert r.returncode == 0, r.stderr
    assert read_json(summary)["status"] == "ok"


def test_hsm_gains_that_are_not_hurwitz_are_refused(tmp_path):
    # positive gains, but k4 k3 k2 = 4 < k2^2 + k4^2 k1 = 1 + 4 * 5: s^4 + 2 s^3 + 2 s^2 + s + 5
    out = tmp_path / "r.csv"
    r = run_cli("run", REPO / "scenarios" / "baselines" / "hsm_pvtol_hover.yaml",
                "--set", "controller.gains.k4=2", "--set", "controller.gains.k3=2",
                "--set", "controller.gains.k2=1", "--set", "controller.gains.k1=5", "-o", out)
    assert r.returncode == 2, r.stderr
    assert "not Hurwitz" in r.stderr and "controller.gains" in r.stderr
    assert not out.exists()


def test_aero_model_scale_without_a_drag_model_is_refused(tmp_path):
    scenario = tmp_path / "no_aero.yaml"
    scenario.write_text(
        "model: {type: symmetric-vtol, mass: 2.0, gravity: 9.81, inertia: {xx: 0.05, zz: 0.03}, "
        "eccentricity: 0.2}\n"
        "controller: {type: aero-cascade, aero_model_scale: 0.8}\n"
        "initial_state: {x: 1.0}\n"
        "simulation: {duration: 1, sample_period: 0.1}\n")
    out = tmp_path / "r.csv"
    r = run_cli("run", scenario, "-o", out)
    assert r.returncode == 2, r.stderr
    assert "aero_model_scale" in r.stderr and "needs a model.aero" in r.stderr
    assert not out.exists()
    # the same scenario without the key runs (the drag-free cascade)
    scenario.write_text(scenario.read_text().replace(", aero_model_scale: 0.8", ""))
    assert run_cli("run", scenario, "-o", out).returncode == 0
