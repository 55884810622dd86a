"""The twelve defects of issue 20 ("hardening"), one test (or a few) each, through the real binary.

Each test states the behaviour that was wrong before: the expected exit status, the message and
its location come from the input text (computed here), not from the program.

  1  --resume finishes a campaign whose runs.csv.partial already holds every run
  2  a second process on one campaign directory is refused (flock), exit 2
  3  simulation.max_steps beyond 9e15 is refused (was a float-to-integer overflow)
  4  limits: output rows, YAML alias expansion, input size and kind (/dev/zero), campaign runs
  5  an output that names an input (or the other output) is refused, nothing replaced
  6  non-scalar mapping keys and a huge --set list index are located errors (no "stoul")
  7  duplicate keys and a second YAML document are refused at file:line:col
  8  aero fit refuses an absurd CN at its cell instead of writing NaN weights
 10  a SIGINT right after start ends with 130 and --resume completes the campaign
 11  messages: a directory, an unterminated quote, duration 1e308, --set nosuch.key, I/O status 4
 12  runs.csv has a message column saying why a run is invalid
"""

from __future__ import annotations

import fcntl
import os
import re
import resource
import signal
import subprocess
import time
from pathlib import Path

import pytest

from cli_support import run_cli, vtolkit_bin

MESSAGE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (?P<rest>.*)$")

SCENARIO = """\
name: hardening
model:
  type: pvtol
  gravity: 1.0
  epsilon: 0.0
controller:
  type: cascade
  thrust_law: modified-nonnegative
initial_state:
  lambda_x: 1
  lambda_y: -1
simulation:
  duration: 0.5
  sample_period: 0.1
"""

CAMPAIGN = """\
scenario:
  model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
  controller: {type: cascade}
  initial_state: {theta: 0}
  simulation: {duration: DURATION, sample_period: DURATION, rtol: 1.0e-6, atol: 1.0e-6}
controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
runs: RUNS
seed: 5
sampling:
  - {type: thesis-3.64}
  - {type: normal, key: model.epsilon, mean: 0.02, std: 0.02}
"""


def campaign_text(runs: int = 20, duration: float = 0.5) -> str:
    return CAMPAIGN.replace("RUNS", str(runs)).replace("DURATION", str(duration))


