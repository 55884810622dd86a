#!/usr/bin/python3
"""Numerical checks of the geometric attitude error on S^2 of the 6DOF cascade (Chapter 5,
docs/chapter5.md section 4; include/vtolkit/control/attitude_backstepping6.hpp,
SphereAttitudeBackstepping) and of the identities it rests on. Independent of the C++ code: the law
is re-implemented here from its formulas, in numpy.

    /usr/bin/python3 scripts/check_sphere_error.py

Notation: q = r3 (body thrust axis), w = wx r1 + wy r2 (tangential angular velocity, q' = w x q),
q_d = r3d, w_d = q_d x q_d', theta_e = angle(q_d, q), n = (q_d x q)/|q_d x q|, e = theta_e n,
e_w = w - P_q w_d, V = d1 theta_e^2/2 + |e_w|^2/2, law
    w' = P_q w_d' - (q . w_d) q' - d1 e - d2 e_w,   w_d' = q_d x q_d''
and the body form wx' = r1 . w' + wz wy, wy' = r2 . w' - wz wx.

Checks (each prints its largest residual):
  1. r3d', r3d'' of F/|F| (thrust_direction_inversion.hpp) against central differences.
  2. theta_e' = n . e_w along arbitrary smooth q(t), q_d(t) (not a closed loop).
  3. V' + d2 |e_w|^2 = 0 at random states under the law (directional derivative along the
     closed-loop vector field, with w_z != 0).
  4. Along integrated closed loops (rigid body R' = R [Omega]x, wz decaying, q_d(t) moving):
     V(t) - V(0) + d2 int |e_w|^2 = 0; theta_e < pi when V(0) < d1 pi^2/2; convergence.
  5. e' = w_d x e + (a term bounded by L(theta_e) |e_w|) - the estimate of the strict Lyapunov
     function W = V + eps e . e_w used for exponential convergence with a moving q_d.
  6. Planar reduction: roll-only motion gives e = zeta Ex, e_w = zeta' Ex and
     zeta'' = -d1 zeta - d2 zeta'.
  7. (added dynamics, dynamic_virtual_control6.hpp) the unit-vector deflection
     h2 = K P_v h1/|P_v h1| turns the velocity of s towards h1:
     d/dt cos(beta) = sin(beta) (K f/|v| + |v| sin(beta)/|s|), beta = angle(v, s).
"""

import numpy as np

D1, D2 = 1.0, 2.0          # the library's default attitude gains
YAW_RATE_DECAY = 2.0       # tau_z = -k wz with k = 0.02, Izz = 0.01: wz' = -2 wz
rng = np.random.default_rng(20070607)


def unit(v):
    return v / np.linalg.norm(v)


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


# ---- desired direction and its derivatives (thrust_direction_inversion.hpp) -----------------------

def direction_jet(F, Fd, Fdd):
    n = np.linalg.norm(F)
    r = F / n
    n_dot = r @ Fd
    r_dot = (Fd - r * n_dot) / n
    P_Fdd = Fdd - r * (r @ Fdd)
    r_ddot = P_Fdd / n - r_dot * (2.0 * n_dot / n) - r * (r_dot @ r_dot)
    return r, r_dot, r_ddot


class SmoothF:
    """F(t) = F0 + sum_k A_k sin(om_k t + ph_k) (componentwise), with two exact derivatives."""

    def __init__(self, base, amp, rng):
        self.F0 = np.array(base, float)
        self.A = rng.uniform(-amp, amp, (3, 3))
        self.om = rng.uniform(0.3, 2.0, (3, 3))
        self.ph = rng.uniform(0, 2 * np.pi, (3, 3))

    def __call__(self, t):
        a = self.om * t + self.ph
        F = self.F0 + (self.A * np.sin(a)).sum(axis=0)
        Fd = (self.A * self.om * np.cos(a)).sum(axis=0)
        Fdd = (-self.A * self.om ** 2 * np.sin(a)).sum(axis=0)
        return F, Fd, Fdd

    def desired(self, t):
        return direction_jet(*self(t))


