#!/usr/bin/python3
"""Figures 2.11-2.12 for `vtolkit reproduce fig2.12 --plot` (a thin wrapper over vtolkit.plot).

    plot_aero.py OUT.png SURFACES.csv [CURVE.csv [TABLE.csv]]

SURFACES.csv: the first-order surface and the RBF networks on a grid (fig2.12_surfaces.csv);
CURVE.csv, TABLE.csv: the cross-flow CN(Re, 0) spline and its table (Fig. 2.11).
The PNG is written to a temporary file and renamed into place. Exit status 2 for bad input.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))

import vtolkit.plot as vp  # noqa: E402


def main(argv):
    if len(argv) < 3 or len(argv) > 5:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out, surfaces = argv[1], argv[2]
    curve = argv[3] if len(argv) > 3 else None
    table = argv[4] if len(argv) > 4 else None
    try:
        vp.save(vp.aero_surfaces(surfaces, curve, table), out)
    except vp.InputError as e:
        print(f"plot_aero.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
