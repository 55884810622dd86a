"""Controller and Model one step at a time: the registry's objects, agreeing with the runs."""

import math

import numpy as np
import pytest

import vtolkit

DIAGNOSTICS = ("u1", "u2", "u1_bar", "k1", "k2", "k2_dot", "k2_ddot", "zeta1", "zeta2",
               "psi_norm", "ad_x", "ad_y")

CASES = {
    "fig3_6": {},
    "fig3_6 conventional": {"controller.thrust_law": "conventional"},
    "fig3_4 eps": {"model.epsilon": 0.3, "controller.thrust_law": "weighted"},
    "fig3_4 saturated": {"controller.virtual_control": "saturated"},
    "fig3_4 dynamic": {"controller.virtual_control": "dynamic", "initial_state.theta": 2.0,
                       "initial_state.omega": -0.5},
    "fig3_4 mismatch": {"model.epsilon": 0.2, "controller.epsilon": 0.1, "controller.gravity": 1.1},
}


@pytest.mark.parametrize("case", CASES)
def test_compute_agrees_with_the_csv_at_t0(case, source_dir):
    scenario = source_dir / "scenarios" / "thesis" / f"{case.split()[0]}.yaml"
    overrides = CASES[case]
    r = vtolkit.simulate(scenario, **overrides)
    ctrl = vtolkit.Controller(scenario, **overrides)
    state = {n: r[n][0] for n in vtolkit.CG_NAMES}
    out = ctrl.compute(state)
    for name in DIAGNOSTICS:
        assert out[name] == r[name][0], name  # exactly: the same object and the same inputs
    assert not out["singular"]
    np.testing.assert_array_equal(out["memory"], ctrl.initial_memory(state))
    # the inputs equal the CSV's and every diagnostic the CSV records
    for name in ctrl.diagnostic_names:
        assert out[name] == r[name][0], name
    # the float twin (what firmware runs) agrees to single precision
    f = ctrl.compute_float(state)
    assert f["u1"] == pytest.approx(out["u1"], rel=1e-4, abs=1e-4)
    assert f["u2"] == pytest.approx(out["u2"], rel=1e-4, abs=1e-3)
    # array form and control-point form give the same
    x = np.array([state[n] for n in vtolkit.CG_NAMES])
    assert ctrl.compute(x)["u2"] == out["u2"]
    if ctrl.epsilon == r.config["model"]["epsilon"]:  # the CSV's control point is the controller's
        cp = {n: r[n][0] for n in vtolkit.CONTROL_POINT_NAMES}
        assert ctrl.compute(cp)["u1_bar"] == pytest.approx(out["u1_bar"], rel=1e-14, abs=1e-14)


def test_memory_rate_and_layout(fig3_4):
    ctrl = vtolkit.Controller(fig3_4)
    out = ctrl.compute([1.0, 0.0, -1.0, 0.0, 0.0, 0.0])
    assert ctrl.memory_names == ("k2_ref",)  # plain: the k2 branch only (no added dynamics)
    assert out["memory_rate"].shape == (1,)
    assert out["memory_rate"][0] == out["k2_dot"]  # k2_ref' = k2'
    dyn = vtolkit.Controller(fig3_4, **{"controller.virtual_control": "dynamic"})
    assert dyn.memory_names == vtolkit.MEMORY_NAMES
    # memory given as a dict (delta terms default to 0) or inside the state dict
    state = {"x": 1.0, "vx": 0.0, "y": -1.0, "vy": 0.0, "theta": 0.0, "omega": 0.0}
    a = dyn.compute(state, {"k2_ref": 0.25})
    b = dyn.compute(dict(state, k2_ref=0.25))
    c = dyn.compute(state, [0.25, 0, 0, 0, 0])
    assert a["u2"] == b["u2"] == c["u2"]
    assert ctrl.compute(state, [0.25])["u2"] == a["u2"]  # delta = 0: the plain law


def test_controller_from_sections_equals_from_scenario(fig3_6):
    from_file = vtolkit.Controller(fig3_6, **{"controller.thrust_law": "conventional"})
    from_dicts = vtolkit.Controller({"thrust_law": "conventional", "virtual_control": "plain",
                                     "gains": {"c11": 1, "c12": 2, "c21": 1, "c22": 2}},
                                    model={"gravity": 1.0})
    state = [0.3, -0.1, -1.0, 0.2, 3.0, 0.1]
    for k, v in from_file.compute(state).items():
        np.testing.assert_array_equal(v, from_dicts.compute(state)[k], err_msg=k)
    assert from_dicts.config["controller"]["thrust_law"] == "conventional"
    assert "cascade" in repr(from_dicts)
    default = vtolkit.Controller()
    assert default.config["controller"]["thrust_law"] == "modified-nonnegative"


