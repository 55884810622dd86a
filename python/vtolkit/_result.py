"""The result of vtolkit.simulate()."""

import json
import os

import numpy as np


class Result:
    """One finished run, as ``vtolkit run`` would write it.

    * ``result["u2"]``: a column as a read-only numpy array (``result.columns`` lists them, in
      the CSV's order; ``result.t`` is ``result["t"]``; ``result.data`` is the (rows, columns)
      array).
    * ``result.metrics``: the ``metrics`` object of the CLI's JSON summary (``None`` where the
      summary has ``null``: a non-finite value, or ``settle_time`` of a run that did not settle).
    * ``result.metadata``: the rest of the summary: ``scenario`` (``source``, ``name``,
      ``resolved`` YAML after overrides), ``integrator`` (method, tolerances, ``steps``,
      ``rhs_evaluations``, ``events``, ...), ``status`` (``ok``, ``diverged``, ``singular``,
      ``max_steps``), ``t_end`` and, when there is one, ``message``.
    * ``result.config``: the typed scenario with every default filled in (``model``,
      ``controller`` with ``gains``, ``initial_state``, ``simulation``).
    * ``to_csv(path)``, ``write_summary(path)``: the CLI's files, byte for byte, written
      atomically; ``summary_json()`` the summary text.

    A run that ends early (``status != "ok"``) is still a result, holding the run up to then.
    """

    def __init__(self, run, label=None):
        self._run = run
        self.columns = tuple(run.columns)
        self.data = run.data
        self._index = {c: i for i, c in enumerate(self.columns)}
        summary = json.loads(run.summary_json())
        self.metrics = summary.pop("metrics")
        self.metadata = summary
        self.config = run.config
        self.label = label if label is not None else self._default_label()

    def _default_label(self):
        c = self.config["controller"]
        name = self.config["name"] or self.config["source"]
        if "thrust_law" not in c:  # a controller without the cascade's parts: its type
            return f"{name} ({c['type']})"
        part = c["thrust_law"] if c.get("virtual_control", "plain") == "plain" else \
            f"{c['thrust_law']}, {c['virtual_control']}"
        return f"{name} ({part})"

    # -- columns -----------------------------------------------------------------------------
    def __getitem__(self, name):
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    def __contains__(self, name):
        return name in self._index

    def keys(self):
        return self.columns

    def get(self, name, default=None):
        return self[name] if name in self._index else default

    def as_dict(self):
        """Column name -> a writable copy of the column."""
        return {c: np.array(self[c]) for c in self.columns}

    @property
    def t(self):
        return self["t"]

    @property
    def rows(self):
        return self.data.shape[0]

    # -- summary -----------------------------------------------------------------------------
    @property
    def status(self):
        return self.metadata["status"]

    @property
    def ok(self):
        return self.status == "ok"

    @property
    def success(self):
        """True when the run reached the end of the simulation (``status == "ok"``), as SciPy's
        ``OptimizeResult.success``."""
        return self.ok

    @property
    def message(self):
        """Why the run ended, in words (the summary's ``message`` when the run failed)."""
        text = self.metadata.get("message")
        if text:
            return text
        if self.ok:
            return f"the run reached the end of the simulation, t = {self.t_end:g} s"
        return f"the run ended with status {self.status} at t = {self.t_end:g} s"

    def to_pandas(self):
        """The run as a pandas DataFrame: one row per output time, the CSV's columns in order
        (a copy; ``df.attrs`` holds ``status``, ``t_end``, ``label`` and the ``metrics``).
        Needs pandas."""
        from ._campaign import _require_pandas
        pd = _require_pandas("Result.to_pandas()")
        df = pd.DataFrame(np.array(self.data), columns=list(self.columns))
        df.attrs.update(status=self.status, t_end=self.t_end, label=self.label,
                        metrics=dict(self.metrics))
        return df

    def plot(self, kind="auto", **kwargs):
        """The figure of this run (a matplotlib Figure; vtolkit.plot): ``"auto"`` picks
        ``time_histories`` (the PVTOL cascade, Figs 3.4-3.6), ``cascade6_histories`` (the 6DOF
        cascade) or ``states`` (any other run: every state and input against time). Any other
        `kind` names a function of vtolkit.plot taking runs (``path``, ``path3d``,
        ``virtual_control_plane``, ...); `kwargs` go to it."""
        from . import plot
        if kind == "auto":
            if all(c in self for c in plot.TIME_HISTORY_COLUMNS):
                kind = "time_histories"
            elif all(c in self for c in plot.CASCADE6_COLUMNS):
                kind = "cascade6_histories"
            else:
                kind = "states"
        if kind not in plot.RUN_FIGURES:
            raise ValueError(f"unknown plot kind {kind!r}; kinds: auto, {', '.join(plot.RUN_FIGURES)}")
        return getattr(plot, kind)(self, **kwargs)

    @property
    def t_end(self):
        return self.metadata["t_end"]

    @property
    def name(self):
        return self.metadata["scenario"]["name"]

    @property
    def source(self):
        return self.metadata["scenario"]["source"]

    @property
    def resolved_yaml(self):
        return self.metadata["scenario"]["resolved"]

    def summary_json(self):
        """The JSON summary text ``vtolkit run --summary`` writes."""
        return self._run.summary_json()

    def to_csv(self, path=None):
        """Write the CSV ``vtolkit run -o`` writes (atomically), or return its text if no path."""
        if path is None:
            return self._run.csv()
        self._run.write_csv(os.fspath(path))
        return None

    def write_summary(self, path):
        """Write the JSON summary (atomically)."""
        self._run.write_summary(os.fspath(path))

    def __repr__(self):
        return (f"<vtolkit.Result {self.label!r}: status {self.status} at t = {self.t_end:g} s, "
                f"{self.rows} rows x {len(self.columns)} columns>")
