#!/usr/bin/python3
"""vtolkit against a straightforward Python/SciPy implementation of the Table 3.1 campaign.

    bench/compare_scipy.py [-n 20] [--method DOP853] [--vtolkit build/release/vtolkit]
                           [--campaign scenarios/thesis/table3_1.yaml] [--threads 1] [--repeat 3]

1. Runs `vtolkit mc CAMPAIGN --threads 1` (one core, so that the time per run is comparable with
   single-threaded Python) and takes its time per simulated run (one controller on one initial
   state, 40 s of simulated time; the whole command, output and statistics included), from the
   wall clock and from the child's CPU time, the best of --repeat runs.
2. Picks N runs (evenly spread over the campaign) from its runs.csv -- the same sampled initial
   states -- and integrates each with each controller of the campaign in SciPy (solve_ivp,
   DOP853 or RK45 at the campaign's rtol = atol, 1e-9 for Table 3.1), each the best of --repeat.
3. Prints ms per run both ways, the speed ratio, and the largest differences: relative in the
   cost integrals int|mu|dt, int(|u1|-g)dt, int|u2|dt, and absolute in the final state
   (|mu(T)|, theta(T)).

The SciPy closed loop is written from the thesis (Wood 2007, section 3.3), sharing nothing with the
C++: the decoupled PVTOL at the control point with eps = 0 (2.26), signs corrected as in
docs/thesis-errata.md#2.25 and #3.33,
    lambda' = sigma,  sigma_x' = -sin(theta) u1,  sigma_y' = cos(theta) u1 - g,
    theta' = omega,  omega' = u2,
and the cascade
    X = a_dx = -c11 lambda_x - c12 sigma_x,  Y = a_dy + g = -c21 lambda_y - c22 sigma_y + g  (3.21)-(3.22)
    k1 = |(X, Y)|                                                              (3.19)
    k2 = atan2(-X, Y) on the branch of the integrated k2 (a state, k2' below)   (3.20)
    zeta1 = theta - k2,  zeta2 = omega - k2'                                    (3.24)
    u1 = k1 (conventional, 3.23) | k1 cos zeta1 (modified, 3.56)
       | max(0, k1 cos zeta1) (modified, non-negative, 3.62)
    a_d' and a_d'' from the actual thrust and its rate (3.28)-(3.35):
       sigma' = (-sin th u1, cos th u1 - g),
       sigma'' = (-u1' sin th - u1 omega cos th, u1' cos th - u1 omega sin th),
       u1' = k1' (conventional) | k1' cos zeta1 - k1 sin zeta1 zeta1' (modified; 0 where clamped)
    k1' = (X X' + Y Y') / k1                                                     (3.36)
    k2' = (X Y' - X' Y) / k1^2                                                   (3.26)
    k2'' = ((X Y'' - X'' Y) k1^2 - 2 (X Y' - X' Y)(X X' + Y Y')) / k1^4          (3.27)
    u2 = k2'' - d1 zeta1 - d2 zeta2                                              (3.25)
with the costs integrated as three more states. No event location: the clamp of the
non-negative law is left to the integrator's step-size control, as a straightforward
implementation would.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from scipy.integrate import solve_ivp

REPO = Path(__file__).resolve().parents[1]
LAWS = ("conventional", "modified", "modified-nonnegative")


def closed_loop(law: str, g: float, c11: float, c12: float, c21: float, c22: float, d1: float,
                d2: float):
    """The right-hand side f(t, y) of y = [lx, sx, ly, sy, th, om, k2, J_mu, J_u1, J_u2]."""
    two_pi = 2.0 * math.pi
    sin, cos, atan2, sqrt = math.sin, math.cos, math.atan2, math.sqrt

    def f(t, y):
        lx, sx, ly, sy, th, om, k2_state = y[0], y[1], y[2], y[3], y[4], y[5], y[6]
        st, ct = sin(th), cos(th)
        X = -c11 * lx - c12 * sx
        Y = -c21 * ly - c22 * sy + g
        k1sq = X * X + Y * Y
        k1 = sqrt(k1sq)
        k2 = atan2(-X, Y)
        k2 += two_pi * round((k2_state - k2) / two_pi)  # the branch nearest the integrated k2
        z1 = th - k2
        if law == "conventional":
            u = k1
        else:
            u = k1 * cos(z1)
            clamped = law == "modified-nonnegative" and u < 0.0
            if clamped:
                u = 0.0
        sx_d = -st * u
        sy_d = ct * u - g
        X_d = -c11 * sx - c12 * sx_d
        Y_d = -c21 * sy - c22 * sy_d
        k1_d = (X * X_d + Y * Y_d) / k1
        n = X * Y_d - X_d * Y
        k2_d = n / k1sq
        if law == "conventional":
            u_d = k1_d
        elif clamped:
            u_d = 0.0
        else:
            u_d = k1_d * cos(z1) - k1 * sin(z1) * (om - k2_d)
        sx_dd = -u_d * st - u * om * ct
        sy_dd = u_d * ct - u * om * st
        X_dd = -c11 * sx_d - c12 * sx_dd
        Y_dd = -c21 * sy_d - c22 * sy_dd
        k2_dd = ((X * Y_dd - X_dd * Y) * k1sq - 2.0 * n * (X * X_d + Y * Y_d)) / (k1sq * k1sq)
        u2 = k2_dd - d1 * z1 - d2 * (om - k2_d)
        mu = sqrt(lx * lx + sx * sx + ly * ly + sy * sy)
        return [sx, sx_d, sy, sy_d, om, u2, k2_d, mu, abs(u) - g, abs(u2)]

    return f


def simulate(law, p, x0, duration, rtol, atol, method):
    lx, sx, ly, sy, th, om = x0
    X = -p["c11"] * lx - p["c12"] * sx
    Y = -p["c21"] * ly - p["c22"] * sy + p["g"]
    y0 = [lx, sx, ly, sy, th, om, math.atan2(-X, Y), 0.0, 0.0, 0.0]  # principal branch at t = 0
    f = closed_loop(law, p["g"], p["c11"], p["c12"], p["c21"], p["c22"], p["d1"], p["d2"])
    r = solve_ivp(f, (0.0, duration), y0, method=method, rtol=rtol, atol=atol)
    if r.status != 0:
        raise RuntimeError(r.message)
    y = r.y[:, -1]
    return dict(cost_mu=y[7], cost_u1=y[8], cost_u2=y[9], final_mu=math.sqrt(sum(y[:4] ** 2)),
                final_theta=y[4], nfev=r.nfev)


def campaign_parameters(path: Path) -> dict:
    """Duration, tolerances, gains and the controllers' thrust laws of a campaign file."""
    c = yaml.safe_load(path.read_text())
    sc = c["scenario"]
    scenario = yaml.safe_load((path.parent / sc).read_text()) if isinstance(sc, str) else sc
    sim = dict(scenario.get("simulation", {}))
    sim.update(c.get("set", {}).get("simulation", {}))
    if "horizon" in c:
        sim["duration"] = c["horizon"]
    model, ctrl = scenario.get("model", {}), scenario.get("controller", {})
    if float(model.get("epsilon", 0.0)) != 0.0 or ctrl.get("virtual_control", "plain") != "plain":
        sys.exit("compare_scipy.py implements eps = 0 and the plain virtual control only")
    gains = dict(c11=1.0, c12=2.0, c21=1.0, c22=2.0, d1=1.0, d2=2.0)
    gains.update({k: float(v) for k, v in ctrl.get("gains", {}).items()})
    laws = {}
    for label, block in c["controllers"].items():
        law = (block or {}).get("thrust_law", ctrl.get("thrust_law", "modified-nonnegative"))
        if law not in LAWS:
            sys.exit(f"compare_scipy.py: thrust law {law} not implemented")
        laws[label] = law
    return dict(duration=float(sim["duration"]), rtol=float(sim.get("rtol", 1e-9)),
                atol=float(sim.get("atol", 1e-9)), g=float(model.get("gravity", 1.0)),
                laws=laws, runs=int(c["runs"]), **gains)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", type=int, default=20, help="runs (initial states) to compare")
    ap.add_argument("--method", default="DOP853", choices=["DOP853", "RK45"])
    ap.add_argument("--vtolkit", default=os.environ.get("VTOLKIT_BIN", str(REPO / "build/release/vtolkit")))
    ap.add_argument("--campaign", default=str(REPO / "scenarios/thesis/table3_1.yaml"))
    ap.add_argument("--threads", type=int, default=1, help="vtolkit threads (default 1)")
    ap.add_argument("--repeat", type=int, default=3, help="time the best of this many runs")
    ap.add_argument("--output-dir", help="where vtolkit writes (default: a temporary directory)")
    args = ap.parse_args()

    campaign = Path(args.campaign)
    p = campaign_parameters(campaign)
    out = Path(args.output_dir or tempfile.mkdtemp(prefix="compare_scipy_"))
    try:
        compare(args, campaign, p, out)
    finally:
        if not args.output_dir:
            shutil.rmtree(out, ignore_errors=True)


