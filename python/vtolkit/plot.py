"""Figures in the layouts of the thesis (matplotlib, Agg canvas; no display needed).

- ``time_histories(runs)``: Figs 3.4-3.6: ``|mu|``, lambda_x, lambda_y, u1, u2, zeta1, ``|psi|``
  against time and the (lambda_x, lambda_y) path, with the desired translational dynamics
  mu' = f(mu) (3.17)
- ``path(runs, vehicle_every=0.5)``: Figs 4.2 and 4.5: the path with the vehicle drawn at fixed
  time increments (body and thrust arrow)
- ``virtual_control_plane(runs)``: Fig. 4.4: a_d trajectories, the singular point (0, -g), the
  circle ``|a_d - g| = c0 g`` and the saturated bound ``|a_dy| = b0``
- ``monte_carlo(table)``: paired distributions of each cost per controller (histogram, ECDF,
  paired differences) with the win rate against a baseline
- ``cascade6_histories(runs)``, ``path3d(runs)``: the 6DOF cascade of Chapter 5
- ``states(runs, columns)``: any columns against time
- ``chapter7_robustness(output_dir)``: the win rates of `vtolkit reproduce chapter7` against full
  backstepping, per block of conditions, with 95% Wilson intervals (``chapter7_win_rates`` returns
  the numbers)
- ``save(fig, path)``: write atomically (temporary file + os.replace)

`runs` is one run, a list of runs, or a dict label -> run. A run is a vtolkit.Result, the path of a
run CSV (the files ``vtolkit run -o`` writes; or a Run from read_csv()), or any mapping of column
name -> array.
Each function returns the matplotlib Figure. Figures are built on an Agg canvas without pyplot,
so nothing is registered globally (no figure accumulates) and no display backend is touched;
pass ``fig=`` / ``ax=`` to draw into a figure of your own (e.g. from pyplot in Jupyter).
"""

import csv
import math
import os
import tempfile
import warnings
from collections.abc import Mapping

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle

__all__ = ["time_histories", "path", "virtual_control_plane", "monte_carlo", "win_rates", "save",
           "image_formats", "read_csv", "check_time_history_columns", "linear_response",
           "desired_dynamics", "InputError", "Run", "chapter7_win_rates", "chapter7_robustness"]


class InputError(ValueError):
    """A run or table lacks what a figure needs (a column, rows), or a file cannot be read.
    The message starts with the file (or label) it is about."""


# ---------------------------------------------------------------------------------------------
# runs
# ---------------------------------------------------------------------------------------------

class Run:
    """A run as the figures see it: a label, columns by name, and (for a vtolkit.Result) its
    typed scenario ``config``; ``where`` names it in messages (its file, or its label)."""

    def __init__(self, label, columns, config=None, where=None):
        self.label = label
        self.columns = columns  # name -> 1-D array
        self.config = config
        self.where = where or label

    def __getitem__(self, name):
        return self.columns[name]

    def __contains__(self, name):
        return name in self.columns

    def has(self, name):
        return name in self.columns


def read_csv(path, label=None):
    """Read a run CSV (one header line, numeric rows; blank lines and '#' lines skipped) into a
    Run labelled `label` (default: the file's stem). Raises InputError naming the file."""
    path = os.fspath(path)
    try:
        with open(path, newline="") as f:
            lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror or e}") from None
    if not lines:
        raise InputError(f"{path}: empty file (no header line)")
    reader = csv.reader(lines)
    header = [h.strip() for h in next(reader)]
    rows = []
    for lineno, row in enumerate(reader, start=2):
        if len(row) != len(header):
            raise InputError(f"{path}: data row {lineno}: {len(row)} fields, header has {len(header)}")
        try:
            rows.append([float(v) for v in row])
        except ValueError:
            bad = next(v for v in row if not _is_float(v))
            raise InputError(f"{path}: data row {lineno}: not a number: {bad!r}") from None
    if not rows:
        raise InputError(f"{path}: no data rows after the header")
    data = np.asarray(rows, dtype=float)
    if label is None:
        label = os.path.splitext(os.path.basename(path))[0]
    return Run(label, {name: data[:, j] for j, name in enumerate(header)}, where=path)


def _is_float(v):
    try:
        float(v)
        return True
    except ValueError:
        return False


def _is_run_like(obj):
    return isinstance(obj, Run) or (hasattr(obj, "columns") and hasattr(obj, "__getitem__")
                                    and not isinstance(obj, Mapping))


def _one_run(obj, label=None, index=0):
    if isinstance(obj, (str, os.PathLike)):  # a run CSV
        return read_csv(obj, label)
    if isinstance(obj, Run):
        if label is not None and label != obj.label:
            return Run(label, obj.columns, obj.config, obj.where)
        return obj
    if _is_run_like(obj):  # a vtolkit.Result (or anything with .columns and [name])
        lab = label if label is not None else getattr(obj, "label", None) or f"run {index + 1}"
        cols = {c: np.asarray(obj[c]) for c in obj.columns}
        return Run(lab, cols, getattr(obj, "config", None), lab)
    if isinstance(obj, Mapping):  # column name -> array
        lab = label if label is not None else f"run {index + 1}"
        return Run(lab, {str(k): np.asarray(v, dtype=float) for k, v in obj.items()}, None, lab)
    raise TypeError(f"expected a vtolkit.Result, a plot.Run or a mapping of columns, got "
                    f"{type(obj).__name__}")


def _runs(results):
    """One run, a sequence of runs or a dict label -> run, as a list of Run."""
    if isinstance(results, (Run, str, os.PathLike)) or _is_run_like(results):
        runs = [_one_run(results)]
    elif isinstance(results, Mapping):
        values = list(results.values())
        if values and all(isinstance(v, (Run, Mapping, str, os.PathLike)) or _is_run_like(v)
                          for v in values):
            runs = [_one_run(v, str(k), i) for i, (k, v) in enumerate(results.items())]
        else:  # a single run given as its columns
            runs = [_one_run(results)]
    else:
        runs = [_one_run(r, None, i) for i, r in enumerate(results)]
    if not runs:
        raise InputError("no runs to plot")
    return runs


def _need(run, names, why):
    for name in names:
        if name not in run:
            raise InputError(f"{run.where}: missing column '{name}' (needed for {why})")


def _new_figure(fig, **kwargs):
    if fig is not None:
        return fig
    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def _gravity(run, default=1.0):
    if run.config is not None:  # the controller's g if it has one, else the model's
        return float(run.config["controller"].get("gravity", run.config["model"]["gravity"]))
    return default


# ---------------------------------------------------------------------------------------------
# desired translational dynamics mu' = f(mu) (3.17)
# ---------------------------------------------------------------------------------------------

