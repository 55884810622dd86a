"""The Python conveniences: success/message (as SciPy's results), to_pandas() of runs and
campaigns (checked against the CSV text parsed independently), Result.plot(), the progress bar
(driven by the engine's counters) and the plot module's exports."""

import csv
import inspect
import io
import sys

import numpy as np
import pytest

import vtolkit
import vtolkit.plot as vp
from vtolkit import _progress

pd = pytest.importorskip("pandas")


@pytest.fixture
def campaign_file(tmp_path, fig3_6):
    path = tmp_path / "tiny.yaml"
    path.write_text(f"""name: tiny
scenario: {fig3_6}
set:
  simulation: {{duration: 3, sample_period: 0.1}}
controllers:
  conventional: {{thrust_law: conventional}}
  modified: {{thrust_law: modified-nonnegative}}
runs: 24
seed: 5
sampling:
  - {{type: thesis-3.64, reading: radius-angle}}
""")
    return path


def test_success_and_message_of_runs(fig3_6):
    ok = vtolkit.simulate(fig3_6, **{"simulation.duration": 2})
    assert ok.success is True and ok.status == "ok"
    assert "t = 2 s" in ok.message
    cut = vtolkit.simulate(fig3_6, **{"simulation.max_steps": 5})
    assert cut.success is False and cut.status == "max_steps"
    assert "max_steps" in cut.message and f"{cut.t_end:g}" in cut.message


def test_result_to_pandas_equals_the_csv(fig3_6):
    r = vtolkit.simulate(fig3_6, **{"simulation.duration": 2})
    df = r.to_pandas()
    rows = list(csv.reader(io.StringIO(r.to_csv())))
    assert list(df.columns) == rows[0]
    assert len(df) == len(rows) - 1
    expected = np.array([[float(v) for v in row] for row in rows[1:]])
    np.testing.assert_array_equal(df.to_numpy(), expected)   # the CSV is shortest round-trip text
    assert df.attrs["status"] == "ok" and df.attrs["metrics"]["cost_total"] == r.metrics["cost_total"]
    df.iloc[0, 0] = 123.0                                    # a copy: the result is unchanged
    assert r.t[0] == 0.0


def test_campaign_to_pandas_success_and_message(campaign_file, tmp_path):
    mc = vtolkit.campaign(campaign_file, tmp_path / "out", threads=2, progress=False)
    df = mc.to_pandas()
    with open(mc.runs_csv, newline="") as f:
        rows = list(csv.reader(f))
    assert list(df.columns) == rows[0] and len(df) == len(rows) - 1 == 48
    j = rows[0].index("cost_total")
    expected = [float(r[j]) if r[j] else np.nan for r in rows[1:]]
    np.testing.assert_array_equal(df["cost_total"].to_numpy(), np.array(expected))
    assert list(df["controller"][:2]) == [rows[1][rows[0].index("controller")], rows[2][rows[0].index("controller")]]
    assert mc.success
    failed = sum(1 for r in rows[1:] if r[rows[0].index("status")] != "ok")
    assert mc.message.startswith("complete: 24 runs x 2 controllers")
    assert ("runs not ok" in mc.message) == (failed > 0)


def test_interrupted_campaign_is_not_a_success(campaign_file, tmp_path):
    core = vtolkit._require_core()
    flag = core.StopFlag()
    flag.set()  # stopped before the first run
    out = core.campaign(str(campaign_file), [], str(tmp_path / "cut"), 1, False, False, flag)
    mc = vtolkit.CampaignResult(out)
    assert not mc.success and mc.message.startswith("interrupted after 0 of 24 runs")
    assert flag.progress() == (1, 0, 24)


def test_to_pandas_without_pandas_says_how_to_install(fig3_6, monkeypatch):
    r = vtolkit.simulate(fig3_6, **{"simulation.duration": 1})
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="python3-pandas"):
        r.to_pandas()


class RecordingBar:
    bars = []

    def __init__(self, total, initial, desc, unit):
        self.total, self.n, self.desc, self.closed = total, initial, desc, False
        RecordingBar.bars.append(self)

    def update(self, k):
        assert k > 0
        self.n += k

    def close(self):
        self.closed = True


def test_progress_bar_follows_the_engine(campaign_file, tmp_path, monkeypatch):
    RecordingBar.bars = []
    monkeypatch.setattr(_progress, "tqdm_class", lambda: RecordingBar)
    vtolkit.campaign(campaign_file, tmp_path / "bar", threads=1, progress=True)
    assert len(RecordingBar.bars) == 1
    bar = RecordingBar.bars[0]
    assert (bar.total, bar.n, bar.closed, bar.desc) == (24, 24, True, "campaign")
    RecordingBar.bars = []
    vtolkit.campaign(campaign_file, tmp_path / "quiet", threads=1, progress=False)
    assert RecordingBar.bars == []


def test_progress_bar_starts_a_bar_per_campaign_stage():
    class Flag:  # (stage, done, total) as core.StopFlag.progress() reports them
        values = [(0, 0, 0), (1, 3, 10), (1, 10, 10), (2, 0, 4), (2, 4, 4)]

        def progress(self):
            return self.values.pop(0) if len(self.values) > 1 else self.values[0]

    RecordingBar.bars = []
    bar = _progress.CampaignBar(RecordingBar, Flag(), "table-3.1")
    for _ in range(4):
        bar.update()
    bar.close()
    assert [(b.desc, b.total, b.n, b.closed) for b in RecordingBar.bars] == \
        [("table-3.1", 10, 10, True), ("table-3.1 [2]", 4, 4, True)]


def test_progress_default_is_off_when_stderr_is_not_a_terminal(monkeypatch):
    monkeypatch.setattr(sys, "stderr", io.StringIO())
    assert _progress.wanted(None) is False
    assert _progress.wanted(True) is True and _progress.wanted(False) is False


def test_result_plot_picks_the_figure(fig3_6, source_dir):
    r = vtolkit.simulate(fig3_6, **{"simulation.duration": 2})
    assert len(r.plot().axes) == 8                                 # time_histories: 7 panels + path
    assert len(r.plot("path").axes) == 1
    r6 = vtolkit.simulate(source_dir / "scenarios" / "chapter5" / "hard_start.yaml",
                          **{"simulation.duration": 1})
    assert len(r6.plot().axes) == 6                                # cascade6_histories
    assert r6.plot("path3d").axes[0].name == "3d"
    fig = r.plot("states", columns=["x", "y", "theta"], ncols=2)
    assert [ax.get_title() for ax in fig.axes if ax.get_visible()] == ["x", "y", "theta"]
    with pytest.raises(ValueError, match="unknown plot kind 'nope'"):
        r.plot("nope")


def test_every_plot_function_is_exported():
    public = {name for name, obj in vars(vp).items()
              if inspect.isfunction(obj) and obj.__module__ == vp.__name__ and not name.startswith("_")}
    assert public <= set(vp.__all__), public - set(vp.__all__)
    for kind in vp.RUN_FIGURES:
        assert kind in vp.__all__
