"""vtolkit.campaign(): the Monte Carlo engine of `vtolkit mc`, from Python."""

import csv
import json
import os

import numpy as np

from . import _progress, _scenario


def read_runs_csv(path):
    """runs.csv as column name -> numpy array (float where every entry is a number or empty,
    empty entries NaN; otherwise str), in the file's column order."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    out = {}
    for j, name in enumerate(header):
        values = [r[j] for r in rows]
        try:
            out[name] = np.array([float(v) if v != "" else np.nan for v in values], dtype=float)
        except ValueError:
            out[name] = np.array(values, dtype=str)
    return out


def _require_pandas(what):
    try:
        import pandas
    except ImportError as e:
        raise ImportError(f"{what} needs pandas, which is not importable ({e}); on Debian: "
                          "apt-get install python3-pandas (scripts/install-deps.sh installs it)") from e
    return pandas


class CampaignResult:
    """A finished (or interrupted) campaign: ``output_dir`` with ``campaign.yaml``, ``runs.csv``
    (``runs.csv.partial`` while incomplete) and ``summary.json``, as ``vtolkit mc`` writes them.

    ``runs``: runs.csv as column name -> numpy array (one row per run and controller: ``run``,
    ``controller``, the sampled keys, ``status``, ``t_end``, the metrics, step counts); it is the
    table ``vtolkit.plot.monte_carlo`` takes. ``summary``: summary.json (``campaign``,
    ``statistics`` with per-controller moments/medians and the paired comparisons).
    ``run_count`` (sampled runs, each run for every controller), ``controllers`` (labels, in
    campaign order), ``name``, ``source``, ``complete``, ``runs_done`` and ``runs_resumed``
    (sampled runs), ``seconds`` and ``summary_table`` (the table ``vtolkit mc`` prints).
    """

    def __init__(self, outcome):
        outcome = dict(outcome)
        self.run_count = outcome.pop("runs")
        for key in ("name", "source", "controllers", "output_dir", "complete", "runs_done",
                    "runs_resumed", "seconds", "summary_table"):
            setattr(self, key, outcome[key])
        self.runs_csv = os.path.join(self.output_dir, "runs.csv" if self.complete else "runs.csv.partial")
        self._runs = None
        self._summary = None

    @property
    def runs(self):
        if self._runs is None:
            self._runs = read_runs_csv(self.runs_csv)
        return self._runs

    @property
    def summary(self):
        if self._summary is None:
            path = os.path.join(self.output_dir, "summary.json")
            with open(path) as f:
                self._summary = json.load(f)
        return self._summary

    @property
    def success(self):
        """True when every run was done and summary.json written (as SciPy's ``success``; runs
        that diverged are results of the campaign, counted in ``message``)."""
        return bool(self.complete)

    @property
    def message(self):
        """What happened, in words: complete or interrupted, and the runs whose status is not ok."""
        if not self.complete:
            return (f"interrupted after {self.runs_done} of {self.run_count} runs "
                    f"(rows kept in {self.runs_csv}; resume with resume=True)")
        status = self.runs.get("status")
        failed = {}
        if status is not None:
            for s in status:
                if s != "ok":
                    failed[s] = failed.get(s, 0) + 1
        text = (f"complete: {self.run_count} runs x {len(self.controllers)} controllers "
                f"in {self.seconds:.3g} s")
        if failed:
            text += "; runs not ok: " + ", ".join(f"{n} {s}" for s, n in sorted(failed.items()))
        return text

    def to_pandas(self):
        """runs.csv as a pandas DataFrame (one row per run and controller, the file's column
        order; numeric columns float with NaN for empty fields). Needs pandas."""
        pd = _require_pandas("CampaignResult.to_pandas()")
        runs = self.runs
        return pd.DataFrame({c: runs[c] for c in runs}, columns=list(runs))

    def __repr__(self):
        state = "complete" if self.complete else f"interrupted after {self.runs_done} runs"
        return (f"<vtolkit.CampaignResult {self.name!r}: {self.run_count} runs x "
                f"{len(self.controllers)} controllers, {state}, in {self.output_dir}>")


def campaign(campaign_file, /, output_dir=None, *, threads=0, resume=False, progress=None,
             **overrides):
    """Run (or, with ``resume=True``, complete) a campaign file as ``vtolkit mc`` does: the same
    sampling (counter-based, so results do not depend on `threads`), the same parallel engine
    (all cores by default) and the same files in `output_dir` (default ``out/mc/NAME``).
    Overrides are the CLI's ``--set`` (dotted keys or nested dicts, as for simulate()).

    `progress`: a progress bar (tqdm: the notebook widget in Jupyter, text on stderr in a
    terminal). ``None`` (default): only when stderr is a terminal; ``True``: always (e.g. in
    Jupyter); ``False``: never. Without tqdm, ``True`` falls back to the engine's own bar on a
    terminal's stderr.

    The C++ runs without the GIL in a worker thread; Ctrl-C (KeyboardInterrupt) stops the
    campaign as SIGINT stops ``vtolkit mc`` (finished rows stay in runs.csv.partial; resume with
    ``resume=True``) and is re-raised. Returns a CampaignResult. Raises ScenarioError for a bad
    campaign file."""
    from . import _require_core
    core = _require_core()
    path = os.fspath(campaign_file)
    sets = _scenario.override_sets(overrides)
    stop = core.StopFlag()
    show = _progress.wanted(progress)
    engine_bar = show and _progress.tqdm_class() is None

    def work():
        return core.campaign(path, sets, "" if output_dir is None else os.fspath(output_dir),
                             int(threads), bool(resume), engine_bar, stop)

    return CampaignResult(_progress.run_polled(work, stop, show and not engine_bar, "campaign"))
