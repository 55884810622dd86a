"""Chapter 5 from the command line: the 6DOF cascade scenarios run and their CSV is consistent with
an independent reconstruction (control point and attitude error recomputed here from the CG state and
the quaternion); the new keys are validated with file:line:col errors; and a 100-run version of the
6DOF Monte Carlo (scenarios/chapter5/table5_1.yaml, 1000 runs in `make bench`-sized runs) keeps its
conclusion: the modified non-negative thrust law beats the conventional one on the total cost.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from cli_support import REPO, read_csv, read_json, run_cli

CH5 = REPO / "scenarios" / "chapter5"


def rotation(qw, qx, qy, qz):
    """R(q) for a unit quaternion (w, x, y, z), body -> inertial (written out independently)."""
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)]])


@pytest.mark.parametrize("name", ["hard_start", "helix"])
def test_scenario_runs_and_its_columns_are_consistent(name, tmp_path):
    out = tmp_path / f"{name}.csv"
    r = run_cli("run", CH5 / f"{name}.yaml", "-o", out)
    assert r.returncode == 0, r.stderr
    d = read_csv(out)
    for k, v in d.items():
        assert np.all(np.isfinite(v)), k
    c = 0.02 / (1.0 * 0.1)  # Ixx / (m l) of both scenarios
    worst_lambda = worst_angle = 0.0
    for i in range(len(d["t"])):
        R = rotation(d["qw"][i], d["qx"][i], d["qy"][i], d["qz"][i])
        r3 = R[:, 2]
        lam = np.array([d["x"][i], d["y"][i], d["z"][i]]) + c * r3
        worst_lambda = max(worst_lambda, np.abs(lam - [d["lambda_x"][i], d["lambda_y"][i], d["lambda_z"][i]]).max())
        r3d = np.array([d["r3d_x"][i], d["r3d_y"][i], d["r3d_z"][i]])
        angle = np.arctan2(np.linalg.norm(np.cross(r3d, r3)), r3d @ r3)
        worst_angle = max(worst_angle, abs(angle - d["error_angle"][i]))
    assert worst_lambda < 1e-12
    assert worst_angle < 1e-9
    assert d["mu_norm"][-1] < 0.05  # settled by the end
    assert d["mu_norm"][0] > 0.5
    # the summary names the 6DOF metrics, not the PVTOL's
    # the rigid-body plant's metrics, with their units (the PVTOL's roll turns are not among them)
    assert "cost_u1" in r.stdout and "[m/s]" in r.stdout and "final_tilt" in r.stdout, r.stdout
    assert "turns" not in r.stdout and "final_theta" not in r.stdout


def test_cascade_in_wind_settles_at_a_plant_equilibrium(tmp_path):
    """model.aero reaches the 6DOF cascade's plant: the final state balances thrust, drag and weight,
    (Tz/m) r3 + A/m = g Ez, recomputed here from the CSV's quaternion, thrust and drag columns."""
    out = tmp_path / "wind.csv"
    r = run_cli("run", CH5 / "cylinder_wind.yaml", "-o", out)
    assert r.returncode == 0, r.stderr
    d = read_csv(out)
    m, g = 2.0, 9.81
    R = rotation(d["qw"][-1], d["qx"][-1], d["qy"][-1], d["qz"][-1])
    drag = np.array([d["drag_x"][-1], d["drag_y"][-1], d["drag_z"][-1]])
    residual = d["T_z"][-1] / m * R[:, 2] + drag / m - np.array([0.0, 0.0, g])
    assert np.abs(residual).max() < 1e-3
    assert drag[0] > 4.0  # the wind blows along +Ex: the drag is large and downwind
    assert d["lambda_x"][-1] > 1.0  # the vehicle is pushed downwind of the set-point