def located(result, file: str, line: int | None = None, col: int | None = None, key: str | None = None,
            words: tuple[str, ...] = (), status: int = 2) -> re.Match:
    """Exit `status` and one `file:line:col: key: message` line on stderr."""
    assert result.returncode == status, (result.returncode, result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    m = MESSAGE.match(lines[0])
    assert m, lines[0]
    assert m["file"] == str(file), lines[0]
    if line is not None:
        assert (int(m["line"]), int(m["col"])) == (line, col), lines[0]
    if key is not None:
        assert m["rest"].startswith(key + ": "), (lines[0], key)
    for w in words:
        assert w in m["rest"], (lines[0], w)
    return m


def pos(text: str, marker: str, token: str, occurrence: int = 1) -> tuple[int, int]:
    """1-based (line, col) of `token` on the `occurrence`-th line containing `marker`."""
    seen = 0
    for number, line in enumerate(text.splitlines(), start=1):
        if marker in line:
            seen += 1
            if seen == occurrence:
                return number, line.index(token, line.index(marker)) + 1
    raise AssertionError(marker)


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


# ---- 1 ------------------------------------------------------------------------------------------

def test_resume_completes_a_partial_file_that_holds_every_run(tmp_path):
    c = write(tmp_path / "c.yaml", campaign_text(runs=12))
    ref = tmp_path / "ref"
    assert run_cli("mc", c, "--output-dir", ref).returncode == 0
    # the state a kill between the last flush and the rename leaves: every row, still .partial
    out = tmp_path / "out"
    assert run_cli("mc", c, "--output-dir", out).returncode == 0
    (out / "runs.csv").rename(out / "runs.csv.partial")
    (out / "summary.json").unlink()
    r = run_cli("mc", c, "--output-dir", out, "--resume")
    assert r.returncode == 0, r.stderr
    assert not (out / "runs.csv.partial").exists()
    for name in ("runs.csv", "summary.json"):
        assert (out / name).read_bytes() == (ref / name).read_bytes(), name


# ---- 2 ------------------------------------------------------------------------------------------

def test_a_locked_campaign_directory_is_refused(tmp_path):
    c = write(tmp_path / "c.yaml", campaign_text(runs=12))
    out = tmp_path / "out"
    assert run_cli("mc", c, "--output-dir", out, "--threads", "1").returncode == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    # another process holds the directory (as a running `vtolkit mc` does)
    with open(out / ".vtolkit-mc.lock", "a+") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        for args in ((), ("--resume",)):
            r = run_cli("mc", c, "--output-dir", out, *args)
            located(r, out, 1, 1, words=("another vtolkit mc", "running on this campaign directory"))
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_a_second_running_process_is_refused_and_the_first_completes(tmp_path):
    c = write(tmp_path / "c.yaml", campaign_text(runs=3000, duration=2))
    out = tmp_path / "out"
    first = subprocess.Popen([vtolkit_bin(), "mc", str(c), "--output-dir", str(out), "--threads", "1"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 30
        while not (out / "runs.csv.partial").exists() and first.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        assert first.poll() is None, "the campaign finished before the second process could start"
        r = run_cli("mc", c, "--output-dir", out, "--resume")
        located(r, out, 1, 1, words=("another vtolkit mc (pid %d)" % first.pid,))
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=60)
    assert first.returncode == 130
    r = run_cli("mc", c, "--output-dir", out, "--resume", timeout=300)
    assert r.returncode == 0, r.stderr
    rows = (out / "runs.csv").read_text().splitlines()
    assert len(rows) == 1 + 3000 * 2
    assert [int(x.split(",")[0]) for x in rows[1::2]] == list(range(3000))


# ---- 3 ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("value", ["1.0e20", "18446744073709551616", "1e300"])
def test_max_steps_beyond_the_integer_limit_is_refused(tmp_path, value):
    text = SCENARIO + f"  max_steps: {value}\n"
    s = write(tmp_path / "s.yaml", text)
    line, col = pos(text, "max_steps", value)
    located(run_cli("run", s), s, line, col, "simulation.max_steps", ("9e15",))
    r = run_cli("run", write(tmp_path / "ok.yaml", SCENARIO), "--set", f"simulation.max_steps={value}")
    located(r, "<command line --set>", 1, 1, "simulation.max_steps", ("9e15",))


# ---- 4 ------------------------------------------------------------------------------------------

def test_too_many_output_rows_is_refused_quickly(tmp_path):
    s = write(tmp_path / "s.yaml", SCENARIO.replace("duration: 0.5", "duration: 30"))
    t0 = time.time()
    r = run_cli("run", s, "--set", "simulation.sample_period=1e-12", "-o", tmp_path / "x.csv", timeout=20)
    located(r, "<command line --set>", 1, 1, "simulation.sample_period", ("output rows", "limit is 1e+06 rows"))
    assert time.time() - t0 < 10
    assert not (tmp_path / "x.csv").exists()


def alias_bomb(levels: int = 12) -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, levels):
        refs = ", ".join([f"*a{i - 1}"] * 10)
        lines.append(f"a{i}: &a{i} [{refs}]")
    return "\n".join(lines) + "\n"


def test_a_yaml_alias_bomb_is_refused_without_expanding_it(tmp_path):
    text = alias_bomb()
    assert len(text) < 1500  # 10^12 nodes once expanded
    s = write(tmp_path / "bomb.yaml", text)
    t0 = time.time()
    r = run_cli("run", s, timeout=20)
    m = located(r, s, words=("more than 1000000 YAML nodes",))
    assert time.time() - t0 < 10
    assert int(m["line"]) <= 7  # where the count passed the limit, not 1:1 of the file
    c = write(tmp_path / "bomb_campaign.yaml", text)
    located(run_cli("mc", c, "--output-dir", tmp_path / "o", timeout=20), c, words=("YAML nodes",))
    assert not (tmp_path / "o").exists()


def test_device_and_oversized_inputs_are_refused(tmp_path):
    located(run_cli("run", "/dev/zero", timeout=20), "/dev/zero", 1, 1, words=("not a regular file",))
    big = tmp_path / "big.yaml"
    big.write_text(SCENARIO + "# " + "x" * (5 << 20) + "\n")
    located(run_cli("run", big, timeout=20), big, 1, 1, words=("larger than the input limit",))


def test_campaign_runs_beyond_the_limit_are_refused(tmp_path):
    text = campaign_text().replace("runs: 20", "runs: 1e12")
    c = write(tmp_path / "c.yaml", text)
    line, col = pos(text, "runs:", "1e12")
    located(run_cli("mc", c, "--output-dir", tmp_path / "o"), c, line, col, "runs", ("at most 10000000",))
    r = run_cli("mc", write(tmp_path / "ok.yaml", campaign_text()), "--set", "runs=1e9",
                "--output-dir", tmp_path / "o")
    located(r, "<command line --set>", 1, 1, "runs", ("at most 10000000",))
    assert not (tmp_path / "o").exists()


# ---- 5 ------------------------------------------------------------------------------------------

def test_an_output_that_names_an_input_is_refused(tmp_path):
    s = write(tmp_path / "s.yaml", SCENARIO)
    before = s.read_bytes()
    os.symlink(s, tmp_path / "link.yaml")
    for args in (["-o", s], ["--summary", s], ["-o", "./s.yaml"], ["-o", tmp_path / "link.yaml"],
                 ["--summary", tmp_path / "sub" / ".." / "s.yaml"]):
        (tmp_path / "sub").mkdir(exist_ok=True)
        r = run_cli("run", "s.yaml", *args, cwd=tmp_path)
        key = args[0]
        located(r, "<command line>", 1, 1, key, ("is the scenario file",))
        assert s.read_bytes() == before
    r = run_cli("run", s, "-o", tmp_path / "x", "--summary", tmp_path / "x")
    located(r, "<command line>", 1, 1, "--summary", ("also the -o file",))
    assert not (tmp_path / "x").exists()


def test_aero_fit_output_that_names_the_data_is_refused(tmp_path):
    import math
    rows = ["Re,alpha,CN"] + [f"{10 ** (3 + i / 4):.6g},{a / 10:.3f},{math.sin(a / 10) ** 2:.6f}"
                              for i in range(12) for a in range(15)]
    d = write(tmp_path / "d.csv", "\n".join(rows) + "\n")
    before = d.read_bytes()
    r = run_cli("aero", "fit", d, "--centres", "4x4", "-o", d)
    located(r, "<command line>", 1, 1, "-o", ("is the data file",))
    assert d.read_bytes() == before


# ---- 6 ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("text,marker,token", ids=["top-level-sequence-key", "flow-mapping-key"], argvalues=[
    ("? [a, b]\n: 1\n" + SCENARIO, "? [a, b]", "["),
    (SCENARIO.replace("  gravity: 1.0\n", "  {x: 1}: 2\n"), "{x: 1}", "{"),
])
def test_a_non_scalar_key_is_located(tmp_path, text, marker, token):
    s = write(tmp_path / "s.yaml", text)
    line, col = pos(text, marker, token)
    r = run_cli("run", s)
    located(r, s, line, col, words=("mapping key must be a plain name",))
    assert "bad conversion" not in r.stderr


