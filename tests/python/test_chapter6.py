"""Chapter 6 through the Python module: vtolkit.Controller serves the aero-aware cascade
(controller.type aero-cascade) as every registered type. At the samples of a figure-eight run in a
headwind its inputs and diagnostics are the run's; its modelled drag is the plant's drag column
(exact knowledge) and, with aero_model_scale 0.8, 0.8 times it (the drag is linear in CN);
and the plot script of docs/chapter6.md draws the comparison."""

import os
import subprocess
import sys

import numpy as np
import pytest

import vtolkit

EIGHT = {"controller.reference.type": "figure-eight", "controller.reference.radius": 30,
         "controller.reference.rate": 0.3, "model.aero.wind.x": -6, "simulation.duration": 8}


def template(source_dir):
    return source_dir / "scenarios" / "chapter6" / "compare_template.yaml"


@pytest.mark.parametrize("inversion", ["numerical", "approximate"])
def test_aero_cascade_controller_reproduces_the_run(source_dir, inversion):
    overrides = dict(EIGHT, **{"controller.inversion": inversion})
    run = vtolkit.simulate(template(source_dir), **overrides)
    ctrl = vtolkit.Controller(template(source_dir), **overrides)
    assert ctrl.memory_size == 0
    for k in range(0, len(run["t"]), max(1, len(run["t"]) // 20)):
        out = ctrl.compute([run[n][k] for n in ctrl.state_names], t=run["t"][k])
        for col in ("T_z", "tau_x", "tau_y", "tau_z", "T_bar_cmd", "r3d_x", "r3d_y", "r3d_z",
                    "inversion_iterations", "inversion_converged", "model_drag_x", "model_drag_y"):
            assert out[col] == pytest.approx(run[col][k], rel=1e-9, abs=1e-9), (col, k)
        # the controller's drag model is the plant's (the plant's own drag column, same state)
        for axis in "xyz":
            assert out["model_drag_" + axis] == pytest.approx(run["drag_" + axis][k], rel=1e-12, abs=1e-12)
    if inversion == "numerical":
        assert np.all(run["inversion_converged"] == 1.0)
        assert np.max(run["inversion_residual"]) < 1e-9
        assert np.mean(run["inversion_iterations"]) > 1
    else:
        assert np.all(run["inversion_iterations"] == 2)  # the default two passes


def test_aero_model_scale_scales_the_controllers_drag(source_dir):
    run = vtolkit.simulate(template(source_dir), **EIGHT)
    ctrl = vtolkit.Controller(template(source_dir), **dict(EIGHT, **{"controller.aero_model_scale": 0.8}))
    k = len(run["t"]) // 2
    out = ctrl.compute([run[n][k] for n in ctrl.state_names], t=run["t"][k])
    assert abs(run["drag_x"][k]) > 1.0  # 16 m/s of headwind airspeed: a drag of newtons
    for axis in "xyz":
        assert out["model_drag_" + axis] == pytest.approx(0.8 * run["drag_" + axis][k], rel=1e-12, abs=1e-12)


def test_plot_chapter6_script(source_dir, vtolkit_bin, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    runs = {}
    for label, extra in (("numerical", {}), ("drag-free", {"controller.aero_model": "none"})):
        args = ["--set", "controller.reference.type=figure-eight", "--set", "controller.reference.radius=30",
                "--set", "controller.reference.rate=0.3", "--set", "simulation.duration=6"]
        for key, value in extra.items():
            args += ["--set", f"{key}={value}"]
        csv = tmp_path / f"{label}.csv"
        r = subprocess.run([vtolkit_bin, "run",
                            str(template(source_dir)), "-o", str(csv), "-q", *args],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        runs[label] = csv
    table = tmp_path / "runs.csv"  # a campaign runs.csv in miniature (two references x two controllers)
    table.write_text("run,controller,status,cost_mu,final_mu\n"
                     "0,helix/numerical,ok,3.0,0.01\n0,helix/drag-free,ok,90,5.3\n"
                     "0,velocity/numerical,ok,2.0,0.002\n0,velocity/drag-free,ok,120,7.1\n")
    out = tmp_path / "fig"
    r = subprocess.run([sys.executable, str(source_dir / "scripts" / "plot_chapter6.py"), str(out),
                        *(f"{p}:{label}" for label, p in runs.items()), "--table", str(table)],
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    for suffix in ("_errors.png", "_path3d.png", "_table.png"):
        assert (tmp_path / ("fig" + suffix)).stat().st_size > 5000
    bad = subprocess.run([sys.executable, str(source_dir / "scripts" / "plot_chapter6.py"), str(out),
                          str(tmp_path / "missing.csv")], capture_output=True, text=True, env=env, timeout=120)
    assert bad.returncode == 2 and "missing.csv" in bad.stderr
