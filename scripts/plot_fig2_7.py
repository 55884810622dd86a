#!/usr/bin/python3
"""Plot a 6DOF run in the manner of the thesis's Fig. 2.7 (section 2.4.3.2): the vehicle drawn at
fixed time intervals with its weight and control thrusts, beside its time histories.

    plot_fig2_7.py OUT.png RUN.csv [--every 0.1] [--eccentricity 0.2] [--mass 2.0] [--gravity 9.81]

RUN.csv is the CSV of `vtolkit run scenarios/thesis/fig2_7.yaml -o RUN.csv` (any vtol6 or
symmetric-vtol run: columns x, y, z, qw..qz, T_x, T_y, T_z, roll, pitch, tilt). Left: one snapshot
per `--every` seconds, each in a small box about the CG: the body axis (CG to the nozzle a distance l below it), the weight -m g Ez
(dark grey), the primary thrust Tz ez and the lateral thrusts Tx ex + Ty ey at the nozzle (light
grey; scaled by the weight). Right: the CG, the roll/pitch/tilt and the inputs against time; the
intervals where Tz < 0 are shaded.

Reading and saving are vtolkit.plot's (read_csv, save: atomic replace); the drawing is plain
matplotlib (vtolkit.plot has no 6DOF layout). Exit status 2 when the CSV is unreadable or lacks a
column. Run with Debian's interpreter (/usr/bin/python3); Agg backend, no display needed.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import vtolkit.plot as vp  # noqa: E402

NEEDED = ["t", "x", "y", "z", "qw", "qx", "qy", "qz", "T_x", "T_y", "T_z", "roll", "pitch", "tilt"]


def rotation(qw, qx, qy, qz):
    """R : B -> E of a unit quaternion (columns r1, r2, r3)."""
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)]])


def main(argv=None):
    ap = argparse.ArgumentParser(prog="plot_fig2_7.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("csv")
    ap.add_argument("--every", type=float, default=0.1, help="snapshot interval [s]")
    ap.add_argument("--eccentricity", type=float, default=0.2, help="l [m] (nozzle below the CG)")
    ap.add_argument("--mass", type=float, default=2.0, help="m [kg] (arrow scale)")
    ap.add_argument("--gravity", type=float, default=9.81)
    ap.add_argument("--title", default="Fig. 2.7: symmetric VTOL under feedback linearisation of its CG")
    a = ap.parse_args(argv)
    try:
        run = vp.read_csv(a.csv)
        missing = [c for c in NEEDED if not run.has(c)]
        if missing:
            raise vp.InputError(f"{a.csv}: no column {missing[0]!r} (is it a 6DOF run?)")
    except vp.InputError as e:
        print(f"plot_fig2_7.py: {e}", file=sys.stderr)
        return 2
    t = run["t"]
    weight = a.mass * a.gravity
    l = a.eccentricity
    arrow = 2.0 * l / weight  # a force of one weight draws as 2 l

    picks = [int(np.argmin(np.abs(t - tk))) for tk in np.arange(0.0, t[-1] + 1e-9, a.every)]
    cols = int(np.ceil(np.sqrt(len(picks))))
    rows = int(np.ceil(len(picks) / cols))
    fig = Figure(figsize=(16, 8))
    grid = fig.add_gridspec(rows, 2 * cols, wspace=0.05, hspace=0.05)
    half = 1.6 * l  # half-width of each snapshot's box
    for k, i in enumerate(picks):
        ax3 = fig.add_subplot(grid[k // cols, k % cols], projection="3d")
        r = rotation(run["qw"][i], run["qx"][i], run["qy"][i], run["qz"][i])
        cg = np.array([run["x"][i], run["y"][i], run["z"][i]])
        nozzle = cg - l * r[:, 2]
        top = cg + 0.5 * l * r[:, 2]
        ax3.plot(*np.c_[nozzle, top], color="k", lw=3)
        ax3.scatter(*cg, color="k", s=10)

        def draw(start, vec, color):
            ax3.quiver(*start, *vec, color=color, arrow_length_ratio=0.2, lw=1.2)

        draw(cg, np.array([0, 0, -weight * arrow]), "0.3")                 # weight -m g Ez
        draw(cg, run["T_z"][i] * arrow * r[:, 2], "0.6")                   # Tz ez
        draw(nozzle, (run["T_x"][i] * r[:, 0] + run["T_y"][i] * r[:, 1]) * arrow, "0.6")  # Tx, Ty
        ax3.set_xlim(cg[0] - half, cg[0] + half)
        ax3.set_ylim(cg[1] - half, cg[1] + half)
        ax3.set_zlim(cg[2] - half, cg[2] + half)
        ax3.set_box_aspect((1, 1, 1))
        ax3.set_xticklabels([])
        ax3.set_yticklabels([])
        ax3.set_zticklabels([])
        ax3.set_title(f"t = {t[i]:.1f} s, Tz = {run['T_z'][i]:.1f} N", fontsize=8, pad=0)
    fig.text(0.27, 0.915, f"every {a.every:g} s, box of {2 * half:.2g} m about the CG (axes x, y, z); "
             "dark: weight, light: Tz (along the body axis) and Tx, Ty (at the nozzle)",
             ha="center", fontsize=9)

    negative = run["T_z"] < 0

    def shade(ax):
        if negative.any():
            ax.fill_between(t, 0, 1, where=negative, color="0.9", transform=ax.get_xaxis_transform(), lw=0)

    right = fig.add_gridspec(3, 2, left=0.56, right=0.98, hspace=0.3)
    axes = [fig.add_subplot(right[j, :]) for j in range(3)]
    for name in ["x", "y", "z"]:
        axes[0].plot(t, run[name], label=name)
    axes[0].set_ylabel("CG [m]")
    for name in ["roll", "pitch", "tilt"]:
        axes[1].plot(t, run[name], label=name)
    axes[1].set_ylabel("[rad]")
    for name in ["T_z", "T_x", "T_y"]:
        axes[2].plot(t, run[name], label=name)
    axes[2].axhline(0, color="k", lw=0.5)
    axes[2].set_ylabel("[N]")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        shade(ax)
        ax.legend(fontsize=8, loc="best")
        ax.grid(alpha=0.3)
    axes[0].set_title("CG held on the linear response; shaded: Tz < 0", fontsize=9)
    fig.suptitle(a.title)
    try:
        vp.save(fig, a.out)
    except (OSError, ValueError) as e:
        print(f"plot_fig2_7.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
