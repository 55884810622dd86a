"""Chapter 6 from the command line: the aero-aware cascade (controller.type aero-cascade) in the
8 m/s wind of scenarios/chapter6/cylinder_wind.yaml ends on the set-point, where the drag-free
cascade of scenarios/chapter5/cylinder_wind.yaml (same vehicle, gains and wind) stands metres off.
The final error is read twice: the summary's final_mu and, independently, the control point
recomputed here from the CSV's CG state and quaternion (lambda = x + c r3, sigma = v + c r3')."""

from __future__ import annotations

import numpy as np

from cli_support import REPO, read_csv, read_json, run_cli

SCENARIOS = REPO / "scenarios"


def rotation(qw, qx, qy, qz):
    """R(q) for a unit quaternion (w, x, y, z), body -> inertial (written out independently)."""
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)]])


def final_control_point_error(d) -> float:
    """|[lambda; sigma]| at the last row (set-point: the origin at rest), c = Ixx/(m l) = 0.05/(2 x 0.2)."""
    c = 0.05 / (2.0 * 0.2)
    R = rotation(d["qw"][-1], d["qx"][-1], d["qy"][-1], d["qz"][-1])
    w = np.array([d["omega_x"][-1], d["omega_y"][-1], d["omega_z"][-1]])
    r3 = R[:, 2]
    r3_dot = R @ np.cross(w, [0.0, 0.0, 1.0])
    lam = np.array([d["x"][-1], d["y"][-1], d["z"][-1]]) + c * r3
    sig = np.array([d["vx"][-1], d["vy"][-1], d["vz"][-1]]) + c * r3_dot
    return float(np.sqrt(lam @ lam + sig @ sig))


def run(path, tmp_path, name):
    csv, js = tmp_path / f"{name}.csv", tmp_path / f"{name}.json"
    r = run_cli("run", path, "-o", csv, "--summary", js, "-q", timeout=300)
    assert r.returncode == 0, r.stderr
    return read_csv(csv), read_json(js)


def test_aero_cascade_in_wind_ends_on_the_set_point_the_drag_free_one_does_not(tmp_path):
    d6, s6 = run(SCENARIOS / "chapter6" / "cylinder_wind.yaml", tmp_path, "aero")
    d5, s5 = run(SCENARIOS / "chapter5" / "cylinder_wind.yaml", tmp_path, "free")
    assert s6["status"] == "ok" and s5["status"] == "ok"
    assert s6["metrics"]["final_mu"] < 1e-3
    assert s5["metrics"]["final_mu"] > 1.0  # 7.96 m downwind and above (docs/chapter6.md)
    assert final_control_point_error(d6) < 1e-3
    assert final_control_point_error(d5) > 1.0
    # the controller's inversion converged at every sample and its drag model saw the wind
    assert np.all(d6["inversion_converged"] == 1.0)
    assert d6["model_drag_x"][-1] > 4.0
    np.testing.assert_allclose(d6["model_drag_x"], d6["drag_x"], rtol=0, atol=1e-9)