def test_a_huge_set_list_index_is_located(tmp_path):
    c = write(tmp_path / "c.yaml", campaign_text())
    r = run_cli("mc", c, "--set", "sampling.99999999999999999999.key=x", "--output-dir", tmp_path / "o")
    located(r, "<command line --set>", 1, 1, "sampling.99999999999999999999.key", ("not an index",))
    assert "stoul" not in r.stderr


# ---- 7 ------------------------------------------------------------------------------------------

DUPLICATES = [
    ("second-model-block", SCENARIO + "model:\n  type: pvtol\n", "model:", "model", 2, "model", (2, 1)),
    ("nested-key", SCENARIO.replace("  epsilon: 0.0\n", "  epsilon: 0.0\n  epsilon: 0.1\n"),
     "epsilon:", "epsilon", 2, "model.epsilon", (5, 3)),
    ("flow-key", SCENARIO.replace("  lambda_x: 1\n", "  lambda_x: 1\n  ls: {a: 1, a: 2}\n"),
     "ls:", "a: 2", 1, "initial_state.ls.a", None),
]


@pytest.mark.parametrize("case_id,text,marker,token,occurrence,key,first", DUPLICATES,
                         ids=[d[0] for d in DUPLICATES])
def test_duplicate_keys_are_refused(tmp_path, case_id, text, marker, token, occurrence, key, first):
    s = write(tmp_path / "s.yaml", text)
    line, col = pos(text, marker, token, occurrence)
    words = ("duplicate key",) + ((f"first given at line {first[0]}, column {first[1]}",) if first else ())
    located(run_cli("run", s), s, line, col, key, words)


