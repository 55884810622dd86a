#!/usr/bin/python3
"""Write the self-contained HTML report of a campaign or a run (`vtolkit report`, docs/report.md).

    report.py INPUT -o OUT.html --vtolkit BIN [--web-dir DIR] [--replay RUNS] [--max-frames N]

INPUT is one of
  - a campaign output directory of `vtolkit mc` (campaign.yaml, runs.csv, summary.json);
  - a run CSV of `vtolkit run -o` (its `--summary` JSON is read when it lies beside it with the
    same stem and the extension .json);
  - a scenario YAML file (it is run with `vtolkit run` first).

The page shows the summary of summary.json as it is (means and medians with their 95% confidence
intervals, paired win rates with their intervals and sign-test p-values: read, never recomputed),
histograms of the per-run metrics of runs.csv, and an animated replay (2D for the PVTOL, 3D with
three.js for the 6DOF rigid body) of the runs chosen with --replay. A campaign keeps no time
histories (runs.csv holds one row per run and controller); a chosen run is re-run here from the
controller's resolved scenario in campaign.yaml with the run's sampled keys of runs.csv, and the
re-run's metrics are compared with the row of runs.csv (the page says whether they agree).

JavaScript comes only from web/ (web/src/report.js, and three.js installed by `npm ci` from the
pinned web/package-lock.json: scripts/install-deps.sh) and is inlined; the page loads nothing.

Exit status 2 with `FILE: message` on bad input (nothing written); 1 on any other failure. OUT is
written to a temporary file beside it and renamed over it, so it is never half-written.
"""

import argparse
import base64
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

PROG = "vtolkit report"
THREE_PATH = os.path.join("node_modules", "three", "build", "three.module.min.js")
DEFAULT_MAX_FRAMES = 400
DEFAULT_REPLAYS = 6
# agreement of a re-run's metrics with its row of runs.csv (both are written with 17 digits)
RERUN_RTOL = 1e-9


class BadInput(Exception):
    """A user error: the message names the file (and what was expected)."""


def fail(path, message):
    raise BadInput(f"{path}: {message}")


# ---- reading --------------------------------------------------------------------------------------

def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        fail(path, f"cannot read ({e.strerror})")
    except json.JSONDecodeError as e:
        fail(path, f"line {e.lineno}: not JSON ({e.msg})")


def read_table(path):
    """A CSV with a header as (header, rows of strings)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail(path, f"cannot read ({e.strerror})")
    except (csv.Error, UnicodeDecodeError) as e:
        fail(path, f"not a CSV file ({e})")
    if not rows or not rows[0]:
        fail(path, "line 1: empty (expected a header line)")
    header = rows[0]
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            fail(path, f"line {i}: {len(r)} fields, the header has {len(header)}")
    return header, rows[1:]


def number(text, path, line, column):
    if text == "":
        return None
    try:
        v = float(text)
    except ValueError:
        fail(path, f"line {line}: column {column}: {text!r} is not a number")
    return v if math.isfinite(v) else None


def read_series(path):
    """A run CSV as {column: [float]}; the time column t is required."""
    header, rows = read_table(path)
    if "t" not in header:
        fail(path, "line 1: no column t (expected a run CSV written by `vtolkit run -o`)")
    cols = {h: [] for h in header}
    for i, r in enumerate(rows, start=2):
        for h, v in zip(header, r):
            cols[h].append(number(v, path, i, h))
    if not rows:
        fail(path, "no samples (expected at least one row after the header)")
    return cols


def model_of_columns(cols, path):
    if all(c in cols for c in ("x", "y", "z", "qw", "qx", "qy", "qz")):
        return "6dof"
    if all(c in cols for c in ("x", "y", "theta", "u1")):
        return "pvtol"
    fail(path, "line 1: neither the PVTOL columns (x, y, theta, u1) nor the 6DOF columns "
               "(x, y, z, qw, qx, qy, qz) are there")


def decimate(cols, keep, max_frames):
    """The columns in `keep` at most max_frames samples (evenly spaced indices, the last kept)."""
    n = len(cols["t"])
    if n <= max_frames:
        idx = list(range(n))
    else:
        idx = sorted({round(i * (n - 1) / (max_frames - 1)) for i in range(max_frames)})
    return {k: [cols[k][i] for i in idx] for k in keep if k in cols}


def trajectory(cols, path, max_frames, tracking_velocity=False):
    kind = model_of_columns(cols, path)
    if kind == "pvtol":
        keep = ["t", "x", "y", "theta", "u1"]
    else:
        keep = ["t", "x", "y", "z", "qw", "qx", "qy", "qz", "T_z", "ref_x", "ref_y", "ref_z"]
    tr = decimate(cols, keep, max_frames)
    # rows of a run that ended early hold finite values only (the run's status says why); a
    # missing value is a bad file
    for k, v in tr.items():
        if any(x is None for x in v):
            fail(path, f"column {k}: an empty or non-finite value (a run CSV holds finite rows only)")
    tr["kind"] = kind
    # the PVTOL regulates its control point to the origin unless it tracks a velocity (its CSV has
    # no reference columns; docs/report.md)
    if kind == "pvtol":
        tr["reference"] = None if tracking_velocity else [0.0, 0.0]
    return tr


# ---- re-running a campaign's runs ----------------------------------------------------------------

def campaign_scenarios(path):
    """campaign.yaml as {controller label: resolved scenario text} (the documents after '--- L')."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        fail(path, f"cannot read ({e.strerror})")
    parts = re.split(r"^--- (.+)$", text, flags=re.M)
    if not text.startswith("vtolkit campaign") or len(parts) < 3:
        fail(path, "line 1: not a campaign.yaml written by `vtolkit mc` (expected 'vtolkit campaign v1' "
                   "and one '--- CONTROLLER' document per controller)")
    return {parts[i].strip(): parts[i + 1].lstrip("\n") for i in range(1, len(parts) - 1, 2)}


