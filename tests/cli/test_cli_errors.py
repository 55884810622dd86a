"""Bad input to `vtolkit run`: exit status 2, one `FILE:LINE:COL: KEY: message` line on stderr that
names the offending key and points at the offending YAML node, and no output written -- a missing
output file is not created, an existing one is left byte-for-byte and mtime unchanged, and no
temporary file is left behind.

The expected line and column are computed here from the scenario text (the position of the
offending token), not taken from the program.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from cli_support import run_cli

# A valid scenario in block style; each case below edits one line of it.
BASE = """\
name: cli-error-test
model:
  type: pvtol
  gravity: 1.0
  epsilon: 0.0
controller:
  type: cascade
  thrust_law: modified-nonnegative
  gains:
    c11: 1
    c12: 2
initial_state:
  lambda_x: 1
  lambda_y: -1
simulation:
  duration: 0.5
  sample_period: 0.1
"""

MESSAGE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (?P<rest>.*)$")


def edited(old: str, new: str) -> str:
    assert BASE.count(old) == 1, old
    return BASE.replace(old, new)


def position(text: str, line_marker: str, token: str) -> tuple[int, int]:
    """1-based (line, column) of `token` on the first line containing `line_marker`."""
    for number, line in enumerate(text.splitlines(), start=1):
        at = line.find(line_marker)
        if at >= 0:
            col = line.find(token, at)
            assert col >= 0, (line, token)
            return number, col + 1
    raise AssertionError(f"no line contains {line_marker!r}")


class Outputs:
    """The -o / --summary targets of a run, either absent or pre-created with known content."""

    def __init__(self, directory: Path, precreate: bool):
        self.dir = directory
        self.csv = directory / "out.csv"
        self.json = directory / "out.json"
        self.precreate = precreate
        self.before: dict[Path, tuple[bytes, int, int]] = {}
        if precreate:
            self.csv.write_bytes(b"t,keep\n0,1\n")
            self.json.write_bytes(b'{"keep": true}\n')
            # an old mtime, so that any rewrite (even with the same bytes) would show
            for p in (self.csv, self.json):
                os.utime(p, ns=(1_000_000_000_000_000_000, 1_000_000_000_000_000_000))
                st = p.stat()
                self.before[p] = (p.read_bytes(), st.st_mtime_ns, st.st_ino)
        self.listing = sorted(os.listdir(directory))

    def args(self) -> list[str]:
        return ["-o", str(self.csv), "--summary", str(self.json)]

    def assert_untouched(self) -> None:
        assert sorted(os.listdir(self.dir)) == self.listing, "files appeared or vanished"
        if not self.precreate:
            assert not self.csv.exists() and not self.json.exists()
            return
        for p, (content, mtime, inode) in self.before.items():
            st = p.stat()
            assert p.read_bytes() == content, f"{p.name} was modified"
            assert st.st_mtime_ns == mtime, f"{p.name} was rewritten"
            assert st.st_ino == inode, f"{p.name} was replaced"


def check_error(result, file: str, key: str | None, where: list[tuple[int, int]] | None,
                words: tuple[str, ...] = ()) -> re.Match:
    """Exit status 2 and exactly one well-formed message line on stderr."""
    assert result.returncode == 2, (result.returncode, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    m = MESSAGE.match(lines[0])
    assert m, lines[0]
    assert m["file"] == file, lines[0]
    if where is not None:
        assert (int(m["line"]), int(m["col"])) in where, (lines[0], where)
    if key is not None:
        assert m["rest"].startswith(key + ": "), (lines[0], key)
        assert len(m["rest"]) > len(key) + 2, "empty message"
    for w in words:
        assert w in m["rest"], (lines[0], w)
    return m


# (id, scenario text, key, [(line, col)] of the offending node, words the message must contain)
def _cases():
    cases = []

    def add(case_id, text, key, where, words=()):
        cases.append(pytest.param(text, key, where, words, id=case_id))

    t = BASE + "bogus: 3\n"
    add("unknown-top-level-key", t, "bogus", [position(t, "bogus", "bogus")], ("unknown key",))
    t = edited("  thrust_law: modified-nonnegative\n",
               "  thrust_law: modified-nonnegative\n  thrustlaw: conventional\n")
    add("unknown-key-in-controller", t, "controller.thrustlaw",
        [position(t, "thrustlaw:", "thrustlaw")], ("unknown key", "thrust_law"))
    t = edited("    c12: 2\n", "    c12: 2\n    c13: 3\n")
    add("unknown-key-in-controller.gains", t, "controller.gains.c13", [position(t, "c13", "c13")],
        ("unknown key", "gains.c11"))
    t = edited("  gains:\n    c11: 1\n    c12: 2\n", "  gains: {c11: 1, c31: 2}\n")
    add("unknown-key-in-flow-gains", t, "controller.gains.c31", [position(t, "gains:", "c31")],
        ("unknown key",))
    t = edited("  lambda_x: 1\n", "  lambda_x: one\n")
    add("string-where-number", t, "initial_state.lambda_x", [position(t, "lambda_x", "one")],
        ("number", '"one"'))
    t = edited("    c11: 1\n", "    c11: fast\n")
    add("string-where-gain", t, "controller.gains.c11", [position(t, "c11", "fast")], ("number",))
    t = edited("  gains:\n    c11: 1\n    c12: 2\n", "  gains: [1, 2]\n")
    add("sequence-where-section", t, "controller.gains", [position(t, "gains:", "[")],
        ("sequence",))
    t = edited("  duration: 0.5\n", "")
    # the offending node is the simulation section that lacks the field: its key or its mapping
    add("missing-simulation.duration", t, "simulation.duration",
        [position(t, "simulation:", "simulation"), position(t, "sample_period", "sample_period")],
        ("missing",))
    t = edited("  type: pvtol\n", "")
    add("missing-model.type", t, "model.type",
        [position(t, "model:", "model"), position(t, "gravity", "gravity")], ("missing", "pvtol"))
    t = edited("  type: cascade\n", "  type: pid\n")
    add("unknown-controller-type", t, "controller.type", [position(t, "type: pid", "pid")],
        ('"pid"', "cascade"))
    t = edited("  type: pvtol\n", "  type: quadrotor\n")
    add("unknown-model-type", t, "model.type", [position(t, "quadrotor", "quadrotor")],
        ('"quadrotor"', "pvtol"))
    t = edited("  thrust_law: modified-nonnegative\n", "  thrust_law: magic\n")
    add("unknown-thrust-law", t, "controller.thrust_law", [position(t, "thrust_law", "magic")],
        ('"magic"', "conventional", "modified-nonnegative", "weighted"))
    t = edited("  lambda_y: -1\n", "  lambda_y: -1\n  theta: .nan\n")
    add("nan", t, "initial_state.theta", [position(t, "theta", ".nan")], ("finite",))
    t = edited("  duration: 0.5\n", "  duration: .inf\n")
    add("inf", t, "simulation.duration", [position(t, "duration", ".inf")], ("finite",))
    t = edited("    c12: 2\n", "    c12: -.inf\n")
    add("minus-inf", t, "controller.gains.c12", [position(t, "c12", "-.inf")], ("finite",))
    t = edited("  duration: 0.5\n", "  duration: -1\n")
    add("negative-duration", t, "simulation.duration", [position(t, "duration", "-1")],
        ("> 0", "-1"))
    t = edited("  sample_period: 0.1\n", "  sample_period: 0\n")
    add("zero-sample-period", t, "simulation.sample_period",
        [position(t, "sample_period: 0", "0")], ("> 0",))
    t = edited("  sample_period: 0.1\n", "  sample_period: 2\n")
    add("sample-period-beyond-duration", t, "simulation.sample_period",
        [position(t, "sample_period: 2", "2")], ("duration",))
    t = edited("    c11: 1\n", "    c11: 0\n")
    add("zero-gain", t, "controller.gains.c11", [position(t, "c11", "0")], ("> 0",))
    t = edited("  lambda_y: -1\n", "  lambda_y: -1\n  y: 2\n")
    add("mixed-cg-and-control-point", t, "initial_state.y",
        [position(t, "  y: 2", "y"), position(t, "  y: 2", "2")], ("CG", "control-point"))
    t = edited("  lambda_x: 1\n  lambda_y: -1\n", "  vx: 1\n  sigma_y: -1\n")
    add("mixed-velocity-keys", t, "initial_state.vx",
        [position(t, "  vx: 1", "vx"), position(t, "  vx: 1", "1")], ("CG", "control-point"))
    return cases


@pytest.mark.parametrize("precreate", [False, True], ids=["no-outputs", "existing-outputs"])
@pytest.mark.parametrize("text,key,where,words", _cases())
def test_bad_scenario(tmp_path, text, key, where, words, precreate):
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(text)
    out = Outputs(tmp_path, precreate)
    r = run_cli("run", scenario, *out.args())
    check_error(r, str(scenario), key, where, words)
    out.assert_untouched()


@pytest.mark.parametrize("precreate", [False, True], ids=["no-outputs", "existing-outputs"])
@pytest.mark.parametrize("text,lines", [
    pytest.param("model: {type: pvtol\ncontroller: {type: cascade}\ninitial_state: {}\n"
                 "simulation: {duration: 1}\n", (1, 2), id="unclosed-flow-map"),
    pytest.param("model:\n  type: pvtol\n controller:\n  type: cascade\n", (2, 3),
                 id="bad-indentation"),
    pytest.param("model: {type: pvtol}\ncontroller: {type: cascade}\ninitial_state: {lambda_x: 1\n"
                 "simulation: {duration: 1}\n", (3, 4), id="unclosed-flow-map-line-3"),
])
def test_yaml_syntax_error(tmp_path, text, lines, precreate):
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(text)
    out = Outputs(tmp_path, precreate)
    r = run_cli("run", scenario, *out.args())
    m = check_error(r, str(scenario), None, None, ("YAML syntax error",))
    assert int(m["line"]) in lines, r.stderr  # where the parser detects it: that line or the next
    assert int(m["col"]) >= 1
    out.assert_untouched()


def test_scenario_that_is_not_a_mapping(tmp_path):
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text("- 1\n- 2\n")
    out = Outputs(tmp_path, True)
    check_error(run_cli("run", scenario, *out.args()), str(scenario), None, [(1, 1)], ("mapping",))
    out.assert_untouched()


@pytest.mark.parametrize("precreate", [False, True], ids=["no-outputs", "existing-outputs"])
def test_nonexistent_scenario_file(tmp_path, precreate):
    missing = tmp_path / "no-such-scenario.yaml"
    out = Outputs(tmp_path, precreate)
    r = run_cli("run", missing, *out.args())
    check_error(r, str(missing), None, [(1, 1)], ("cannot open",))
    out.assert_untouched()


def _valid_scenario(tmp_path: Path) -> Path:
    p = tmp_path / "scenario.yaml"
    p.write_text(BASE)
    return p


SET_SOURCE = "<command line --set>"


@pytest.mark.parametrize("argument,key,words", [
    ("simulation.duration", "simulation.duration", ("key.path=value",)),   # no '='
    ("=3", "=3", ("key.path=value",)),                                     # no key
    ("controller..thrust_law=conventional", "controller..thrust_law", ("malformed",)),
    (".simulation.duration=1", ".simulation.duration", ("malformed",)),
    ("simulation.duration.=1", "simulation.duration.", ("malformed",)),
])
def test_malformed_set(tmp_path, argument, key, words):
    scenario = _valid_scenario(tmp_path)
    out = Outputs(tmp_path, True)
    r = run_cli("run", scenario, "--set", argument, *out.args())
    check_error(r, SET_SOURCE, key, [(1, 1)], words)
    out.assert_untouched()


@pytest.mark.parametrize("argument,key,words", [
    ("simulation.duration=abc", "simulation.duration", ('"abc"', "number")),
    ("simulation.duration=-2", "simulation.duration", ("> 0",)),
    ("simulation.sample_period=.nan", "simulation.sample_period", ("finite",)),
    ("controller.gains.c11=-1", "controller.gains.c11", ("> 0",)),
    ("controller.thrust_law=magic", "controller.thrust_law", ('"magic"',)),
    ("controller.type=pid", "controller.type", ('"pid"',)),
    ("controller.bogus=1", "controller.bogus", ("unknown key",)),
    ("simulation.duration=[1", "simulation.duration", ("YAML",)),
    ("model.type.x=1", "model.type.x", ("not a section",)),
    ("initial_state.x=0.5", "initial_state.x", ("CG",)),  # mixes with the file's lambda_x, lambda_y
])
def test_set_with_a_bad_value_names_the_key(tmp_path, argument, key, words):
    scenario = _valid_scenario(tmp_path)
    out = Outputs(tmp_path, True)
    r = run_cli("run", scenario, "--set", argument, *out.args())
    check_error(r, SET_SOURCE, key, [(1, 1)], words)
    out.assert_untouched()


def test_bad_set_after_a_good_one(tmp_path):
    scenario = _valid_scenario(tmp_path)
    out = Outputs(tmp_path, True)
    r = run_cli("run", scenario, "--set", "simulation.duration=1", "--set", "controller.gains.d2=0",
                *out.args())
    check_error(r, SET_SOURCE, "controller.gains.d2", [(1, 1)], ("> 0",))
    out.assert_untouched()


@pytest.mark.parametrize("args", [
    ["run", "{scenario}", "--frobnicate"],
    ["run", "{scenario}", "-x", "1"],
    ["run"],                    # the scenario argument is required
    ["frobnicate"],             # unknown subcommand
    [],                         # a subcommand is required
])
def test_bad_command_line(tmp_path, args):
    scenario = _valid_scenario(tmp_path)
    out = Outputs(tmp_path, True)
    argv = [a.format(scenario=scenario) for a in args]
    r = run_cli(*argv, *(out.args() if argv[:1] == ["run"] and len(argv) > 1 else []))
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert r.stderr.strip(), "no message"
    if "--frobnicate" in argv:
        assert "--frobnicate" in r.stderr
    out.assert_untouched()


@pytest.mark.parametrize("which", ["summary", "csv"])
def test_unwritable_output_writes_nothing(tmp_path, which):
    """An output target in a directory that does not exist is bad input: exit 2, and the other,
    writable target is not written either (it is checked before the run, not after the first file
    has been renamed into place)."""
    scenario = _valid_scenario(tmp_path)
    out = Outputs(tmp_path, True)
    bad = tmp_path / "no-such-directory" / "x.out"
    args = (["-o", str(out.csv), "--summary", str(bad)] if which == "summary"
            else ["-o", str(bad), "--summary", str(out.json)])
    r = run_cli("run", scenario, *args)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert str(bad) in r.stderr
    out.assert_untouched()


def test_output_that_is_a_directory_writes_nothing(tmp_path):
    scenario = _valid_scenario(tmp_path)
    out = Outputs(tmp_path, True)
    (tmp_path / "adir").mkdir()
    out.listing = sorted(os.listdir(tmp_path))
    r = run_cli("run", scenario, "-o", str(out.csv), "--summary", str(tmp_path / "adir"))
    assert r.returncode == 2, (r.returncode, r.stderr)
    out.assert_untouched()
    assert os.listdir(tmp_path / "adir") == []
