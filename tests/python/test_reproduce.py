"""vtolkit.reproduce(): the same reproductions as `vtolkit reproduce`, PNGs included."""
import os

import pytest

import vtolkit


def test_reproductions_are_listed():
    names = [r[0] for r in vtolkit.reproductions()]
    for expected in ("fig3.4", "fig3.5", "fig3.6", "fig3.8", "fig4.2", "table-3.1", "chapter4", "chapter5", "chapter6"):
        assert expected in names


def test_reproduce_fig4_2_writes_csvs_and_three_pngs(tmp_path):
    r = vtolkit.reproduce("fig4.2", tmp_path, plot=True)
    pngs = [f for f in r["files"] if f.endswith(".png")]
    csvs = [f for f in r["files"] if f.endswith(".csv")]
    assert len(pngs) == 3 and len(csvs) == 3
    for f in r["files"]:
        assert os.path.getsize(f) > 0
    with open(pngs[0], "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    # the report carries A's singular roll command and C's full turn
    assert "A-plain" in r["report"] and "C-dynamic" in r["report"]
    a = vtolkit.plot.read_csv([c for c in csvs if "A-plain" in c][0])
    assert abs(a["u2"]).max() > 500


def test_unknown_reproduction_raises_scenario_error():
    with pytest.raises(vtolkit.ScenarioError, match="unknown reproduction"):
        vtolkit.reproduce("fig9.9")