STATE = ("lambda_x", "sigma_x", "lambda_y", "sigma_y")


def linear_response(p0, v0, c1, c2, t):
    """Solution of p'' = -c1 p - c2 p' with p(0) = p0, p'(0) = v0 at times t >= 0.

    exp(A t) for A = [[0, 1], [-c1, -c2]] by the 2x2 formula::

        exp(A t) = e^{tau t} (C(t) I + S(t) (A - tau I)),  tau = -c2/2,  q^2 = tau^2 - c1,
        C = cosh(q t),  S = sinh(q t)/q  (S -> t as q -> 0),

    in complex arithmetic so that real, repeated and complex roots are one case.
    """
    t = np.asarray(t, dtype=float)
    tau = -0.5 * c2
    q = np.sqrt(complex(tau * tau - c1))
    qt = q * t
    cosh = np.cosh(qt)
    small = np.abs(qt) < 1e-4
    with np.errstate(divide="ignore", invalid="ignore"):
        sinh_q = np.where(small, t * (1 + qt * qt / 6), np.sinh(qt) / (q if q != 0 else 1))
    growth = np.exp(tau * t)
    # A - tau I = [[-tau, 1], [-c1, -c2 - tau]]
    p = growth * (cosh * p0 + sinh_q * (-tau * p0 + v0))
    v = growth * (cosh * v0 + sinh_q * (-c1 * p0 + (-c2 - tau) * v0))
    return p.real, v.real


def _gains(run, gains):
    if gains is not None:
        values = [float(g) for g in gains]
        if len(values) != 4 or not all(math.isfinite(v) for v in values):
            raise ValueError(f"gains: expected four finite numbers c11, c12, c21, c22, got {gains!r}")
        return values
    if run.config is not None:
        g = run.config["controller"]["gains"]
        return [g["c11"], g["c12"], g["c21"], g["c22"]]
    return [1.0, 2.0, 1.0, 2.0]  # the thesis's gains


def desired_dynamics(run, t_end, gains=None, samples=2001):
    """The desired translational dynamics mu' = f(mu) (3.17) from the first row of `run`: the
    linear response lambda'' = -c1 lambda - c2 lambda' per axis (horizontal c11, c12; vertical
    c21, c22: from `gains`, else the run's scenario, else the thesis's 1, 2, 1, 2)."""
    run = _one_run(run)
    for name in STATE:
        if name not in run:
            raise InputError(f"{run.where}: missing column '{name}' (needed for the reference "
                             "mu' = f(mu); use --no-reference / reference=False to plot without it)")
    c11, c12, c21, c22 = _gains(run, gains)
    t0 = float(run["t"][0])
    t = np.linspace(t0, max(t_end, t0), samples)
    lx, sx = linear_response(run["lambda_x"][0], run["sigma_x"][0], c11, c12, t - t0)
    ly, sy = linear_response(run["lambda_y"][0], run["sigma_y"][0], c21, c22, t - t0)
    return {"t": t, "lambda_x": lx, "lambda_y": ly, "mu_norm": np.sqrt(lx**2 + sx**2 + ly**2 + sy**2)}


# ---------------------------------------------------------------------------------------------
# (1) time histories, Figs 3.4-3.6
# ---------------------------------------------------------------------------------------------

# Columns every run needs, with what needs them.
TIME_HISTORY_COLUMNS = {
    "t": "the time axis",
    "lambda_x": "panels (b) and (h)",
    "lambda_y": "panels (c) and (h)",
    "u1": "panel (d)",
    "u2": "panel (e)",
    "zeta1": "panel (f)",
    "psi_norm": "panel (g)",
}
PANELS = [
    ("(a)", "mu_norm", r"$\|\mu\|$", True),
    ("(b)", "lambda_x", r"$\lambda_x$", True),
    ("(c)", "lambda_y", r"$\lambda_y$", True),
    ("(d)", "u1", r"$u_1$", False),
    ("(e)", "u2", r"$u_2$", False),
    ("(f)", "zeta1", r"$\zeta_1$", False),
    ("(g)", "psi_norm", r"$\|\psi\|$", False),
]
STYLES = ["-", "--", "-.", (0, (5, 1, 1, 1, 1, 1))]
REFERENCE_STYLE = dict(color="0.35", linestyle=":", linewidth=1.6,
                       label=r"Desired translational dynamics: $\dot\mu = f(\mu)$")


def check_time_history_columns(run):
    """Raise InputError unless `run` has what time_histories() draws (``|mu|`` may be computed from
    the control-point state when there is no mu_norm column)."""
    for name, why in TIME_HISTORY_COLUMNS.items():
        _need(run, [name], why)
    if "mu_norm" not in run:
        for name in STATE:
            if name not in run:
                raise InputError(
                    f"{run.where}: missing column '{name}' (needed to compute |mu| for panel (a), "
                    "as there is no 'mu_norm' column)")


def time_histories(results, *, reference=True, gains=None, tmax=None, title=None, fig=None):
    """The panel layout of the thesis's Figs 3.4-3.6: (a) ``|mu|``, (b) lambda_x, (c) lambda_y,
    (d) u1, (e) u2, (f) zeta1, (g) ``|psi|`` against time and (h) the path (lambda_x, lambda_y); eight
    axes. Panels (a)-(c) and (h) show the desired translational dynamics mu' = f(mu) from the
    first run's initial state (``reference=False`` omits it; ``gains`` = c11, c12, c21, c22
    overrides the first run's). ``tmax`` ends the time axis. Warns when the runs start from
    different states (the reference is the first run's)."""
    runs = _runs(results)
    for run in runs:
        check_time_history_columns(run)
    runs = [_with_mu_norm(r) for r in runs]
    ref = None
    if reference:
        t_end = tmax if tmax is not None else max(float(r["t"][-1]) for r in runs)
        ref = desired_dynamics(runs[0], t_end, gains)
        x0 = [runs[0][n][0] for n in STATE]
        for r in runs[1:]:
            if all(n in r for n in STATE) and not np.allclose([r[n][0] for n in STATE], x0,
                                                              rtol=1e-9, atol=1e-12):
                warnings.warn(f"{r.where} starts from a different state than {runs[0].where}; "
                              "the reference is drawn from the latter", stacklevel=2)

    fig = _new_figure(fig, figsize=(10, 12.5))
    flat = fig.subplots(4, 2).ravel()
    for ax, (tag, col, ylabel, with_ref) in zip(flat, PANELS):
        for k, run in enumerate(runs):
            ax.plot(run["t"], run[col], linestyle=STYLES[k % len(STYLES)], color=f"C{k}",
                    linewidth=1.3, label=run.label)
        if with_ref and ref is not None:
            ax.plot(ref["t"], ref[col], **REFERENCE_STYLE)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.set_title(tag, loc="left", fontsize=10)
        ax.grid(True, linewidth=0.4, alpha=0.5)
        if tmax is not None:
            ax.set_xlim(left=min(float(r["t"][0]) for r in runs), right=tmax)

    ax = flat[7]
    for k, run in enumerate(runs):
        lx, ly = run["lambda_x"], run["lambda_y"]
        if tmax is not None:
            keep = run["t"] <= tmax
            lx, ly = lx[keep], ly[keep]
        ax.plot(lx, ly, linestyle=STYLES[k % len(STYLES)], color=f"C{k}", linewidth=1.3)
        ax.plot(lx[:1], ly[:1], marker="o", color=f"C{k}", markersize=5)
    if ref is not None:
        ax.plot(ref["lambda_x"], ref["lambda_y"], **{**REFERENCE_STYLE, "label": None})
    ax.plot([0], [0], marker="+", color="k", markersize=10, linestyle="none")
    ax.set_xlabel(r"$\lambda_x$")
    ax.set_ylabel(r"$\lambda_y$")
    ax.set_title(r"(h) path of the control point (o: start, +: target)", loc="left", fontsize=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, linewidth=0.4, alpha=0.5)

    handles, labels = flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(3, len(labels)), frameon=False)
    if title:
        fig.suptitle(title)
    # leave room for the legend below and the title above (figure legends are outside any layout)
    rows = (len(labels) + 2) // 3
    fig.tight_layout(rect=(0, 0.012 + 0.022 * rows, 1, 0.97 if title else 1))
    return fig


