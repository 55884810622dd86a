"""The baseline controllers through the Python module (docs/baselines.md).

LQR about hover: the gain K and the Riccati solution P the registry's controller carries (read
back from the controller itself, which is linear in the error state: u = u_hover - K e, its
diagnostic lqr_value = e^T P e) equal SciPy's solve_continuous_are for the linearisation written
out here by hand (not with the code under test's autodiff)."""

import math

import numpy as np
import pytest
import scipy.linalg

import vtolkit


def _pvtol_ab(g, eps):
    # (2.24) at hover, state (x, vx, y, vy, theta, omega), input (u1, u2), u1 = g
    A = np.zeros((6, 6))
    A[0, 1] = A[2, 3] = A[4, 5] = 1.0
    A[1, 4] = -g
    B = np.zeros((6, 2))
    B[1, 1] = eps
    B[3, 0] = 1.0
    B[5, 1] = 1.0
    return A, B


def _vtol6_ab(m, g, inertia, ecc, yaw):
    # (2.30) at hover with heading yaw, error state (p, v, phi, Omega), R = Rz(yaw)(I + hat phi):
    # v' = Rz [g (phi_y, -phi_x, 0) + ez dTz/m + E dtau/m], phi' = Omega, Omega' = J^-1 dtau
    c, s = math.cos(yaw), math.sin(yaw)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    E = np.zeros((3, 3))
    if ecc != 0:
        E[0, 1], E[1, 0] = -1 / ecc, 1 / ecc
    A = np.zeros((12, 12))
    A[0:3, 3:6] = np.eye(3)
    A[3:6, 6:9] = Rz @ np.array([[0, g, 0], [-g, 0, 0], [0, 0, 0]])
    A[6:9, 9:12] = np.eye(3)
    B = np.zeros((12, 4))
    B[3:6, 0] = Rz @ np.array([0, 0, 1 / m])
    B[3:6, 1:4] = Rz @ E / m
    B[9:12, 1:4] = np.diag(1 / np.asarray(inertia))
    return A, B


def _read_back(ctrl, n, base, to_state):
    """K and diag(P) of a controller linear in the error e: evaluate at e = unit vectors."""
    u0 = np.array([ctrl.compute(to_state(np.zeros(n)))[k] for k in ctrl.input_names])
    K = np.zeros((len(u0), n))
    p = np.zeros(n)
    h = 1e-3
    for i in range(n):
        e = np.zeros(n)
        e[i] = h
        out = ctrl.compute(to_state(e))
        K[:, i] = -(np.array([out[k] for k in ctrl.input_names]) - u0) / h
        p[i] = out["lqr_value"] / h**2
    return u0, K, p