def test_a_repeated_campaign_key_and_a_second_document_are_refused(tmp_path):
    text = campaign_text() + "runs: 7\n"
    c = write(tmp_path / "c.yaml", text)
    line, col = pos(text, "runs:", "runs", 2)
    located(run_cli("mc", c, "--output-dir", tmp_path / "o"), c, line, col, "runs", ("duplicate key",))
    text = SCENARIO + "---\nname: other\n"
    s = write(tmp_path / "s.yaml", text)
    line, _ = pos(text, "---", "---")
    m = located(run_cli("run", s), s, words=("second YAML document",))
    assert int(m["line"]) in (line, line + 1)


# ---- 8 ------------------------------------------------------------------------------------------

def test_aero_fit_refuses_an_absurd_cn_at_its_cell(tmp_path):
    import math
    rows = ["Re,alpha,CN"] + [f"{10 ** (3 + i / 4):.6g},{a / 10:.3f},{math.sin(a / 10) ** 2:.6f}"
                              for i in range(12) for a in range(15)]
    rows[40] = rows[40].rsplit(",", 1)[0] + ",1e200"
    d = write(tmp_path / "d.csv", "\n".join(rows) + "\n")
    out = tmp_path / "m.yaml"
    r = run_cli("aero", "fit", d, "--centres", "4x4", "-o", out)
    located(r, d, 41, len(rows[40].rsplit(",", 1)[0]) + 2, "CN", ("|CN| <= 1e6",))
    assert not out.exists()