def run_vtolkit(binary, args, what):
    try:
        p = subprocess.run([binary, *args], capture_output=True, text=True, timeout=600)
    except OSError as e:
        raise RuntimeError(f"cannot run {binary} ({e.strerror})")
    if p.returncode == 2:
        raise BadInput(p.stderr.strip() or f"{what}: bad input")
    if p.returncode not in (0, 3):  # 3: the run ended early; its CSV holds the run up to then
        raise RuntimeError(f"{what}: vtolkit exited with status {p.returncode}: {p.stderr.strip()}")
    return p


def rerun(binary, scenario_text, sets, tmp, stem):
    scenario = os.path.join(tmp, stem + ".yaml")
    with open(scenario, "w") as f:
        f.write(scenario_text)
    out_csv, out_json = os.path.join(tmp, stem + ".csv"), os.path.join(tmp, stem + ".json")
    args = ["run", scenario, "-q", "-o", out_csv, "--summary", out_json]
    for k, v in sets:
        args += ["--set", f"{k}={v}"]
    run_vtolkit(binary, args, stem)
    return read_series(out_csv), read_json(out_json)


def rerun_agrees(row_metrics, summary):
    """Metric name -> (runs.csv value, re-run value) for every metric that differs."""
    got = summary.get("metrics", {})
    differ = {}
    for k, v in row_metrics.items():
        w = got.get(k)
        if v is None and w is None:
            continue
        if v is None or w is None or abs(v - w) > RERUN_RTOL * max(1.0, abs(v)):
            differ[k] = (v, w)
    return differ


def choose_runs(selection, runs, controllers, metric, count):
    """Run indices to replay: a list of indices, 'all', or by default the first runs and, for each
    controller, the run with the largest value of the first metric (the outliers a reader looks
    for), `count` runs at most."""
    indices = sorted({r["run"] for r in runs})
    if selection == "all":
        return indices
    if selection:
        chosen = []
        for part in selection.split(","):
            try:
                i = int(part)
            except ValueError:
                raise BadInput(f"<command line>: --replay: {part!r} is not a run index (expected e.g. 0,3,17 or all)")
            if i not in indices:
                raise BadInput(f"<command line>: --replay: run {i} is not in runs.csv (runs {indices[0]}..{indices[-1]})")
            chosen.append(i)
        return sorted(set(chosen))
    first = indices[: max(1, count - len(controllers))]
    worst = []
    for c in controllers if metric else []:
        rows = [r for r in runs if r["controller"] == c and r["metrics"].get(metric) is not None]
        if rows:
            w = max(rows, key=lambda r: r["metrics"][metric])["run"]
            if w not in first and w not in worst:
                worst.append(w)
    return sorted(first + worst[: max(0, count - len(first))])


