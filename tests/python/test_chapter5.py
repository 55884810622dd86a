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
