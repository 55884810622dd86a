"""vtolkit.campaign(): the engine of `vtolkit mc` (same files, same numbers), and its runs table
feeding vtolkit.plot.monte_carlo with the win rates of the campaign summary."""

import json
import subprocess

import numpy as np
import pytest

import vtolkit
import vtolkit.plot as vp


@pytest.fixture
def campaign_file(tmp_path, fig3_6):
    path = tmp_path / "tiny.yaml"
    path.write_text(f"""name: tiny
scenario: {fig3_6}
set:
  simulation: {{duration: 4, sample_period: 0.05}}
controllers:
  conventional: {{thrust_law: conventional}}
  modified-nonnegative: {{thrust_law: modified-nonnegative}}
runs: 40
seed: 11
sampling:
  - {{type: thesis-3.64, reading: radius-angle}}
""")
    return path


def run_mc(vtolkit_bin, campaign, out, *args):
    return subprocess.run([vtolkit_bin, "mc", str(campaign), "--output-dir", str(out), *args],
                          capture_output=True, text=True, timeout=300)


def test_same_files_as_the_cli(campaign_file, vtolkit_bin, tmp_path):
    proc = run_mc(vtolkit_bin, campaign_file, tmp_path / "cli")
    assert proc.returncode == 0, proc.stderr
    mc = vtolkit.campaign(campaign_file, tmp_path / "py")
    assert mc.complete and mc.runs_done == 40 and mc.run_count == 40
    assert mc.controllers == ["conventional", "modified-nonnegative"]
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    assert (py_dir / "runs.csv").read_bytes() == (cli_dir / "runs.csv").read_bytes()
    assert json.loads((py_dir / "summary.json").read_text()) == \
        json.loads((cli_dir / "summary.json").read_text())
    assert mc.summary_table in proc.stdout
    one_thread = vtolkit.campaign(campaign_file, tmp_path / "one", threads=1)
    assert (tmp_path / "one" / "runs.csv").read_bytes() == (py_dir / "runs.csv").read_bytes()
    assert "tiny" in repr(one_thread)


def test_runs_table_and_win_rates_agree_with_the_summary(campaign_file, tmp_path):
    mc = vtolkit.campaign(campaign_file, tmp_path / "out", **{"set.simulation.duration": 3})
    runs = mc.runs
    assert list(runs)[:2] == ["run", "controller"]
    assert runs["cost_mu"].dtype == float and runs["controller"][1] == "modified-nonnegative"
    np.testing.assert_array_equal(runs["run"], np.repeat(np.arange(40), 2))
    rates = vp.win_rates(runs, ["cost_mu", "cost_u1", "cost_u2", "cost_total", "peak_abs_u2"])
    (pair,) = mc.summary["statistics"]["pairs"]
    assert (pair["a"], pair["b"]) == ("conventional", "modified-nonnegative")
    for metric, stats in rates.items():
        ours = stats["modified-nonnegative"]
        theirs = pair["metrics"][metric]
        assert ours["pairs"] == theirs["n"] and ours["excluded"] == theirs["excluded"], metric
        assert ours["wins"] == theirs["b_wins"] and ours["ties"] == theirs["ties"], metric
        assert 100 * ours["win_rate"] == pytest.approx(theirs["b_win_percent"], rel=1e-12), metric
    fig = vp.monte_carlo(mc.output_dir, title="tiny campaign")  # the output directory itself
    assert len(fig.axes) == 3 * 4  # cost_mu, cost_u1, cost_u2, cost_total
    vp.save(fig, tmp_path / "mc.png")
    assert (tmp_path / "mc.png").read_bytes().startswith(b"\x89PNG")


def test_stop_and_resume(campaign_file, tmp_path):
    stop = vtolkit._core.StopFlag()
    stop.set()  # as if interrupted at once
    out = tmp_path / "out"
    outcome = vtolkit._core.campaign(str(campaign_file), [], str(out), 0, False, False, stop)
    assert not outcome["complete"]
    assert (out / "runs.csv.partial").exists() and not (out / "runs.csv").exists()
    mc = vtolkit.campaign(campaign_file, out, resume=True)
    assert mc.complete and mc.runs_resumed == outcome["runs_done"]
    whole = vtolkit.campaign(campaign_file, tmp_path / "whole")
    assert (out / "runs.csv").read_bytes() == (tmp_path / "whole" / "runs.csv").read_bytes()
    assert whole.runs_csv.endswith("runs.csv")


def test_bad_campaign_raises_the_cli_message(campaign_file, vtolkit_bin, tmp_path):
    text = campaign_file.read_text().replace("runs: 40", "runs: -3")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    proc = run_mc(vtolkit_bin, bad, tmp_path / "cli")
    assert proc.returncode == 2
    with pytest.raises(vtolkit.ScenarioError) as info:
        vtolkit.campaign(bad, tmp_path / "py")
    assert str(info.value) == proc.stderr.strip()
    assert info.value.file == str(bad)
