#!/usr/bin/env python3
"""The robustness table of docs/chapter7_filter.md section 7 from a campaign's runs.csv.

Usage: vtolkit mc scenarios/chapter7/robustness.yaml --output-dir out/ch7rob
       scripts/chapter7_robustness_table.py out/ch7rob/runs.csv
Groups the runs by (epsilon, k) of model.aero.cn_error and prints, per controller, the mean
final |mu|, cost_mu and cost_u2, and the paired win rate (lower final |mu|) of each filter design against the
aero-cascade on the same runs.
"""
import csv
import sys
from collections import defaultdict


def main(path: str) -> None:
    rows = list(csv.DictReader(open(path)))
    eps_key, k_key = "model.aero.cn_error.epsilon", "model.aero.cn_error.k"
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    by = defaultdict(dict)  # (eps, k) -> run -> controller -> row
    for r in rows:
        by[(float(r[eps_key]), float(r[k_key]))].setdefault(r["run"], {})[r["controller"]] = r
    base = "aero-cascade"
    head = "| eps | k | n |" + "".join(f" {c} final_mu | {c} cost_mu | {c} cost_u2 |" for c in controllers)
    head += "".join(f" {c} wins (final_mu) |" for c in controllers if c != base)
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for (eps, k), runs in sorted(by.items()):
        line = f"| {eps:g} | {k:g} | {len(runs)} |"
        for c in controllers:
            ok = [r[c] for r in runs.values() if c in r and r[c]["status"] == "ok"]
            fm = sum(float(r["final_mu"]) for r in ok) / max(len(ok), 1)
            cm = sum(float(r["cost_mu"]) for r in ok) / max(len(ok), 1)
            cu = sum(float(r["cost_u2"]) for r in ok) / max(len(ok), 1)
            line += f" {fm:.3g} | {cm:.3g} | {cu:.3g} |"
        for c in controllers:
            if c == base:
                continue
            pairs = [(float(r[c]["final_mu"]), float(r[base]["final_mu"])) for r in runs.values()
                     if c in r and base in r and r[c]["status"] == "ok" and r[base]["status"] == "ok"]
            wins = sum(a < b for a, b in pairs)
            line += f" {wins}/{len(pairs)} |"
        print(line)


if __name__ == "__main__":
    main(sys.argv[1])
