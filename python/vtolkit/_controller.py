"""vtolkit.Controller: any registered controller of a scenario, one evaluation at a time."""

import os
from collections.abc import Mapping

import numpy as np

from ._state import CONTROL_POINT_NAMES, coordinates_flag, load, vector

RIGID_BODY_NAMES = ("x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "omega_x", "omega_y", "omega_z")


def _quaternion_from_euler(roll, pitch, yaw):
    """q of R = Rx(roll) Ry(pitch) Rz(yaw) (2.27), as (w, x, y, z)."""
    def axis(a, i):
        q = np.zeros(4)
        q[0] = np.cos(a / 2)
        q[1 + i] = np.sin(a / 2)
        return q

    def mul(p, q):
        w1, x1, y1, z1 = p
        w2, x2, y2, z2 = q
        return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])

    return mul(mul(axis(roll, 0), axis(pitch, 1)), axis(yaw, 2))


def _controller_models():
    """{controller type: the model types it runs on}, from the registry."""
    from . import components
    return {c["name"]: list(c["models"]) for c in components() if c["section"] == "controller"}


class Controller:
    """Any registered controller of a scenario (``vtolkit list`` names them), one evaluation at a
    time: the object ``vtolkit run`` integrates, built by the registry from the same parameters.

    ``Controller(scenario)`` takes the controller and model of a scenario (a path, YAML text or a
    dict with the sections); ``Controller(controller_dict, model=model_dict)`` takes the sections
    alone (``type`` defaults to ``cascade`` / ``pvtol``); ``Controller("se3-geometric")`` takes a
    registered type with its defaults, on the first model it supports unless ``model`` is given. Overrides are keyword arguments with full
    dotted keys, as in ``simulate``: ``Controller(path, **{"controller.thrust_law": "modified"})``.

    States are at the centre of gravity in ``state_names`` order (a dict or an array): the PVTOL's
    ``x, vx, y, vy, theta, omega`` (or a dict with ``lambda_x, sigma_x, lambda_y, sigma_y, theta,
    omega`` at the control point of the controller's epsilon; an array with
    ``coordinates="control_point"``), the 6DOF models' ``x, y, z, vx, vy, vz, qw, qx, qy, qz,
    omega_x, omega_y, omega_z`` (a dict may give ``roll, pitch, yaw`` instead of the quaternion;
    unset entries are 0, qw 1). The memory is named by ``memory_names`` (the PVTOL cascade:
    ``k2_ref`` and, with the added dynamics, ``delta_x, delta_y, delta_dot_x, delta_dot_y``).
    """

    def __init__(self, scenario=None, model=None, **overrides):
        if isinstance(scenario, str) and not os.path.exists(scenario):
            plants = _controller_models().get(scenario)
            if plants is not None:  # a registered type: Controller("se3-geometric"), on its first model
                scenario = {"type": scenario}
                if model is None:
                    model = {"type": plants[0]}
        self._core = load("Controller", scenario, {"model": model}, "controller", overrides)
        self.state_names = tuple(self._core.state_names)
        self.input_names = tuple(self._core.input_names)
        self.diagnostic_names = tuple(self._core.diagnostic_names)
        self.memory_names = tuple(self._core.memory_names)

    @property
    def config(self):
        """The typed scenario around the controller (defaults filled in)."""
        return self._core.config

    @property
    def memory_size(self):
        return self._core.memory_size

    @property
    def gravity(self):
        c = self.config
        return c["controller"].get("gravity", c["model"]["gravity"])

    @property
    def epsilon(self):
        c = self.config
        return c["controller"].get("epsilon", c["model"].get("epsilon", 0.0))

    def state(self, value, coordinates=None):
        """A state dict or sequence as the array the controller takes (CG, ``state_names``)."""
        pvtol = self.state_names[0] == "x" and len(self.state_names) == 6
        if pvtol:
            at_cp = coordinates_flag(coordinates or ("control_point" if isinstance(value, Mapping) and "lambda_x" in value
                                                     else "centre_of_gravity"))
            x = vector(value, CONTROL_POINT_NAMES if at_cp else self.state_names, "state")
            if at_cp:  # inverse of (2.25), corrected, with the controller's epsilon
                lx, sx, ly, sy, th, om = x
                e = self.epsilon
                x = np.array([lx + e * np.sin(th), sx + e * om * np.cos(th), ly - e * np.cos(th),
                              sy + e * om * np.sin(th), th, om])
            return x
        if not isinstance(value, Mapping):
            return np.asarray(value, dtype=float)
        v = {n: 0.0 for n in self.state_names}
        v["qw"] = 1.0
        if any(k in value for k in ("roll", "pitch", "yaw")):
            if any(k in value for k in ("qw", "qx", "qy", "qz")):
                raise KeyError("state: give a quaternion (qw, qx, qy, qz) or angles (roll, pitch, yaw), not both")
            q = _quaternion_from_euler(*(float(value.get(k, 0.0)) for k in ("roll", "pitch", "yaw")))
            v.update(dict(zip(("qw", "qx", "qy", "qz"), q)))
        unknown = set(value) - set(self.state_names) - {"roll", "pitch", "yaw"} - set(self.memory_names)
        if unknown:
            raise KeyError(f"state: unknown keys {sorted(unknown)} (keys: {', '.join(self.state_names)}, roll, pitch, yaw)")
        v.update({k: float(x) for k, x in value.items() if k in self.state_names})
        return np.array([v[n] for n in self.state_names])

    def _memory(self, memory, state):
        if memory is None and isinstance(state, Mapping) and any(n in state for n in self.memory_names):
            memory = {n: state[n] for n in self.memory_names if n in state}
        if memory is None:
            return None
        if isinstance(memory, Mapping):
            unknown = set(memory) - set(self.memory_names)
            if unknown:
                raise KeyError(f"memory: unknown keys {sorted(unknown)} (keys: {', '.join(self.memory_names)})")
            full = {n: 0.0 for n in self.memory_names}
            full.update(memory)
            return np.array([float(full[n]) for n in self.memory_names])
        return np.asarray(memory, dtype=float)

    def initial_memory(self, state, coordinates=None, t=0.0):
        """The memory at time `t` for a vehicle in `state` (as ``vtolkit run`` starts it)."""
        return self._core.initial_memory(self.state(state, coordinates), float(t))

    def compute(self, state, memory=None, t=0.0, coordinates=None):
        """The control law at `state`, `memory` (default: ``initial_memory(state)``; a state dict
        may carry the memory entries too) and time `t`.

        Returns a dict: the plant inputs (``input_names``: PVTOL ``u1, u2``; 6DOF ``T_z, tau_x,
        tau_y, tau_z``), the controller's diagnostics (``diagnostic_names``, the CSV's diagnostic
        columns), ``memory`` (the memory used), ``memory_rate`` (its time derivative),
        ``singular`` and ``finite``.
        """
        return self._core.compute(self.state(state, coordinates), self._memory(memory, state), float(t), False)

    def compute_float(self, state, memory=None, t=0.0, coordinates=None):
        """The plant inputs of the same law evaluated in single precision (what firmware runs)."""
        return self._core.compute(self.state(state, coordinates), self._memory(memory, state), float(t), True)

    def __repr__(self):
        c = self.config
        return f"<vtolkit.Controller {c['controller']['type']} on {c['model']['type']}>"


# The 6DOF cascade used to have a class of its own; every controller now has the one above.
Cascade6Controller = Controller