def load_campaign(directory, binary, replay_spec, max_frames):
    summary_path = os.path.join(directory, "summary.json")
    runs_path = os.path.join(directory, "runs.csv")
    yaml_path = os.path.join(directory, "campaign.yaml")
    for p in (summary_path, runs_path, yaml_path):
        if not os.path.isfile(p):
            if os.path.isfile(os.path.join(directory, "runs.csv.partial")):
                fail(directory, "the campaign is incomplete (runs.csv.partial): finish it with `vtolkit mc --resume`")
            fail(p, "missing (expected the output directory of `vtolkit mc`: campaign.yaml, runs.csv, summary.json)")
    summary = read_json(summary_path)
    try:
        camp = summary["campaign"]
        controllers = list(camp["controllers"])
        metrics = list(camp["metrics"])
        sampled = list(camp.get("sampled_keys", []))
        stats = summary["statistics"]
        stats["controllers"], stats["pairs"]
    except (KeyError, TypeError) as e:
        fail(summary_path, f"key {e}: missing (expected a summary.json written by `vtolkit mc`)")
    header, rows = read_table(runs_path)
    for k in ["run", "controller", "status"] + sampled:
        if k not in header:
            fail(runs_path, f"line 1: no column {k}")
    runs = []
    for i, r in enumerate(rows, start=2):
        row = dict(zip(header, r))
        try:
            index = int(row["run"])
        except ValueError:
            fail(runs_path, f"line {i}: column run: {row['run']!r} is not a run index")
        if row["controller"] not in controllers:
            fail(runs_path, f"line {i}: column controller: {row['controller']!r} is not one of the campaign's "
                            f"controllers ({', '.join(controllers)})")
        runs.append({
            "run": index, "controller": row["controller"], "status": row["status"],
            "sampled": {k: row[k] for k in sampled},
            "metrics": {m: number(row[m], runs_path, i, m) for m in metrics if m in header},
        })
    if not runs:
        fail(runs_path, "no runs (expected one row per run and controller)")
    scenarios = campaign_scenarios(yaml_path)
    for c in controllers:
        if c not in scenarios:
            fail(yaml_path, f"no '--- {c}' document (the resolved scenario of controller {c})")
    chosen = choose_runs(replay_spec, runs, controllers, metrics[0] if metrics else None, DEFAULT_REPLAYS)
    replays = []
    by_key = {(r["run"], r["controller"]): r for r in runs}
    with tempfile.TemporaryDirectory(prefix="vtolkit-report-") as tmp:
        for i in chosen:
            for c in controllers:
                row = by_key.get((i, c))
                if row is None:
                    continue
                if row["status"] in ("invalid", "failed"):  # no run to replay: its message says why
                    print(f"{PROG}: warning: run {i} ({c}) is {row['status']}; not replayed", file=sys.stderr)
                    continue
                text = scenarios[c]
                cols, run_summary = rerun(binary, text, row["sampled"].items(), tmp, f"run{i}_{len(replays)}")
                differ = rerun_agrees(row["metrics"], run_summary)
                if differ:
                    print(f"{PROG}: warning: run {i} ({c}) re-run differs from runs.csv in "
                          + ", ".join(f"{k} ({a} vs {b})" for k, (a, b) in differ.items()), file=sys.stderr)
                replays.append({
                    "label": f"run {i} \u00b7 {c}", "run": i, "controller": c, "status": run_summary.get("status"),
                    "t_end": run_summary.get("t_end"), "sampled": row["sampled"],
                    "rerun_matches": not differ,
                    "trajectory": trajectory(cols, f"run {i} ({c})", max_frames,
                                             tracking_velocity=is_velocity_tracking(text)),
                })
    per_run = {c: {m: [r["metrics"].get(m) for r in runs if r["controller"] == c] for m in metrics}
               for c in controllers}
    return {
        "kind": "campaign", "title": camp.get("name", os.path.basename(directory)),
        "description": camp.get("description", ""), "source": camp.get("source", directory),
        "model": camp.get("model", ""), "runs": camp.get("runs"), "controllers": controllers,
        "metrics": metrics, "metric_definitions": summary.get("metric_definitions", {}),
        "statistics": stats, "per_run": per_run, "replays": replays,
    }


def is_velocity_tracking(scenario_text):
    return re.search(r"^\s*tracking:\s*velocity\b", scenario_text, flags=re.M) is not None


def load_run_csv(path, summary_path, max_frames):
    cols = read_series(path)
    summary = read_json(summary_path) if summary_path else None
    resolved = ((summary or {}).get("scenario") or {}).get("resolved", "")
    name = ((summary or {}).get("scenario") or {}).get("name") or os.path.splitext(os.path.basename(path))[0]
    return {
        "kind": "run", "title": name, "description": "", "source": path,
        "model": (summary or {}).get("model", ""), "controllers": [], "metrics": [],
        "run_summary": None if summary is None else {
            "status": summary.get("status"), "t_end": summary.get("t_end"),
            "metrics": summary.get("metrics", {}), "units": summary.get("metric_units", {})},
        "replays": [{"label": name, "run": 0, "controller": "", "status": (summary or {}).get("status"),
                     "t_end": (summary or {}).get("t_end"), "sampled": {}, "rerun_matches": True,
                     "trajectory": trajectory(cols, path, max_frames, tracking_velocity=is_velocity_tracking(resolved))}],
    }


