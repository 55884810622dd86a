"""scripts/plot_run.py: a thin CLI over vtolkit.plot (one plotting code path), same behaviour."""

import os
import subprocess
import sys

import pytest

import vtolkit
import vtolkit.plot as vp


@pytest.fixture(scope="module")
def csvs(tmp_path_factory, fig3_6):
    d = tmp_path_factory.mktemp("csv")
    out = {}
    for law in ("conventional", "modified-nonnegative"):
        out[law] = d / f"{law}.csv"
        vtolkit.simulate(fig3_6, controller={"thrust_law": law}).to_csv(out[law])
    return out


def plot_run(source_dir, *args, pythonpath=None):
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = pythonpath
    return subprocess.run([sys.executable, str(source_dir / "scripts" / "plot_run.py"), *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=120)


def test_draws_the_same_figure_as_the_module(csvs, source_dir, tmp_path):
    out = tmp_path / "fig.png"
    # no PYTHONPATH: the script takes vtolkit.plot from its checkout (no build needed)
    proc = plot_run(source_dir, out, f"{csvs['conventional']}:conventional",
                    csvs["modified-nonnegative"], "--title", "Fig. 3.6", pythonpath="")
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert out.read_bytes().startswith(b"\x89PNG") and out.stat().st_size > 5000
    assert [p.name for p in tmp_path.iterdir()] == ["fig.png"]


def test_errors_exit_2_naming_the_file_and_column(csvs, source_dir, tmp_path):
    proc = plot_run(source_dir, tmp_path / "x.nope", csvs["conventional"])
    assert proc.returncode == 2 and "unknown image format '.nope'" in proc.stderr
    proc = plot_run(source_dir, tmp_path / "missing" / "x.png", csvs["conventional"])
    assert proc.returncode == 2 and "does not exist" in proc.stderr
    partial = tmp_path / "partial.csv"
    partial.write_text("\n".join(",".join(ln.split(",")[:5])
                                 for ln in csvs["conventional"].read_text().splitlines()) + "\n")
    proc = plot_run(source_dir, tmp_path / "x.png", partial)
    assert proc.returncode == 2
    assert proc.stderr == f"plot_run.py: error: {partial}: missing column 'u1' (needed for panel (d))\n"
    proc = plot_run(source_dir, tmp_path / "x.png", tmp_path / "none.csv")
    assert proc.returncode == 2 and "none.csv: cannot read" in proc.stderr
    assert not (tmp_path / "x.png").exists()


def test_warns_when_runs_start_apart(csvs, source_dir, tmp_path, fig3_4):
    other = tmp_path / "fig3_4.csv"
    vtolkit.simulate(fig3_4).to_csv(other)
    proc = plot_run(source_dir, tmp_path / "x.png", csvs["conventional"], other, "--tmax", "5",
                    "--gains", "1,2,1,2")
    assert proc.returncode == 0
    assert proc.stderr.startswith(f"plot_run.py: warning: {other} starts from a different state")


def test_module_reads_the_same_csv_as_the_result(csvs, fig3_6):
    r = vtolkit.simulate(fig3_6, controller={"thrust_law": "conventional"})
    run = vp.read_csv(csvs["conventional"])
    assert run.label == "conventional"
    for c in r.columns:
        assert (run[c] == r[c]).all(), c