# ---- 10 -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("delay_ms", [0, 1, 3, 6, 12])
def test_an_early_sigint_ends_cleanly_and_resume_completes(tmp_path, delay_ms):
    c = write(tmp_path / "c.yaml", campaign_text(runs=12))
    ref = tmp_path / "ref"
    assert run_cli("mc", c, "--output-dir", ref).returncode == 0
    out = tmp_path / "out"
    p = subprocess.Popen([vtolkit_bin(), "mc", str(c), "--output-dir", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(delay_ms / 1000)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    # handled from static initialisation on; only a signal before the program runs at all (while
    # the loader maps it) can kill it, and then it has written nothing
    assert p.returncode in (0, 130) or (p.returncode == -signal.SIGINT and not out.exists()), \
        (p.returncode, err)
    r = run_cli("mc", c, "--output-dir", out, "--resume")
    assert r.returncode == 0, r.stderr
    for name in ("runs.csv", "summary.json"):
        assert (out / name).read_bytes() == (ref / name).read_bytes()


# ---- 11 -----------------------------------------------------------------------------------------

def test_a_directory_as_the_scenario_says_so(tmp_path):
    r = run_cli("run", tmp_path)
    located(r, tmp_path, 1, 1, words=("is a directory",))
    assert "missing required section" not in r.stderr


@pytest.mark.parametrize("quote", ['"', "'"])
def test_an_unterminated_quote_is_located(tmp_path, quote):
    text = SCENARIO.replace("name: hardening", f"name: {quote}hardening")
    s = write(tmp_path / "s.yaml", text)
    r = run_cli("run", s)
    located(r, s, 1, 7, words=("unterminated quoted string",))
    assert "missing required section" not in r.stderr


def test_a_duration_beyond_the_limit_names_the_limit(tmp_path):
    text = SCENARIO.replace("duration: 0.5", "duration: 1e308")
    s = write(tmp_path / "s.yaml", text)
    line, col = pos(text, "duration", "1e308")
    located(run_cli("run", s), s, line, col, "simulation.duration", ("the limit is 1e+300",))


def test_an_unknown_set_key_is_blamed_on_the_command_line(tmp_path):
    s = write(tmp_path / "s.yaml", SCENARIO)
    r = run_cli("run", s, "--set", "nosuch.key=1")
    located(r, "<command line --set>", 1, 1, "nosuch.key", ("unknown key",))


def _file_size_limit(limit: int):
    def apply():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # the write fails with EFBIG instead
    return apply


def test_a_failed_write_is_an_io_error_with_its_own_status(tmp_path):
    s = write(tmp_path / "s.yaml", SCENARIO.replace("sample_period: 0.1", "sample_period: 0.001"))
    out = tmp_path / "out.csv"
    out.write_text("keep\n")
    r = subprocess.run([vtolkit_bin(), "run", str(s), "-o", str(out), "-q"], capture_output=True, text=True,
                       preexec_fn=_file_size_limit(4096), timeout=60)
    assert r.returncode == 4, (r.returncode, r.stderr)
    assert "write failed" in r.stderr and "File too large" in r.stderr, r.stderr
    assert out.read_text() == "keep\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv", "s.yaml"]  # no temporary left


# ---- 12 -----------------------------------------------------------------------------------------

def test_runs_csv_says_why_a_run_is_invalid(tmp_path):
    # epsilon ~ N(0.02, 0.02): some samples are negative, outside model.epsilon's range
    c = write(tmp_path / "c.yaml", campaign_text(runs=40))
    out = tmp_path / "o"
    assert run_cli("mc", c, "--output-dir", out).returncode == 0
    import csv
    with open(out / "runs.csv", newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames[-1] == "message"
        rows = list(reader)
    invalid = [r for r in rows if r["status"] == "invalid"]
    assert invalid and all("model.epsilon" in r["message"] and "outside the range" in r["message"]
                           for r in invalid)
    assert all(r["message"] == "" for r in rows if r["status"] == "ok")
    assert all(len(line.split(",")) == len(reader.fieldnames)
               for line in (out / "runs.csv").read_text().splitlines())


def test_a_sampled_sample_period_beyond_the_row_limit_is_an_invalid_run(tmp_path):
    text = campaign_text(runs=3).replace(
        "  - {type: normal, key: model.epsilon, mean: 0.02, std: 0.02}\n",
        "  - {type: list, key: simulation.sample_period, values: [1.0e-9, 0.1]}\n")
    c = write(tmp_path / "c.yaml", text)
    t0 = time.time()
    r = run_cli("mc", c, "--output-dir", tmp_path / "o", timeout=60)
    assert r.returncode == 0, r.stderr
    assert time.time() - t0 < 30
    rows = (tmp_path / "o" / "runs.csv").read_text().splitlines()[1:]
    assert [row.split(",")[-1].startswith("sampled value 1e-09 of simulation.sample_period gives more than")
            for row in rows] == [True, True, False, False, True, True]


def test_an_aero_model_file_with_a_duplicate_key_is_refused_at_it(tmp_path):
    import math
    rows = ["Re,alpha,CN"] + [f"{10 ** (3 + i / 4):.6g},{a / 10:.3f},{math.sin(a / 10) ** 2:.6f}"
                              for i in range(12) for a in range(15)]
    d = write(tmp_path / "d.csv", "\n".join(rows) + "\n")
    model = tmp_path / "m.yaml"
    assert run_cli("aero", "fit", d, "--centres", "4x4", "-o", model).returncode == 0
    text = model.read_text()
    assert text.count("\ntype: rbf\n") == 1
    text = text.replace("\ntype: rbf\n", "\ntype: rbf\ntype: rbf\n", 1)
    model.write_text(text)
    line = text.splitlines().index("type: rbf") + 2  # the second one
    s = write(tmp_path / "s.yaml", """\
model:
  type: symmetric-vtol
  aero: {type: rbf, file: m.yaml, wind: {x: 3, y: 0, z: 0}}
controller: {type: feedback-linearisation}
initial_state: {x: 0}
simulation: {duration: 0.1, sample_period: 0.1}
""")
    located(run_cli("run", s), model, line, 1, "type", ("invalid YAML", "duplicate key"))