def _with_mu_norm(run):
    if "mu_norm" in run:
        return run
    cols = dict(run.columns)
    cols["mu_norm"] = np.sqrt(sum(np.asarray(run[n], dtype=float) ** 2 for n in STATE))
    return Run(run.label, cols, run.config, run.where)


# ---------------------------------------------------------------------------------------------
# (2) path with the vehicle drawn at fixed time increments, Figs 4.2 and 4.5
# ---------------------------------------------------------------------------------------------

def _draw_vehicle(ax, x, y, theta, thrust, size, color):
    """A small PVTOL: wing bar across the body axis, a short fuselage and the thrust arrow along
    r(theta) = (-sin theta, cos theta), its length proportional to u1/g (clipped to 2)."""
    c, s = math.cos(theta), math.sin(theta)
    half = 0.5 * size
    ax.plot([x - half * c, x + half * c], [y - half * s, y + half * s], color=color,
            linewidth=1.8, solid_capstyle="round", zorder=3)
    rx, ry = -s, c
    stub = 0.18 * size
    ax.plot([x - stub * rx, x + stub * rx], [y - stub * ry, y + stub * ry], color=color,
            linewidth=3.0, solid_capstyle="round", zorder=3)
    length = size * 0.9 * min(max(thrust, 0.0), 2.0)
    if length > 1e-3 * size:
        ax.annotate("", xy=(x + length * rx, y + length * ry), xytext=(x, y),
                    arrowprops=dict(arrowstyle="-|>", color=color, linewidth=1.0,
                                    shrinkA=0, shrinkB=0, mutation_scale=8), zorder=4)


def path(results, vehicle_every=0.5, *, reference=False, gains=None, vehicle_size=None, tmax=None,
         title=None, ax=None):
    """The path of the control point (lambda_x, lambda_y) of each run, with the vehicle drawn at
    t = 0, vehicle_every, 2 vehicle_every, ... (its centre of gravity x, y and roll theta; the
    arrow is the thrust u1, scaled by g), as in the thesis's Figs 4.2 and 4.5. One axes.
    ``vehicle_every=None`` draws no vehicles; ``vehicle_size`` (in the plot's length units)
    defaults to 5 % of the extent of the paths; ``reference=True`` adds mu' = f(mu)."""
    runs = _runs(results)
    for run in runs:
        _need(run, ["t", "lambda_x", "lambda_y"], "the path")
        if vehicle_every:
            _need(run, ["theta", "u1"], "the vehicle drawn along the path")
    if vehicle_every is not None and not vehicle_every > 0:
        raise ValueError(f"vehicle_every: expected a positive time step or None, got {vehicle_every!r}")

    def clip(run, name):
        v = np.asarray(run[name], dtype=float)
        return v if tmax is None else v[np.asarray(run["t"]) <= tmax]

    xs = np.concatenate([clip(r, "lambda_x") for r in runs])
    ys = np.concatenate([clip(r, "lambda_y") for r in runs])
    finite = np.isfinite(xs) & np.isfinite(ys)
    span = max(np.ptp(np.append(xs[finite], 0.0)), np.ptp(np.append(ys[finite], 0.0)), 1e-9)
    size = vehicle_size if vehicle_size is not None else 0.05 * span

    if ax is None:
        fig = _new_figure(None, figsize=(7, 6))
        ax = fig.subplots()
    else:
        fig = ax.figure
    for k, run in enumerate(runs):
        color = f"C{k}"
        t = clip(run, "t")
        ax.plot(clip(run, "lambda_x"), clip(run, "lambda_y"), linestyle=STYLES[k % len(STYLES)],
                color=color, linewidth=1.3, label=run.label)
        if vehicle_every and t.size:
            g = _gravity(run)
            px = clip(run, "x") if "x" in run else clip(run, "lambda_x")
            py = clip(run, "y") if "y" in run else clip(run, "lambda_y")
            th, u1 = clip(run, "theta"), clip(run, "u1")
            n = int(math.floor((t[-1] - t[0]) / vehicle_every + 1e-9))
            for tv in t[0] + vehicle_every * np.arange(n + 1):
                _draw_vehicle(ax, float(np.interp(tv, t, px)), float(np.interp(tv, t, py)),
                              float(np.interp(tv, t, th)), float(np.interp(tv, t, u1)) / g,
                              size, color)
    if reference:
        t_end = tmax if tmax is not None else float(runs[0]["t"][-1])
        ref = desired_dynamics(runs[0], t_end, gains)
        ax.plot(ref["lambda_x"], ref["lambda_y"], **REFERENCE_STYLE)
    ax.plot([0], [0], marker="+", color="k", markersize=10, linestyle="none")
    ax.set_xlabel(r"$\lambda_x$")
    ax.set_ylabel(r"$\lambda_y$")
    note = f"vehicle every {vehicle_every:g} s; " if vehicle_every else ""
    ax.set_title(title or f"Path of the control point ({note}+: target)", fontsize=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, linewidth=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8, frameon=False)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# (3) the virtual-control plane, Fig. 4.4
