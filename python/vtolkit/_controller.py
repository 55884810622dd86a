"""vtolkit.Controller: the registry's cascade controller one evaluation at a time."""

from collections.abc import Mapping

import numpy as np

from ._state import MEMORY_NAMES, load, state_and_coordinates, vector


class Controller:
    """The PVTOL cascade controller of a scenario, one evaluation at a time.

    ``Controller(scenario)`` takes the controller and model of a scenario (a path, YAML text or a
    dict with the sections); ``Controller(controller_dict, model=model_dict)`` takes the sections
    alone (``type`` defaults to ``cascade`` / ``pvtol``). Overrides are keyword arguments with full
    dotted keys, as in ``simulate``: ``Controller(path, **{"controller.thrust_law": "modified"})``.
    Built with the registry's ``make_pvtol_cascade``: the same object ``vtolkit run`` integrates.

    States are in centre-of-gravity coordinates ``x, vx, y, vy, theta, omega`` (a dict or an array
    of 6), or at the control point (``lambda_x, sigma_x, lambda_y, sigma_y, theta, omega``; a dict
    with ``lambda_x`` is taken as such, an array with ``coordinates="control_point"``).
    The memory is ``k2_ref, delta_x, delta_y, delta_dot_x, delta_dot_y`` (``MEMORY_NAMES``).
    """

    memory_names = MEMORY_NAMES

    def __init__(self, scenario=None, model=None, **overrides):
        self._core = load("Controller", scenario, {"model": model}, "controller", overrides)

    @property
    def config(self):
        """The typed scenario around the controller (defaults filled in)."""
        return self._core.config

    @property
    def gravity(self):
        return self._core.gravity

    @property
    def epsilon(self):
        return self._core.epsilon

    def _memory(self, memory, state):
        if memory is None and isinstance(state, Mapping) and "k2_ref" in state:
            memory = state
        if memory is None:
            return None
        if isinstance(memory, Mapping):
            full = {n: 0.0 for n in MEMORY_NAMES[1:]}
            full.update(memory)
            return vector(full, MEMORY_NAMES, "memory")
        return np.asarray(memory, dtype=float)

    def initial_memory(self, state, coordinates=None):
        """The memory at t = 0 for a vehicle in `state` (as ``vtolkit run`` starts it)."""
        x, at_cp = state_and_coordinates(state, coordinates)
        return self._core.initial_memory(x, at_cp)

    def compute(self, state, memory=None, coordinates=None):
        """The control law at `state` with `memory` (default: ``initial_memory(state)``; a state
        dict may carry the memory entries too).

        Returns a dict: ``u1`` (physical thrust), ``u2``, the diagnostics ``u1_bar``,
        ``u1_bar_dot``, ``k1``, ``k1_dot``, ``k2``, ``k2_dot``, ``k2_ddot``, ``zeta1``, ``zeta2``,
        ``psi_norm``, ``psi``, ``a_d`` (and ``ad_x``, ``ad_y``), ``a_d_dot``, ``singular``, the
        memory used (``memory``) and its time derivative ``memory_rate`` (arrays in
        ``MEMORY_NAMES`` order).
        """
        x, at_cp = state_and_coordinates(state, coordinates)
        return self._core.compute(x, self._memory(memory, state), at_cp)

    def __repr__(self):
        c = self.config["controller"]
        return (f"<vtolkit.Controller {c['type']}: thrust law {c['thrust_law']}, virtual control "
                f"{c['virtual_control']}, g = {self.gravity:g}, eps = {self.epsilon:g}>")
