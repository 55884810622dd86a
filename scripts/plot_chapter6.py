#!/usr/bin/python3
"""Plot the Chapter 6 comparison: tracking-error histories, the 3D path, the comparison table.

    plot_chapter6.py OUT_PREFIX RUN.csv[:LABEL] [RUN2.csv[:LABEL] ...] [--table RUNS.csv]

writes OUT_PREFIX_errors.png (|mu - mu_r| on a log scale and the inversion's iterations per sample,
one colour per run), OUT_PREFIX_path3d.png (vtolkit.plot.path3d: the control point with its
reference) and, with --table (the runs.csv of scenarios/chapter6/compare.yaml, as `vtolkit reproduce
chapter6` writes it under compare/), OUT_PREFIX_table.png: the mean final error and int |e| dt per
reference and controller (log scale). RUN.csv is the CSV of `vtolkit run` on an aero-cascade
scenario (e.g. scenarios/chapter6/compare_template.yaml with a reference set). Exit status 2 when a
file is unreadable or lacks a column. Debian's /usr/bin/python3; Agg backend, no display needed.
"""

import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))

import vtolkit.plot as vp  # noqa: E402


def errors_figure(runs):
    import matplotlib.figure
    fig = matplotlib.figure.Figure(figsize=(10, 6), layout="constrained")
    ax_e, ax_i = fig.subplots(2, 1, sharex=True)
    for i, r in enumerate(runs.values()):
        ax_e.semilogy(r["t"], r["mu_norm"], color=f"C{i}", label=r.label)
        if "inversion_iterations" in r.columns:
            ax_i.step(r["t"], r["inversion_iterations"], color=f"C{i}", where="post", label=r.label)
    ax_e.set_ylabel("|mu - mu_r|  [m, m/s]")
    ax_e.legend()
    ax_e.grid(True, which="both", alpha=0.3)
    ax_i.set_ylabel("inversion iterations")
    ax_i.set_xlabel("t [s]")
    ax_i.grid(True, alpha=0.3)
    return fig


def table_figure(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "controller" not in rows[0] or "final_mu" not in rows[0]:
        raise vp.InputError(f"{path}: not a campaign runs.csv with controller and final_mu columns")
    labels = list(dict.fromkeys(r["controller"] for r in rows))
    refs = list(dict.fromkeys(lab.split("/")[0] for lab in labels))
    methods = list(dict.fromkeys(lab.split("/", 1)[-1] for lab in labels))

    def mean(label, key):
        v = [float(r[key]) for r in rows if r["controller"] == label and r["status"] == "ok" and r[key] != ""]
        return sum(v) / len(v) if v else math.nan

    import matplotlib.figure
    fig = matplotlib.figure.Figure(figsize=(12, 5), layout="constrained")
    axes = fig.subplots(1, 2)
    width = 0.8 / len(methods)
    for ax, key, title in ((axes[0], "final_mu", "|e(t_end)|, mean over runs"),
                           (axes[1], "cost_mu", "int |e| dt, mean over runs")):
        for j, m in enumerate(methods):
            vals = [mean(f"{ref}/{m}", key) for ref in refs]
            ax.bar([i + j * width for i in range(len(refs))], vals, width, label=m, color=f"C{j}")
        ax.set_yscale("log")
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi * 30)  # room for the legend above the bars
        ax.set_xticks([i + 0.4 - width / 2 for i in range(len(refs))], refs)
        ax.set_title(title)
        ax.grid(True, axis="y", which="both", alpha=0.3)
    axes[0].legend(fontsize=8, ncol=3, loc="upper center")
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_prefix")
    ap.add_argument("runs", nargs="+", help="RUN.csv[:LABEL]")
    ap.add_argument("--table", default=None, help="runs.csv of the comparison campaign")
    a = ap.parse_args(argv)
    try:
        runs = {}
        for spec in a.runs:
            path, _, label = spec.partition(":")
            label = label or os.path.splitext(os.path.basename(path))[0]
            runs[label] = vp.read_csv(path, label)
        vp.save(errors_figure(runs), a.out_prefix + "_errors.png")
        vp.save(vp.path3d(runs), a.out_prefix + "_path3d.png")
        if a.table:
            vp.save(table_figure(a.table), a.out_prefix + "_table.png")
    except (OSError, KeyError, vp.InputError, ValueError) as e:
        print(f"plot_chapter6.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
