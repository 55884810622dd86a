"""Realistic conditions from the command line (docs/realism.md): the example scenario runs and
respects its actuator limits, a campaign with sensor noise is byte-identical on 1 and 2 threads
(the noise is keyed by (campaign seed, run index, sample)), and bad keys exit 2 naming file, line
and key. Small horizons: about a second of CPU in all."""

from __future__ import annotations

import re
from pathlib import Path

from cli_support import REPO, read_csv, run_cli

EXAMPLE = REPO / "scenarios" / "baselines" / "realistic_hover.yaml"


def test_realistic_hover_respects_its_limits(tmp_path):
    out = tmp_path / "run.csv"
    r = run_cli("run", EXAMPLE, "-o", out, "--set", "simulation.duration=3")
    assert r.returncode == 0, r.stderr
    c = read_csv(out)
    assert c["T_z"].min() >= 2 - 1e-12 and c["T_z"].max() <= 15 + 1e-12
    for k in ("tau_x", "tau_y", "tau_z"):
        assert abs(c[k]).max() <= 0.2 + 1e-12, k


CAMPAIGN = """scenario:
  model: {type: pvtol, gravity: 1.0}
  controller: {type: hover-pd, target: {x: 1}}
  initial_state: {theta: 0}
  simulation: {duration: 2, sample_period: 0.1, control_rate: 50}
  sensors: {position_std: 0.05, rate_std: 0.02}
  actuators: {thrust_min: 0, thrust_max: 2, time_constant: 0.02}
controllers:
  soft: {gains: {kp: 1}}
  stiff: {gains: {kp: 2}}
runs: 12
seed: 5
sampling:
  - {type: uniform, key: initial_state.x, low: -0.01, high: 0.01}
metrics: [cost_mu, peak_mu, time_saturated]
"""


def test_noisy_campaign_is_identical_on_1_and_2_threads(tmp_path):
    campaign = tmp_path / "noisy.yaml"
    campaign.write_text(CAMPAIGN)
    outs = []
    for threads in (1, 2):
        out = tmp_path / f"t{threads}"
        r = run_cli("mc", campaign, "--output-dir", out, "--threads", threads, timeout=120)
        assert r.returncode == 0, r.stderr
        outs.append(out)
    a, b = ((o / "runs.csv").read_bytes() for o in outs)
    assert a == b
    rows = a.decode().splitlines()
    assert len(rows) == 1 + 12 * 2
    # the noise differs between runs: the cost is not a smooth function of the tiny x offset alone
    quiet = tmp_path / "quiet.yaml"
    quiet.write_text(CAMPAIGN.replace("  sensors: {position_std: 0.05, rate_std: 0.02}\n", ""))
    r = run_cli("mc", quiet, "--output-dir", tmp_path / "q", "--threads", 2, timeout=120)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "q" / "runs.csv").read_bytes() != a


MESSAGE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<key>[\w.]+): (?P<msg>.+)$")


def test_bad_keys_exit_2_with_file_line_and_key(tmp_path):
    cases = [
        ("actuators: {thrust_maxx: 1}\n", "actuators.thrust_maxx"),
        ("actuators: {thrust_min: 3, thrust_max: 1}\n", "actuators.thrust_min"),
        ("actuators: {thrust_rate_max: 1}\n", "actuators.thrust_rate_max"),
        ("sensors: {position_std: 0.1}\n", "simulation.control_rate"),
        ("sensors: {bias: 0.1}\n", "sensors.bias"),
    ]
    base = ("model: {type: pvtol}\ncontroller: {type: hover-pd}\ninitial_state: {x: 0}\n"
            "simulation: {duration: 1}\n")
    for i, (extra, key) in enumerate(cases):
        path = tmp_path / f"bad{i}.yaml"
        path.write_text(base + extra)
        out = tmp_path / f"bad{i}.csv"
        r = run_cli("run", path, "-o", out)
        assert r.returncode == 2, (extra, r.returncode, r.stderr)
        line = r.stderr.strip().splitlines()[-1]
        m = MESSAGE.match(line)
        assert m, line
        assert m["file"].endswith(path.name) and m["key"] == key, line
        assert int(m["line"]) >= 4, line
        assert not out.exists()
