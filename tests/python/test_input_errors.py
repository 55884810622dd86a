"""Issue 20, item 6 from Python: malformed YAML that yaml-cpp itself cannot convert (a non-scalar
mapping key; also a duplicate key) raises vtolkit.ScenarioError with the CLI's exact message and
position -- it used to escape as RuntimeError ("yaml-cpp: ... bad conversion")."""

import subprocess

import pytest

import vtolkit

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


@pytest.mark.parametrize("text,line,col", [
    ("? [a, b]\n: 1\n" + SCENARIO, 1, 3),
    (SCENARIO.replace("  gravity: 1.0\n", "  {x: 1}: 2\n"), 3, 3),
    (SCENARIO.replace("  gravity: 1.0\n", "  gravity: 1.0\n  gravity: 2.0\n"), 4, 3),
], ids=["sequence-key", "mapping-key", "duplicate-key"])
def test_malformed_keys_raise_scenario_error_with_the_cli_message(tmp_path, vtolkit_bin, text, line, col):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    cli = subprocess.run([vtolkit_bin, "run", str(path)], capture_output=True, text=True)
    assert cli.returncode == 2
    with pytest.raises(vtolkit.ScenarioError) as info:
        vtolkit.simulate(str(path))
    e = info.value
    assert str(e) == cli.stderr.strip()
    assert (e.file, e.line, e.column) == (str(path), line, col)
