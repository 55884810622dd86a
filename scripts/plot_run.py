#!/usr/bin/python3
"""Plot PVTOL closed-loop runs in the panel layout of the thesis's Figures 3.4-3.6.

    plot_run.py OUT.png RUN.csv[:LABEL] [RUN.csv[:LABEL] ...] [--title T] [--gains c11,c12,c21,c22]
                [--tmax T] [--no-reference]

Each RUN.csv is a time series written by `vtolkit run` (one header line, one row per sample).
Panels: (a) |mu|, (b) lambda_x, (c) lambda_y, (d) u1, (e) u2, (f) zeta1, (g) |psi|, each against
time, and (h) the path (lambda_x, lambda_y). Panels (a)-(c) and (h) also show the desired
translational dynamics mu' = f(mu) (3.17): the linear response lambda'' = -c1 lambda - c2 lambda'
per axis (horizontal c11, c12; vertical c21, c22; thesis gains 1, 2, 1, 2) from the first file's
first row.

The figure is written to a temporary file beside OUT and renamed over it, so OUT is never
half-written. Exit status 2 (with a message naming the file and the column) when an input is
missing, unreadable or lacks a needed column; 1 on any other failure.

Run with Debian's interpreter (/usr/bin/python3: numpy and matplotlib from python3-numpy and
python3-matplotlib); the Agg backend is used, so no display is needed.
"""

import argparse
import csv
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

PROG = "plot_run.py"

# Columns every input needs, with what needs them.
REQUIRED = {
    "t": "the time axis",
    "lambda_x": "panels (b) and (h)",
    "lambda_y": "panels (c) and (h)",
    "u1": "panel (d)",
    "u2": "panel (e)",
    "zeta1": "panel (f)",
    "psi_norm": "panel (g)",
}
# Needed only when mu_norm is absent (to compute it) or for the reference from the first row.
STATE = ("lambda_x", "sigma_x", "lambda_y", "sigma_y")


class InputError(Exception):
    """A problem with an input file: reported on stderr, exit status 2."""


class Run:
    def __init__(self, path, label, columns):
        self.path = path
        self.label = label
        self.columns = columns  # name -> numpy array

    def __getitem__(self, name):
        return self.columns[name]

    def has(self, name):
        return name in self.columns


def split_spec(spec):
    """'path.csv:label' -> (path, label). The label is optional (default: the file's stem); a path
    that itself contains ':' is recognised when the part before some ':' is an existing file."""
    if os.path.exists(spec) or ":" not in spec:
        path, label = spec, None
    else:
        path, label = spec.split(":", 1)
        for i, ch in enumerate(spec):
            if ch == ":" and os.path.isfile(spec[:i]):
                path, label = spec[:i], spec[i + 1:]
                break
    if not label:
        label = os.path.splitext(os.path.basename(path))[0]
    return path, label


def read_run(path, label):
    """Read one CSV (header line, numeric rows; blank lines and lines starting with '#' skipped)."""
    try:
        with open(path, newline="") as f:
            lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror or e}") from None
    if not lines:
        raise InputError(f"{path}: empty file (no header line)")
    reader = csv.reader(lines)
    header = [h.strip() for h in next(reader)]
    for name, why in REQUIRED.items():
        if name not in header:
            raise InputError(f"{path}: missing column '{name}' (needed for {why})")
    if "mu_norm" not in header:
        for name in STATE:
            if name not in header:
                raise InputError(
                    f"{path}: missing column '{name}' (needed to compute |mu| for panel (a), "
                    "as there is no 'mu_norm' column)")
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
    columns = {name: data[:, j] for j, name in enumerate(header)}

    if "mu_norm" not in columns:
        columns["mu_norm"] = np.sqrt(sum(columns[n] ** 2 for n in STATE))
    return Run(path, label, columns)


def _is_float(v):
    try:
        float(v)
        return True
    except ValueError:
        return False


def parse_gains(text):
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected four numbers c11,c12,c21,c22, got {text!r}")
    return values