# ---- the sphere law -------------------------------------------------------------------------------

def sphere_error(q, w, qd, qd_dot, r1):
    c = np.cross(qd, q)
    sn, cs = np.linalg.norm(c), qd @ q
    theta = np.arctan2(sn, cs)
    if sn > 1e-12:
        e = c * (theta / sn)
    elif cs > 0:
        e = c
    else:
        e = r1 * theta  # antipode: the code's choice
    wd = np.cross(qd, qd_dot)
    e_w = w - (wd - q * (q @ wd))
    return theta, e, e_w, wd


def lyapunov(q, w, qd, qd_dot, r1):
    theta, _, e_w, _ = sphere_error(q, w, qd, qd_dot, r1)
    return 0.5 * D1 * theta ** 2 + 0.5 * e_w @ e_w


def body_law(R, Om, qd, qd_dot, qd_ddot):
    """(wx', wy') of SphereAttitudeBackstepping, from R and the body rate Omega."""
    r1, r2, q = R[:, 0], R[:, 1], R[:, 2]
    w = r1 * Om[0] + r2 * Om[1]
    q_dot = np.cross(w, q)
    theta, e, e_w, wd = sphere_error(q, w, qd, qd_dot, r1)
    wd_dot = np.cross(qd, qd_ddot)
    w_dot = (wd_dot - q * (q @ wd_dot)) - q_dot * (q @ wd) - D1 * e - D2 * e_w
    return np.array([r1 @ w_dot + Om[2] * Om[1], r2 @ w_dot - Om[2] * Om[0]])


def closed_loop(t, x, Fgen):
    """x = (R (9), Omega (3), J = d2 int |e_w|^2)."""
    R = x[:9].reshape(3, 3)
    Om = x[9:12]
    qd, qd_dot, qd_ddot = Fgen.desired(t)
    wxy = body_law(R, Om, qd, qd_dot, qd_ddot)
    dR = R @ skew(Om)
    w = R[:, 0] * Om[0] + R[:, 1] * Om[1]
    _, _, e_w, _ = sphere_error(R[:, 2], w, qd, qd_dot, R[:, 0])
    return np.concatenate([dR.ravel(), [wxy[0], wxy[1], -YAW_RATE_DECAY * Om[2]], [D2 * (e_w @ e_w)]])


