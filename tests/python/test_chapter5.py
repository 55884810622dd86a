"""Chapter 5 through the Python module: the 6DOF cascade from a scenario file or a dict (the same
path as the CLI), its structure visible in the result (the sphere error's Lyapunov value never
increases; the modified law never thrusts below zero), and the plots of vtolkit.plot /
scripts/plot_chapter5.py."""

import os
import subprocess
import sys

import numpy as np
import pytest

import vtolkit
import vtolkit.plot as vp


def hard_start(source_dir, **overrides):
    return vtolkit.simulate(source_dir / "scenarios" / "chapter5" / "hard_start.yaml", **overrides)


def test_simulate_the_6dof_cascade(source_dir):
    run = hard_start(source_dir)
    assert run.metadata["status"] == "ok"
    V = np.asarray(run["lyapunov"])
    assert np.all(np.diff(V) <= 1e-12 * (1 + V[:-1]))  # V' = -d2 |e_w|^2 <= 0
    assert min(run["T_bar"]) >= 0.0  # modified-nonnegative
    assert run.metrics["final_mu"] < 1e-3
    conv = hard_start(source_dir, **{"controller.thrust_law": "conventional"})
    assert conv.metrics["cost_u1"] > 3 * run.metrics["cost_u1"]


def test_a_bad_key_raises_scenario_error(source_dir):
    with pytest.raises(vtolkit.ScenarioError) as e:
        hard_start(source_dir, **{"controller.attitude_error": "quaternion"})
    assert "controller.attitude_error" in str(e.value) and "angles, sphere" in str(e.value)


def test_plots(source_dir, tmp_path):
    a = hard_start(source_dir)
    b = hard_start(source_dir, **{"controller.attitude_error": "angles"})
    fig = vp.cascade6_histories({"sphere": a, "angles": b})
    assert len(fig.axes) == 6
    vp.save(fig, tmp_path / "h.png")
    fig = vp.path3d({"sphere": a}, every=1.0)
    vp.save(fig, tmp_path / "p.png")
    assert (tmp_path / "p.png").read_bytes().startswith(b"\x89PNG")
    with pytest.raises(vp.InputError, match="missing column"):
        vp.cascade6_histories(vtolkit.simulate(source_dir / "scenarios" / "thesis" / "fig2_7.yaml"))


def test_plot_script(source_dir, tmp_path):
    csv = tmp_path / "run.csv"
    hard_start(source_dir).to_csv(csv)
    env = dict(os.environ)
    env["PYTHONPATH"] = ""
    proc = subprocess.run([sys.executable, str(source_dir / "scripts" / "plot_chapter5.py"), str(tmp_path / "out"),
                           str(csv)], capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    for suffix in ("_histories.png", "_path.png"):
        assert (tmp_path / ("out" + suffix)).stat().st_size > 5000
    bad = subprocess.run([sys.executable, str(source_dir / "scripts" / "plot_chapter5.py"), str(tmp_path / "x"),
                          str(tmp_path / "missing.csv")], capture_output=True, text=True, env=env, timeout=120)
    assert bad.returncode == 2


@pytest.mark.parametrize("scenario, overrides", [
    ("hard_start.yaml", {}),
    ("hard_start.yaml", {"controller.virtual_control": "dynamic", "controller.attitude_error": "angles"}),
    ("helix.yaml", {}),
])
def test_cascade6_controller_reproduces_the_run(source_dir, scenario, overrides):
    """vtolkit.Controller is the object the run integrates: at every sample its inputs and
    diagnostics equal the CSV's (memory from the delta columns, the reference at the sample time)."""
    path = source_dir / "scenarios" / "chapter5" / scenario
    run = vtolkit.simulate(path, **overrides)
    ctrl = vtolkit.Controller(path, **overrides)
    dynamic = overrides.get("controller.virtual_control") == "dynamic"
    assert ctrl.memory_size == (6 if dynamic else 0)
    names = ["delta_x", "delta_y", "delta_z", "delta_dot_x", "delta_dot_y", "delta_dot_z"]
    for k in range(0, len(run["t"]), max(1, len(run["t"]) // 25)):
        state = [run[n][k] for n in ctrl.state_names]
        memory = [run[n][k] for n in names] if dynamic else None
        out = ctrl.compute(state, memory, t=run["t"][k])
        for col in ("T_z", "tau_x", "tau_y", "tau_z", "T_bar_cmd", "k1", "error_angle", "lyapunov",
                    "r3d_x", "r3d_y", "r3d_z"):
            assert out[col] == pytest.approx(run[col][k], rel=1e-9, abs=1e-9), (col, k)
        # the plant's control-point thrust (2.47) of the applied input is the commanded one
        assert run["T_bar"][k] == pytest.approx(out["T_bar_cmd"], rel=1e-9, abs=1e-9)


def test_cascade6_controller_states_and_errors(source_dir):
    ctrl = vtolkit.Controller(source_dir / "scenarios" / "chapter5" / "hard_start.yaml")
    a = ctrl.compute({"x": 0.5, "z": -1.0, "roll": 0.4, "pitch": -0.2, "yaw": 0.3})
    q = ctrl.state({"roll": 0.4, "pitch": -0.2, "yaw": 0.3})[6:10]
    b = ctrl.compute({"x": 0.5, "z": -1.0, **dict(zip(("qw", "qx", "qy", "qz"), q))})
    assert a["T_z"] == pytest.approx(b["T_z"], abs=1e-12)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-12)
    # the angle convention is the scenario's (2.27): hard_start starts at roll 3, pitch 0.1, yaw 0.5
    run = vtolkit.simulate(source_dir / "scenarios" / "chapter5" / "hard_start.yaml")
    q0 = ctrl.state({"roll": 3.0, "pitch": 0.1, "yaw": 0.5})[6:10]
    assert q0 == pytest.approx([run[n][0] for n in ("qw", "qx", "qy", "qz")], abs=1e-12)
    with pytest.raises(KeyError, match="not both"):
        ctrl.compute({"roll": 0.1, "qw": 1.0})
    with pytest.raises(ValueError, match="shape"):
        ctrl.compute(np.zeros(6))
    # one Controller class serves every registered type: the PVTOL cascade has the PVTOL's state
    assert vtolkit.Controller(source_dir / "scenarios" / "thesis" / "fig3_6.yaml").state_names == vtolkit.CG_NAMES