# ---------------------------------------------------------------------------------------------

def virtual_control_plane(results, *, c0=None, b0=None, gravity=None, tmax=None, title=None,
                          ax=None):
    """The trajectories of the virtual control a_d = (ad_x, ad_y) actually used by each run
    (solid) and, for saturated/dynamic virtual controls, the plain a_d = -C1 lambda - C2 sigma of
    (4.2) it cures (columns ad_plain_x, ad_plain_y; dashed), with the singular point
    g = (0, -g) where k1 = 0 (x), the circle ``|a_d - g|`` = c0 g bounding the active region of the
    added dynamics (4.23) and the bound ``|a_dy|`` = b0 of the saturated virtual control (4.14), as in
    the thesis's Fig. 4.4. One axes. c0 and b0 default to those of the dynamic and saturated runs
    (the circle/bound is drawn only when there is one or they are given); g to the first run's."""
    runs = _runs(results)
    for run in runs:
        _need(run, ["ad_x", "ad_y"], "the virtual-control plane")
    if gravity is None:
        gravity = _gravity(runs[0])
    circles = [] if c0 is None else [float(c0)]
    bounds = [] if b0 is None else [float(b0)]
    for run in runs:
        if run.config is None:
            continue
        c = run.config["controller"]
        if c0 is None and c.get("virtual_control") == "dynamic" and c["c0"] not in circles:
            circles.append(float(c["c0"]))
        if b0 is None and c.get("virtual_control") == "saturated" and c["b0"] not in bounds:
            bounds.append(float(c["b0"]))

    if ax is None:
        fig = _new_figure(None, figsize=(9.5, 6))
        ax = fig.subplots()
    else:
        fig = ax.figure

    def clip(run, name):
        v = np.asarray(run[name], dtype=float)
        return v if tmax is None or "t" not in run else v[np.asarray(run["t"]) <= tmax]

    for k, run in enumerate(runs):
        color = f"C{k}"
        cured = "ad_plain_x" in run and "ad_plain_y" in run
        ax.plot(clip(run, "ad_x"), clip(run, "ad_y"), color=color, linewidth=1.4,
                label=(rf"{run.label}: $\bar a_d$" if cured else rf"{run.label}: $a_d$"))
        ax.plot(clip(run, "ad_x")[:1], clip(run, "ad_y")[:1], marker="o", color=color, markersize=4)
        if cured:
            ax.plot(clip(run, "ad_plain_x"), clip(run, "ad_plain_y"), color=color, linewidth=1.0,
                    linestyle="--", label=rf"{run.label}: $a_d$ (4.2)")
    for c in circles:
        ax.add_patch(Circle((0.0, -gravity), c * gravity, fill=True, facecolor="0.85",
                            edgecolor="0.3", linestyle="--", linewidth=1.0, alpha=0.6, zorder=0,
                            label=rf"$\|a_d - g\| < c_0 g$ ($c_0$ = {c:g})"))
    for i, b in enumerate(bounds):
        kw = dict(color="0.3", linestyle="-.", linewidth=1.0, zorder=1)
        ax.axhline(b, label=rf"$|a_{{d,y}}| = b_0$ ($b_0$ = {b:g})", **kw)
        ax.axhline(-b, **kw)
    ax.plot([0.0], [-gravity], marker="x", color="k", markersize=10, markeredgewidth=2,
            linestyle="none", label=rf"singular point $g = (0, -{gravity:g})$", zorder=5)
    ax.set_xlabel(r"$a_{d,x}$")
    ax.set_ylabel(r"$a_{d,y}$")
    ax.set_title(title or "Virtual control trajectories", fontsize=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, linewidth=0.4, alpha=0.5)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# (4) Monte Carlo: paired distributions of the costs
# ---------------------------------------------------------------------------------------------

NON_COST_COLUMNS = {"status", "seed", "index", "message", "t_end", "steps", "rhs_evaluations",
                    "events"}


def _table(table):
    """A runs table as column name -> list: a dict of columns, a sequence of row dicts, a numpy
    structured array, an object with to_dict('list') (a pandas DataFrame), the path of a runs
    CSV (``vtolkit mc`` writes runs.csv) or a campaign output directory holding one."""
    if isinstance(table, (str, os.PathLike)):
        path = os.fspath(table)
        if os.path.isdir(path):
            for name in ("runs.csv", "runs.csv.partial"):
                if os.path.isfile(os.path.join(path, name)):
                    path = os.path.join(path, name)
                    break
        try:
            with open(path, newline="") as f:
                rows = list(csv.DictReader(ln for ln in f if not ln.lstrip().startswith("#")))
        except OSError as e:
            raise InputError(f"{path}: cannot read: {e.strerror or e}") from None
        return _columns_from_rows([{k: _number_or_text(v) for k, v in r.items()} for r in rows], path)
    if isinstance(table, np.ndarray) and table.dtype.names:
        return {n: table[n].tolist() for n in table.dtype.names}
    if isinstance(table, Mapping):
        cols = {str(k): list(np.asarray(v).tolist()) for k, v in table.items()}
        lengths = {len(v) for v in cols.values()}
        if len(lengths) > 1:
            raise InputError(f"runs table: columns of different lengths {sorted(lengths)}")
        return cols
    to_dict = getattr(table, "to_dict", None)
    if callable(to_dict):
        return _table(to_dict("list"))
    return _columns_from_rows(list(table), "runs table")


def _number_or_text(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return v


def _columns_from_rows(rows, where):
    if not rows:
        raise InputError(f"{where}: no runs")
    names = list(rows[0].keys())
    for i, r in enumerate(rows):
        if set(r.keys()) != set(names):
            raise InputError(f"{where}: row {i + 1} has keys {sorted(r)}, the first row {sorted(names)}")
    return {n: [r[n] for r in rows] for n in names}


def _is_number(v):
    return v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))


def _cost_columns(cols, costs, controller, run):
    if costs is not None:
        costs = [costs] if isinstance(costs, str) else list(costs)
        for c in costs:
            if c not in cols:
                raise InputError(f"runs table: no cost column '{c}'; columns: {', '.join(cols)}")
        return costs
    named = [c for c in cols if c.startswith("cost_")]
    if named:
        return named
    numeric = [c for c in cols if c not in (controller, run) and c not in NON_COST_COLUMNS
               and all(_is_number(v) for v in cols[c])]
    if not numeric:
        raise InputError("runs table: no cost columns (name them cost_* or pass costs=[...])")
    return numeric


def _run_key(index):
    try:
        number = float(index)
        return int(number) if number.is_integer() else number
    except (TypeError, ValueError):
        return index


