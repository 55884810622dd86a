"""vtolkit.Model: the registry's PVTOL model and its coordinate transforms."""

from ._state import CG_NAMES, CONTROL_POINT_NAMES, INPUT_NAMES, as_named, load, rows_like


class Model:
    """The PVTOL model of a scenario (``Model(scenario)``) or of a model dict
    (``Model({"epsilon": 0.1})``; default: the default pvtol), built with ``make_pvtol``.

    ``derivative(state, input)``: the time derivative (2.24) of a CG state for inputs (u1, u2);
    ``to_control_point(state)`` and ``to_centre_of_gravity(point)``: the coordinate change (2.25)
    with the model's epsilon. Arrays of shape (6,) or (N, 6) (inputs (2,) or (N, 2)) give arrays;
    dicts give dicts keyed by ``CG_NAMES`` / ``CONTROL_POINT_NAMES``.
    """

    state_names = CG_NAMES
    control_point_names = CONTROL_POINT_NAMES
    input_names = INPUT_NAMES

    def __init__(self, scenario=None, **overrides):
        self._core = load("Model", scenario, {}, "model", overrides)

    @property
    def config(self):
        return self._core.config

    @property
    def gravity(self):
        return self._core.gravity

    @property
    def epsilon(self):
        return self._core.epsilon

    def derivative(self, state, input):  # noqa: A002  (the thesis's name)
        x, named = rows_like(state, CG_NAMES, "state")
        u, _ = rows_like(input, INPUT_NAMES, "input")
        d = self._core.derivative(x, u)
        return as_named(d, CG_NAMES) if named else d

    def to_control_point(self, state):
        x, named = rows_like(state, CG_NAMES, "state")
        p = self._core.to_control_point(x)
        return as_named(p, CONTROL_POINT_NAMES) if named else p

    def to_centre_of_gravity(self, point):
        p, named = rows_like(point, CONTROL_POINT_NAMES, "control-point state")
        x = self._core.to_centre_of_gravity(p)
        return as_named(x, CG_NAMES) if named else x

    def __repr__(self):
        return f"<vtolkit.Model {self.config['model']['type']}: g = {self.gravity:g}, eps = {self.epsilon:g}>"