def load_input(path, binary, replay_spec, max_frames):
    if os.path.isdir(path):
        return load_campaign(path, binary, replay_spec, max_frames)
    if not os.path.exists(path):
        fail(path, "no such file or directory (expected a campaign output directory, a run CSV or a scenario YAML)")
    ext = os.path.splitext(path)[1].lower()
    if ext == ".csv":
        stem = os.path.splitext(path)[0] + ".json"
        return load_run_csv(path, stem if os.path.isfile(stem) else None, max_frames)
    if ext in (".yaml", ".yml"):
        try:
            with open(path) as f:
                text = f.read()
        except OSError as e:
            fail(path, f"cannot read ({e.strerror})")
        if re.search(r"^controllers:", text, flags=re.M) and re.search(r"^runs:", text, flags=re.M):
            fail(path, "is a campaign file: run `vtolkit mc` on it and report its output directory")
        with tempfile.TemporaryDirectory(prefix="vtolkit-report-") as tmp:
            out_csv, out_json = os.path.join(tmp, "run.csv"), os.path.join(tmp, "run.json")
            run_vtolkit(binary, ["run", path, "-q", "-o", out_csv, "--summary", out_json], path)
            data = load_run_csv(out_csv, out_json, max_frames)
        data["source"] = path
        return data
    fail(path, "expected a campaign output directory, a run CSV (.csv) or a scenario (.yaml)")


# ---- writing ---------------------------------------------------------------------------------------

def read_web(web_dir, rel, needed_for):
    p = os.path.join(web_dir, rel)
    try:
        with open(p, encoding="utf-8") as f:
            return f.read()
    except OSError:
        raise RuntimeError(f"{p}: missing ({needed_for}; run scripts/install-deps.sh, which runs `npm ci` in web/)")


def script_safe(text):
    """Text that cannot end the <script> element it is inlined in."""
    return text.replace("</", "<\\/")


def render(data, web_dir):
    js = read_web(web_dir, os.path.join("src", "report.js"), "the page's script")
    css = read_web(web_dir, os.path.join("src", "report.css"), "the page's style")
    needs_3d = any(r["trajectory"]["kind"] == "6dof" for r in data["replays"])
    importmap = ""
    if needs_3d:
        three = read_web(web_dir, THREE_PATH, "three.js, for the 6DOF replay")
        b64 = base64.b64encode(three.encode("utf-8")).decode("ascii")
        importmap = ('<script type="importmap">{"imports":{"three":"data:text/javascript;base64,'
                     + b64 + '"}}</script>\n')
    payload = script_safe(json.dumps(data, separators=(",", ":"), allow_nan=False))
    title = (data["title"] or "vtolkit report").replace("&", "&amp;").replace("<", "&lt;")
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'unsafe-inline' data:; style-src 'unsafe-inline'; img-src data:">
<title>vtolkit report: {title}</title>
<style>{css}</style>
{importmap}</head><body>
<div id="app"></div>
<script type="application/json" id="vtolkit-data">{payload}</script>
<script type="module">
const has3d = {str(needs_3d).lower()};
const THREE = has3d ? await import("three") : null;
{script_safe(js)}
</script>
</body></html>
"""


def write_atomically(path, text):
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".report-", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("input")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--vtolkit", required=True, help="the vtolkit binary (re-runs the chosen runs)")
    ap.add_argument("--web-dir", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "web"))
    ap.add_argument("--replay", default="", help="run indices to replay, e.g. 0,3,17, or all")
    ap.add_argument("--max-frames", type=int, default=DEFAULT_MAX_FRAMES)
    a = ap.parse_args(argv)
    try:
        out_dir = os.path.dirname(os.path.abspath(a.output))
        if not os.path.isdir(out_dir):
            fail(a.output, f"no directory {out_dir}")
        if os.path.isdir(a.output):
            fail(a.output, "is a directory")
        if a.max_frames < 2:
            fail("<command line>", f"--max-frames: {a.max_frames} (expected at least 2)")
        if os.path.exists(a.output) and os.path.exists(a.input) and os.path.samefile(a.output, a.input):
            fail(a.output, "is the input; choose another output")
        data = load_input(a.input, a.vtolkit, a.replay, a.max_frames)
        html = render(data, a.web_dir)
        write_atomically(a.output, html)
    except BadInput as e:
        print(e, file=sys.stderr)
        return 2
    except RuntimeError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    n = len(data["replays"])
    print(f"wrote {a.output} ({len(html) // 1024} KiB, {n} replay{'s' if n != 1 else ''})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