def random_rotation(rng):
    qv = unit(rng.normal(size=4))
    a, b, c, d = qv
    return np.array([[a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
                     [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
                     [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d]])


def rk4(f, t, x, h):
    k1 = f(t, x)
    k2 = f(t + h / 2, x + h / 2 * k1)
    k3 = f(t + h / 2, x + h / 2 * k2)
    k4 = f(t + h, x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def main():
    print("Checks of the S^2 attitude error (docs/chapter5.md section 4), d1 = %g, d2 = %g" % (D1, D2))

    # 1. r3d', r3d'' against central differences of F(t)/|F(t)|
    worst1 = 0.0
    h = 1e-4
    for _ in range(200):
        Fg = SmoothF(rng.uniform(-3, 3, 3), 3.0, rng)
        t = rng.uniform(0, 10)
        if np.linalg.norm(Fg(t)[0]) < 0.3:
            continue
        r, rd, rdd = Fg.desired(t)
        rp, rm = unit(Fg(t + h)[0]), unit(Fg(t - h)[0])
        fd1 = (rp - rm) / (2 * h)
        fd2 = (rp - 2 * r + rm) / h ** 2
        worst1 = max(worst1, np.linalg.norm(fd1 - rd) / (1 + np.linalg.norm(rd)),
                     np.linalg.norm(fd2 - rdd) / (1 + np.linalg.norm(rdd)))
    print("1. r3d', r3d'' vs central differences (h = 1e-4), max rel. residual:  %.1e" % worst1)

    # 2. theta_e' = n . e_w along arbitrary smooth q(t), q_d(t)
    worst2 = 0.0
    h = 1e-5
    count = 0
    while count < 500:
        Gq = SmoothF(rng.uniform(-2, 2, 3), 2.0, rng)
        Gd = SmoothF(rng.uniform(-2, 2, 3), 2.0, rng)
        t = rng.uniform(0, 10)
        q, qd_, _ = Gd.desired(t)  # (reuse of the jet: q_d and q_d')
        qd, qd_dot = q, qd_
        qq, qq_dot, _ = Gq.desired(t)
        w = np.cross(qq, qq_dot)   # tangential angular velocity of q: q' = w x q
        theta, e, e_w, _ = sphere_error(qq, w, qd, qd_dot, np.zeros(3))
        if not (0.05 < theta < np.pi - 0.05):
            continue
        n = e / theta

        def th(s):
            a, b = unit(Gq(s)[0]), unit(Gd(s)[0])
            return np.arctan2(np.linalg.norm(np.cross(b, a)), b @ a)

        fd = (th(t + h) - th(t - h)) / (2 * h)
        worst2 = max(worst2, abs(fd - n @ e_w) / (1 + abs(fd)))
        count += 1
    print("2. theta_e' - n.e_w along random smooth q(t), q_d(t), max rel. residual: %.1e" % worst2)

    # 3. V' + d2 |e_w|^2 at random states (directional derivative along the closed-loop field)
    worst3 = 0.0
    h = 1e-5
    for _ in range(1000):
        Fg = SmoothF([0, 0, 9.81], 4.0, rng)
        t = rng.uniform(0, 10)
        R = random_rotation(rng)
        Om = rng.uniform(-3, 3, 3)
        x = np.concatenate([R.ravel(), Om, [0.0]])
        f = closed_loop(t, x, Fg)

        def Vat(s, xs):
            Rs = xs[:9].reshape(3, 3)
            # re-orthonormalise the perturbed matrix (a first-order step leaves SO(3) at O(h^2))
            U, _, Vt = np.linalg.svd(Rs)
            Rs = U @ Vt
            qd, qd_dot, _ = Fg.desired(s)
            w = Rs[:, 0] * xs[9] + Rs[:, 1] * xs[10]
            return lyapunov(Rs[:, 2], w, qd, qd_dot, Rs[:, 0])

        qd, qd_dot, _ = Fg.desired(t)
        theta, _, e_w, _ = sphere_error(R[:, 2], R[:, 0] * Om[0] + R[:, 1] * Om[1], qd, qd_dot, R[:, 0])
        if theta > np.pi - 1e-3:
            continue
        Vdot = (Vat(t + h, x + h * f) - Vat(t - h, x - h * f)) / (2 * h)
        worst3 = max(worst3, abs(Vdot + D2 * (e_w @ e_w)) / (1 + D2 * (e_w @ e_w)))
    print("3. V' + d2|e_w|^2 at 1000 random states (wz != 0, moving q_d), max rel. residual: %.1e" % worst3)

    # 4. integrated closed loops
    h, T = 4e-3, 12.0
    worst4, max_theta_inside, final_inside, final_outside = 0.0, 0.0, 0.0, 0.0
    inside = outside = near_antipode = 0
    monotone = True
    for trial in range(12):
        Fg = SmoothF([0, 0, 9.81], 4.0, rng)
        R = random_rotation(rng)
        Om = np.concatenate([rng.uniform(-4, 4, 2), rng.uniform(-2, 2, 1)])
        x = np.concatenate([R.ravel(), Om, [0.0]])

        def V_of(t, x):
            R = x[:9].reshape(3, 3)
            qd, qd_dot, _ = Fg.desired(t)
            w = R[:, 0] * x[9] + R[:, 1] * x[10]
            th, _, e_w, _ = sphere_error(R[:, 2], w, qd, qd_dot, R[:, 0])
            return 0.5 * D1 * th ** 2 + 0.5 * e_w @ e_w, th

        V0, th0 = V_of(0.0, x)
        t, max_th, V_prev = 0.0, th0, V0
        for k in range(int(T / h)):
            x = rk4(lambda s, y: closed_loop(s, y, Fg), t, x, h)
            t += h
            V, th = V_of(t, x)
            worst4 = max(worst4, abs(V - V0 + x[12]) / (1 + V0))
            monotone = monotone and V <= V_prev + 1e-9
            V_prev = V
            max_th = max(max_th, th)
        if V0 < 0.5 * D1 * np.pi ** 2:
            inside += 1
            max_theta_inside = max(max_theta_inside, max_th)
            final_inside = max(final_inside, th)
        else:
            outside += 1
            near_antipode += max_th > np.pi - 0.05
            final_outside = max(final_outside, th)
    print("4. closed loops (RK4 dt = %g, %g s): max |V - V(0) + d2 int|e_w|^2| / (1 + V(0)) = %.1e, "
          "V non-increasing: %s" % (h, T, worst4, monotone))
    print("   %d runs with V(0) < d1 pi^2/2: max theta_e %.3f < pi, final theta_e <= %.1e" %
          (inside, max_theta_inside, final_inside))
    print("   %d runs with V(0) >= d1 pi^2/2: %d came within 0.05 rad of the antipode, final theta_e <= %.1e" %
          (outside, near_antipode, final_outside))

    # 4b. a passage through the antipode: q_d = Ez fixed, roll 2.8 rad rolling on at 3 rad/s
    for pitch in (0.0, 0.02):
        Fg = SmoothF([0, 0, 9.81], 0.0, rng)  # constant F: q_d = Ez, w_d = 0
        cr, sr, cp, sp = np.cos(2.8), np.sin(2.8), np.cos(pitch), np.sin(pitch)
        R = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]]) @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        x = np.concatenate([R.ravel(), [3.0, 0.0, 0.0], [0.0]])
        V0 = None
        t, max_th, monotone_b, V_prev = 0.0, 0.0, True, np.inf
        for k in range(int(T / h)):
            Rk = x[:9].reshape(3, 3)
            th, _, e_w, _ = sphere_error(Rk[:, 2], Rk[:, 0] * x[9] + Rk[:, 1] * x[10], np.array([0, 0, 1.0]),
                                         np.zeros(3), Rk[:, 0])
            V = 0.5 * D1 * th ** 2 + 0.5 * e_w @ e_w
            V0 = V if V0 is None else V0
            monotone_b = monotone_b and V <= V_prev + 1e-9
            V_prev, max_th = V, max(max_th, th)
            x = rk4(lambda s, y: closed_loop(s, y, Fg), t, x, h)
            t += h
        print("   antipode passage (pitch %.2f): V(0) = %.2f >= d1 pi^2/2 = %.2f, max theta_e = %.4f, "
              "V non-increasing: %s, final theta_e = %.1e" % (pitch, V0, 0.5 * D1 * np.pi ** 2, max_th, monotone_b, th))

    # 5. e' - w_d x e bounded by L(theta) |e_w| (strict Lyapunov function with a moving q_d)
    worst5 = 0.0
    h = 1e-6
    for _ in range(1000):
        Gq = SmoothF(rng.uniform(-2, 2, 3), 2.0, rng)
        Gd = SmoothF(rng.uniform(-2, 2, 3), 2.0, rng)
        t = rng.uniform(0, 10)

        def e_at(s):
            a, b = unit(Gq(s)[0]), unit(Gd(s)[0])
            c = np.cross(b, a)
            sn = np.linalg.norm(c)
            return c * np.arctan2(sn, b @ a) / sn

        qd, qd_dot, _ = Gd.desired(t)
        q, q_dot, _ = Gq.desired(t)
        w = np.cross(q, q_dot)
        theta, e, e_w, wd = sphere_error(q, w, qd, qd_dot, np.zeros(3))
        if theta > 2.5:
            continue
        e_dot = (e_at(t + h) - e_at(t - h)) / (2 * h)
        L = (1 - theta / np.tan(theta) if theta > 1e-8 else 0.0) + (theta / np.sin(theta) if theta > 1e-8 else 1.0)
        ratio = np.linalg.norm(e_dot - np.cross(wd, e)) / (L * np.linalg.norm(e_w))
        worst5 = max(worst5, ratio)
    print("5. max |e' - w_d x e| / (L(theta_e)|e_w|) over 1000 states (theta_e < 2.5): %.6f (<= 1 expected)" % worst5)

    # 6. planar reduction: roll phi, desired roll phi_d(t) = a sin(b t)
    worst6 = 0.0
    for _ in range(200):
        a, b, t = rng.uniform(-2.5, 2.5), rng.uniform(0.2, 2), rng.uniform(0, 10)
        phi, wx = rng.uniform(-np.pi, np.pi), rng.uniform(-3, 3)
        pd, pd1, pd2 = a * np.sin(b * t), a * b * np.cos(b * t), -a * b * b * np.sin(b * t)
        rot = lambda p: np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]])
        R = rot(phi)
        qd = rot(pd)[:, 2]
        qd_dot = pd1 * np.cross([1, 0, 0], qd)
        qd_ddot = pd2 * np.cross([1, 0, 0], qd) + pd1 ** 2 * np.cross([1, 0, 0], np.cross([1, 0, 0], qd))
        zeta = (phi - pd + np.pi) % (2 * np.pi) - np.pi
        if abs(zeta) > np.pi - 1e-6:
            continue
        _, e, e_w, _ = sphere_error(R[:, 2], R[:, 0] * wx, qd, qd_dot, R[:, 0])
        wdot = body_law(R, np.array([wx, 0.0, 0.0]), qd, qd_dot, qd_ddot)
        worst6 = max(worst6, np.linalg.norm(e - zeta * np.array([1, 0, 0])),
                     np.linalg.norm(e_w - (wx - pd1) * np.array([1, 0, 0])),
                     abs(wdot[0] - (pd2 - D1 * zeta - D2 * (wx - pd1))), abs(wdot[1]))
    print("6. planar reduction (e = zeta Ex, e_w = zeta' Ex, wx' = phi_d'' - d1 zeta - d2 zeta'), max residual: %.1e"
          % worst6)

    # 7. the 3D deflection aligns v with h1 (added dynamics, section 5 of the doc)
    worst7 = 0.0
    K, c0g = 50.0, 0.8 * 9.81
    f_of = lambda r: 1 / r + r / c0g ** 2 - 2 / c0g
    h = 1e-7
    for _ in range(500):
        s = unit(rng.normal(size=3)) * rng.uniform(0.1, 0.9) * c0g
        v = rng.normal(size=3) * rng.uniform(0.1, 3)
        h1 = unit(s)
        Pv = h1 - unit(v) * (unit(v) @ h1)
        acc = K * f_of(np.linalg.norm(s)) * unit(Pv)      # only the deflection acts
        cosb = lambda S_, V_: unit(S_) @ unit(V_)
        fd = (cosb(s + h * v, v + h * acc) - cosb(s - h * v, v - h * acc)) / (2 * h)
        sb = np.linalg.norm(Pv)
        pred = sb * (K * f_of(np.linalg.norm(s)) / np.linalg.norm(v) + np.linalg.norm(v) * sb / np.linalg.norm(s))
        worst7 = max(worst7, abs(fd - pred) / (1 + abs(pred)))
    print("7. d/dt cos(beta) = sin(beta)(K f/|v| + |v| sin(beta)/|s|) under h2 alone, max rel. residual: %.1e"
          % worst7)


if __name__ == "__main__":
    main()
