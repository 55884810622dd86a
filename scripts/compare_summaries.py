#!/usr/bin/python3
"""Print run summaries (vtolkit run --summary) side by side.

usage: compare_summaries.py A.json:label B.json:label ...
"""
import json
import sys

ROWS = [
    ("status", "status", None),
    ("int |mu| dt", "cost_mu", "{:.3f}"),
    ("int (|u1| - g) dt", "cost_u1", "{:.3f}"),
    ("int |u2| dt", "cost_u2", "{:.3f}"),
    ("total cost", "cost_total", "{:.3f}"),
    ("peak |mu|", "peak_mu", "{:.3f}"),
    ("u1(0)", "initial_u1", "{:.3f}"),
    ("peak u1", "peak_u1", "{:.3f}"),
    ("peak |u2|", "peak_abs_u2", "{:.3f}"),
    ("peak |psi|", "peak_psi", "{:.3f}"),
    ("settling time [s]", "settle_time", "{:.2f}"),
    ("roll turns", "turns", "{:+.2f}"),
]


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    runs = []
    for arg in argv[1:]:
        path, _, label = arg.partition(":")
        try:
            with open(path) as f:
                runs.append((label or path, json.load(f)))
        except (OSError, json.JSONDecodeError) as e:
            print(f"{path}: cannot read summary: {e}", file=sys.stderr)
            return 2
    width = max(22, *(len(l) + 2 for l, _ in runs))
    print(f"{'':20}" + "".join(f"{l:>{width}}" for l, _ in runs))
    for title, key, fmt in ROWS:
        cells = []
        for _, s in runs:
            v = s["status"] if key == "status" else s["metrics"].get(key)
            if v is None:
                cells.append("not settled" if key == "settle_time" else "-")
            else:
                cells.append(fmt.format(v) if fmt else str(v))
        print(f"{title:20}" + "".join(f"{c:>{width}}" for c in cells))
    tol = runs[0][1]["metrics"].get("settle_tolerance")
    print(f"(settling: |mu| stays below {tol}; costs integrated with the plant, "
          f"{runs[0][1]['integrator']['method']} rtol={runs[0][1]['integrator']['rtol']})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
