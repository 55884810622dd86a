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

A thin command-line wrapper: reading, drawing and saving are vtolkit.plot's (read_csv,
time_histories, save), the one plotting code path shared with the Python module. vtolkit.plot is
pure Python, so this runs from a source checkout without a build (the package is taken from this
checkout's python/ directory).

The figure is written to a temporary file beside OUT and renamed over it, so OUT is never
half-written. Exit status 2 (with a message naming the file and the column) when an input is
missing, unreadable or lacks a needed column; 1 on any other failure.

Run with Debian's interpreter (/usr/bin/python3: numpy and matplotlib from python3-numpy and
python3-matplotlib); the Agg backend is used, so no display is needed.
"""

import argparse
import math
import os
import sys
import warnings

# the checkout's own vtolkit package (pure-Python parts suffice), ahead of any other on the path
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))

import vtolkit.plot as vp  # noqa: E402

PROG = "plot_run.py"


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


def parse_gains(text):
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected four numbers c11,c12,c21,c22, got {text!r}")
    return values


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog=PROG,
        description="Plot vtolkit run CSVs in the layout of the thesis's Figures 3.4-3.6.",
        epilog="example: plot_run.py fig3_6.png conv.csv:conventional "
               "mod.csv:'modified (non-negative)' --title 'Fig. 3.6'")
    ap.add_argument("output", help="image to write (format from the extension: png, pdf, svg, ...)")
    ap.add_argument("runs", nargs="+", metavar="CSV[:LABEL]", help="run time series with a legend label")
    ap.add_argument("--title", default=None, help="figure title")
    ap.add_argument("--gains", type=parse_gains, default=None, metavar="c11,c12,c21,c22",
                    help="gains of the desired dynamics mu' = f(mu) (default 1,2,1,2)")
    ap.add_argument("--tmax", type=float, default=None, help="end of the time axis [s] (default: all)")
    ap.add_argument("--no-reference", action="store_true", help="omit the desired-dynamics curve")
    args = ap.parse_args(argv)

    ext = os.path.splitext(args.output)[1][1:].lower()
    supported = vp.image_formats()
    if ext not in supported:
        print(f"{PROG}: error: {args.output}: unknown image format '.{ext}' "
              f"(use one of: {', '.join(supported)})", file=sys.stderr)
        return 2
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        print(f"{PROG}: error: {args.output}: directory {out_dir} does not exist", file=sys.stderr)
        return 2
    try:
        runs = []
        for spec in args.runs:
            runs.append(vp.read_csv(*split_spec(spec)))
            vp.check_time_history_columns(runs[-1])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            fig = vp.time_histories(runs, reference=not args.no_reference, gains=args.gains,
                                    tmax=args.tmax, title=args.title)
    except vp.InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    for w in caught:
        print(f"{PROG}: warning: {w.message}", file=sys.stderr)
    vp.save(fig, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
