"""vtolkit: Lyapunov-based cascade control of the PVTOL aircraft (Wood, 2007), from Python.

The same scenario description, registry and runner as the ``vtolkit`` CLI::

    import vtolkit
    r = vtolkit.simulate("scenarios/thesis/fig3_6.yaml", **{"controller.thrust_law": "conventional"})
    r["u2"], r.t, r.columns, r.metrics["cost_total"], r.metadata["status"]

    ctrl = vtolkit.Controller("scenarios/thesis/fig3_6.yaml")
    out = ctrl.compute({"x": 0, "vx": 0, "y": -1, "vy": 0, "theta": 3.14159, "omega": 0})
    model = vtolkit.Model({"epsilon": 0.1})
    model.derivative(state, (out["u1"], out["u2"]))

    mc = vtolkit.campaign("scenarios/thesis/table3_1.yaml", "out/mc/table3_1")   # all cores
    mc.runs["cost_total"], mc.summary["statistics"]

    from vtolkit import plot        # matplotlib figures in the thesis's layouts (Agg)
    plot.save(plot.time_histories({"A": r}), "a.png"); plot.monte_carlo(mc.runs)

Bad scenarios raise ``vtolkit.ScenarioError`` (a ValueError) with the CLI's message.

The pure-Python parts (``vtolkit.plot``, ``ScenarioError``) import without the compiled extension
``vtolkit._core``; everything that runs the C++ raises ImportError naming the problem if it is
missing.
"""

from ._errors import ScenarioError
from ._result import Result
from ._state import CG_NAMES, CONTROL_POINT_NAMES, INPUT_NAMES, MEMORY_NAMES
from ._controller import Cascade6Controller, Controller
from ._model import Model
from ._campaign import CampaignResult, campaign
from . import _scenario

try:
    from . import _core
except ImportError as _exc:  # a source checkout without a build: plotting still works
    _core = None
    _core_import_error = _exc
else:
    _core_import_error = None

__all__ = ["simulate", "reproduce", "reproductions", "Result", "Controller", "Cascade6Controller", "Model", "ScenarioError", "campaign",
           "CampaignResult", "components", "columns", "resolve", "plot", "CG_NAMES", "CONTROL_POINT_NAMES", "INPUT_NAMES", "MEMORY_NAMES"]
__version__ = "0.1.0"


def _require_core():
    if _core is None:
        raise ImportError(
            "vtolkit's compiled extension vtolkit._core is not importable "
            f"({_core_import_error}); build it (cmake --preset release && cmake --build --preset "
            "release) and put build/release/python on PYTHONPATH (source scripts/env.sh)"
        ) from _core_import_error
    return _core


def simulate(scenario, /, **overrides):
    """Run a scenario as ``vtolkit run`` does and return a :class:`Result`.

    `scenario`: a YAML file path (str or os.PathLike), YAML text, or a dict of the sections.
    `overrides`: the CLI's ``--set``, as dotted keyword arguments
    (``simulate(s, **{"controller.thrust_law": "conventional", "simulation.duration": 15})``) or
    nested dicts (``simulate(s, simulation={"duration": 15})``), applied in order.

    The C++ runs without the GIL: threads running simulate() run in parallel.
    Raises ScenarioError for a bad scenario or override; a run that fails numerically is a
    Result whose ``status`` says how (``diverged``, ``singular``, ``max_steps``).
    """
    kind, text, source = _scenario.scenario_source(scenario)
    run = _require_core().run(kind, text, source, _scenario.override_sets(overrides))
    return Result(run)


def reproduce(name, output_dir="", *, plot=True, threads=0, progress=None):
    """Reproduce a thesis figure or table as ``vtolkit reproduce NAME [--plot]`` does: runs its
    scenario or campaign variants, writes CSVs/JSON (and PNGs with ``plot=True``) under
    `output_dir` (default out/reproduce/NAME) and returns a dict with ``output_dir``, ``files``
    and ``report`` (the printed comparison). Names: see :func:`reproductions`.

    `progress`: a bar per campaign the reproduction runs, as for :func:`campaign` (``None``:
    only when stderr is a terminal; ``True``: always, e.g. in Jupyter; ``False``: never).
    The C++ runs in a worker thread without the GIL; a Ctrl-C is raised when the reproduction
    has finished (its campaigns are not interrupted half-way)."""
    from . import _progress
    core = _require_core()
    flag = core.StopFlag()
    return _progress.run_polled(lambda: core.reproduce(name, str(output_dir), plot, threads, flag),
                                flag, _progress.wanted(progress), name)


def reproductions():
    """The available reproductions as (name, thesis figure/table, files) tuples."""
    return [tuple(r) for r in _require_core().reproductions()]


def resolve(scenario, /, **overrides):
    """Validate a scenario without running it: its typed configuration (every default filled
    in) plus ``resolved_yaml``, the scenario after the overrides. Raises ScenarioError."""
    kind, text, source = _scenario.scenario_source(scenario)
    return _require_core().resolve(kind, text, source, _scenario.override_sets(overrides))


def columns(scenario, /, **overrides):
    """The CSV columns a run of this scenario has (``vtolkit list`` prints the full set)."""
    kind, text, source = _scenario.scenario_source(scenario)
    return _require_core().columns(kind, text, source, _scenario.override_sets(overrides))


def components():
    """The registry's parameter table (what ``vtolkit list`` prints): a list of dicts with
    ``section``, ``name``, ``summary``, ``thesis`` and ``params`` (``key``, ``kind``, ``default``,
    ``required``, ``units``, ``meaning``, ``choices``, ``min``, ``max``)."""
    return _require_core().components()


def __getattr__(name):  # `vtolkit.plot` without importing matplotlib at `import vtolkit`
    if name == "plot":
        import importlib
        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'vtolkit' has no attribute {name!r}")