def _by_controller(cols, cost, controller, run):
    """controller label -> {run index: cost or None (failed: status not ok, or a non-finite or
    missing cost)}, and the labels in order of first appearance."""
    for key in (controller, run):
        if key not in cols:
            raise InputError(f"runs table: no '{key}' column; columns: {', '.join(cols)}")
    status = cols.get("status", [None] * len(cols[cost]))
    by = {}
    for label, index, value, st in zip(cols[controller], cols[run], cols[cost], status):
        label, idx = str(label), _run_key(index)
        try:
            v = float(value)
        except (TypeError, ValueError):
            v = math.nan
        ok = math.isfinite(v) and (st is None or str(st) == "ok")
        runs = by.setdefault(label, {})
        if idx in runs:
            raise InputError(f"runs table: controller '{label}' has run {idx} twice")
        runs[idx] = v if ok else None
    return by, list(by)


def win_rates(table, costs=None, *, controller="controller", run="run", baseline=None):
    """Paired comparison of each controller against `baseline` (default: the first controller in
    the table) on each cost, as the campaign summary counts it: over the run indices where both
    runs succeeded (status ``ok`` when the table has a status column, and a finite cost), the
    fraction in which the controller's cost is strictly lower. Pairs with a failed run are
    ``excluded``. Returns {cost: {controller: {"win_rate", "wins", "losses", "ties", "pairs",
    "excluded"}}} (win_rate is NaN without pairs)."""
    cols = _table(table)
    out = {}
    for cost in _cost_columns(cols, costs, controller, run):
        by, labels = _by_controller(cols, cost, controller, run)
        base = baseline if baseline is not None else labels[0]
        if base not in by:
            raise InputError(f"runs table: no controller '{base}'; controllers: {', '.join(labels)}")
        out[cost] = {}
        for label in labels:
            if label == base:
                continue
            common = set(by[label]) & set(by[base])
            both = [i for i in common if by[label][i] is not None and by[base][i] is not None]
            a = np.array([by[label][i] for i in both], dtype=float)
            b = np.array([by[base][i] for i in both], dtype=float)
            wins, losses = int(np.sum(a < b)), int(np.sum(a > b))
            pairs = len(both)
            out[cost][label] = {"win_rate": wins / pairs if pairs else math.nan, "wins": wins,
                                "losses": losses, "ties": pairs - wins - losses, "pairs": pairs,
                                "excluded": len(common) - pairs}
    return out


def _symlog_edges(values, bins):
    """Bin edges equally spaced in sign(x) log(1 + |x|), for heavy-tailed costs."""
    values = np.asarray(values, dtype=float)
    t = np.sign(values) * np.log1p(np.abs(values))
    lo, hi = float(t.min()), float(t.max())
    if lo == hi:
        lo, hi = lo - 0.5, hi + 0.5
    u = np.linspace(lo, hi, (bins if isinstance(bins, int) else 30) + 1)
    return np.sign(u) * np.expm1(np.abs(u))


def monte_carlo(table, costs=None, *, controller="controller", run="run", baseline=None, bins=30,
                title=None, fig=None, xscale="linear"):
    """Paired Monte Carlo distributions: for each cost a row of three axes, the histograms and
    the empirical CDFs of the cost per controller, and the histogram of the paired differences
    (controller - baseline, over the runs both completed: left of 0 the controller wins), with
    each controller's win rate against `baseline` (see win_rates()) in the legends.

    `table` has one row per run and controller: a controller label (column `controller`), a run
    index (column `run`: rows with the same index ran from the same sample), optionally a
    ``status`` and the cost columns (default: every ``cost_*`` column). It may be a dict of
    columns, a list of row dicts, a numpy structured array, a DataFrame, the path of a runs CSV
    or a campaign output directory (``vtolkit mc``'s runs.csv has exactly these columns).
    Failed runs (status not ok, non-finite cost) are left out of the distributions and counted
    in the legend; the ECDF is over all runs of a controller, so it stops short of 1 by the
    fraction that failed. ``xscale="symlog"`` puts the cost axes on a symmetric log scale with
    log-spaced bins (costs near the singularity are heavy-tailed). Returns a Figure with
    3 x len(costs) axes."""
    if xscale not in ("linear", "symlog"):
        raise ValueError(f"xscale must be 'linear' or 'symlog', not {xscale!r}")
    cols = _table(table)
    cost_names = _cost_columns(cols, costs, controller, run)
    rates = win_rates(cols, cost_names, controller=controller, run=run, baseline=baseline)
    fig = _new_figure(fig, figsize=(15, 3.3 * len(cost_names) + 0.6))
    axes = fig.subplots(len(cost_names), 3, squeeze=False)
    for (hist_ax, cdf_ax, diff_ax), cost in zip(axes, cost_names):
        by, labels = _by_controller(cols, cost, controller, run)
        base = baseline if baseline is not None else labels[0]
        good = {lab: np.sort([v for v in by[lab].values() if v is not None]) for lab in labels}
        pooled = np.concatenate(list(good.values()))
        if xscale == "symlog" and pooled.size:
            edges = _symlog_edges(pooled, bins)
        else:
            edges = np.histogram_bin_edges(pooled, bins=bins) if pooled.size else bins
        diffs = {}
        for lab in labels:
            if lab != base:
                both = [i for i in by[lab] if by[lab][i] is not None and by[base].get(i) is not None]
                diffs[lab] = np.array([by[lab][i] - by[base][i] for i in both], dtype=float)
        pooled_d = np.concatenate(list(diffs.values())) if diffs else np.array([])
        if pooled_d.size:
            lo, hi = float(pooled_d.min()), float(pooled_d.max())
            if lo == hi:
                lo, hi = lo - 0.5, hi + 0.5
            diff_edges = (_symlog_edges(pooled_d, bins) if xscale == "symlog" else
                          np.linspace(lo, hi, (bins if isinstance(bins, int) else 30) + 1))
        for k, lab in enumerate(labels):
            f, total = good[lab], len(by[lab])
            failed = total - f.size
            if f.size:
                text = lab + (f" ({failed} of {total} failed)" if failed else "")
                hist_ax.hist(f, bins=edges, histtype="step", linewidth=1.4, color=f"C{k}", label=text)
                y = np.arange(1, f.size + 1) / total
                cdf_ax.step(np.concatenate([[f[0]], f]), np.concatenate([[0.0], y]), where="post",
                            color=f"C{k}", linewidth=1.4, label=_rate_label(lab, base, rates[cost]))
            if lab in diffs and diffs[lab].size:
                diff_ax.hist(diffs[lab], bins=diff_edges, histtype="step", linewidth=1.4,
                             color=f"C{k}", label=_rate_label(lab, base, rates[cost]))
        if diffs:
            diff_ax.axvline(0.0, color="k", linewidth=0.8)
        if xscale == "symlog":
            for ax in (hist_ax, cdf_ax, diff_ax):
                ax.set_xscale("symlog", linthresh=1.0)
        else:
            diff_ax.locator_params(axis="x", nbins=6)
        hist_ax.set_xlabel(cost)
        hist_ax.set_ylabel("runs")
        hist_ax.set_title(f"{cost}: distribution per controller", loc="left", fontsize=10)
        cdf_ax.set_xlabel(cost)
        cdf_ax.set_ylabel("fraction of runs")
        cdf_ax.set_ylim(0, 1.02)
        cdf_ax.set_title(f"{cost}: empirical CDF", loc="left", fontsize=10)
        diff_ax.set_xlabel(f"{cost} - {cost} of {base} (paired)")
        diff_ax.set_ylabel("paired runs")
        diff_ax.set_title(f"{cost}: paired difference vs {base} (< 0: lower)", loc="left",
                          fontsize=10)
        for ax, where in ((hist_ax, "best"), (cdf_ax, "lower right"), (diff_ax, "best")):
            ax.grid(True, linewidth=0.4, alpha=0.5)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8, frameon=False, loc=where)
    if title:
        fig.suptitle(title)
    fig.tight_layout(rect=(0, 0, 1, 0.97 if title else 1))
    return fig


