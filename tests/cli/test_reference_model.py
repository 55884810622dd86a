"""The CLI against an independent reference implementation of the Chapter 3 cascade.

tests/regression/reference_pvtol.py implements the decoupled PVTOL (2.26) and the conventional,
modified non-negative and weighted laws directly from the thesis equations (3.19)-(3.36), (3.56),
(3.62), (3.69), with its own k2', k2'' and thrust-rate formulas, the k2 branch carried as an
integrated state, and scipy's DOP853 at rtol = atol = 1e-11 (split at the non-negative switch and
at the kinks of the cost integrands). It shares no code with the C++ core.

Compared: every state and diagnostic column of the CLI's CSV at its sample times, and the summary's
cost integrals against the reference's (integrated) quadratures.

Tolerances:
  * CLI at rtol = atol = 1e-11 (overridden with --set, so that the comparison tests the equations
    rather than the scenario's tolerance): states 1e-6 absolute (measured worst 7e-9, omega after
    the Fig. 3.6 u2 spike), other columns 1e-6 x (1 + max |column|) (u2 and k2'' peak at ~31 there;
    measured worst 4e-7), costs 1e-7 relative (measured worst 1.4e-8).
  * CLI at the scenario files' own rtol = atol = 1e-9: states 1e-5 absolute, looser for a stated
    reason: that is the CLI's own integration error at 1e-9 (measured 2.7e-6 in omega after the
    Fig. 3.6 spike; 2e-7 elsewhere); costs 5e-6 relative (the kinks of |u2| that the CLI does not
    locate: measured 1.5e-6 for Fig. 3.8 at ratio 0, 2e-7 elsewhere).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from cli_support import REPO, SCENARIOS, read_csv, read_json, run_cli

sys.path.insert(0, str(REPO / "tests" / "regression"))
import reference_pvtol as ref  # noqa: E402

STATE = ["lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega"]

EPS_SCENARIO = """\
name: eps-0.3
description: rolled-over start with input coupling eps = 0.3 (the CLI integrates the CG plant)
model: {type: pvtol, gravity: 1.0, epsilon: 0.3}
controller: {type: cascade, thrust_law: modified-nonnegative}
initial_state: {lambda_x: 1, sigma_x: 0.5, lambda_y: -0.5, sigma_y: 0, theta: 2.5, omega: 0.8}
simulation: {duration: 10, sample_period: 0.01}
"""

# id: (scenario file or text, --set overrides, reference parameters)
CONVENTIONAL = ["controller.thrust_law=conventional"]
CASES = {
    "fig3_4-conventional": ("fig3_4.yaml", CONVENTIONAL, dict(law="conventional")),
    "fig3_4-modified": ("fig3_4.yaml", [], dict(law="modified-nonnegative")),
    "fig3_5-conventional": ("fig3_5.yaml", CONVENTIONAL, dict(law="conventional")),
    "fig3_5-modified": ("fig3_5.yaml", [], dict(law="modified-nonnegative")),
    "fig3_6-conventional": ("fig3_6.yaml", CONVENTIONAL, dict(law="conventional")),
    "fig3_6-modified": ("fig3_6.yaml", [], dict(law="modified-nonnegative")),
    "eps0.3-modified": (EPS_SCENARIO, [], dict(law="modified-nonnegative", eps=0.3)),
    "eps0.3-conventional": (EPS_SCENARIO, CONVENTIONAL, dict(law="conventional", eps=0.3)),
    "fig3_8-ratio0": ("fig3_8.yaml", ["controller.weight_ratio=0"], dict(law="weighted", rho=0.0)),
    "fig3_8-ratio16": ("fig3_8.yaml", ["controller.weight_ratio=16"],
                       dict(law="weighted", rho=16.0)),
}

_reference_cache: dict[str, ref.Solution] = {}


def scenario_text(case_id: str) -> str:
    source = CASES[case_id][0]
    return (SCENARIOS / source).read_text() if source.endswith(".yaml") else source


def reference(case_id: str) -> ref.Solution:
    """The reference run of a case, from the initial state written in the scenario (control-point
    coordinates in every case here; unset entries are 0)."""
    if case_id not in _reference_cache:
        s = yaml.safe_load(scenario_text(case_id))["initial_state"]
        p = ref.Params(**CASES[case_id][2])
        y0 = ref.initial_state(*(float(s.get(n, 0.0)) for n in STATE), p)
        _reference_cache[case_id] = ref.simulate(y0, p, 10.0, tol=1e-11)
    return _reference_cache[case_id]


def run_case(tmp_path: Path, case_id: str, tol: str | None):
    source, sets, _ = CASES[case_id]
    if source.endswith(".yaml"):
        scenario = SCENARIOS / source
    else:
        scenario = tmp_path / "scenario.yaml"
        scenario.write_text(source)
    args = ["run", scenario, "-o", tmp_path / "run.csv", "--summary", tmp_path / "run.json", "-q"]
    for s in sets + ([f"simulation.rtol={tol}", f"simulation.atol={tol}"] if tol else []):
        args += ["--set", s]
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    return read_csv(tmp_path / "run.csv"), read_json(tmp_path / "run.json")


def reference_columns(sol: ref.Solution, t: np.ndarray) -> dict[str, np.ndarray]:
    p = sol.params
    Y = np.array([sol.state(x) for x in t])
    C = [ref.controller(y, p) for y in Y]
    th, w = Y[:, 4], Y[:, 5]
    cols = {name: Y[:, i] for i, name in enumerate(STATE)}
    for k in ["u1", "u2", "u1_bar", "k1", "k2", "k2_dot", "k2_ddot", "zeta1", "zeta2", "psi_norm"]:
        cols[k] = np.array([c[k] for c in C])
    cols["ad_x"] = np.array([c["adx"] for c in C])
    cols["ad_y"] = np.array([c["ady"] for c in C])
    # the CG from the control point, inverse of the corrected (2.25) (docs/thesis-errata.md#2.25)
    e = p.eps
    cols["x"] = Y[:, 0] + e * np.sin(th)
    cols["vx"] = Y[:, 1] + e * w * np.cos(th)
    cols["y"] = Y[:, 2] - e * np.cos(th)
    cols["vy"] = Y[:, 3] + e * w * np.sin(th)
    cols["mu_norm"] = np.linalg.norm(Y[:, :4], axis=1)
    return cols


def compare(case_id, tmp_path, tol, state_tol, column_tol, cost_tol):
    d, summary = run_case(tmp_path, case_id, tol)
    sol = reference(case_id)
    want = reference_columns(sol, d["t"])
    worst = {}
    for name, v in want.items():
        err = float(np.max(np.abs(d[name] - v)))
        worst[name] = err
        bound = state_tol if name in STATE else column_tol * (1 + float(np.max(np.abs(v))))
        assert err <= bound, f"{case_id}: column {name} differs by {err:.3g} (bound {bound:.3g})"
    m = summary["metrics"]
    for name, value in zip(["cost_mu", "cost_u1", "cost_u2"], sol.costs()):
        rel = abs(m[name] - value) / abs(value)
        assert rel <= cost_tol, f"{case_id}: {name} {m[name]!r} vs reference {value!r} ({rel:.3g})"
    print(f"{case_id} tol={tol}: worst state error {max(worst[n] for n in STATE):.2g}, "
          f"worst column error {max(worst.values()):.2g}")


@pytest.mark.parametrize("case_id", list(CASES))
def test_cli_matches_reference_at_tight_tolerance(tmp_path, case_id):
    compare(case_id, tmp_path, "1e-11", state_tol=1e-6, column_tol=1e-6, cost_tol=1e-7)


@pytest.mark.parametrize("case_id", list(CASES))
def test_cli_matches_reference_at_scenario_tolerance(tmp_path, case_id):
    compare(case_id, tmp_path, None, state_tol=1e-5, column_tol=1e-5, cost_tol=5e-6)


# ---- checks of the reference itself, against closed forms (so that a wrong reference cannot
# ---- agree with a wrong CLI by accident) ---------------------------------------------------------

def test_reference_free_fall_of_fig3_6():
    """Fig. 3.6, modified non-negative law: u1 = 0 while cos zeta1 < 0, so lambda_x = sigma_x = 0,
    k2 = 0 and zeta1 = theta = pi (1 + t) e^{-t}; lambda_y = -1 - t^2/2. The thrust switches on at
    pi (1 + t*) e^{-t*} = pi/2."""
    sol = reference("fig3_6-modified")
    p = sol.params
    lo, hi = 1.0, 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if (1 + mid) * math.exp(-mid) > 0.5 else (lo, mid)
    t_star = 0.5 * (lo + hi)
    assert len(sol.switch_times) == 1
    assert sol.switch_times[0] == pytest.approx(t_star, abs=1e-10)
    for t in np.linspace(0, t_star - 1e-6, 50):
        y = sol.state(t)
        assert y[0] == 0 and y[1] == 0
        assert y[4] == pytest.approx(math.pi * (1 + t) * math.exp(-t), abs=1e-9)
        assert y[2] == pytest.approx(-1 - t * t / 2, abs=1e-9)
        assert ref.controller(y, p)["u1"] == 0.0


@pytest.mark.parametrize("case_id", list(CASES))
def test_reference_roll_error_dynamics(case_id):
    """For every law, zeta1'' = -zeta1 - 2 zeta1' along solutions, so
    zeta1 = (z0 + (zd0 + z0) t) e^{-t}: this holds only if k2', k2'' use the thrust actually applied
    and its rate (docs/thesis-errata.md#3.32)."""
    sol = reference(case_id)
    p = sol.params
    c0 = ref.controller(sol.state(0.0), p)
    z0, zd0 = c0["zeta1"], c0["zeta2"]
    for t in np.linspace(0, 10, 101):
        z = ref.controller(sol.state(t), p)["zeta1"]
        assert z == pytest.approx((z0 + (zd0 + z0) * t) * math.exp(-t), abs=1e-8), t


@pytest.mark.parametrize("case_id", ["fig3_4-conventional", "fig3_5-modified", "fig3_6-modified",
                                     "eps0.3-modified", "fig3_8-ratio0", "fig3_8-ratio16"])
def test_reference_thrust_rate_is_the_derivative_of_the_thrust(case_id):
    """The thrust rate u1' that the reference feeds into sigma'' (and so into k2'') equals the time
    derivative of its thrust along its own solution (central differences of the dense output,
    h = 1e-5, truncation ~1e-10; samples within 1e-3 s of a clamp switch are skipped)."""
    sol = reference(case_id)
    p = sol.params
    h = 1e-5
    for t in np.linspace(0.05, 9.9, 40):
        if any(abs(t - ts) < 1e-3 for ts in sol.switch_times):
            continue
        u_m, u_p = (ref.controller(sol.state(t + k * h), p)["u1_bar"] for k in (-1, 1))
        rate = ref.controller(sol.state(t), p)["u1_bar_dot"]
        assert (u_p - u_m) / (2 * h) == pytest.approx(rate, abs=1e-6 * (1 + abs(rate))), t
