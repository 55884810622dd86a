"""vtolkit.plot: each figure writes a non-empty PNG with the expected axes; the Monte Carlo
figure and win rates on synthetic runs tables."""

import math
import os

import numpy as np
import pytest
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

import vtolkit
import vtolkit.plot as vp

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def assert_png(path):
    data = path.read_bytes()
    assert data.startswith(PNG_SIGNATURE) and len(data) > 5000, path
    leftovers = [p.name for p in path.parent.iterdir() if p.name.startswith(".")]
    assert leftovers == [], leftovers


@pytest.fixture(scope="module")
def fig3_6_pair(fig3_6):
    return {law: vtolkit.simulate(fig3_6, controller={"thrust_law": law})
            for law in ("conventional", "modified-nonnegative")}


@pytest.fixture(scope="module")
def chapter4(fig3_4):
    """Controllers A, B, C of section 4.3.3 from lambda(0) = (-1.285, 1.285)."""
    start = {"initial_state": {"lambda_x": -1.285, "lambda_y": 1.285},
             "simulation": {"duration": 8}}
    return {f"{name} ({vc})": vtolkit.simulate(fig3_4, controller={"thrust_law": "conventional",
                                                                     "virtual_control": vc}, **start)
            for name, vc in (("A", "plain"), ("B", "saturated"), ("C", "dynamic"))}


def test_time_histories(fig3_6_pair, tmp_path):
    fig = vp.time_histories(fig3_6_pair, title="Fig. 3.6")
    assert len(fig.axes) == 8
    # each time panel: one line per run, plus the reference in (a)-(c)
    assert [len(ax.get_lines()) for ax in fig.axes[:7]] == [3, 3, 3, 2, 2, 2, 2]
    assert fig.axes[3].get_lines()[0].get_label() == "conventional"
    out = vp.save(fig, tmp_path / "th.png")
    assert out == str(tmp_path / "th.png")
    assert_png(tmp_path / "th.png")


def test_time_histories_forms(fig3_6_pair, tmp_path):
    one = next(iter(fig3_6_pair.values()))
    assert len(vp.time_histories(one).axes) == 8
    assert len(vp.time_histories(list(fig3_6_pair.values()), reference=False, tmax=5).axes) == 8
    assert vp.time_histories(one).axes[3].get_lines()[0].get_label() == one.label
    # a run CSV as the CLI writes it, and a plain dict of columns
    one.to_csv(tmp_path / "run.csv")
    for run in (str(tmp_path / "run.csv"), vp.read_csv(tmp_path / "run.csv"), one.as_dict()):
        fig = vp.time_histories(run)
        assert len(fig.axes) == 8
        np.testing.assert_array_equal(fig.axes[4].get_lines()[0].get_ydata(), one["u2"])