def _rate_label(label, base, rates):
    if label == base or label not in rates:
        return f"{label} (baseline)" if rates else label
    r = rates[label]
    if not r["pairs"]:
        return f"{label}: no paired runs"
    tied = f", tied in {r['ties'] / r['pairs']:.1%}" if r["ties"] else ""
    return f"{label}: lower in {r['win_rate']:.1%}{tied} of {r['pairs']} paired runs"


# ---------------------------------------------------------------------------------------------
# saving
# ---------------------------------------------------------------------------------------------

def image_formats():
    """The file extensions save() can write (png, pdf, svg, ...), sorted."""
    return sorted(FigureCanvasAgg(Figure()).get_supported_filetypes())


def save(fig, path, dpi=150, **savefig_kwargs):
    """Write `fig` to `path` (format from the extension) through a temporary file in the same
    directory renamed over `path` with os.replace: `path` is never half-written."""
    path = os.fspath(path)
    directory = os.path.dirname(os.path.abspath(path))
    base, ext = os.path.splitext(os.path.basename(path))
    fmt = ext[1:].lower()
    if fig.canvas is None or not hasattr(fig.canvas, "get_supported_filetypes"):
        FigureCanvasAgg(fig)
    supported = fig.canvas.get_supported_filetypes()
    if fmt not in supported:
        raise ValueError(f"{path}: unknown image format '.{fmt}' (use one of: "
                         f"{', '.join(sorted(supported))})")
    if not os.path.isdir(directory):
        raise FileNotFoundError(f"{path}: directory {directory} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=f".tmp{ext}", dir=directory)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual mode of a new file
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format=fmt, dpi=dpi, **savefig_kwargs)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path


# ---------------------------------------------------------------------------------------------
# aerodynamic models: thesis Figs 2.11-2.12 (section 2.4.4-2.4.5)
# ---------------------------------------------------------------------------------------------

def _read_numeric_csv(path, needed):
    """A numeric CSV (one header line; blank and '#' lines skipped) as {column: array}."""
    path = os.fspath(path)
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})") from None
    if not rows:
        raise InputError(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    for name in needed:
        if name not in header:
            raise InputError(f"{path}: missing column '{name}'")
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
    except ValueError as e:
        raise InputError(f"{path}: non-numeric value ({e})") from None
    if data.size == 0:
        raise InputError(f"{path}: no data rows")
    return {name: data[:, i] for i, name in enumerate(header)}


def cross_flow_curve(curve, table=None, *, ax=None, fig=None, title=None):
    """Fig. 2.11: the cross-flow coefficient CN(Re, alpha = 0) of the cylinder against Re (log
    axis): the spline of each fit (`curve`, columns Re, cd_fit_a[, cd_fit_b]; the files
    ``vtolkit reproduce fig2.12`` writes) and the tabulated points (`table`, same columns)."""
    c = _read_numeric_csv(curve, ["Re", "cd_fit_a"])
    if ax is None:
        fig = _new_figure(fig, figsize=(6, 4.2))
        ax = fig.add_subplot(1, 1, 1)
    fits = [("cd_fit_a", "fit A (default)", "C0"), ("cd_fit_b", "fit B", "C1")]
    for col, label, color in fits:
        if col in c:
            ax.semilogx(c["Re"], c[col], color=color, label=f"spline, {label}")
    if table is not None:
        t = _read_numeric_csv(table, ["Re", "cd_fit_a"])
        for col, label, color in fits:
            if col in t:
                ax.semilogx(t["Re"], t[col], "o", color=color, markersize=3.5, label=f"table, {label}")
    ax.set_xlabel("Re")
    ax.set_ylabel("CN(Re, 0)")
    ax.set_ylim(0, min(4.0, 1.1 * float(np.nanmax(c["cd_fit_a"]))))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title or "Fig. 2.11: cylinder in cross flow, C2 monotone spline", fontsize=9)
    return ax.figure


