"""Independent reference implementation of the Chapter 3 cascade laws on the decoupled PVTOL.

Written directly from the thesis equations (Wood 2007), in numpy/scipy, sharing no code with the C++
core; used by tests/cli/test_reference_model.py to check the CLI's CSV and JSON output.

Model: the decoupled PVTOL at the control point (2.26), with the signs corrected as in
docs/thesis-errata.md#2.25 and #3.33:
    lambda_x' = sigma_x,  sigma_x' = -sin(theta) u,  lambda_y' = sigma_y,
    sigma_y' = cos(theta) u - g,  theta' = omega,  omega' = u2,
where u = u1_bar = u1 - eps omega^2 is the thrust seen at the control point; the physical thrust
is u1 = u + eps omega^2.

Controller (in the thesis's own variables k1, k2, zeta1, not in the C++'s force-vector form):
    a_dx = -c11 lambda_x - c12 sigma_x                          (3.21)
    a_dy = -c21 lambda_y - c22 sigma_y                          (3.22)
    X = a_dx, Y = a_dy + g
    k1 = sqrt(X^2 + Y^2)                                        (3.19)
    k2 = atan2(-X, Y), branch nearest the integrated k2_ref     (3.20) + footnote of 3.3.2
    zeta1 = theta - k2,  zeta2 = omega - k2'                    (3.24)
    u = k1                           conventional               (3.23)
      = k1 cos(zeta1)                modified                   (3.56)
      = max(0, k1 cos(zeta1))        modified, non-negative     (3.62)
      = k1 (rho sin k2 sin th + cos k2 cos th)/(rho sin^2 th + cos^2 th)   weighted (3.69),
        with rho = wx^2/wy^2 (numerator and denominator of (3.69) divided by wy^2)
    sigma_x' = -u sin th,  sigma_y' = u cos th - g             (3.32)-(3.33), corrected signs
    a_dx' = -c11 sigma_x - c12 sigma_x'                        (3.28)
    a_dy' = -c21 sigma_y - c22 sigma_y'                        (3.29)
    k1' = (X X' + Y Y') / k1                                   (3.36)
    k2' = (X Y' - X' Y) / k1^2                                 (3.26)
    u'  = derivative of the thrust law actually used (worked out below per law)
    sigma_x'' = -u' sin th - u omega cos th                    (3.34), with u' for k1' (docs/thesis-errata.md#3.32)
    sigma_y'' =  u' cos th - u omega sin th                    (3.35) likewise
    a_dx'' = -c11 sigma_x' - c12 sigma_x''                     (3.30)
    a_dy'' = -c21 sigma_y' - c22 sigma_y''                     (3.31)
    k2'' = ((X Y'' - X'' Y) k1^2 - 2 (X Y' - X' Y)(X X' + Y Y')) / k1^4     (3.27)
    u2 = k2'' - d1 zeta1 - d2 zeta2                            (3.25)

k2' and k2'' by hand: k2 = atan2(-X, Y), so tan k2 = -X/Y and
    d/dt k2 = (-X' Y + X Y') / (X^2 + Y^2),
the numerator n = X Y' - X' Y has n' = X Y'' - X'' Y (the X'Y' terms cancel) and the denominator
k1^2 has derivative 2 (X X' + Y Y'); the quotient rule gives (3.27).

Thrust-law rates (zeta1' = omega - k2'):
    conventional   u' = k1'
    modified       u' = k1' cos zeta1 - k1 sin zeta1 zeta1'
    non-negative   u' = modified u' where |zeta1| <= pi/2 (the closed interval of (3.62)), else 0
    weighted       u = k1 N / D, N = rho sin k2 sin th + cos k2 cos th, D = rho sin^2 th + cos^2 th
                   N' = rho (cos k2 k2' sin th + sin k2 cos th omega)
                        - sin k2 k2' cos th - cos k2 sin th omega
                   D' = 2 (rho - 1) sin th cos th omega
                   u' = k1' N / D + k1 (N' D - N D') / D^2

The k2 branch: the state carries k2_ref with k2_ref' = k2'; at every evaluation k2 is the value of
atan2(-X, Y) + 2 pi m nearest k2_ref, so the branch is a function of integrated state. At t = 0,
k2_ref is the principal value of atan2.

The cost integrals of Table 3.1 are integrated as extra states, under the integrator's error
control:
J_mu = int |mu| dt, J_u1 = int (|u1| - g) dt (u1 the physical thrust), J_u2 = int |u2| dt.

The non-negative law's clamp switches where k1 cos zeta1 crosses 0; the integration is split there
by a terminal event so that the (non-smooth) switch is located to integrator precision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp


@dataclass
class Params:
    law: str = "modified-nonnegative"
    rho: float = 1.0          # wx^2 / wy^2 of the weighted law
    c11: float = 1.0
    c12: float = 2.0
    c21: float = 1.0
    c22: float = 2.0
    d1: float = 1.0
    d2: float = 2.0
    g: float = 1.0
    eps: float = 0.0


def wrap_near(angle: float, reference: float) -> float:
    """angle + 2 pi m nearest to reference."""
    return reference + math.remainder(angle - reference, 2.0 * math.pi)


def controller(y: np.ndarray, p: Params) -> dict:
    """Everything the cascade computes at state y = [lx, sx, ly, sy, th, om, k2_ref, ...]."""
    lx, sx, ly, sy, th, om, k2_ref = (float(v) for v in y[:7])
    st, ct = math.sin(th), math.cos(th)
    adx = -p.c11 * lx - p.c12 * sx                                   # (3.21)
    ady = -p.c21 * ly - p.c22 * sy                                   # (3.22)
    X, Y = adx, ady + p.g
    k1 = math.hypot(X, Y)                                            # (3.19)
    k2 = wrap_near(math.atan2(-X, Y), k2_ref)                        # (3.20)
    zeta1 = th - k2
    s2, c2 = math.sin(k2), math.cos(k2)
    unclamped = k1 * math.cos(zeta1)
    rho = p.rho
    if p.law == "conventional":
        u = k1                                                       # (3.23)
    elif p.law == "modified":
        u = unclamped                                                # (3.56)
    elif p.law == "modified-nonnegative":
        u = max(0.0, unclamped)                                      # (3.62)
    elif p.law == "weighted":
        N = rho * s2 * st + c2 * ct
        D = rho * st * st + ct * ct
        u = k1 * N / D                                               # (3.69)
    else:
        raise ValueError(p.law)
    sx_dot = -st * u                                                 # (3.32)
    sy_dot = ct * u - p.g                                            # (3.33)
    X_dot = -p.c11 * sx - p.c12 * sx_dot                             # (3.28)
    Y_dot = -p.c21 * sy - p.c22 * sy_dot                             # (3.29)
    k1sq = k1 * k1
    k1_dot = (X * X_dot + Y * Y_dot) / k1                            # (3.36)
    n = X * Y_dot - X_dot * Y
    k2_dot = n / k1sq                                                # (3.26)
    zeta1_dot = om - k2_dot
    if p.law == "conventional":
        u_dot = k1_dot
    elif p.law == "modified":
        u_dot = k1_dot * math.cos(zeta1) - k1 * math.sin(zeta1) * zeta1_dot
    elif p.law == "modified-nonnegative":
        # (3.62) as printed: the k1 cos zeta1 branch on the closed interval |zeta1| <= pi/2 (so a
        # state exactly on the switching surface, Fig. 3.5 at t = 0, takes that branch's rate)
        on = abs(math.remainder(zeta1, 2.0 * math.pi)) <= math.pi / 2
        u_dot = (k1_dot * math.cos(zeta1) - k1 * math.sin(zeta1) * zeta1_dot) if on else 0.0
    else:  # weighted
        N_dot = (rho * (c2 * k2_dot * st + s2 * ct * om)
                 - s2 * k2_dot * ct - c2 * st * om)
        D_dot = 2.0 * (rho - 1.0) * st * ct * om
        u_dot = k1_dot * N / D + k1 * (N_dot * D - N * D_dot) / (D * D)
    sx_ddot = -u_dot * st - u * om * ct                              # (3.34)
    sy_ddot = u_dot * ct - u * om * st                               # (3.35)
    X_ddot = -p.c11 * sx_dot - p.c12 * sx_ddot                       # (3.30)
    Y_ddot = -p.c21 * sy_dot - p.c22 * sy_ddot                       # (3.31)
    k2_ddot = ((X * Y_ddot - X_ddot * Y) * k1sq
               - 2.0 * n * (X * X_dot + Y * Y_dot)) / (k1sq * k1sq)  # (3.27)
    zeta2 = om - k2_dot                                              # (3.24)
    u2 = k2_ddot - p.d1 * zeta1 - p.d2 * zeta2                       # (3.25)
    # interconnection term psi = achieved - desired acceleration (section 3.3.3)
    psi = math.hypot(sx_dot - X, sy_dot - ady)
    return dict(adx=adx, ady=ady, k1=k1, k2=k2, k2_dot=k2_dot, k2_ddot=k2_ddot, zeta1=zeta1,
                zeta2=zeta2, u1_bar=u, u1_bar_dot=u_dot, u1=u + p.eps * om * om, u2=u2,
                sx_dot=sx_dot, sy_dot=sy_dot, psi_norm=psi, unclamped=unclamped)


def rhs(t: float, y: np.ndarray, p: Params) -> np.ndarray:
    c = controller(y, p)
    mu = math.sqrt(y[0] ** 2 + y[1] ** 2 + y[2] ** 2 + y[3] ** 2)
    return np.array([y[1], c["sx_dot"], y[3], c["sy_dot"], y[5], c["u2"], c["k2_dot"],
                     mu, abs(c["u1"]) - p.g, abs(c["u2"])])


@dataclass
class Solution:
    params: Params
    segments: list = field(default_factory=list)   # (t0, t1, dense OdeSolution)
    switch_times: list = field(default_factory=list)
    y_end: np.ndarray | None = None
    nfev: int = 0

    def state(self, t: float) -> np.ndarray:
        """The state at time t (dense output of the segment that holds t)."""
        for t0, t1, sol in self.segments:
            if t <= t1:
                return sol(max(t, t0))
        return self.segments[-1][2](self.segments[-1][1])

    def costs(self) -> tuple[float, float, float]:
        return float(self.y_end[7]), float(self.y_end[8]), float(self.y_end[9])


def initial_state(lx, sx, ly, sy, th, om, p: Params) -> np.ndarray:
    X = -p.c11 * lx - p.c12 * sx
    Y = -p.c21 * ly - p.c22 * sy + p.g
    return np.array([lx, sx, ly, sy, th, om, math.atan2(-X, Y), 0.0, 0.0, 0.0])


def simulate(y0: np.ndarray, p: Params, duration: float, tol: float = 1e-11) -> Solution:
    """DOP853 at rtol = atol = tol, split at every point where an integrand loses smoothness.

    Splits (terminal events, then a restart): the clamp switch of the non-negative law (u2 jumps
    there), and the sign changes of u2 and, for laws that can command negative thrust, of u1: the
    cost integrands |u2| and |u1| have kinks there, and an embedded RK pair's error estimate does
    not see a kink inside a step (measured: int |u2| dt of Fig. 3.8, rho = 0, came out 2e-6
    relative too small at tol = 1e-11 without these splits).
    """
    out = Solution(params=p)
    t, y = 0.0, np.asarray(y0, dtype=float)

    def clamp_event(tt, yy, pp):
        return controller(yy, pp)["unclamped"]

    def u2_event(tt, yy, pp):
        return controller(yy, pp)["u2"]

    def u1_event(tt, yy, pp):
        return controller(yy, pp)["u1"]

    events = [u2_event]
    if p.law == "modified-nonnegative":
        events.append(clamp_event)
    if p.law in ("modified", "weighted"):
        events.append(u1_event)
    for e in events:
        e.terminal = True
    clamp_side = controller(y, p)["unclamped"] > 0
    while True:
        r = solve_ivp(rhs, (t, duration), y, method="DOP853", rtol=tol, atol=tol,
                      dense_output=True, events=events, args=(p,), first_step=1e-4)
        if r.status not in (0, 1):
            raise RuntimeError(r.message)
        out.nfev += r.nfev
        out.segments.append((t, float(r.t[-1]), r.sol))
        y = r.y[:, -1]
        if r.status == 1 and r.t[-1] < duration:
            t = float(r.t[-1])
            # step a hair (1e-12 s, one Euler step: error ~1e-24) past the zero so that the event
            # does not fire again at the restart point
            nudge = 1e-12
            y = y + nudge * rhs(t, y, p)
            t += nudge
            # a clamp switch, wherever it was found (u2 jumps there, so the u2 event may fire at
            # the same instant and be the one reported)
            side = controller(y, p)["unclamped"] > 0
            if p.law == "modified-nonnegative" and side != clamp_side:
                out.switch_times.append(t)
            clamp_side = side
            continue
        break
    out.y_end = y
    return out
