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


class Cascade6Controller:
    """The 6DOF cascade controller of Chapter 5 of a scenario (``controller.type: cascade`` on
    ``model.type: symmetric-vtol``), one evaluation at a time: the object ``vtolkit run`` integrates
    (registry ``evaluate_cascade6``). Overrides as in ``simulate``.

    States are at the centre of gravity: an array of 13 ``x, y, z, vx, vy, vz, qw, qx, qy, qz,
    omega_x, omega_y, omega_z`` (``RIGID_BODY_NAMES``, the CSV's names), or a dict with those keys
    (``roll, pitch, yaw`` may replace the quaternion; unset entries are 0, qw 1). The memory is
    ``delta, delta'`` (6 numbers) for the added dynamics and empty otherwise; ``t`` is the time of
    the reference.
    """

    state_names = RIGID_BODY_NAMES

    def __init__(self, scenario=None, model=None, **overrides):
        self._core = load("Cascade6Controller", scenario, {"model": model}, "controller", overrides)

    @property
    def config(self):
        return self._core.config

    @property
    def memory_size(self):
        return self._core.memory_size

    @staticmethod
    def state(value):
        """A state dict or sequence as the array of 13 the controller takes."""
        if not isinstance(value, Mapping):
            return np.asarray(value, dtype=float)
        v = {n: 0.0 for n in RIGID_BODY_NAMES}
        v["qw"] = 1.0
        if any(k in value for k in ("roll", "pitch", "yaw")):
            if any(k in value for k in ("qw", "qx", "qy", "qz")):
                raise KeyError("state: give a quaternion (qw, qx, qy, qz) or angles (roll, pitch, yaw), not both")
            q = _quaternion_from_euler(*(float(value.get(k, 0.0)) for k in ("roll", "pitch", "yaw")))
            v.update(dict(zip(("qw", "qx", "qy", "qz"), q)))
        unknown = set(value) - set(RIGID_BODY_NAMES) - {"roll", "pitch", "yaw"}
        if unknown:
            raise KeyError(f"state: unknown keys {sorted(unknown)} (keys: {', '.join(RIGID_BODY_NAMES)}, roll, pitch, yaw)")
        v.update({k: float(x) for k, x in value.items() if k in RIGID_BODY_NAMES})
        return np.array([v[n] for n in RIGID_BODY_NAMES])

    def compute(self, state, memory=None, t=0.0):
        """The control law at CG `state`, `memory` (default zeros) and time `t`. Returns a dict:
        inputs ``T_z``, ``T_x``, ``T_y``, ``tau_z`` [N, N m] and ``tau`` (the general model's torque
        (l Ty, -l Tx, tau_z)); diagnostics ``T_bar``, ``T_bar_dot``, ``k1``, ``a_d``, ``a_d_dot``,
        ``r3d``, ``psi``, ``psi_norm``, ``mu_norm``, ``error_angle``, ``zeta1``, ``zeta2`` (and
        their rates), ``lyapunov``, ``reference``, ``singular``, ``memory`` and ``memory_rate``."""
        m = None if memory is None else np.asarray(memory, dtype=float)
        if m is not None and m.size == 0:
            m = None
        return self._core.compute(self.state(state), m, float(t))

    def __repr__(self):
        c = self.config["controller"]
        return (f"<vtolkit.Cascade6Controller: thrust law {c['thrust_law']}, virtual control "
                f"{c['virtual_control']}>")