def test_controller_errors():
    with pytest.raises(vtolkit.ScenarioError) as info:
        vtolkit.Controller({"thrust_law": "fastest"})
    assert info.value.key == "controller.thrust_law" and info.value.file == "<dict>"
    with pytest.raises(TypeError, match="not both"):
        vtolkit.Controller("x.yaml", model={"epsilon": 0.1})
    ctrl = vtolkit.Controller()
    with pytest.raises(ValueError, match="shape"):
        ctrl.compute([1, 2, 3])
    with pytest.raises(ValueError, match="memory"):
        ctrl.compute([0] * 6, [1, 2])
    with pytest.raises(KeyError, match="missing omega"):
        ctrl.compute({"x": 0, "vx": 0, "y": 0, "vy": 0, "theta": 0})
    with pytest.raises(ValueError, match="coordinates"):
        ctrl.compute([0] * 6, coordinates="polar")


def test_model_derivative_is_2_24():
    eps, g = 0.3, 9.81
    model = vtolkit.Model({"epsilon": eps, "gravity": g})
    assert (model.epsilon, model.gravity) == (eps, g)
    x = np.array([1.0, 2.0, 3.0, 4.0, 0.7, -0.4])
    u = (12.0, 0.5)
    d = model.derivative(x, u)
    th = x[4]
    expected = [x[1], -u[0] * math.sin(th) + eps * u[1] * math.cos(th), x[3],
                u[0] * math.cos(th) + eps * u[1] * math.sin(th) - g, x[5], u[1]]
    np.testing.assert_allclose(d, expected, rtol=1e-15, atol=1e-15)
    named = model.derivative(dict(zip(vtolkit.CG_NAMES, x)), {"u1": u[0], "u2": u[1]})
    assert list(named) == list(vtolkit.CG_NAMES)
    assert [named[n] for n in vtolkit.CG_NAMES] == list(d)
    # rows: (N, 6) states with one input broadcast, or (N, 2) inputs
    xs = np.vstack([x, 2 * x, 3 * x])
    ds = model.derivative(xs, u)
    assert ds.shape == (3, 6)
    np.testing.assert_array_equal(ds[1], model.derivative(2 * x, u))
    assert model.derivative(x, np.array([u, u])).shape == (2, 6)
    with pytest.raises(ValueError, match="different numbers of rows"):
        model.derivative(xs, np.zeros((2, 2)))


def test_control_point_transforms_match_the_csv(fig3_4):
    r = vtolkit.simulate(fig3_4, **{"model.epsilon": 0.25})
    model = vtolkit.Model(fig3_4, **{"model.epsilon": 0.25})
    cg = np.column_stack([r[n] for n in vtolkit.CG_NAMES])
    cp = model.to_control_point(cg)
    np.testing.assert_array_equal(cp, np.column_stack([r[n] for n in vtolkit.CONTROL_POINT_NAMES]))
    np.testing.assert_allclose(model.to_centre_of_gravity(cp), cg, rtol=0, atol=1e-14)
    one = model.to_control_point(dict(zip(vtolkit.CG_NAMES, cg[10])))
    assert one["lambda_y"] == r["lambda_y"][10]


def test_own_loop_reproduces_a_run(fig3_4):
    """A user's own RK4 loop over Model.derivative and Controller.compute (plant + memory)
    follows `vtolkit run` with the same fixed-step RK4 to rounding."""
    sets = {"model.epsilon": 0.1, "controller.virtual_control": "dynamic",
            "initial_state.theta": 0.5, "simulation.integrator": "rk4",
            "simulation.fixed_step": 0.01, "simulation.sample_period": 0.01,
            "simulation.duration": 2}
    r = vtolkit.simulate(fig3_4, **sets)
    ctrl, model = vtolkit.Controller(fig3_4, **sets), vtolkit.Model(fig3_4, **sets)

    def rhs(z):
        out = ctrl.compute(z[:6], z[6:])
        return np.concatenate([model.derivative(z[:6], (out["u1"], out["u2"])), out["memory_rate"]])

    x0 = np.array([r[n][0] for n in vtolkit.CG_NAMES])
    z = np.concatenate([x0, ctrl.initial_memory(x0)])
    h = 0.01
    for _ in range(200):
        k1 = rhs(z)
        k2 = rhs(z + h / 2 * k1)
        k3 = rhs(z + h / 2 * k2)
        k4 = rhs(z + h * k3)
        z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    final = np.array([r[n][-1] for n in vtolkit.CG_NAMES])
    np.testing.assert_allclose(z[:6], final, rtol=0, atol=1e-9)
    np.testing.assert_allclose(z[7:9], [r["delta_x"][-1], r["delta_y"][-1]], rtol=0, atol=1e-9)
