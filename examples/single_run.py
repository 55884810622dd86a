#!/usr/bin/python3
"""A single run from Python: the scenario of the thesis's Figs 4.2-4.6 given as a dict, its
metrics, and three figures (time histories, the path with the vehicle every 0.5 s, the
virtual-control plane with the singular point).

    source scripts/env.sh                      # PYTHONPATH for the build tree
    /usr/bin/python3 examples/single_run.py [--out DIR]

`make test` runs it (ctest python_example_single_run) so that it cannot rot.
"""

import argparse
import pathlib
import sys
import tempfile

import vtolkit
from vtolkit import plot

SCENARIO = {
    "name": "fig4_2",
    "description": "Controller A (plain virtual control) from lambda(0) = (-1.285, 1.285)",
    "model": {"type": "pvtol", "gravity": 1.0, "epsilon": 0.0},
    "controller": {"type": "cascade", "thrust_law": "conventional", "virtual_control": "plain",
                   "gains": {"c11": 1, "c12": 2, "c21": 1, "c22": 2, "d1": 1, "d2": 2}},
    "initial_state": {"lambda_x": -1.285, "sigma_x": 0, "lambda_y": 1.285, "sigma_y": 0,
                      "theta": 0, "omega": 0},
    "simulation": {"duration": 10, "sample_period": 0.01},
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="directory for the figures (default: a new temporary directory)")
    args = ap.parse_args()
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="vtolkit-single-run-"))
    out.mkdir(parents=True, exist_ok=True)

    r = vtolkit.simulate(SCENARIO)
    print(f"{r.label}: status {r.status} at t = {r.t_end:g} s, "
          f"{r.metadata['integrator']['steps']} steps")
    for key in ("cost_mu", "cost_u1", "cost_u2", "cost_total", "peak_abs_u2", "settle_time"):
        print(f"  {key:12s} {r.metrics[key]}")
    i = int(abs(r["u2"]).argmax())
    distance = ((r["ad_x"] ** 2 + (r["ad_y"] + 1.0) ** 2) ** 0.5).min()
    print(f"  sampled peak |u2| = {abs(r['u2'][i]):.4g} at t = {r.t[i]:.2f} s: a_d passes within "
          f"{distance:.3g} of the singular point (0, -g)")

    written = [
        plot.save(plot.time_histories({"controller A": r}, title="Thesis Fig. 4.2 scenario"),
                  out / "time_histories.png"),
        plot.save(plot.path({"controller A": r}, vehicle_every=0.5), out / "path.png"),
        plot.save(plot.virtual_control_plane({"controller A": r}, c0=0.8), out / "virtual_control.png"),
    ]
    for w in written:
        print("wrote", w)
    return 0 if r.ok else 1


if __name__ == "__main__":
    sys.exit(main())
