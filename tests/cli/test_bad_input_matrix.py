"""The bad-input matrix: malformed scenarios, campaigns, --set arguments, aero CSV files and
output paths, each with the exit status, the file and position the message must name, and words
it must contain. For every case the outputs are checked too: a pre-existing output file keeps its
bytes, no new file appears next to it, a campaign output directory is not created.

Positions are computed from the input text here (the token the message must point at).
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import pytest

from cli_support import run_cli

MESSAGE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (?P<rest>.*)$")

SCENARIO = """\
model:
  type: pvtol
  gravity: 1.0
controller:
  type: cascade
initial_state:
  lambda_x: 1
simulation:
  duration: 0.5
  sample_period: 0.1
"""

CAMPAIGN = """\
scenario:
  model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
  controller: {type: cascade}
  initial_state: {theta: 0}
  simulation: {duration: 0.2, sample_period: 0.2}
controllers:
  a: {thrust_law: conventional}
runs: 4
seed: 1
sampling:
  - {type: thesis-3.64}
"""

AERO = "Re,alpha,CN\n" + "".join(f"{10 ** (3 + i / 3):.6g},{a / 8:.4f},{math.sin(a / 8) ** 2:.6f}\n"
                                 for i in range(9) for a in range(12))


def at(text: str, marker: str, token: str | None = None, occurrence: int = 1) -> tuple[int, int]:
    seen = 0
    for number, line in enumerate(text.splitlines(), start=1):
        if marker in line:
            seen += 1
            if seen == occurrence:
                return number, line.index(token or marker, line.index(marker)) + 1
    raise AssertionError(marker)


def sub(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, old
    return text.replace(old, new)


CMD = "<command line>"
SET = "<command line --set>"
IN = "IN"  # the input file of the case


class Case:
    """kind: run | mc | fit. text: the input file. args: extra arguments. where: (line, col) or None
    for 'any position'. file: IN, CMD or SET."""

    def __init__(self, case_id, kind, text, args=(), file=IN, where=None, words=(), status=2):
        self.id, self.kind, self.text, self.args = case_id, kind, text, list(args)
        self.file, self.where, self.words, self.status = file, where, words, status


def cases() -> list[Case]:
    c: list[Case] = []
    # --- scenario files ---
    t = sub(SCENARIO, "  gravity: 1.0\n", "  gravity: 1.0\n  gravity: 2.0\n")
    c.append(Case("scenario-duplicate-key", "run", t, where=at(t, "gravity", occurrence=2), words=("duplicate key",)))
    t = SCENARIO + "model:\n  type: pvtol\n"
    c.append(Case("scenario-duplicate-section", "run", t, where=at(t, "model:", occurrence=2), words=("duplicate key",)))
    t = SCENARIO + "---\n{}\n"
    c.append(Case("scenario-second-document", "run", t, words=("second YAML document",)))
    t = "? [a]\n: 1\n" + SCENARIO
    c.append(Case("scenario-sequence-key", "run", t, where=at(t, "? [a]", "["), words=("plain name",)))
    t = sub(SCENARIO, "  type: pvtol\n", '  type: "pvtol\n')
    c.append(Case("scenario-unterminated-quote", "run", t, where=at(t, '"pvtol', '"'), words=("unterminated",)))
    t = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"a{i}: &a{i} [{', '.join(['*a' if i == 1 else f'*a{i - 1}'] * 10)}]\n" for i in range(1, 9))
    c.append(Case("scenario-alias-bomb", "run", t, words=("YAML nodes",)))
    t = sub(SCENARIO, "  duration: 0.5\n", "  duration: 1e308\n")
    c.append(Case("scenario-duration-1e308", "run", t, where=at(t, "duration", "1e308"), words=("limit is 1e+300",)))
    t = SCENARIO + "  max_steps: 1e19\n"
    c.append(Case("scenario-max-steps-2^64", "run", t, where=at(t, "max_steps", "1e19"), words=("9e15",)))
    t = sub(SCENARIO, "  sample_period: 0.1\n", "  sample_period: 1e-9\n")
    c.append(Case("scenario-too-many-rows", "run", t, where=at(t, "sample_period", "1e-9"), words=("output rows",)))
    t = sub(SCENARIO, "  lambda_x: 1\n", "  lambda_x: [1]\n")
    c.append(Case("scenario-sequence-value", "run", t, where=at(t, "lambda_x", "["), words=("scalar",)))
    c.append(Case("scenario-empty-file", "run", "", where=(1, 1), words=("missing required section",)))
    c.append(Case("scenario-binary-garbage", "run", "\x00\x01\x02: [\n", words=("YAML",)))
    # --- --set arguments ---
    c.append(Case("set-unknown-section", "run", SCENARIO, ["--set", "nosuch.key=1"], SET, (1, 1), ("unknown key",)))
    c.append(Case("set-no-equals", "run", SCENARIO, ["--set", "model.gravity"], SET, (1, 1), ("key.path=value",)))
    c.append(Case("set-second-document", "run", SCENARIO, ["--set", "model.gravity=1\n---\n2"], SET, (1, 1),
                  ("second YAML document",)))
    c.append(Case("set-duplicate-in-value", "run", SCENARIO, ["--set", "controller.gains={c11: 1, c11: 2}"], SET,
                  (1, 1), ("duplicate key",)))
    c.append(Case("set-max-steps", "run", SCENARIO, ["--set", "simulation.max_steps=1e20"], SET, (1, 1), ("9e15",)))
    c.append(Case("set-huge-index", "mc", CAMPAIGN, ["--set", "sampling.99999999999999999999.type=x"], SET, (1, 1),
                  ("not an index",)))
    c.append(Case("set-runs-1e12", "mc", CAMPAIGN, ["--set", "runs=1e12"], SET, (1, 1), ("at most",)))
    # --- campaign files ---
    t = CAMPAIGN + "runs: 5\n"
    c.append(Case("campaign-duplicate-runs", "mc", t, where=at(t, "runs:", occurrence=2), words=("duplicate key",)))
    t = sub(CAMPAIGN, "runs: 4\n", "runs: 1e12\n")
    c.append(Case("campaign-runs-1e12", "mc", t, where=at(t, "runs:", "1e12"), words=("at most 10000000",)))
    t = sub(CAMPAIGN, "  a: {thrust_law: conventional}\n", "  a: {thrust_law: conventional}\n  a: {}\n")
    c.append(Case("campaign-duplicate-label", "mc", t, where=at(t, "  a: {}", "a"), words=("duplicate key",)))
    t = sub(CAMPAIGN, "  - {type: thesis-3.64}\n", "  - {type: thesis-3.64, type: uniform}\n")
    c.append(Case("campaign-duplicate-in-flow", "mc", t, where=at(t, "type: uniform", "type"), words=("duplicate key",)))
    t = CAMPAIGN + "--- \nruns: 3\n"
    c.append(Case("campaign-second-document", "mc", t, words=("second YAML document",)))
    t = sub(CAMPAIGN, "  initial_state: {theta: 0}\n", "  initial_state: {theta: 0}\n  initial_state: {}\n")
    c.append(Case("campaign-inline-scenario-duplicate", "mc", t, where=at(t, "initial_state: {}", "initial_state"),
                  words=("duplicate key",)))
    # --- aero CSV ---
    lines = AERO.splitlines()
    t = "\n".join(lines[:10] + [lines[10].rsplit(",", 1)[0] + ",1e200"] + lines[11:]) + "\n"
    c.append(Case("csv-absurd-cn", "fit", t, where=(11, len(lines[10].rsplit(",", 1)[0]) + 2), words=("|CN| <= 1e6",)))
    t = "\n".join(lines[:5] + [lines[5].rsplit(",", 1)[0] + ",nan"] + lines[6:]) + "\n"
    c.append(Case("csv-nan-cn", "fit", t, where=(6, len(lines[5].rsplit(",", 1)[0]) + 2), words=("finite",)))
    t = "\n".join(lines[:3] + [lines[3] + ",7"] + lines[4:]) + "\n"
    c.append(Case("csv-extra-field", "fit", t, where=None, words=("fields",)))
    # --- output paths ---
    c.append(Case("output-is-the-scenario", "run", SCENARIO, ["-o", "IN"], CMD, (1, 1), ("is the scenario file",)))
    c.append(Case("summary-is-the-scenario", "run", SCENARIO, ["--summary", "IN"], CMD, (1, 1), ("is the scenario file",)))
    c.append(Case("summary-is-the-csv", "run", SCENARIO, ["-o", "OUT", "--summary", "OUT"], CMD, (1, 1),
                  ("also the -o file",)))
    c.append(Case("fit-output-is-the-data", "fit", AERO, ["-o", "IN"], CMD, (1, 1), ("is the data file",)))
    return c


ALL = cases()


@pytest.mark.parametrize("case", ALL, ids=[c.id for c in ALL])
def test_bad_input(tmp_path, case):
    work = tmp_path / "work"
    work.mkdir()
    name = {"run": "s.yaml", "mc": "c.yaml", "fit": "d.csv"}[case.kind]
    src = work / name
    src.write_bytes(case.text.encode("utf-8", "surrogateescape"))
    keep = work / "out.csv"
    keep.write_bytes(b"keep\n")
    os.utime(keep, ns=(10**18, 10**18))
    listing = sorted(os.listdir(work))
    before = {p: p.read_bytes() for p in (src, keep)}
    args = [str(src) if a == "IN" else str(keep) if a == "OUT" else a for a in case.args]
    if case.kind == "run":
        r = run_cli("run", src, *args, timeout=30)
    elif case.kind == "mc":
        r = run_cli("mc", src, "--output-dir", work / "mc", *args, timeout=30)
    else:
        r = run_cli("aero", "fit", src, "--centres", "4x4", *args, timeout=30)
    assert r.returncode == case.status, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    m = MESSAGE.match(lines[0])
    assert m, lines[0]
    want_file = str(src) if case.file == IN else case.file
    assert m["file"] == want_file, lines[0]
    if case.where is not None:
        assert (int(m["line"]), int(m["col"])) == case.where, lines[0]
    for w in case.words:
        assert w in m["rest"], (lines[0], w)
    # nothing written: inputs and the existing output keep their bytes (and mtime), nothing new
    assert sorted(os.listdir(work)) == listing
    for p, content in before.items():
        assert p.read_bytes() == content
    assert keep.stat().st_mtime_ns == 10**18
