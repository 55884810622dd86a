"""`vtolkit mc`: Monte Carlo campaigns through the real binary.

What is checked, each against an expectation that does not come from the code under test:
  * the same campaign on 1 and 2 threads writes byte-identical files;
  * SIGINT ends a campaign with exit status 130 leaving a runs.csv.partial of complete runs that is
    a byte prefix of the uninterrupted runs.csv, `--resume` completes it to byte-identical files,
    and a changed campaign or a fresh start over a partial is refused (exit 2);
  * the samplers: the (3.64) set in both readings (bounds; P(|lambda| <= 1/2) = 1/2 for
    radius-angle and 1/4 for area, within 4 binomial sigma; Kolmogorov-Smirnov tests of the
    angles, radii, theta and omega), uniform and normal samplers (moments within 4 sigma of
    their sampling error, KS), list and states samplers cycling by run index, and out-of-range
    samples becoming `invalid` rows that are counted and never averaged;
  * summary.json against an independent recomputation from runs.csv with numpy/scipy (means,
    sd, z intervals, medians and their order-statistic intervals, win percentages, Wilson
    intervals via scipy.stats.binomtest, sign tests, mean paired differences, exclusions),
    including failed runs;
  * a 200-run Table 3.1 against the thesis's findings, with binomial tolerances;
  * bad campaign files: exit 2, `file:line:col: key: message`, nothing created;
  * 6DOF campaigns (a symmetric-vtol, feedback-linearisation template): thesis-3.64-6dof writes
    its 13 columns within its bounds (unit quaternion, tilt bound), byte-identical on 1 and 2
    threads; a sampled quaternion is used normalised ((2, 1/4, 0, 0) runs as (1, 1/8, 0, 0)),
    a zero one and an out-of-range model.mass are `invalid`; each thesis sampler on the other
    kind of template exits 2 naming the sampler's type.

Sizes are kept small (tiny horizons, few runs) for the sanitizer build: the module takes ~3 s
of CPU with the release binary, ~8 s with the ASan/UBSan one.
"""

from __future__ import annotations

import csv
import json
import math
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from cli_support import REPO, run_cli, vtolkit_bin


# An inline scenario template: the thesis's gains (all poles at -1), g = 1.
SCENARIO = """scenario:
  model: {{type: pvtol, gravity: 1.0, epsilon: 0.0}}
  controller: {{type: cascade}}
  initial_state: {{theta: 0}}
  simulation: {{duration: {duration}, sample_period: {sample}, rtol: 1.0e-9, atol: 1.0e-9{extra}}}
"""


def write_campaign(path: Path, body: str, duration: float, sample: float | None = None,
                   extra: str = "") -> Path:
    sample = duration if sample is None else sample
    path.write_text(SCENARIO.format(duration=duration, sample=sample, extra=extra) + body)
    return path


def mc(campaign: Path, out: Path, *args, timeout: float = 120) -> subprocess.CompletedProcess:
    return run_cli("mc", campaign, "--output-dir", out, *args, timeout=timeout)


