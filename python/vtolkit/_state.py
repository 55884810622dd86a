"""State vectors, their names and loading of step-at-a-time objects (Controller, Model)."""

from collections.abc import Mapping

import numpy as np

from . import _scenario

CG_NAMES = ("x", "vx", "y", "vy", "theta", "omega")
CONTROL_POINT_NAMES = ("lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega")
INPUT_NAMES = ("u1", "u2")
MEMORY_NAMES = ("k2_ref", "delta_x", "delta_y", "delta_dot_x", "delta_dot_y")  # the PVTOL cascade with added dynamics

_COORDINATES = {"centre_of_gravity": False, "cg": False, "center_of_gravity": False,
                "control_point": True, "cp": True}


def core():
    from . import _require_core
    return _require_core()


def load(cls_name, spec, section, section_key, overrides):
    """A _core.Controller or _core.Model from a scenario (path, YAML text or dict) or from a
    section dict (the controller or model alone)."""
    if isinstance(spec, Mapping) and not _scenario.is_scenario_mapping(spec):
        spec = _scenario.section_scenario(**{section_key: spec, **section})
    elif spec is None:
        spec = _scenario.section_scenario(**section)
    elif any(v is not None for v in section.values()):
        raise TypeError(f"{cls_name}: give either a whole scenario or the sections, not both")
    kind, text, source = _scenario.scenario_source(spec)
    return getattr(core(), cls_name)(kind, text, source, _scenario.override_sets(overrides))


def coordinates_flag(coordinates):
    try:
        return _COORDINATES[coordinates]
    except KeyError:
        raise ValueError(f"coordinates: expected 'centre_of_gravity' or 'control_point', "
                         f"got {coordinates!r}") from None


def vector(value, names, what):
    """A Mapping (every name required) or a sequence, as a float array."""
    if isinstance(value, Mapping):
        missing = [n for n in names if n not in value]
        if missing:
            raise KeyError(f"{what}: missing {', '.join(missing)} (keys: {', '.join(names)})")
        return np.array([float(value[n]) for n in names])
    return np.asarray(value, dtype=float)


def state_and_coordinates(state, coordinates):
    """(array, control_point flag) for a state dict or array."""
    if isinstance(state, Mapping):
        if coordinates is None:
            coordinates = "control_point" if "lambda_x" in state else "centre_of_gravity"
        at_cp = coordinates_flag(coordinates)
        return vector(state, CONTROL_POINT_NAMES if at_cp else CG_NAMES, "state"), at_cp
    return np.asarray(state, dtype=float), coordinates_flag(coordinates or "centre_of_gravity")


def rows_like(value, names, what):
    if isinstance(value, Mapping):
        return vector(value, names, what), True
    return np.asarray(value, dtype=float), False


def as_named(array, names):
    return {n: float(v) for n, v in zip(names, array)}
