"""Chapter 6 on the planar vehicle from the command line (docs/chapter6.md sections 11-12):
scenarios/chapter6/pvtol_velocity_tracking.yaml flies a velocity reference of 12 m/s forward and
1 m/s up into a 3 m/s headwind with aero-cascade on model.type pvtol. The velocity error is
recomputed here from the CSV's CG velocity and the reference velocity written out independently
(the septic blend), the drag ratio from the plant's drag columns."""

from __future__ import annotations

import numpy as np

from cli_support import REPO, read_csv, read_json, run_cli

SCENARIO = REPO / "scenarios" / "chapter6" / "pvtol_velocity_tracking.yaml"


def reference_velocity(t):
    """v_r(t): 0 until 2 s, (12, 1) m/s from 8 s, the septic smoothstep between."""
    s = np.clip((t - 2.0) / 6.0, 0.0, 1.0)
    h = 35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7
    return 12.0 * h, 1.0 * h


def run(tmp_path, name, *extra):
    csv, js = tmp_path / f"{name}.csv", tmp_path / f"{name}.json"
    r = run_cli("run", SCENARIO, "-o", csv, "--summary", js, "-q", *extra, timeout=300)
    assert r.returncode == 0, r.stderr
    return read_csv(csv), read_json(js)


def test_planar_velocity_tracking_with_drag_beyond_30_percent_of_the_weight(tmp_path):
    d, s = run(tmp_path, "aero")
    assert s["status"] == "ok"
    vx_r, vy_r = reference_velocity(d["t"])
    ev = np.hypot(d["vx"] - vx_r, d["vy"] - vy_r)
    assert ev[-1] < 1e-4
    np.testing.assert_allclose(d["velocity_error_x"], d["vx"] - vx_r, atol=1e-9)
    drag_ratio = np.hypot(d["drag_x"], d["drag_y"]) / (2.0 * 9.81)
    assert drag_ratio[-1] > 0.3
    assert np.all(d["inversion_converged"] == 1.0)
    np.testing.assert_allclose(d["model_drag_x"], d["drag_x"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(d["model_drag_y"], d["drag_y"], rtol=0, atol=1e-9)
    # the drag-free inversion (the PVTOL cascade's) leaves a standing velocity error in the same run
    d0, s0 = run(tmp_path, "free", "--set", "controller.aero_model=none")
    assert s0["status"] == "ok"
    vx_r, vy_r = reference_velocity(d0["t"])
    assert np.hypot(d0["vx"] - vx_r, d0["vy"] - vy_r)[-1] > 1.0


def test_pvtol_aero_needs_si_gravity(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("model: {type: pvtol, aero: {type: first-order}}\ncontroller: {type: aero-cascade}\n"
                   "initial_state: {}\nsimulation: {duration: 1}\n")
    r = run_cli("run", bad, "-o", tmp_path / "x.csv", "-q")
    assert r.returncode == 2
    assert "model.gravity" in r.stderr and "SI" in r.stderr
    assert not (tmp_path / "x.csv").exists()
