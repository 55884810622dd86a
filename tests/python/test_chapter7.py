"""Chapter 7 through the Python module: vtolkit.plot.chapter7_win_rates reads the output of a real
`vtolkit reproduce chapter7` (--runs 6: each (eps, k) cell once, in each of the three blocks) and its
win counts equal the pairs counted here from each runs.csv; chapter7_robustness draws them."""

import csv
import subprocess

import pytest

from vtolkit import plot


@pytest.fixture(scope="module")
def reproduced(vtolkit_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("ch7py")
    r = subprocess.run([vtolkit_bin, "reproduce", "chapter7", "--runs", "6", "--output-dir", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return out


def test_win_rates_are_the_pairs_of_each_runs_csv(reproduced):
    rates = plot.chapter7_win_rates(reproduced)
    assert list(rates) == [b for b, _ in plot.CHAPTER7_BLOCKS]
    for block, by_cost in rates.items():
        with open(reproduced / block / "runs.csv", newline="") as f:
            rows = [r for r in csv.DictReader(f) if float(r["model.aero.cn_error.epsilon"]) > 0]
        base = {r["run"]: r for r in rows if r["controller"] == "full-backstepping"}
        for cost, by in by_cost.items():
            assert set(by) == {"filter-wn20", "filter-wn80", "aero-cascade"}
            for label, r in by.items():
                mine = [x for x in rows if x["controller"] == label]
                wins = sum(float(x[cost]) < float(base[x["run"]][cost]) for x in mine)
                assert len(mine) == 4  # eps > 0: four of the six cells
                assert (r["wins"], r["pairs"]) == (wins, 4), (block, cost, label)
                assert 0 <= r["low"] <= r["win_rate"] <= r["high"] <= 1


def test_chapter7_robustness_draws_every_bar(reproduced, tmp_path):
    fig = plot.chapter7_robustness(reproduced)
    axes = fig.get_axes()
    assert len(axes) == 3
    for ax in axes:
        assert len(ax.patches) == 3 * 3  # three controllers x three blocks
    out = tmp_path / "ch7.png"
    plot.save(fig, out)
    assert out.stat().st_size > 5000


def test_an_empty_directory_is_an_input_error(tmp_path):
    with pytest.raises(plot.InputError, match="no runs.csv"):
        plot.chapter7_win_rates(tmp_path)


def test_the_plant_error_is_in_the_typed_configuration(source_dir):
    import vtolkit
    ctrl = vtolkit.Controller(source_dir / "scenarios" / "chapter7" / "full_helix.yaml",
                              **{"model.plant_error.mass": 1.05, "model.plant_error.lever": 0.95})
    model = ctrl.config["model"]
    assert model["plant_error"] == {"mass": 1.05, "inertia": 1.0, "lever": 0.95}
    assert model["mass"] == 2.0  # the controller's model is unchanged
