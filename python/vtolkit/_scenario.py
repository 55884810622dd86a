"""Conversion of Python arguments to what the C++ scenario loader takes.

A scenario is given as
  * a path (``str`` naming an existing file or ending in ``.yaml``/``.yml``, or ``os.PathLike``):
    read by the same loader as ``vtolkit run FILE``, so messages name the file as the CLI does;
  * YAML text (any other ``str``): parsed with the source ``<string>``;
  * a ``dict`` (nested, as the YAML would be): dumped to YAML text with ``yaml.safe_dump`` and
    parsed with the source ``<dict>`` (floats keep their exact value: ``repr`` round-trips).

Overrides are the CLI's ``--set key.path=value``: keyword arguments with dotted keys
(``**{"controller.thrust_law": "conventional"}``) or nested dicts
(``controller={"thrust_law": "conventional"}``, merged key by key: one ``--set`` per leaf). A ``str``
value is YAML text exactly as after ``=`` on the command line; other values are written as YAML.
"""

import math
import os
from collections.abc import Mapping

import yaml

from ._errors import ScenarioError

OVERRIDE_SOURCE = "<command line --set>"  # the source the C++ loader names overrides by
TOP_LEVEL_KEYS = ("name", "description", "model", "controller", "initial_state", "simulation")


def plain(value):
    """Numpy scalars/arrays, tuples and Mappings -> plain Python values safe_dump understands."""
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    tolist = getattr(value, "tolist", None)  # numpy scalar or array
    if tolist is not None and not isinstance(value, (str, bytes)):
        return plain(tolist())
    return value


def dump_yaml(mapping):
    """A dict scenario as YAML text, keys in the dict's order."""
    return yaml.safe_dump(plain(mapping), sort_keys=False, default_flow_style=False,
                          allow_unicode=True)


def looks_like_path(text):
    if os.path.isfile(text):
        return True
    if "\n" in text:
        return False
    stripped = text.strip()
    if stripped.lower().endswith((".yaml", ".yml")):
        return True
    # A one-line YAML mapping needs a ':' (block) or '{' (flow); anything else is a file name.
    return ":" not in stripped and "{" not in stripped


def scenario_source(scenario):
    """(kind, text, source) for _core: kind 'file' (text = the path) or 'text' (YAML text)."""
    if isinstance(scenario, os.PathLike):
        path = os.fspath(scenario)
        return "file", path, path
    if isinstance(scenario, str):
        if looks_like_path(scenario):
            return "file", scenario, scenario
        return "text", scenario, "<string>"
    if isinstance(scenario, Mapping):
        return "text", dump_yaml(scenario), "<dict>"
    raise TypeError("scenario: expected a YAML file path, YAML text or a dict, got "
                    f"{type(scenario).__name__}")


def yaml_scalar(value):
    """An override value as the YAML text the CLI would take after '='."""
    value = plain(value)
    if isinstance(value, str):
        return value
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    text = yaml.safe_dump(value, default_flow_style=True).strip()
    return text[:-3].strip() if text.endswith("...") else text


def override_sets(overrides):
    """Keyword overrides -> the CLI's --set strings, in order (nested dicts flattened)."""
    sets = []

    def add(prefix, value):
        if isinstance(value, Mapping) and value:
            for k, v in value.items():
                add(f"{prefix}.{k}", v)
            return
        if "=" in prefix:
            raise ScenarioError(f"{OVERRIDE_SOURCE}:1:1: {prefix}: malformed key path",
                                OVERRIDE_SOURCE, 1, 1, prefix, "malformed key path")
        sets.append(f"{prefix}={yaml_scalar(value)}")

    for key, value in (overrides or {}).items():
        add(str(key), value)
    return sets


def is_scenario_mapping(mapping):
    """True for a whole scenario dict (as opposed to one section, e.g. a controller dict)."""
    return any(k in mapping for k in ("model", "controller", "initial_state", "simulation"))


def section_scenario(model=None, controller=None):
    """A minimal scenario around a model and/or controller section (for Model and Controller)."""
    m = dict(plain(model) if model is not None else {})
    m.setdefault("type", "pvtol")
    c = dict(plain(controller) if controller is not None else {})
    c.setdefault("type", "cascade")
    return {"model": m, "controller": c, "initial_state": {}, "simulation": {"duration": 1}}
