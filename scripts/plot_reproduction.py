#!/usr/bin/python3
"""Figures for `vtolkit reproduce NAME --plot` (a thin wrapper over vtolkit.plot).

    plot_reproduction.py KIND OUT.png INPUT [INPUT ...]

KIND is one of
  time             thesis panel layout of Figs 3.4-3.6 / 4.6 (INPUT = run.csv[:label])
  chapter4         the same, for the Chapter 4 controllers A, B, C
  path             the (lambda_x, lambda_y) path with the vehicle every 0.5 s (Figs 4.2, 4.5)
  virtual-control  the virtual-control plane with the singular point (Fig. 4.4)
  monte-carlo      paired cost distributions of a campaign (INPUT = runs.csv)
The PNG is written to a temporary file and renamed into place. Exit status 2 for bad input.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))

import vtolkit.plot as vp  # noqa: E402

KINDS = ("time", "chapter4", "path", "virtual-control", "monte-carlo")


def split_spec(spec):
    if os.path.exists(spec) or ":" not in spec:
        return spec, None
    for i, ch in enumerate(spec):
        if ch == ":" and os.path.isfile(spec[:i]):
            return spec[:i], spec[i + 1:] or None
    path, label = spec.split(":", 1)
    return path, label or None


def chapter4_parameters(csv_paths):
    """c0, b0 and g of the runs, from the summaries written beside their CSVs (else the thesis
    values of section 4.3.3.1: c0 = 0.8, b0 = 0.5, g = 1)."""
    import json
    import yaml
    c0, b0, g = 0.8, 0.5, 1.0
    for path in csv_paths:
        try:
            with open(os.path.splitext(path)[0] + ".json") as f:
                scenario = yaml.safe_load(json.load(f)["scenario"]["resolved"])
        except (OSError, KeyError, ValueError, yaml.YAMLError):
            continue
        ctrl, model = scenario.get("controller", {}), scenario.get("model", {})
        c0, b0 = float(ctrl.get("c0", c0)), float(ctrl.get("b0", b0))
        g = float(ctrl.get("gravity", model.get("gravity", g)))
    return c0, b0, g


def main(argv):
    if len(argv) < 4 or argv[1] not in KINDS:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    kind, out, inputs = argv[1], argv[2], argv[3:]
    try:
        if kind == "monte-carlo":
            fig = vp.monte_carlo(inputs[0], ["cost_mu", "cost_u1", "cost_u2", "cost_total"],
                                 title=os.path.basename(os.path.dirname(os.path.abspath(inputs[0]))),
                                 xscale="symlog")
        else:
            runs = [vp.read_csv(p, label) for p, label in map(split_spec, inputs)]
            if kind in ("time", "chapter4"):
                fig = vp.time_histories(runs)
            elif kind == "path":
                fig = vp.path(runs, vehicle_every=0.5)
            else:
                c0, b0, g = chapter4_parameters([p for p, _ in map(split_spec, inputs)])
                fig = vp.virtual_control_plane(runs, c0=c0, b0=b0, gravity=g)
        vp.save(fig, out)
    except vp.InputError as e:
        print(f"plot_reproduction.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