def read_rows(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        return list(reader.fieldnames or []), list(reader)


def column(rows: list[dict[str, str]], name: str) -> np.ndarray:
    return np.array([float(r[name]) if r[name] != "" else math.nan for r in rows])


def summary(out: Path) -> dict:
    with open(out / "summary.json") as f:
        return json.load(f)


def binomial_within(k: int, n: int, p: float, sigmas: float = 4.0) -> bool:
    return abs(k / n - p) <= sigmas * math.sqrt(p * (1 - p) / n)


# ---- 1. bit-identical for any thread count -------------------------------------------------------

SMALL_PAIRED = """controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
runs: 30
seed: 31
sampling:
  - {type: thesis-3.64}
  - {type: normal, key: model.epsilon, mean: 0.02, std: 0.02}
metrics: [cost_mu, cost_u1, cost_u2, cost_total, settle_time]
"""


def test_threads_1_and_2_give_byte_identical_files(tmp_path):
    campaign = write_campaign(tmp_path / "small.yaml", SMALL_PAIRED, duration=3, sample=0.1)
    outs = {}
    for threads in (1, 2):
        out = tmp_path / f"t{threads}"
        r = mc(campaign, out, "--threads", threads)
        assert r.returncode == 0, r.stderr
        outs[threads] = (out, r.stdout.replace(str(out), "OUT"))
    (a, table_a), (b, table_b) = outs[1], outs[2]
    for name in ("runs.csv", "summary.json", "campaign.yaml"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    assert table_a == table_b
    header, rows = read_rows(a / "runs.csv")
    assert len(rows) == 30 * 2
    assert [int(r["run"]) for r in rows] == [i // 2 for i in range(60)]
    assert {r["status"] for r in rows} == {"ok", "invalid"}  # P(eps < 0) = 16% per run


# ---- 2. interrupt (SIGINT) and resume --------------------------------------------------------------

INTERRUPTIBLE = """controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
runs: 1000
seed: 9
sampling:
  - {type: thesis-3.64}
metrics: [cost_mu, cost_u1, cost_total]
"""


@pytest.fixture(scope="module")
def interrupted(tmp_path_factory):
    """An uninterrupted reference run, and a run interrupted by SIGINT once it has written its
    first rows (the campaign takes ~0.2 s on two threads of the release build, ~2 s sanitized;
    waiting for rows rather than a fixed time keeps the signal early on fast and slow builds)."""
    base = tmp_path_factory.mktemp("interrupt")
    campaign = write_campaign(base / "interruptible.yaml", INTERRUPTIBLE, duration=2, sample=0.5)
    reference = base / "reference"
    r = mc(campaign, reference, "--threads", 2)
    assert r.returncode == 0, r.stderr
    out = base / "interrupted"
    proc = subprocess.Popen([vtolkit_bin(), "mc", str(campaign), "--output-dir", str(out),
                             "--threads", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    partial = out / "runs.csv.partial"
    header_size = len((reference / "runs.csv").read_bytes().split(b"\n", 1)[0]) + 1
    deadline = time.monotonic() + 60
    while proc.poll() is None and time.monotonic() < deadline:
        if partial.exists() and partial.stat().st_size > header_size:
            break
        time.sleep(0.002)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    return dict(campaign=campaign, reference=reference, out=out, returncode=proc.returncode,
                stdout=stdout, stderr=stderr)


def copy_of(interrupted, tmp_path) -> Path:
    d = tmp_path / "copy"
    shutil.copytree(interrupted["out"], d)
    return d


def test_sigint_exits_130_leaving_complete_runs(interrupted):
    assert interrupted["returncode"] == 130, (
        f"expected the interrupted exit status 130 (a 0 means the campaign finished before the "
        f"signal): {interrupted['stderr']}")
    assert "--resume" in interrupted["stderr"]
    out = interrupted["out"]
    assert not (out / "runs.csv").exists()
    assert not (out / "summary.json").exists()
    partial = (out / "runs.csv.partial").read_bytes()
    assert partial.endswith(b"\n")
    reference = (interrupted["reference"] / "runs.csv").read_bytes()
    # every row complete and the same as the uninterrupted run's: a prefix of whole runs
    assert reference.startswith(partial)
    header, rows = read_rows(out / "runs.csv.partial")
    assert len(rows) % 2 == 0
    runs = len(rows) // 2
    assert 0 < runs < 1000
    assert [int(r["run"]) for r in rows] == [i // 2 for i in range(len(rows))]
    assert [r["controller"] for r in rows] == ["conventional", "modified-nonnegative"] * runs
    assert f"after {runs} of 1000 runs" in interrupted["stderr"]
    print(f"[ measured ] interrupted after {runs} of 1000 runs")


def test_resume_after_sigint_gives_the_uninterrupted_files(interrupted, tmp_path):
    d = copy_of(interrupted, tmp_path)
    _, rows = read_rows(d / "runs.csv.partial")
    r = mc(interrupted["campaign"], d, "--resume", "--threads", 2)
    assert r.returncode == 0, r.stderr
    assert f"({len(rows) // 2} resumed)" in r.stdout
    assert not (d / "runs.csv.partial").exists()
    for name in ("runs.csv", "summary.json", "campaign.yaml"):
        assert (d / name).read_bytes() == (interrupted["reference"] / name).read_bytes(), name


def test_resume_of_a_changed_campaign_is_refused(interrupted, tmp_path):
    d = copy_of(interrupted, tmp_path)
    before = (d / "runs.csv.partial").read_bytes()
    r = mc(interrupted["campaign"], d, "--resume", "--set", "seed=10")
    assert r.returncode == 2
    assert re.match(re.escape(str(d / "campaign.yaml")) + r":\d+:\d+: .*different campaign",
                    r.stderr), r.stderr
    assert (d / "runs.csv.partial").read_bytes() == before
    assert not (d / "runs.csv").exists()


def test_fresh_start_over_a_partial_is_refused(interrupted, tmp_path):
    d = copy_of(interrupted, tmp_path)
    before = (d / "runs.csv.partial").read_bytes()
    r = mc(interrupted["campaign"], d)
    assert r.returncode == 2
    assert re.match(re.escape(str(d / "runs.csv.partial")) + r":\d+:\d+: .*--resume", r.stderr), \
        r.stderr
    assert (d / "runs.csv.partial").read_bytes() == before


# ---- 3. sampling ------------------------------------------------------------------------------------

N_SAMPLES = {"radius-angle": 20000, "area": 10000}
THESIS_KEYS = ["initial_state." + k for k in
               ("lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega")]

# A trivial run (1 ms of simulated time): the campaign is about the samples.
SAMPLING = """controllers:
  c: {{thrust_law: modified-nonnegative}}
runs: {runs}
seed: {seed}
sampling:
  - {{type: thesis-3.64{reading}}}
{more}metrics: [initial_u1, min_u1, cost_mu, peak_error_cg]
"""
# epsilon ~ N(0.02, 0.01^2): P(epsilon < 0) = Phi(-2) = 2.28%, those runs are `invalid`
MORE_SAMPLERS = """  - {type: normal, key: model.epsilon, mean: 0.02, std: 0.01}
  - {type: uniform, key: controller.gains.d1, low: 0.5, high: 1.5}
"""


@pytest.fixture(scope="module")
def sampled(tmp_path_factory):
    """A 20000-run radius-angle campaign (the default reading, given implicitly) with a normal
    and a uniform sampler besides, and a 10000-run area campaign."""
    base = tmp_path_factory.mktemp("sampling")
    out = {}
    for reading, text, more in (("radius-angle", "", MORE_SAMPLERS),
                                ("area", ", reading: area", "")):
        campaign = write_campaign(base / f"{reading}.yaml", SAMPLING.format(
            runs=N_SAMPLES[reading], seed=11, reading=text, more=more), duration=0.001)
        d = base / reading
        r = mc(campaign, d, "--threads", 2)
        assert r.returncode == 0, r.stderr
        header, rows = read_rows(d / "runs.csv")
        out[reading] = dict(dir=d, header=header, rows=rows,
                            cols={k: column(rows, k) for k in header if k not in ("controller", "status", "message")},
                            status=np.array([r["status"] for r in rows]))
    return out


@pytest.mark.parametrize("reading,p_half", [("radius-angle", 0.5), ("area", 0.25)])
def test_thesis_3_64_set_and_reading(sampled, reading, p_half):
    s = sampled[reading]
    c = s["cols"]
    n = N_SAMPLES[reading]
    assert s["header"][2:8] == THESIS_KEYS
    assert len(s["rows"]) == n
    lx, sx, ly, sy, th, om = (c[k] for k in THESIS_KEYS)
    lam, sig = np.hypot(lx, ly), np.hypot(sx, sy)
    assert lam.max() <= 1 and sig.max() <= 1
    assert np.abs(th).max() <= math.pi and np.abs(om).max() <= 1
    # P(|lambda| <= 1/2): radius uniform -> 1/2; uniform over the disc's area -> (1/2)^2
    for r in (lam, sig):
        k = int(np.sum(r <= 0.5))
        assert binomial_within(k, n, p_half), (reading, k / n)
    # the radius distribution: r ~ U(0, 1) (radius-angle) or r^2 ~ U(0, 1) (area)
    for r in (lam, sig):
        u = r if reading == "radius-angle" else r ** 2
        assert stats.kstest(u, "uniform").pvalue > 1e-3
        # and not the other reading (the test can tell them apart)
        other = r ** 2 if reading == "radius-angle" else r
        assert stats.kstest(other, "uniform").pvalue < 1e-6
    # the angles of both discs, theta and omega uniform
    for phi in (np.arctan2(ly, lx), np.arctan2(sy, sx), th):
        assert stats.kstest(phi, "uniform", args=(-math.pi, 2 * math.pi)).pvalue > 1e-3
    assert stats.kstest(om, "uniform", args=(-1, 2)).pvalue > 1e-3
    # independent components: |corr| within 4 / sqrt(n)
    for a, b in ((lam, sig), (th, om), (lx, ly), (lam, th)):
        assert abs(np.corrcoef(a, b)[0, 1]) < 4 / math.sqrt(n)
    print(f"[ measured ] {reading}: P(|lambda| <= 1/2) = {np.mean(lam <= 0.5):.4f}, "
          f"P(|sigma| <= 1/2) = {np.mean(sig <= 0.5):.4f}")


def test_uniform_and_normal_samplers(sampled):
    c = sampled["radius-angle"]["cols"]
    n = N_SAMPLES["radius-angle"]
    d1 = c["controller.gains.d1"]      # U(0.5, 1.5]
    assert d1.min() > 0.5 and d1.max() <= 1.5
    w = 1.0
    assert abs(d1.mean() - 1.0) < 4 * (w / math.sqrt(12)) / math.sqrt(n)
    # Var(s^2) of a uniform of width w: w^4 (1/80 - 1/144) / n
    assert abs(d1.var(ddof=1) - w ** 2 / 12) < 4 * w ** 2 * math.sqrt(1 / 80 - 1 / 144) / math.sqrt(n)
    assert stats.kstest(d1, "uniform", args=(0.5, 1.0)).pvalue > 1e-3
    eps = c["model.epsilon"]           # N(0.02, 0.01^2), written for invalid runs too
    assert abs(eps.mean() - 0.02) < 4 * 0.01 / math.sqrt(n)
    assert abs(eps.var(ddof=1) - 1e-4) < 4 * 1e-4 * math.sqrt(2 / (n - 1))
    assert stats.kstest(eps, "norm", args=(0.02, 0.01)).pvalue > 1e-3


def test_out_of_range_samples_are_invalid_counted_and_never_averaged(sampled):
    s = sampled["radius-angle"]
    n = N_SAMPLES["radius-angle"]
    eps, status = s["cols"]["model.epsilon"], s["status"]
    # epsilon >= 0 is required: exactly the negative samples are invalid
    assert np.array_equal(status == "invalid", eps < 0)
    assert set(status) == {"ok", "invalid"}
    k = int(np.sum(eps < 0))
    assert binomial_within(k, n, stats.norm.cdf(-2.0))
    invalid_rows = [r for r in s["rows"] if r["status"] == "invalid"]
    assert all(r["initial_u1"] == "" and r["cost_mu"] == "" for r in invalid_rows)
    st = summary(s["dir"])["statistics"]["controllers"]["c"]
    assert st["status"] == {"ok": n - k, "invalid": k}
    ok = status == "ok"
    for m in ("initial_u1", "cost_mu"):
        assert st["metrics"][m]["n"] == n - k
        assert st["metrics"][m]["mean"] == pytest.approx(np.mean(s["cols"][m][ok]), rel=1e-9)


LIST_STATES = """controllers:
  conventional: {thrust_law: conventional}
runs: 7
sampling:
  - type: states
    values:
      - {lambda_x: 0.5, theta: 0.25}
      - {sigma_y: -0.5, omega: 0.75}
      - {lambda_x: -1, lambda_y: 2, theta: -3}
  - {type: list, key: model.epsilon, values: [0, 0.1, -0.1, 0.2]}
metrics: [cost_mu]
"""


def test_list_and_states_samplers_cycle_by_run_index(tmp_path):
    campaign = write_campaign(tmp_path / "cycle.yaml", LIST_STATES, duration=0.01)
    r = mc(campaign, tmp_path / "out")
    assert r.returncode == 0, r.stderr
    header, rows = read_rows(tmp_path / "out" / "runs.csv")
    # the states sampler's columns: every key any state sets, in order of first appearance
    assert header[2:8] == ["initial_state.lambda_x", "initial_state.theta", "initial_state.sigma_y",
                           "initial_state.omega", "initial_state.lambda_y", "model.epsilon"]
    states = [dict(lambda_x=0.5, theta=0.25), dict(sigma_y=-0.5, omega=0.75),
              dict(lambda_x=-1, lambda_y=2, theta=-3)]
    eps = [0, 0.1, -0.1, 0.2]
    assert len(rows) == 7
    for i, row in enumerate(rows):
        assert int(row["run"]) == i
        st = states[i % 3]
        for k in ("lambda_x", "theta", "sigma_y", "omega", "lambda_y"):
            assert float(row["initial_state." + k]) == st.get(k, 0.0), (i, k)
        assert float(row["model.epsilon"]) == eps[i % 4]
        assert row["status"] == ("invalid" if eps[i % 4] < 0 else "ok")
    # run 2 and run 6: epsilon -0.1
    assert summary(tmp_path / "out")["statistics"]["controllers"]["conventional"]["status"] == \
        {"ok": 5, "invalid": 2}


# ---- 4. statistics against an independent recomputation ---------------------------------------------

def order_statistic_ranks(n: int) -> tuple[int, int]:
    """1-based ranks (r, n + 1 - r) of the exact distribution-free 95% interval of the median:
    the largest r with P(B <= r - 1) <= 0.025, B ~ Binomial(n, 1/2)."""
    r = int(stats.binom.ppf(0.025, n, 0.5))
    while stats.binom.cdf(r, n, 0.5) <= 0.025:
        r += 1
    while r > 0 and stats.binom.cdf(r - 1, n, 0.5) > 0.025:
        r -= 1
    return r, n + 1 - r


def check_controller_statistics(rows, label, metric, got):
    vals = np.array([float(r[metric]) for r in rows
                     if r["controller"] == label and r["status"] == "ok" and r[metric] != ""])
    vals = vals[np.isfinite(vals)]
    n = len(vals)
    assert got["n"] == n, (label, metric)
    if n == 0:
        return
    mean, sd = vals.mean(), vals.std(ddof=1) if n > 1 else 0.0
    approx = lambda v: pytest.approx(v, rel=1e-9, abs=1e-12 * max(1.0, abs(mean)))  # noqa: E731
    assert got["mean"] == approx(mean), (label, metric)
    assert got["sd"] == approx(sd), (label, metric)
    assert got["min"] == vals.min() and got["max"] == vals.max()
    if n > 1:
        h = stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n)  # Student t, n - 1 degrees of freedom
        lo, hi = got["mean_ci95"]
        assert (hi - lo) / 2 == pytest.approx(h, rel=1e-9, abs=1e-12), (label, metric)
        assert (hi + lo) / 2 == approx(mean), (label, metric)
    assert got["median"] == approx(np.median(vals)), (label, metric)
    if n >= 20:
        # the interval's ends are order statistics, at the exact binomial ranks or at most one
        # rank further out (normal-approximation ranks rounded outward)
        srt = np.sort(vals)
        r, s = order_statistic_ranks(n)
        assert got["median_ci95"][0] in (srt[r - 1], srt[max(r - 2, 0)]), (label, metric)
        assert got["median_ci95"][1] in (srt[s - 1], srt[min(s, n - 1)]), (label, metric)


def check_pair_statistics(rows, a, b, metric, runs, got):
    by = {(r["run"], r["controller"]): r for r in rows}
    da, db = [], []
    for i in range(runs):
        ra, rb = by[(str(i), a)], by[(str(i), b)]
        if ra["status"] != "ok" or rb["status"] != "ok" or ra[metric] == "" or rb[metric] == "":
            continue
        da.append(float(ra[metric]))
        db.append(float(rb[metric]))
    va, vb = np.array(da), np.array(db)
    n = len(va)
    assert got["n"] == n and got["excluded"] == runs - n, (a, b, metric)
    if n == 0:
        return
    wins, losses = int(np.sum(vb < va)), int(np.sum(va < vb))
    assert (got["b_wins"], got["a_wins"], got["ties"]) == (wins, losses, n - wins - losses)
    assert got["b_win_percent"] == pytest.approx(100 * wins / n, rel=1e-12)
    ci = stats.binomtest(wins, n).proportion_ci(method="wilson")
    assert got["b_win_percent_ci95"] == [pytest.approx(100 * ci.low, rel=1e-9, abs=1e-9),
                                         pytest.approx(100 * ci.high, rel=1e-9, abs=1e-9)]
    if wins + losses:
        p = stats.binomtest(wins, wins + losses, 0.5).pvalue
        assert got["sign_test_p"] == pytest.approx(p, rel=1e-9), (a, b, metric)
    d = vb - va
    scale = 1e-12 * max(1.0, float(np.abs(d).max()))
    assert got["mean_difference"] == pytest.approx(d.mean(), rel=1e-9, abs=scale)
    if n > 1:
        h = stats.t.ppf(0.975, n - 1) * d.std(ddof=1) / math.sqrt(n)  # scipy's ppf: +-2e-11 relative
        lo, hi = got["mean_difference_ci95"]
        assert (hi - lo) / 2 == pytest.approx(h, rel=1e-9, abs=scale), (a, b, metric)
        assert (hi + lo) / 2 == pytest.approx(d.mean(), rel=1e-9, abs=scale + 1e-9 * h), (a, b, metric)


# The vertical-linearisation law (weighted, weight_ratio 0, (3.70)) is singular at theta = +-pi/2:
# from large |theta(0)| many runs diverge; max_steps and divergence_threshold end them early.
# `modified` and `modified-nonnegative` coincide wherever the clamp never acts: exact ties, which
# count in the win percentage's n but not in the sign test.
FAILURES = """controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
  modified: {thrust_law: modified}
  vertical: {thrust_law: weighted, weight_ratio: 0}
runs: 200
seed: 5
sampling:
  - {type: thesis-3.64}
metrics: [cost_mu, cost_u1, cost_u2, cost_total, settle_time]
"""


@pytest.fixture(scope="module")
def failures(tmp_path_factory):
    base = tmp_path_factory.mktemp("failures")
    campaign = write_campaign(base / "failures.yaml", FAILURES, duration=10, sample=0.5,
                              extra=", max_steps: 2000, divergence_threshold: 1000")
    r = mc(campaign, base / "out", "--threads", 2)
    assert r.returncode == 0, r.stderr
    header, rows = read_rows(base / "out" / "runs.csv")
    return dict(dir=base / "out", rows=rows, summary=summary(base / "out"))


def test_failed_runs_are_counted_and_excluded(failures):
    rows, st = failures["rows"], failures["summary"]["statistics"]
    assert st["runs"] == 200
    for label in ("conventional", "modified-nonnegative", "modified", "vertical"):
        counts: dict[str, int] = {}
        for r in rows:
            if r["controller"] == label:
                counts[r["status"]] = counts.get(r["status"], 0) + 1
        assert st["controllers"][label]["status"] == counts, label
    vertical = st["controllers"]["vertical"]["status"]
    failed = 200 - vertical.get("ok", 0)
    assert failed >= 20 and set(vertical) - {"ok"}, vertical  # the case has failures to exclude
    # failed runs report metrics up to where they stopped; none may reach the statistics
    bad = [float(r["cost_mu"]) for r in rows
           if r["controller"] == "vertical" and r["status"] != "ok" and r["cost_mu"] != ""]
    assert bad and st["controllers"]["vertical"]["metrics"]["cost_mu"]["max"] < max(bad)
    pair = next(p for p in st["pairs"] if (p["a"], p["b"]) == ("conventional", "vertical"))
    assert pair["metrics"]["cost_mu"]["excluded"] == failed
    print(f"[ measured ] vertical law: {vertical}")


def test_summary_matches_an_independent_recomputation(failures):
    rows, st = failures["rows"], failures["summary"]["statistics"]
    labels = ["conventional", "modified-nonnegative", "modified", "vertical"]
    metrics = ["cost_mu", "cost_u1", "cost_u2", "cost_total", "settle_time"]
    assert failures["summary"]["campaign"]["controllers"] == labels
    assert failures["summary"]["campaign"]["metrics"] == metrics
    for label in labels:
        for m in metrics:
            check_controller_statistics(rows, label, m, st["controllers"][label]["metrics"][m])
    pairs = [(a, b) for i, a in enumerate(labels) for b in labels[i + 1:]]
    assert [(p["a"], p["b"]) for p in st["pairs"]] == pairs
    for p in st["pairs"]:
        for m in metrics:
            check_pair_statistics(rows, p["a"], p["b"], m, 200, p["metrics"][m])
    ties = next(p for p in st["pairs"] if p["b"] == "modified" and p["a"] == "modified-nonnegative")
    assert 0 < ties["metrics"]["cost_mu"]["ties"] < 200  # the case has ties and decided pairs


def test_large_campaign_statistics_with_ties(sampled):
    # n = 10000-20000 per group exercises the bounded-memory (histogram refinement) order statistics;
    # in the area campaign (epsilon = 0) about half the runs start clamped, u1(0) = 0 exactly,
    # so initial_u1 and min_u1 hold thousands of ties.
    for reading in ("radius-angle", "area"):
        s = sampled[reading]
        st = summary(s["dir"])["statistics"]["controllers"]["c"]["metrics"]
        for m in ("initial_u1", "min_u1", "cost_mu", "peak_error_cg"):
            check_controller_statistics(s["rows"], "c", m, st[m])
    zeros = int(np.sum(sampled["area"]["cols"]["initial_u1"] == 0))
    assert zeros > 4096


# ---- 5. Table 3.1 with 200 runs -----------------------------------------------------------------------

def test_table_3_1_findings_with_200_runs(tmp_path):
    """The thesis's findings (Table 3.1, 10^3 runs) on 200 runs of the same campaign.

    Win percentages: within 3 sigma of the thesis's, sigma = sqrt(p (1 - p) / 200) (the sampling
    error of a 200-run estimate; the thesis's own 1000-run error would widen it by 10%):
    cost_mu 70.8% +- 9.6, cost_u1 81.4% +- 8.3. Total: the modified law wins in >= 80% (thesis:
    91.0%). Means: conventional int|mu| > modified (27.67 vs 8.65 in the thesis), and the
    paired differences significant (sign test p < 1e-3).
    """
    out = tmp_path / "table3_1"
    r = mc(REPO / "scenarios" / "thesis" / "table3_1.yaml", out, "--set", "runs=200",
           "--threads", 2)
    assert r.returncode == 0, r.stderr
    st = summary(out)["statistics"]
    assert st["runs"] == 200
    ctrl = st["controllers"]
    assert ctrl["conventional"]["status"] == {"ok": 200}
    assert ctrl["modified-nonnegative"]["status"] == {"ok": 200}
    pair = st["pairs"][0]
    assert (pair["a"], pair["b"]) == ("conventional", "modified-nonnegative")
    pm = pair["metrics"]
    for metric, thesis in (("cost_mu", 70.8), ("cost_u1", 81.4)):
        p = thesis / 100
        tol = 3 * 100 * math.sqrt(p * (1 - p) / 200)
        assert abs(pm[metric]["b_win_percent"] - thesis) <= tol, (metric, pm[metric])
        assert pm[metric]["sign_test_p"] < 1e-3
    assert pm["cost_total"]["b_win_percent"] >= 80
    conv, mod = ctrl["conventional"]["metrics"], ctrl["modified-nonnegative"]["metrics"]
    assert conv["cost_mu"]["mean"] > mod["cost_mu"]["mean"]
    assert conv["cost_u1"]["mean"] > mod["cost_u1"]["mean"]
    print("\n[ measured ] Table 3.1, 200 runs: metric conventional/modified mean (median), "
          "modified wins")
    for m, thesis in (("cost_mu", "27.67/8.65/70.8%"), ("cost_u1", "37.21/1.14/81.4%"),
                      ("cost_u2", "12.68/11.05/53.7%"), ("cost_total", "77.56/20.84/91.0%")):
        print(f"  {m:10s} {conv[m]['mean']:.2f} ({conv[m]['median']:.2f}) / "
              f"{mod[m]['mean']:.2f} ({mod[m]['median']:.2f}) / "
              f"{pm[m]['b_win_percent']:.1f}%   thesis {thesis}")


# ---- 6. bad campaign input ----------------------------------------------------------------------------

GOOD = """controllers:
  conventional: {thrust_law: conventional}
runs: 4
seed: 1
sampling:
  - {type: thesis-3.64}
metrics: [cost_mu]
"""

# (name, edit of GOOD, key, token whose position the error names (None: 1:1), message fragment)
BAD = [
    ("unknown_key", lambda t: t + "runz: 5\n", "runz", "runz", "unknown key"),
    ("unknown_sampler", lambda t: t.replace("type: thesis-3.64", "type: gaussian"),
     "sampling[0].type", "gaussian", 'unknown sampler "gaussian"'),
    ("bad_metric", lambda t: t.replace("[cost_mu]", "[cost_mu, cost_mux]"), "metrics",
     "cost_mux", 'unknown metric "cost_mux"'),
    ("missing_controllers",
     lambda t: t.replace("controllers:\n  conventional: {thrust_law: conventional}\n", ""),
     "controllers", None, "missing required field"),
    ("non_numeric_runs", lambda t: t.replace("runs: 4", "runs: many"), "runs", "many",
     "expected a number"),
    ("fractional_runs", lambda t: t.replace("runs: 4", "runs: 2.5"), "runs", "2.5",
     "expected an integer"),
    ("unknown_sampler_key",
     lambda t: t.replace("  - {type: thesis-3.64}\n", "  - {type: thesis-3.64}\n"
                         "  - {type: uniform, key: initial_state.lambda_z, low: 0, high: 1}\n"),
     "sampling[1].key", "initial_state.lambda_z", "not a numeric scenario key"),
    ("unknown_sampler_field",
     lambda t: t.replace("{type: thesis-3.64}", "{type: thesis-3.64, radius: 2}"),
     "sampling[0].radius", "radius", "unknown key for sampler thesis-3.64"),
    ("bad_reading", lambda t: t.replace("{type: thesis-3.64}", "{type: thesis-3.64, reading: disc}"),
     "sampling[0].reading", "disc", 'unknown value "disc"'),
    ("bad_controller_block",
     lambda t: t.replace("thrust_law: conventional", "thrust_law: sideways"),
     "controller.thrust_law", "sideways", 'unknown value "sideways"'),
]


@pytest.mark.parametrize("name,edit,key,token,fragment", BAD, ids=[b[0] for b in BAD])
def test_bad_campaign_exits_2_naming_file_line_column_and_key(tmp_path, name, edit, key, token,
                                                            fragment):
    text = SCENARIO.format(duration=1, sample=0.5, extra="") + edit(GOOD)
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    line, col = 1, 1
    if token is not None:
        for i, l in enumerate(text.splitlines()):
            if re.search(r"\b" + re.escape(token), l):
                line, col = i + 1, re.search(r"\b" + re.escape(token), l).start() + 1
                break
    out = tmp_path / "out"
    r = mc(path, out)
    assert r.returncode == 2, r.stderr
    first = r.stderr.splitlines()[0]
    assert first.startswith(f"{path}:{line}:{col}: {key}: "), first
    assert fragment in first, first
    assert not out.exists()
    assert r.stdout == ""


# ---- 7. 6DOF campaigns (model.type symmetric-vtol / vtol6) ---------------------------------------------

# Fig. 2.7's vehicle and controller (scenarios/thesis/fig2_7.yaml), 2 s.
TEMPLATE_6DOF = """name: fig2_7_template
model: {type: symmetric-vtol, mass: 2.0, gravity: 9.81, inertia: {xx: 0.05, zz: 0.03}, eccentricity: 0.2}
controller:
  type: feedback-linearisation
  yaw: damp
  yaw_damping: 0
  target: {x: 0, y: 0, z: 0}
  gains: {kp: 1, kd: 2}
initial_state: {x: 0.5, y: -0.3, z: 0.2, roll: 0.1, pitch: -0.05, yaw: 0}
simulation: {duration: 2, sample_period: 0.05, integrator: dopri5, rtol: 1.0e-9, atol: 1.0e-9}
"""
TEMPLATE_PVTOL = """model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
controller: {type: cascade}
initial_state: {theta: 0}
simulation: {duration: 1, sample_period: 0.5}
"""
KEYS_6DOF = ["initial_state." + k for k in
             ("lambda_x", "lambda_y", "lambda_z", "sigma_x", "sigma_y", "sigma_z",
              "qw", "qx", "qy", "qz", "omega_x", "omega_y", "omega_z")]
CAMPAIGN_6DOF = """scenario: template.yaml
controllers:
{controllers}runs: 6
seed: 2007
sampling:
  - {{type: {sampler}}}
metrics: [cost_mu, settle_time]
"""
# poles at -1 (the thesis's) and at -2
PAIRED_6DOF = "  thesis: {}\n  fast: {gains: {kp: 4, kd: 4}}\n"


def write_6dof(tmp_path: Path, template: str, sampler: str, controllers: str = "  a: {}\n") -> Path:
    (tmp_path / "template.yaml").write_text(template)
    path = tmp_path / "campaign6.yaml"
    path.write_text(CAMPAIGN_6DOF.format(sampler=sampler, controllers=controllers))
    return path


def test_6dof_campaign_runs_byte_identical_for_1_and_2_threads(tmp_path):
    campaign = write_6dof(tmp_path, TEMPLATE_6DOF, "thesis-3.64-6dof, tilt_max: 0.6, position_radius: 0.5",
                          PAIRED_6DOF)
    outs = []
    for threads in (1, 2):
        out = tmp_path / f"t{threads}"
        r = mc(campaign, out, "--threads", threads)
        assert r.returncode == 0, r.stderr
        outs.append(out)
    for name in ("runs.csv", "summary.json", "campaign.yaml"):
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes(), name
    header, rows = read_rows(outs[0] / "runs.csv")
    assert header[:2] == ["run", "controller"]
    assert header[2:15] == KEYS_6DOF            # the 13 sampled columns, in this order
    assert header[15] == "status"
    assert len(rows) == 6 * 2
    assert [r["controller"] for r in rows] == ["thesis", "fast"] * 6
    assert {r["status"] for r in rows} == {"ok"}
    assert all(float(r["t_end"]) == 2 for r in rows)
    c = {k: column(rows, k) for k in KEYS_6DOF}
    lam = np.sqrt(c[KEYS_6DOF[0]] ** 2 + c[KEYS_6DOF[1]] ** 2 + c[KEYS_6DOF[2]] ** 2)
    sig = np.sqrt(c[KEYS_6DOF[3]] ** 2 + c[KEYS_6DOF[4]] ** 2 + c[KEYS_6DOF[5]] ** 2)
    qw, qx, qy, qz = (c[k] for k in KEYS_6DOF[6:10])
    assert lam.max() <= 0.5 and sig.max() <= 1
    assert np.allclose(qw ** 2 + qx ** 2 + qy ** 2 + qz ** 2, 1, atol=1e-14)
    # r3 = R(q) ez: its z component 1 - 2 (qx^2 + qy^2) = cos(tilt) >= cos(0.6)
    assert (1 - 2 * (qx ** 2 + qy ** 2)).min() >= math.cos(0.6) - 1e-12
    assert np.all(np.hypot(c[KEYS_6DOF[10]], c[KEYS_6DOF[11]]) <= 1)
    assert np.all(c[KEYS_6DOF[12]] == 0)
    # both controllers ran on the same samples (paired), with different results
    assert np.array_equal(lam[0::2], lam[1::2])
    cost = column(rows, "cost_mu")
    assert np.all(np.isfinite(cost)) and not np.array_equal(cost[0::2], cost[1::2])


QUATERNION_STATES = """scenario: template.yaml
controllers:
  fl: {}
runs: 4
sampling:
  - type: states
    values:
      - {lambda_x: 0.2, qw: 2, qx: 0.25}
      - {lambda_x: 0.2, qw: 1, qx: 0.125}
      - {lambda_x: 0.2, qw: 0}
      - {lambda_x: 0.2, qw: 1, qx: 0.125}
  - {type: list, key: model.mass, values: [2, 2, 2, 0]}
metrics: [cost_mu]
"""


def test_6dof_sampled_quaternion_is_normalised_and_bad_values_are_invalid(tmp_path):
    # upright template (its quaternion (1, 0, 0, 0)): the states set qw and qx, qy = qz = 0
    (tmp_path / "template.yaml").write_text(
        TEMPLATE_6DOF.replace("duration: 2", "duration: 0.5")
        .replace("{x: 0.5, y: -0.3, z: 0.2, roll: 0.1, pitch: -0.05, yaw: 0}", "{x: 0.5}"))
    campaign = tmp_path / "quaternion.yaml"
    campaign.write_text(QUATERNION_STATES)
    r = mc(campaign, tmp_path / "out")
    assert r.returncode == 0, r.stderr
    header, rows = read_rows(tmp_path / "out" / "runs.csv")
    assert header[2:6] == ["initial_state.lambda_x", "initial_state.qw", "initial_state.qx",
                           "model.mass"]
    # (2, 1/4, 0, 0) and (1, 1/8, 0, 0) are the same attitude once normalised: the same run
    assert [r["status"] for r in rows] == ["ok", "ok", "invalid", "invalid"]  # q = 0; mass 0
    metrics = [k for k in header[6:] if k != "status"]
    assert [rows[0][k] for k in metrics] == [rows[1][k] for k in metrics]


# (template, sampler, message fragment)
BAD_6DOF = [
    (TEMPLATE_PVTOL, "thesis-3.64-6dof", "template's model is pvtol"),
    (TEMPLATE_6DOF, "thesis-3.64", "template's model is symmetric-vtol (6DOF); use thesis-3.64-6dof"),
]


@pytest.mark.parametrize("template,sampler,fragment", BAD_6DOF, ids=["6dof_on_pvtol", "pvtol_on_6dof"])
def test_sampler_for_the_other_model_exits_2_naming_file_line_column(tmp_path, template, sampler,
                                                                   fragment):
    campaign = write_6dof(tmp_path, template, sampler)
    text = campaign.read_text().splitlines()
    line = next(i for i, l in enumerate(text) if "type: thesis" in l) + 1
    col = text[line - 1].index("thesis") + 1
    out = tmp_path / "out"
    r = mc(campaign, out)
    assert r.returncode == 2, r.stderr
    first = r.stderr.splitlines()[0]
    assert first.startswith(f"{campaign}:{line}:{col}: sampling[0].type: "), first
    assert fragment in first, first
    assert not out.exists()
    assert r.stdout == ""


@pytest.mark.parametrize("setting, key", [
    ("runs=abc", "runs"),
    ("set.simulation.duration=-1", "simulation.duration"),
    ("controllers.conventional.thrust_law=nope", "controller.thrust_law"),
    ("sampling.0.reading=xyz", "sampling[0].reading"),
])
def test_bad_set_values_name_the_command_line(setting, key, tmp_path):
    """A bad --set value is reported at <command line --set>, not at a position of the file."""
    out = tmp_path / "out"
    r = mc(REPO / "scenarios" / "thesis" / "table3_1.yaml", out, "--set", setting)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith(f"<command line --set>:1:1: {key}: "), r.stderr
    assert not out.exists()
