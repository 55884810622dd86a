#!/usr/bin/python3
"""A small comparison: the thrust laws of Chapter 3 on the thesis's Fig. 3.6 scenario (an
inverted, stationary vehicle one unit below its target), run in parallel threads (the C++ runs
without the GIL), with a table of the Table 3.1 costs and the Fig. 3.6 panel plot.

    source scripts/env.sh
    /usr/bin/python3 examples/compare_thrust_laws.py [--out DIR]

`make test` runs it (ctest python_example_compare_thrust_laws) so that it cannot rot.
"""

import argparse
import pathlib
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

import vtolkit
from vtolkit import plot

SCENARIO = pathlib.Path(__file__).resolve().parent.parent / "scenarios" / "thesis" / "fig3_6.yaml"
LAWS = {
    "conventional (3.23)": {"controller.thrust_law": "conventional"},
    "modified (3.56)": {"controller.thrust_law": "modified"},
    "modified, non-negative (3.62)": {"controller.thrust_law": "modified-nonnegative"},
    "weighted, non-negative (3.69)": {"controller.thrust_law": "weighted-nonnegative",
                                      "controller.weight_ratio": 0.5},
}
COSTS = ("cost_mu", "cost_u1", "cost_u2", "cost_total", "peak_abs_u2")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="directory for the figure (default: a new temporary directory)")
    args = ap.parse_args()
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="vtolkit-compare-"))
    out.mkdir(parents=True, exist_ok=True)

    with ThreadPoolExecutor() as pool:
        futures = {label: pool.submit(vtolkit.simulate, SCENARIO, simulation={"duration": 15}, **sets)
                   for label, sets in LAWS.items()}
        results = {label: f.result() for label, f in futures.items()}

    width = max(map(len, results))
    print(f"{'thrust law':{width}s}  status " + " ".join(f"{c:>12s}" for c in COSTS))
    for label, r in results.items():
        print(f"{label:{width}s}  {r.status:6s} " + " ".join(f"{r.metrics[c]:12.4g}" for c in COSTS))
    best = min(results, key=lambda k: results[k].metrics["cost_total"])
    print(f"lowest total cost: {best}")

    fig = plot.time_histories(results, tmax=10,
                              title="Thesis Fig. 3.6: recovery of an inverted PVTOL, by thrust law")
    print("wrote", plot.save(fig, out / "fig3_6_thrust_laws.png"))
    return 0 if all(r.ok for r in results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