def aero_surfaces(surfaces, curve=None, table=None, *, fig=None, title=None):
    """Fig. 2.12: the first-order surface CN(Re, alpha) = CN(Re, 0) cos^2 alpha (2.55) and each
    RBF network fitted to samples of it, over (sin alpha, normalised Re), with the error of each
    network as a map. `surfaces` is a CSV on a grid with columns sin_alpha, re_normalised,
    cn_first_order and one cn_rbf_<name> per network (fig2.12_surfaces.csv of
    ``vtolkit reproduce fig2.12``); with `curve` (and `table`) Fig. 2.11 is drawn too."""
    d = _read_numeric_csv(surfaces, ["sin_alpha", "re_normalised", "cn_first_order"])
    nets = [k for k in d if k.startswith("cn_rbf_")]
    s_axis, r_axis = np.unique(d["sin_alpha"]), np.unique(d["re_normalised"])
    if s_axis.size * r_axis.size != d["sin_alpha"].size:
        raise InputError(f"{os.fspath(surfaces)}: the rows are not a full (sin_alpha, re_normalised) grid")
    order = np.lexsort((d["re_normalised"], d["sin_alpha"]))

    def grid(col):
        return d[col][order].reshape(s_axis.size, r_axis.size)

    S, R = np.meshgrid(s_axis, r_axis, indexing="ij")
    cols = 1 + (curve is not None) + len(nets)
    fig = _new_figure(fig, figsize=(4.2 * cols, 7.6), constrained_layout=True)
    first = grid("cn_first_order")
    zmax = float(np.nanmax(first)) * 1.05
    k = 1
    if curve is not None:
        cross_flow_curve(curve, table, ax=fig.add_subplot(2, cols, k))
        k += 1

    def surface(pos, Z, label):
        ax = fig.add_subplot(2, cols, pos, projection="3d")
        ax.plot_surface(R, S, Z, cmap="viridis", vmin=0, vmax=zmax, linewidth=0, antialiased=True)
        ax.set_xlabel("Re (normalised)", fontsize=8)
        ax.set_ylabel("sin alpha", fontsize=8)
        ax.set_zlabel("CN", fontsize=8)
        ax.set_zlim(min(0.0, float(np.nanmin(Z))), zmax)
        ax.set_title(label, fontsize=9)
        ax.view_init(elev=28, azim=-125)
        return ax

    surface(k, first, "(a) first-order approximation (2.55)")
    summary = []
    for i, name in enumerate(nets):
        Z = grid(name)
        err = Z - first
        rms, mx = float(np.sqrt(np.mean(err ** 2))), float(np.max(np.abs(err)))
        label = name[len("cn_rbf_"):].replace("_", "-")
        surface(k + 1 + i, Z, f"({chr(ord('b') + i)}) RBF network, {label} basis")
        ax = fig.add_subplot(2, cols, cols + k + 1 + i)
        lim = mx if mx > 0 else 1.0
        m = ax.pcolormesh(r_axis, s_axis, err, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
        fig.colorbar(m, ax=ax, label="CN error")
        ax.set_xlabel("Re (normalised)")
        ax.set_ylabel("sin alpha")
        ax.set_title(f"({chr(ord('b') + i)}) - (a): rms {rms:.2g}, max {mx:.2g}", fontsize=9)
        summary.append(f"{label}: rms {rms:.3g}, max {mx:.3g}")
    ax = fig.add_subplot(2, cols, cols + 1)
    ax.axis("off")
    ax.text(0.0, 0.95, "RBF fit error against (a)\non the plotted grid:\n\n" + "\n".join(summary),
            va="top", fontsize=9, family="monospace", transform=ax.transAxes)
    fig.suptitle(title or "Fig. 2.12: CN(Re, alpha) of the cylinder, first-order model and RBF networks",
                 fontsize=11)
    return fig


__all__ += ["aero_surfaces", "cross_flow_curve"]


# ---------------------------------------------------------------------------------------------
# the 6DOF cascade of Chapter 5 (vtolkit run of a symmetric-vtol cascade scenario)
# ---------------------------------------------------------------------------------------------

CASCADE6_COLUMNS = ("t", "lambda_x", "lambda_y", "lambda_z", "ref_x", "ref_y", "ref_z", "mu_norm",
                    "error_angle", "tilt", "T_z", "k1", "T_x", "T_y", "lyapunov")


def cascade6_histories(results, *, tmax=None, title=None, fig=None):
    """Time histories of 6DOF cascade runs (Chapter 5), one colour per run: the control point
    against its reference, ``|mu|`` (log scale), the angle between r3 and r3d and the tilt, the primary
    thrust Tz beside the desired thrust k1 = m|F|, the lateral thrusts, and the attitude Lyapunov
    value V (non-increasing for the sphere error: docs/chapter5.md)."""
    runs = _runs(results)
    for r in runs:
        _need(r, CASCADE6_COLUMNS, "the 6DOF cascade time histories")
    fig = _new_figure(fig, figsize=(13, 8), layout="constrained")
    axes = fig.subplots(2, 3, sharex=True)
    for i, r in enumerate(runs):
        colour = f"C{i}"
        t = r["t"]
        keep = t <= tmax if tmax is not None else np.ones_like(t, dtype=bool)
        t = t[keep]
        for axis, style in zip("xyz", ("-", "--", ":")):
            axes[0, 0].plot(t, r[f"lambda_{axis}"][keep], style, color=colour,
                            label=f"{r.label}: lambda_{axis}" if len(runs) > 1 else f"lambda_{axis}")
            axes[0, 0].plot(t, r[f"ref_{axis}"][keep], style, color="0.6", lw=0.8)
        axes[0, 1].semilogy(t, np.maximum(r["mu_norm"][keep], 1e-16), color=colour, label=r.label)
        axes[0, 2].plot(t, r["error_angle"][keep], color=colour, label=f"{r.label}: angle(r3, r3d)")
        axes[0, 2].plot(t, r["tilt"][keep], "--", color=colour, label=f"{r.label}: tilt")
        axes[1, 0].plot(t, r["T_z"][keep], color=colour, label=f"{r.label}: T_z")
        axes[1, 0].plot(t, r["k1"][keep], ":", color=colour, label=f"{r.label}: k1 = m|F|")
        axes[1, 1].plot(t, r["T_x"][keep], color=colour, label=f"{r.label}: T_x")
        axes[1, 1].plot(t, r["T_y"][keep], "--", color=colour, label=f"{r.label}: T_y")
        axes[1, 2].semilogy(t, np.maximum(r["lyapunov"][keep], 1e-16), color=colour, label=r.label)
    titles = ["control point lambda [m] (grey: reference)", "|mu| = |[lambda - lambda_r; sigma - lambda_r']|",
              "thrust-axis error and tilt [rad]", "primary thrust [N]", "lateral thrusts [N]",
              "attitude Lyapunov value V"]
    for ax, ttl in zip(axes.flat, titles):
        ax.set_title(ttl, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    if title:
        fig.suptitle(title)
    return fig


def path3d(results, *, every=None, tmax=None, title=None, fig=None):
    """The control point's path in 3D (with its reference, grey), one colour per run; `every`
    [s] marks the thrust axis r3 at the CG (columns x, y, z, qw..qz) at that interval."""
    runs = _runs(results)
    for r in runs:
        _need(r, ("t", "lambda_x", "lambda_y", "lambda_z", "ref_x", "ref_y", "ref_z"), "the 3D path")
    fig = _new_figure(fig, figsize=(7, 6), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    for i, r in enumerate(runs):
        t = r["t"]
        keep = t <= tmax if tmax is not None else np.ones_like(t, dtype=bool)
        ax.plot(r["lambda_x"][keep], r["lambda_y"][keep], r["lambda_z"][keep], color=f"C{i}", label=r.label)
        ax.plot(r["ref_x"][keep], r["ref_y"][keep], r["ref_z"][keep], color="0.6", lw=0.8)
        if every and all(c in r for c in ("x", "y", "z", "qw", "qx", "qy", "qz")):
            t0 = 0.0
            for k in np.flatnonzero(keep):
                if t[k] + 1e-9 < t0:
                    continue
                t0 = t[k] + every
                w, x, y, z = (r[c][k] for c in ("qw", "qx", "qy", "qz"))
                r3 = np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
                p = np.array([r["x"][k], r["y"][k], r["z"][k]])
                q = p + 0.5 * r3
                ax.plot([p[0], q[0]], [p[1], q[1]], [p[2], q[2]], color=f"C{i}", lw=1.5, alpha=0.7)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return fig


# ---------------------------------------------------------------------------------------------
# any run: its columns against time
# ---------------------------------------------------------------------------------------------

def states(results, columns=None, *, tmax=None, ncols=4, title=None, fig=None):
    """Columns of runs against time, one small axes per column, one colour per run: `columns`
    (default every column of the first run but ``t``). The figure Result.plot() draws for a run
    that has neither the PVTOL nor the 6DOF cascade's columns."""
    runs = _runs(results)
    if columns is None:
        columns = [c for c in runs[0].columns if c != "t"]
    columns = list(columns)
    if not columns:
        raise InputError(f"{runs[0].where}: no columns to plot")
    for r in runs:
        _need(r, ["t"] + columns, "the time histories of its columns")
    ncols = max(1, min(int(ncols), len(columns)))
    nrows = -(-len(columns) // ncols)
    fig = _new_figure(fig, figsize=(3.2 * ncols, 2.2 * nrows + 0.6), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True, squeeze=False)).ravel()
    for i, r in enumerate(runs):
        t = r["t"]
        keep = t <= tmax if tmax is not None else np.ones_like(t, dtype=bool)
        for ax, c in zip(axes, columns):
            ax.plot(t[keep], np.asarray(r[c])[keep], color=f"C{i}", label=r.label)
    for ax, c in zip(axes, columns):
        ax.set_title(c, fontsize=9)
        ax.grid(True, alpha=0.3)
    for ax in axes[len(columns):]:
        ax.set_visible(False)
    for ax in axes[max(0, len(columns) - ncols):len(columns)]:
        ax.set_xlabel("t [s]")
    if len(runs) > 1:
        axes[0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    return fig


# The figures of runs, by name (Result.plot(kind)).
RUN_FIGURES = ("time_histories", "path", "virtual_control_plane", "cascade6_histories", "path3d", "states")

__all__ += ["cascade6_histories", "path3d", "states"]


# ---------------------------------------------------------------------------------------------
# Chapter 7: the robustness reproduction (docs/chapter7.md#robustness)
# ---------------------------------------------------------------------------------------------

#: the blocks of conditions `vtolkit reproduce chapter7` writes, in its order (subdirectory, title)
CHAPTER7_BLOCKS = (("robustness", "CN error"),
                   ("robustness_parameters", "+ parameter error"),
                   ("robustness_realistic", "+ noise, lag, 200 Hz"))


def _wilson(wins, n, z=1.959963984540054):
    """95% Wilson score interval of wins/n (as the reproduction prints it)."""
    if n == 0:
        return math.nan, math.nan
    p = wins / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def chapter7_win_rates(output_dir, *, baseline="full-backstepping",
                       costs=("cost_mu", "cost_thrust", "cost_u2")):
    """The paired win rates against `baseline` over the runs with a CN error (eps > 0) of each block
    of `vtolkit reproduce chapter7 --output-dir OUTPUT_DIR` that is there:
    {block: {cost: {controller: {"win_rate", "wins", "pairs", "low", "high", ...}}}} (low, high: the
    95% Wilson interval). Raises InputError when no block is there."""
    out = {}
    for block, _ in CHAPTER7_BLOCKS:
        path = os.path.join(os.fspath(output_dir), block, "runs.csv")
        if not os.path.isfile(path):
            continue
        cols = _table(path)
        eps = cols.get("model.aero.cn_error.epsilon")
        if eps is None:
            raise InputError(f"{path}: no column model.aero.cn_error.epsilon (not a chapter7 reproduction)")
        keep = [i for i, e in enumerate(eps) if e > 0]
        table = {k: [v[i] for i in keep] for k, v in cols.items()}
        rates = win_rates(table, list(costs), baseline=baseline)
        for by in rates.values():
            for r in by.values():
                r["low"], r["high"] = _wilson(r["wins"], r["pairs"])
        out[block] = rates
    if not out:
        raise InputError(f"{os.fspath(output_dir)}: no runs.csv of a chapter7 block "
                         f"({', '.join(b for b, _ in CHAPTER7_BLOCKS)})")
    return out


def chapter7_robustness(output_dir, *, baseline="full-backstepping",
                        costs=("cost_mu", "cost_thrust", "cost_u2"), title=None, fig=None):
    """Bars of the paired win rates against `baseline` (eps > 0), one panel per cost, one group per
    controller, one bar per block of conditions, with the 95% Wilson intervals as error bars; 50%
    marked. `output_dir` is that of `vtolkit reproduce chapter7`."""
    rates = chapter7_win_rates(output_dir, baseline=baseline, costs=costs)
    names = {"cost_mu": "tracking int|e|", "cost_thrust": "thrust effort int|T - mg|",
             "cost_u2": "lateral effort int|u2|"}
    titles = dict(CHAPTER7_BLOCKS)
    blocks = list(rates)
    fig = _new_figure(fig, figsize=(4.2 * len(costs), 4.2))
    axes = fig.subplots(1, len(costs), squeeze=False)[0]
    width = 0.8 / len(blocks)
    for ax, cost in zip(axes, costs):
        labels = list(rates[blocks[0]][cost])
        for j, block in enumerate(blocks):
            r = [rates[block][cost][c] for c in labels]
            x = np.arange(len(labels)) + (j - (len(blocks) - 1) / 2) * width
            y = np.array([v["win_rate"] for v in r])
            err = np.array([[v["win_rate"] - v["low"] for v in r], [v["high"] - v["win_rate"] for v in r]])
            ax.bar(x, 100 * y, width, yerr=100 * err, capsize=3, label=titles[block])
        ax.axhline(50, color="0.4", lw=0.8, ls="--")
        ax.set_xticks(np.arange(len(labels)))
        ax.set_xticklabels(labels, rotation=20, fontsize=8)
        ax.set_ylim(0, 105)
        ax.set_ylabel(f"wins against {baseline} [%]")
        ax.set_title(names.get(cost, cost), fontsize=10)
    axes[-1].legend(fontsize=7, loc="upper center")
    fig.suptitle(title or "Chapter 7 robustness: paired win rates under the CN error (95% Wilson)", fontsize=10)
    fig.tight_layout()
    return fig
