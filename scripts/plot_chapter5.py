#!/usr/bin/python3
"""Plot 6DOF cascade runs (Chapter 5): time histories and the 3D path of the control point.

    plot_chapter5.py OUT_PREFIX RUN.csv [RUN2.csv ...] [--labels a,b] [--every 0.5]

writes OUT_PREFIX_histories.png and OUT_PREFIX_path.png (vtolkit.plot.cascade6_histories and
path3d). RUN.csv is the CSV of `vtolkit run` on a symmetric-vtol cascade scenario (e.g.
scenarios/chapter5/hard_start.yaml). Exit status 2 when a CSV is unreadable or lacks a column.
Run with Debian's interpreter (/usr/bin/python3); Agg backend, no display needed.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))

import vtolkit.plot as vp  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_prefix")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--labels", default=None, help="comma-separated labels, one per run")
    ap.add_argument("--every", type=float, default=0.5, help="thrust-axis marks every this many seconds")
    a = ap.parse_args(argv)
    labels = a.labels.split(",") if a.labels else [os.path.splitext(os.path.basename(p))[0] for p in a.runs]
    if len(labels) != len(a.runs):
        print(f"plot_chapter5.py: {len(labels)} labels for {len(a.runs)} runs", file=sys.stderr)
        return 2
    try:
        runs = {lab: vp.read_csv(p, lab) for lab, p in zip(labels, a.runs)}
        vp.save(vp.cascade6_histories(runs), a.out_prefix + "_histories.png")
        vp.save(vp.path3d(runs, every=a.every), a.out_prefix + "_path.png")
    except (OSError, vp.InputError, ValueError) as e:
        print(f"plot_chapter5.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