@pytest.mark.parametrize("model, key, value, expected", [
    ("pvtol", "controller.attitude_error", "sphere", "applies to model.type symmetric-vtol only, not pvtol"),
    ("6dof", "controller.epsilon", "0.1", "applies to model.type pvtol only, not symmetric-vtol"),
    ("6dof", "controller.deflection", "thesis-raw", "3D h2 is continuous"),
    ("6dof", "controller.reference.radius", "2", "does not apply to reference.type constant"),
    ("6dof", "controller.attitude_error", "euler", "expected one of: angles, sphere"),
    ("6dof", "controller.b0", "12", "expected a number < g"),
])
def test_bad_keys_are_refused_at_their_position(model, key, value, expected, tmp_path):
    path = tmp_path / "s.yaml"
    if model == "pvtol":
        path.write_text("model: {type: pvtol}\ncontroller:\n  type: cascade\n"
                        f"  {key.split('.', 1)[1]}: {value}\n"
                        "initial_state: {lambda_x: 1}\nsimulation: {duration: 1}\n")
    else:
        head, _, leaf = key.split(".", 1)[1].rpartition(".")
        body = f"  {leaf}: {value}\n" if not head else f"  {head}: {{{leaf}: {value}}}\n"
        path.write_text("model: {type: symmetric-vtol}\ncontroller:\n  type: cascade\n" + body +
                        "initial_state: {lambda_x: 1}\nsimulation: {duration: 1}\n")
    out = tmp_path / "out.csv"
    r = run_cli("run", path, "-o", out)
    assert r.returncode == 2, r.stderr
    assert re.search(rf"{re.escape(str(path))}:4:\d+", r.stderr), r.stderr
    assert key in r.stderr and expected in r.stderr, r.stderr
    assert not out.exists()


def test_six_dof_monte_carlo_keeps_its_conclusion(tmp_path):
    r = run_cli("mc", CH5 / "table5_1.yaml", "--set", "runs=100", "--output-dir", tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    stats = read_json(tmp_path / "summary.json")["statistics"]
    ctrl = stats["controllers"]

    def counts(name):
        return ctrl[name]["status"] if "status" in ctrl[name] else ctrl[name]["statuses"]

    # the sphere error is singularity-free: every run completes; the angles meet pitch +-pi/2
    assert counts("conventional-sphere") == {"ok": 100}
    assert counts("modified-nonnegative-sphere") == {"ok": 100}
    assert counts("conventional-angles").get("singular", 0) > 0
    pair = next(p for p in stats["pairs"]
                if {p["a"], p["b"]} == {"conventional-sphere", "modified-nonnegative-sphere"})
    m = pair["metrics"]
    modified_is_b = pair["b"] == "modified-nonnegative-sphere"
    win = m["cost_total"]["b_win_percent"] if modified_is_b else 100 - m["cost_total"]["b_win_percent"]
    # 1000 runs give 92.3% [90.5, 93.8]; 100 runs keep > 80% with a wide margin
    assert win > 80
    win_u1 = m["cost_u1"]["b_win_percent"] if modified_is_b else 100 - m["cost_u1"]["b_win_percent"]
    assert win_u1 > 80


def test_hard_starts_campaign(tmp_path):
    """scenarios/chapter5/hard_starts.yaml (also run by `vtolkit reproduce chapter5`): every
    sphere-error controller completes all five hard starts; the angles error reports the Euler
    singularity (never a non-finite value) for the conventional law from high rates."""
    r = run_cli("mc", CH5 / "hard_starts.yaml", "--output-dir", tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    ctrl = read_json(tmp_path / "summary.json")["statistics"]["controllers"]
    assert len(ctrl) == 18
    for label, c in ctrl.items():
        assert set(c["status"]) <= {"ok", "singular"}, (label, c["status"])
        if "-sphere-" in label:
            assert c["status"] == {"ok": 5}, label
            if not label.startswith("saturated-sphere-conventional"):
                assert c["metrics"]["settle_time"]["n"] == 5, label
    assert ctrl["plain-angles-conventional"]["status"].get("singular", 0) == 1