@pytest.mark.parametrize("eps", [0.0, 0.3])
def test_pvtol_lqr_gain_is_scipys(eps):
    q = {"position": 2.0, "velocity": 0.5, "attitude": 3.0, "rate": 0.25, "thrust": 0.7, "torque": 1.5}
    ctrl = vtolkit.Controller({"type": "lqr-hover", "target": {"x": 0.3, "y": -0.2},
                               "weights": q}, model={"type": "pvtol", "epsilon": eps, "gravity": 1.3})
    A, B = _pvtol_ab(1.3, eps)
    Q = np.diag([q["position"], q["velocity"], q["position"], q["velocity"], q["attitude"], q["rate"]])
    R = np.diag([q["thrust"], q["torque"]])
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ P)
    target = np.array([0.3, 0, -0.2, 0, 0, 0])
    u0, K_code, p_code = _read_back(ctrl, 6, target, lambda e: target + e)
    np.testing.assert_allclose(u0, [1.3, 0.0], atol=1e-14)
    np.testing.assert_allclose(K_code, K, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(p_code, np.diag(P), rtol=1e-6)


@pytest.mark.parametrize("model", [
    {"type": "vtol6", "mass": 1.2, "inertia": {"xx": 0.021, "yy": 0.025, "zz": 0.013}, "eccentricity": 0.1},
    {"type": "vtol6", "mass": 0.03, "inertia": {"xx": 1.43e-5, "yy": 1.43e-5, "zz": 2.89e-5}, "eccentricity": 0.0},
    {"type": "symmetric-vtol", "mass": 2.0, "inertia": {"xx": 0.05, "zz": 0.03}, "eccentricity": 0.2},
])
def test_vtol6_lqr_gain_is_scipys(model):
    w = {"position": 1.5, "velocity": 0.8, "attitude": 2.0, "rate": 0.3, "thrust": 0.9, "torque": 40.0}
    yaw = 0.4
    ctrl = vtolkit.Controller({"type": "lqr-hover", "target": {"x": 0.1, "y": 0.2, "z": 0.3, "yaw": yaw},
                               "weights": w}, model=model)
    inertia = model["inertia"]
    J = (inertia["xx"], inertia.get("yy", inertia["xx"]), inertia["zz"])
    A, B = _vtol6_ab(model["mass"], 9.81, J, model["eccentricity"], yaw)
    Q = np.diag([w["position"]] * 3 + [w["velocity"]] * 3 + [w["attitude"]] * 3 + [w["rate"]] * 3)
    R = np.diag([w["thrust"]] + [w["torque"]] * 3)
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ P)

    def to_state(e):
        # error (p, v, phi, Omega) -> state; q = Rz(yaw) (x) (1, phi/2) normalised, whose
        # 2 vec(q_e) is phi / |(1, phi/2)|: exact to first order, so h = 1e-3 costs ~1e-7 relative
        phi = e[6:9]
        qe = np.array([1.0, *(phi / 2)])
        qe /= np.linalg.norm(qe)
        c, s = math.cos(yaw / 2), math.sin(yaw / 2)
        w0, x0, y0, z0 = qe
        q = (c * w0 - s * z0, c * x0 - s * y0, c * y0 + s * x0, c * z0 + s * w0)  # (c,0,0,s) (x) qe
        return {"x": 0.1 + e[0], "y": 0.2 + e[1], "z": 0.3 + e[2], "vx": e[3], "vy": e[4], "vz": e[5],
                "qw": q[0], "qx": q[1], "qy": q[2], "qz": q[3], "omega_x": e[9], "omega_y": e[10], "omega_z": e[11]}

    u0, K_code, p_code = _read_back(ctrl, 12, None, to_state)
    np.testing.assert_allclose(u0, [model["mass"] * 9.81, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(K_code, K, rtol=1e-6, atol=1e-6 * np.abs(K).max())
    np.testing.assert_allclose(p_code, np.diag(P), rtol=1e-5)


def test_se3_geometric_is_a_registered_controller():
    ctrl = vtolkit.Controller({"type": "se3-geometric"}, model={"type": "vtol6", "mass": 0.03,
                                                                "inertia": {"xx": 1.43e-5, "yy": 1.43e-5, "zz": 2.89e-5},
                                                                "eccentricity": 0})
    out = ctrl.compute({"x": 0.1, "roll": 0.2})
    assert not out["singular"]
    # at rest, displaced 0.1 m: thrust = (m g - kx ex . 0 ...) . r3 with kx = 16 m / 4.34
    assert ctrl.config["controller"]["gains"]["kx"] == pytest.approx(16 * 0.03 / 4.34)
    assert 0 < out["psi_R"] < 2


@pytest.mark.parametrize("name, model", [("se3-geometric", "vtol6"), ("lqr-hover", "pvtol"),
                                         ("approximate-linearisation", "pvtol")])
def test_a_baseline_by_its_name(name, model):
    ctrl = vtolkit.Controller(name)
    assert ctrl.config["controller"]["type"] == name
    assert ctrl.config["model"]["type"] == model
    out = ctrl.compute(np.zeros(len(ctrl.state_names)) if model == "pvtol" else {"x": 0.1})
    assert out["finite"] and not out["singular"]
    # a model given explicitly wins; overrides reach the controller
    sym = vtolkit.Controller("se3-geometric", model={"type": "symmetric-vtol"}, **{"controller.gains.kx": 2.5})
    assert sym.config["model"]["type"] == "symmetric-vtol"
    assert sym.config["controller"]["gains"]["kx"] == 2.5
