"""scripts/plot_fig2_7.py: the Fig. 2.7 layout of a 6DOF run (vtolkit.plot reads and saves)."""

import os
import subprocess
import sys

import vtolkit


def plot(source_dir, *args):
    env = dict(os.environ)
    env["PYTHONPATH"] = ""  # the script takes vtolkit.plot from its checkout
    return subprocess.run([sys.executable, str(source_dir / "scripts" / "plot_fig2_7.py"), *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=120)


def test_draws_fig2_7_from_a_6dof_run(source_dir, tmp_path):
    run = vtolkit.simulate(source_dir / "scenarios" / "thesis" / "fig2_7.yaml")
    assert min(run["T_z"]) < 0  # the feature the figure shows
    csv = tmp_path / "fig2_7.csv"
    run.to_csv(csv)
    out = tmp_path / "fig.png"
    proc = plot(source_dir, out, csv)
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes().startswith(b"\x89PNG") and out.stat().st_size > 5000


def test_a_pvtol_run_is_refused_with_the_missing_column(source_dir, tmp_path):
    csv = tmp_path / "pvtol.csv"
    vtolkit.simulate(source_dir / "scenarios" / "thesis" / "fig3_6.yaml").to_csv(csv)
    proc = plot(source_dir, tmp_path / "fig.png", csv)
    assert proc.returncode == 2
    assert "no column" in proc.stderr and str(csv) in proc.stderr
    assert not (tmp_path / "fig.png").exists()