def linear_response(p0, v0, c1, c2, t):
    """Solution of p'' = -c1 p - c2 p' with p(0) = p0, p'(0) = v0 at times t >= 0.

    exp(A t) for A = [[0, 1], [-c1, -c2]] by the 2x2 formula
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


def reference_run(first, gains, t_end):
    """Desired translational dynamics mu' = f(mu) from the first row of `first`."""
    for name in STATE:
        if not first.has(name):
            raise InputError(f"{first.path}: missing column '{name}' (needed for the reference "
                             "mu' = f(mu); use --no-reference to plot without it)")
    c11, c12, c21, c22 = gains
    t0 = float(first["t"][0])
    t = np.linspace(t0, max(t_end, t0), 2001)
    lx, sx = linear_response(first["lambda_x"][0], first["sigma_x"][0], c11, c12, t - t0)
    ly, sy = linear_response(first["lambda_y"][0], first["sigma_y"][0], c21, c22, t - t0)
    return {"t": t, "lambda_x": lx, "lambda_y": ly, "mu_norm": np.sqrt(lx**2 + sx**2 + ly**2 + sy**2)}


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


def draw(runs, ref, title, tmax):
    fig, axes = plt.subplots(4, 2, figsize=(10, 12.5))
    flat = axes.ravel()
    ref_style = dict(color="0.35", linestyle=":", linewidth=1.6,
                     label=r"Desired translational dynamics: $\dot\mu = f(\mu)$")
    for ax, (tag, col, ylabel, with_ref) in zip(flat, PANELS):
        for k, run in enumerate(runs):
            ax.plot(run["t"], run[col], linestyle=STYLES[k % len(STYLES)], color=f"C{k}",
                    linewidth=1.3, label=run.label)
        if with_ref and ref is not None:
            ax.plot(ref["t"], ref[col], **ref_style)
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
        ax.plot(ref["lambda_x"], ref["lambda_y"], **{**ref_style, "label": None})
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


def save_atomically(fig, out):
    directory = os.path.dirname(os.path.abspath(out))
    base, ext = os.path.splitext(os.path.basename(out))
    fmt = ext[1:].lower()
    fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=f".tmp{ext}", dir=directory)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual mode of a new file
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format=fmt, dpi=150)
        os.replace(tmp, out)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog=PROG,
        description="Plot vtolkit run CSVs in the layout of the thesis's Figures 3.4-3.6.",
        epilog="example: plot_run.py fig3_6.png conv.csv:conventional "
               "mod.csv:'modified (non-negative)' --title 'Fig. 3.6'")
    ap.add_argument("output", help="image to write (format from the extension: png, pdf, svg, ...)")
    ap.add_argument("runs", nargs="+", metavar="CSV[:LABEL]", help="run time series with a legend label")
    ap.add_argument("--title", default=None, help="figure title")
    ap.add_argument("--gains", type=parse_gains, default=[1.0, 2.0, 1.0, 2.0], metavar="c11,c12,c21,c22",
                    help="gains of the desired dynamics mu' = f(mu) (default 1,2,1,2)")
    ap.add_argument("--tmax", type=float, default=None, help="end of the time axis [s] (default: all)")
    ap.add_argument("--no-reference", action="store_true", help="omit the desired-dynamics curve")
    args = ap.parse_args(argv)

    ext = os.path.splitext(args.output)[1][1:].lower()
    supported = plt.figure().canvas.get_supported_filetypes()
    plt.close("all")
    if ext not in supported:
        print(f"{PROG}: error: {args.output}: unknown image format '.{ext}' "
              f"(use one of: {', '.join(sorted(supported))})", file=sys.stderr)
        return 2
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        print(f"{PROG}: error: {args.output}: directory {out_dir} does not exist", file=sys.stderr)
        return 2
    try:
        runs = [read_run(*split_spec(spec)) for spec in args.runs]
        ref = None
        if not args.no_reference:
            t_end = args.tmax if args.tmax is not None else max(float(r["t"][-1]) for r in runs)
            ref = reference_run(runs[0], args.gains, t_end)
            x0 = [runs[0][n][0] for n in STATE]
            for r in runs[1:]:
                if all(r.has(n) for n in STATE) and not np.allclose([r[n][0] for n in STATE], x0,
                                                                    rtol=1e-9, atol=1e-12):
                    print(f"{PROG}: warning: {r.path} starts from a different state than {runs[0].path}; "
                          "the reference is drawn from the latter", file=sys.stderr)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2

    fig = draw(runs, ref, args.title, args.tmax)
    save_atomically(fig, args.output)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
