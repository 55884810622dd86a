"""`vtolkit report` without a browser (tests/report loads the page in Chromium): what the page
carries, and its bad inputs (exit 2, a message naming the file, no output written or replaced)."""

from __future__ import annotations

import csv
import json
import re
import shutil
from pathlib import Path

import pytest

from cli_support import REPO, SCENARIOS, read_csv, run_cli


def page_data(html: Path) -> dict:
    m = re.search(r'<script type="application/json" id="vtolkit-data">(.*?)</script>', html.read_text(), re.S)
    assert m, "no data element"
    return json.loads(m.group(1).replace("<\\/", "</"))


@pytest.fixture(scope="module")
def campaign(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("report_cli") / "t31"
    r = run_cli("mc", REPO / "scenarios/thesis/table3_1.yaml", "--set", "runs=4", "--set",
                "set.simulation.duration=6", "--output-dir", out, "--threads", "2")
    assert r.returncode == 0, r.stderr
    return out


def test_campaign_page_replays_the_chosen_runs(campaign, tmp_path):
    html = tmp_path / "r.html"
    r = run_cli("report", campaign, "-o", html, "--replay", "1,3")
    assert r.returncode == 0, r.stderr
    data = page_data(html)
    with open(campaign / "runs.csv", newline="") as f:
        rows = {(int(x["run"]), x["controller"]): x for x in csv.DictReader(f)}
    assert {(p["run"], p["controller"]) for p in data["replays"]} == \
        {(i, c) for i in (1, 3) for c in ("conventional", "modified-nonnegative")}
    for p in data["replays"]:
        row, tr = rows[(p["run"], p["controller"])], p["trajectory"]
        assert p["rerun_matches"] and p["status"] == row["status"]
        # eps = 0: the CG is the control point, so the first sample is the run's sampled state
        assert tr["t"][0] == 0
        assert tr["x"][0] == pytest.approx(float(row["initial_state.lambda_x"]), abs=1e-12)
        assert tr["y"][0] == pytest.approx(float(row["initial_state.lambda_y"]), abs=1e-12)
        assert tr["theta"][0] == pytest.approx(float(row["initial_state.theta"]), abs=1e-12)
        assert tr["t"][-1] == pytest.approx(float(row["t_end"]))
        assert tr["reference"] == [0.0, 0.0]
    # the summary is summary.json's, as written
    assert data["statistics"] == json.loads((campaign / "summary.json").read_text())["statistics"]
    # per-run metrics for the histograms: runs.csv's column of each controller
    conv = [float(x["cost_total"]) for (i, c), x in sorted(rows.items()) if c == "conventional"]
    assert data["per_run"]["conventional"]["cost_total"] == conv
    assert "three" not in html.read_text()[:5000]  # a 2D page carries no three.js


def test_run_csv_page(tmp_path):
    csv_path, js = tmp_path / "run.csv", tmp_path / "run.json"
    r = run_cli("run", SCENARIOS / "fig3_6.yaml", "-q", "-o", csv_path, "--summary", js)
    assert r.returncode == 0, r.stderr
    html = tmp_path / "run.html"
    r = run_cli("report", csv_path, "-o", html, "--max-frames", "50")
    assert r.returncode == 0, r.stderr
    data = page_data(html)
    series = read_csv(csv_path)
    tr = data["replays"][0]["trajectory"]
    assert len(tr["t"]) == 50 and tr["t"][0] == series["t"][0] and tr["t"][-1] == series["t"][-1]
    k = list(series["t"]).index(tr["t"][20])
    assert (tr["x"][20], tr["y"][20], tr["theta"][20], tr["u1"][20]) == \
        (series["x"][k], series["y"][k], series["theta"][k], series["u1"][k])
    assert data["run_summary"]["metrics"] == json.loads(js.read_text())["metrics"]


def assert_refused(args, out: Path, *needles):
    r = run_cli("report", *args, "-o", out)
    assert r.returncode == 2, (r.returncode, r.stderr)
    for n in needles:
        assert n in r.stderr, r.stderr
    return r


def test_bad_inputs_exit_2_and_write_nothing(campaign, tmp_path):
    out = tmp_path / "r.html"
    assert_refused([tmp_path / "nothing"], out, "nothing", "no such file")
    assert_refused([SCENARIOS / "table3_1.yaml"], out, "is a campaign file")
    assert_refused([campaign, "--replay", "9"], out, "--replay", "run 9")
    assert_refused([campaign, "--replay", "x"], out, "--replay")
    broken = tmp_path / "broken"
    shutil.copytree(campaign, broken)
    (broken / "summary.json").write_text('{"campaign": ')
    assert_refused([broken], out, "summary.json", "not JSON")
    (broken / "summary.json").unlink()
    assert_refused([broken], out, "summary.json", "missing")
    shutil.copy(campaign / "summary.json", broken / "summary.json")
    with open(broken / "runs.csv", "a") as f:
        f.write("1,conventional,0.1\n")
    assert_refused([broken], out, "runs.csv", "fields")
    assert not out.exists()
    partial = tmp_path / "partial"
    partial.mkdir()
    (partial / "runs.csv.partial").write_text("run\n")
    assert_refused([partial], out, "--resume")
    bad_csv = tmp_path / "bad.csv"
    bad_csv.write_text("t,x\n0,1\n")
    assert_refused([bad_csv], out, "bad.csv", "columns")
    # an existing output is left as it was
    out.write_text("before")
    assert_refused([bad_csv], out)
    assert out.read_text() == "before"
    assert_refused([campaign], tmp_path / "no" / "r.html", "no directory")
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".report-")] == []
