"""Fault injection: a 200-run campaign interrupted at random (seeded) moments by SIGINT, SIGTERM
and SIGKILL -- including the first milliseconds, while the directory is being created, and in
the middle of a write -- and resumed each time with `--resume`, ends with runs.csv and
summary.json byte-identical to an uninterrupted run.

SIGINT/SIGTERM must end the process with status 130 (or 0 if it had finished); SIGKILL cannot be
handled, so the resume must cope with whatever was on disk: a torn last row, a missing summary,
a partial file that already holds every run.
"""

from __future__ import annotations

import random
import re
import signal
import subprocess
import time
from pathlib import Path

from cli_support import run_cli, vtolkit_bin

CAMPAIGN = """\
scenario:
  model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
  controller: {type: cascade}
  initial_state: {theta: 0}
  simulation: {duration: 3, sample_period: 3, integrator: rk4, fixed_step: 4.0e-4}
controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
runs: 200
seed: 11
sampling:
  - {type: thesis-3.64}
"""

SIGNALS = [signal.SIGINT, signal.SIGTERM, signal.SIGKILL]


def test_interrupted_and_resumed_campaign_is_byte_identical(tmp_path):
    campaign = tmp_path / "c.yaml"
    campaign.write_text(CAMPAIGN)
    ref = tmp_path / "ref"
    t0 = time.monotonic()
    r = run_cli("mc", campaign, "--output-dir", ref, "--threads", "2")
    full = time.monotonic() - t0
    assert r.returncode == 0, r.stderr

    rng = random.Random(20)
    out = tmp_path / "out"
    landed = {s: 0 for s in SIGNALS}
    for attempt in range(10):
        sig = SIGNALS[attempt % 3]
        # the first attempts aim at the start (directory creation, header), later ones anywhere
        delay = rng.uniform(0, 0.02) if attempt < 3 else rng.uniform(0.05, 0.3 * full)
        p = subprocess.Popen([vtolkit_bin(), "mc", str(campaign), "--output-dir", str(out), "--threads", "2",
                              "--resume"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
        if p.returncode == 0:
            break  # it finished before the signal
        last = (err.strip().splitlines() or [""])[-1]
        if p.returncode == -sig and re.fullmatch(r"[0-9.e+-]+ s( \([0-9.e+-]+ runs/s\))?", last):
            # the campaign had finished and printed its closing line: the signal landed during the
            # exit, after the outputs were committed, and its default action ended it (the resumed run is
            # shorter than `full`, so a late delay can miss it); the final comparison still applies
            break
        landed[sig] += 1
        if sig == signal.SIGKILL:
            assert p.returncode == -signal.SIGKILL, (p.returncode, err)
        elif attempt < 3:
            # a signal while the loader still maps the program (before any of it runs) kills it
            # with the default action; from static initialisation on it is handled
            assert p.returncode in (130, -sig), (sig, p.returncode, err)
        else:
            assert p.returncode == 130, (sig, p.returncode, err)
    assert sum(landed.values()) >= 6, landed
    r = run_cli("mc", campaign, "--output-dir", out, "--threads", "2", "--resume")
    assert r.returncode == 0, r.stderr
    for name in ("runs.csv", "summary.json", "campaign.yaml"):
        assert (out / name).read_bytes() == (ref / name).read_bytes(), name
    assert not (out / "runs.csv.partial").exists()