def test_reference_is_the_desired_dynamics(fig3_6_pair):
    r = fig3_6_pair["conventional"]
    ref = vp.desired_dynamics(r, 10.0)
    # lambda_y'' = -lambda_y - 2 lambda_y' from lambda_y(0) = -1 at rest: -(1 + t) e^-t
    t = ref["t"]
    np.testing.assert_allclose(ref["lambda_y"], -(1 + t) * np.exp(-t), atol=1e-12)
    np.testing.assert_allclose(ref["lambda_x"], 0.0, atol=1e-15)
    p, v = vp.linear_response(1.0, 0.0, 4.0, 0.0, np.array([0.0, math.pi / 4]))  # undamped, w = 2
    np.testing.assert_allclose(p, [1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(v, [0.0, -2.0], atol=1e-12)


def test_time_histories_warns_on_different_starts(fig3_6_pair, fig3_4):
    runs = dict(fig3_6_pair, other=vtolkit.simulate(fig3_4))
    with pytest.warns(UserWarning, match="starts from a different state"):
        vp.time_histories(runs)


def test_missing_columns_name_the_run():
    with pytest.raises(vp.InputError, match=r"^bare: missing column 'u1' \(needed for panel \(d\)\)"):
        vp.time_histories({"bare": {"t": [0, 1], "lambda_x": [0, 0], "lambda_y": [0, 0]}})
    with pytest.raises(vp.InputError, match="ad_x"):
        vp.virtual_control_plane({"t": [0.0], "lambda_x": [0.0]})


def test_path_draws_the_vehicle_at_fixed_increments(chapter4, tmp_path):
    a = chapter4["A (plain)"]
    fig = vp.path(a, vehicle_every=0.5)
    assert len(fig.axes) == 1
    ax = fig.axes[0]
    vehicles = int(math.floor(a.t[-1] / 0.5)) + 1  # t = 0, 0.5, ..., 8
    # the path, two strokes per vehicle (wings, fuselage) and the target marker
    assert len(ax.get_lines()) == 1 + 2 * vehicles + 1
    # thrust arrows where u1 > 0
    assert len(ax.texts) == sum(np.interp(t, a.t, a["u1"]) > 0 for t in 0.5 * np.arange(vehicles))
    vp.save(fig, tmp_path / "path.png")
    assert_png(tmp_path / "path.png")

    fig = vp.path(chapter4, vehicle_every=1.0, reference=True)
    assert len(fig.axes) == 1
    assert len(vp.path(chapter4, vehicle_every=None).axes[0].texts) == 0
    with pytest.raises(ValueError, match="vehicle_every"):
        vp.path(a, vehicle_every=-1)


def test_virtual_control_plane(chapter4, tmp_path):
    fig = vp.virtual_control_plane(chapter4, title="Fig. 4.4")
    assert len(fig.axes) == 1
    ax = fig.axes[0]
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    assert len(circles) == 1
    assert circles[0].center == (0.0, -1.0) and circles[0].radius == pytest.approx(0.8)
    horizontal = sorted(ln.get_ydata()[0] for ln in ax.get_lines()
                        if len(ln.get_ydata()) == 2 and ln.get_ydata()[0] == ln.get_ydata()[1]
                        and ln.get_linestyle() == "-.")
    assert horizontal == [-0.5, 0.5]  # |a_dy| = b0
    singular = [ln for ln in ax.get_lines() if ln.get_marker() == "x"]
    assert len(singular) == 1 and tuple(singular[0].get_xydata()[0]) == (0.0, -1.0)
    # a_d and, for the cured virtual controls B and C, the plain a_d they cure (dashed)
    dashed = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert len(dashed) == 2
    c = chapter4["C (dynamic)"]
    np.testing.assert_array_equal(dashed[1].get_xdata(), c["ad_plain_x"])
    vp.save(fig, tmp_path / "vc.png")
    assert_png(tmp_path / "vc.png")
    # given explicitly (no config in a CSV-like run): drawn from the arguments
    fig = vp.virtual_control_plane({"ad_x": [0.0, 0.1], "ad_y": [1.0, -0.5]}, c0=0.5, b0=0.3)
    assert [p.radius for p in fig.axes[0].patches if isinstance(p, Circle)] == [0.5]


def test_draws_into_given_axes(chapter4):
    from matplotlib.figure import Figure
    fig = Figure()
    a, b = fig.subplots(1, 2)
    assert vp.path(chapter4, ax=a) is fig
    assert vp.virtual_control_plane(chapter4, ax=b) is fig
    assert len(fig.axes) == 2


def synthetic_table(n=200, seed=1):
    """Controllers A and B on n paired runs: B's cost is A's minus a known shift on 3/4 of them."""
    rng = np.random.default_rng(seed)
    a_mu = rng.uniform(1, 2, n)
    a_u = rng.uniform(0, 1, n)
    better = np.arange(n) % 4 != 0
    b_mu = np.where(better, a_mu - 0.1, a_mu + 0.1)
    b_u = a_u.copy()  # all ties
    rows = []
    for i in range(n):
        rows.append({"run": i, "controller": "A", "status": "ok", "cost_mu": a_mu[i], "cost_u2": a_u[i]})
        rows.append({"run": i, "controller": "B", "status": "ok", "cost_mu": b_mu[i], "cost_u2": b_u[i]})
    return rows


def test_win_rates_on_synthetic_runs():
    rows = synthetic_table()
    rates = vp.win_rates(rows)
    assert set(rates) == {"cost_mu", "cost_u2"}
    assert rates["cost_mu"]["B"] == {"win_rate": 0.75, "wins": 150, "losses": 50, "ties": 0,
                                     "pairs": 200, "excluded": 0}
    assert rates["cost_u2"]["B"]["ties"] == 200 and rates["cost_u2"]["B"]["win_rate"] == 0.0
    assert vp.win_rates(rows, "cost_mu", baseline="B")["cost_mu"]["A"]["win_rate"] == 0.25
    # a failed run excludes its pair, as the campaign summary counts
    rows[1]["status"] = "diverged"          # run 0 of B
    rows[2]["cost_mu"] = float("nan")       # run 1 of A
    r = vp.win_rates(rows, ["cost_mu"])["cost_mu"]["B"]
    assert r["pairs"] == 198 and r["excluded"] == 2


def test_table_forms_agree(tmp_path):
    rows = synthetic_table(40)
    columns = {k: [r[k] for r in rows] for k in rows[0]}
    structured = np.array([tuple(r.values()) for r in rows],
                          dtype=[("run", int), ("controller", "U8"), ("status", "U8"),
                                 ("cost_mu", float), ("cost_u2", float)])
    path = tmp_path / "runs.csv"
    path.write_text("run,controller,status,cost_mu,cost_u2\n" + "".join(
        f"{r['run']},{r['controller']},{r['status']},{r['cost_mu']!r},{r['cost_u2']!r}\n" for r in rows))
    expected = vp.win_rates(rows)
    for form in (columns, structured, path, str(path), tmp_path):
        assert vp.win_rates(form) == expected, type(form)


def test_monte_carlo_figure(tmp_path):
    rows = synthetic_table()
    for r in rows:
        if r["controller"] == "A":
            rows.append(dict(r, controller="C", cost_mu=r["cost_mu"] * 1.1))
    rows.append({"run": 999, "controller": "C", "status": "singular", "cost_mu": float("nan"),
                 "cost_u2": float("nan")})
    fig = vp.monte_carlo(rows, title="synthetic")
    assert len(fig.axes) == 6  # two costs x (histogram, ECDF, paired differences)
    labels = [t.get_text() for t in fig.axes[1].get_legend().get_texts()]
    assert labels[0] == "A (baseline)"
    assert labels[1] == "B: lower in 75.0% of 200 paired runs"
    assert labels[2] == "C: lower in 0.0% of 200 paired runs"
    hist_labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert hist_labels[2] == "C (1 of 201 failed)"
    diff_labels = [t.get_text() for t in fig.axes[5].get_legend().get_texts()]
    assert diff_labels[0] == "B: lower in 0.0%, tied in 100.0% of 200 paired runs"
    # the paired differences of B - A on cost_mu: -0.1 on 150 runs, +0.1 on 50
    counts = [p for p in fig.axes[2].patches]
    assert counts, "no paired-difference histogram"
    vp.save(fig, tmp_path / "mc.png")
    assert_png(tmp_path / "mc.png")
    fig = vp.monte_carlo(rows, costs="cost_mu", baseline="B", bins=10)
    assert len(fig.axes) == 3


def test_monte_carlo_bad_tables():
    with pytest.raises(vp.InputError, match="no runs"):
        vp.monte_carlo([])
    with pytest.raises(vp.InputError, match="has run 0 twice"):
        vp.win_rates([{"run": 0, "controller": "A", "cost_mu": 1.0}] * 2)
    with pytest.raises(vp.InputError, match="no cost column 'cost_x'"):
        vp.win_rates([{"run": 0, "controller": "A", "cost_mu": 1.0}], "cost_x")
    with pytest.raises(vp.InputError, match="no 'controller' column"):
        vp.win_rates({"run": [0], "cost_mu": [1.0]})


def test_save_is_atomic_and_checks_the_format(fig3_6_pair, tmp_path):
    fig = vp.time_histories(fig3_6_pair)
    target = tmp_path / "keep.png"
    target.write_bytes(b"old")
    with pytest.raises(ValueError, match="unknown image format '.nope'"):
        vp.save(fig, tmp_path / "x.nope")
    with pytest.raises(FileNotFoundError):
        vp.save(fig, tmp_path / "missing" / "x.png")
    vp.save(fig, target)
    assert_png(target)
    assert oct(os.stat(target).st_mode & 0o777) != "0o600"
    vp.save(fig, tmp_path / "x.svg")
    assert (tmp_path / "x.svg").read_text().lstrip().startswith("<?xml")


def test_figures_are_not_registered_with_pyplot(fig3_6_pair):
    import matplotlib.pyplot as plt
    before = len(plt.get_fignums())
    for _ in range(3):
        vp.time_histories(fig3_6_pair)
    assert len(plt.get_fignums()) == before
    assert isinstance(vp.time_histories(fig3_6_pair).axes[0].get_lines()[0], Line2D)