def compare(args, campaign: Path, p: dict, out: Path) -> None:

    # the best of --repeat runs each way (the machine may be shared: CPU time is the fairer clock)
    wall = cpu = math.inf
    for _ in range(args.repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        r = subprocess.run([args.vtolkit, "mc", str(campaign), "--output-dir", str(out),
                            "--threads", str(args.threads)], capture_output=True, text=True)
        wall = min(wall, time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if r.returncode != 0:
            sys.exit(f"vtolkit mc failed ({r.returncode}): {r.stderr}")
        cpu = min(cpu, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
    reported = re.search(r"^([0-9.eE+-]+) s", r.stderr, re.M)
    with open(out / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    labels = list(p["laws"])
    sims = len(rows)
    assert sims == p["runs"] * len(labels)
    vt_wall_ms = 1e3 * wall / sims
    vt_cpu_ms = 1e3 * cpu / sims
    print(f"campaign {campaign.name}: {p['runs']} runs x {len(labels)} controllers "
          f"({', '.join(labels)}), {p['duration']:g} s each, rtol = {p['rtol']:g}, atol = {p['atol']:g}")
    print(f"vtolkit mc --threads {args.threads}: {sims} simulations in {wall:.3f} s wall "
          f"({reported.group(1) if reported else '?'} s as reported), {cpu:.3f} s CPU "
          f"-> {vt_wall_ms:.4f} ms/run wall, {vt_cpu_ms:.4f} ms/run CPU")

    by = {(int(row["run"]), row["controller"]): row for row in rows}
    picks = sorted(set(np.linspace(0, p["runs"] - 1, args.n).round().astype(int).tolist()))
    keys = ["initial_state." + k for k in ("lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega")]
    worst = {k: (0.0, None) for k in ("cost_mu", "cost_u1", "cost_u2")}
    worst_state = {k: (0.0, None) for k in ("final_mu", "final_theta")}
    py_cpu = py_wall = 0.0
    nfev = []
    for i in picks:
        for label in labels:
            row = by[(i, label)]
            if row["status"] != "ok":
                print(f"  run {i} {label}: vtolkit status {row['status']}, skipped")
                continue
            x0 = [float(row[k]) for k in keys]
            best_cpu = best_wall = math.inf
            for _ in range(args.repeat):
                c0, w0 = time.process_time(), time.perf_counter()
                s = simulate(p["laws"][label], p, x0, p["duration"], p["rtol"], p["atol"],
                             args.method)
                best_cpu = min(best_cpu, time.process_time() - c0)
                best_wall = min(best_wall, time.perf_counter() - w0)
            py_cpu += best_cpu
            py_wall += best_wall
            nfev.append(s["nfev"])
            for k in worst:
                a, b = float(row[k]), s[k]
                rel = abs(a - b) / max(abs(a), abs(b), 1e-300)
                if rel > worst[k][0]:
                    worst[k] = (rel, (i, label, a, b))
            for k in worst_state:
                d = abs(float(row[k]) - s[k])
                if d > worst_state[k][0]:
                    worst_state[k] = (d, (i, label, float(row[k]), s[k]))
    n = len(nfev)
    py_ms, py_wall_ms = 1e3 * py_cpu / n, 1e3 * py_wall / n
    print(f"scipy solve_ivp {args.method}: {n} simulations ({len(picks)} runs x {len(labels)}) in "
          f"{py_wall:.2f} s wall, {py_cpu:.2f} s CPU -> {py_wall_ms:.2f} ms/run wall, "
          f"{py_ms:.2f} ms/run CPU; {np.mean(nfev):.0f} rhs evaluations per run "
          f"(vtolkit: {np.mean([float(by[(i, l)]['rhs_evaluations']) for i in picks for l in labels]):.0f})")
    print(f"speed ratio scipy / vtolkit: {py_ms / vt_cpu_ms:.0f}x (CPU), "
          f"{py_wall_ms / vt_wall_ms:.0f}x (wall)")
    overall = max(v[0] for v in worst.values())
    print(f"largest relative difference in the cost integrals: {overall:.2e}")
    for k, (rel, where) in worst.items():
        if where:
            i, label, a, b = where
            print(f"  {k:8s} {rel:.2e}  (run {i} {label}: vtolkit {a:.12g}, scipy {b:.12g})")
    for k, (d, where) in worst_state.items():
        if where:
            i, label, a, b = where
            print(f"  largest |d {k}| {d:.2e}  (run {i} {label}: vtolkit {a:.6g}, scipy {b:.6g})")


if __name__ == "__main__":
    main()
