"""simulate(): the same scenario, registry and runner as `vtolkit run`, to the last digit."""

import json
import pathlib
import pickle
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
import yaml

import vtolkit

THESIS = sorted((pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "thesis").glob("*.yaml"))

# (scenario stem, CLI --set arguments): every part of the pipeline and both integrators.
CASES = [(p.stem, ()) for p in THESIS] + [
    ("fig3_6", ("controller.thrust_law=conventional",)),
    ("fig3_6", ("controller.thrust_law=weighted", "controller.weight_ratio=0.5")),
    ("fig3_4", ("controller.virtual_control=saturated", "controller.b0=0.4")),
    ("fig3_4", ("controller.virtual_control=dynamic", "initial_state.lambda_x=-1.285",
                "initial_state.lambda_y=1.285")),
    ("fig3_4", ("model.epsilon=0.2", "simulation.integrator=rk4", "simulation.fixed_step=0.005")),
    ("fig3_4", ("simulation.control_rate=50", "simulation.duration=3")),
]


def read_cli_csv(path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return header, data


def sets_as_kwargs(sets):
    """CLI --set strings -> simulate() keyword overrides (values given as YAML text, like the CLI)."""
    return dict(s.split("=", 1) for s in sets)


@pytest.mark.parametrize("stem,sets", CASES, ids=[f"{s}{'+' + '+'.join(o) if o else ''}" for s, o in CASES])
def test_agrees_with_the_cli_to_the_last_digit(stem, sets, run_cli, source_dir):
    scenario = source_dir / "scenarios" / "thesis" / f"{stem}.yaml"
    proc, csv, summary = run_cli(scenario, *sets)
    if proc.returncode == 2:  # a scenario this build rejects: the same rejection
        with pytest.raises(vtolkit.ScenarioError) as info:
            vtolkit.simulate(str(scenario), **sets_as_kwargs(sets))
        assert str(info.value) == proc.stderr.strip()
        return
    assert proc.returncode in (0, 3), proc.stderr
    r = vtolkit.simulate(str(scenario), **sets_as_kwargs(sets))
    assert (proc.returncode == 0) == r.ok

    header, data = read_cli_csv(csv)
    assert list(r.columns) == header
    assert r.data.shape == data.shape
    for j, name in enumerate(header):  # every column, exactly (shortest round-trip formatting)
        np.testing.assert_array_equal(r[name], data[:, j], err_msg=name)
    assert r.to_csv() == csv.read_text()
    assert r.summary_json() == summary.read_text()
    cli = json.loads(summary.read_text())
    assert r.metrics == cli["metrics"]
    assert r.metadata == {k: v for k, v in cli.items() if k != "metrics"}


def test_result_object(fig3_6):
    r = vtolkit.simulate(fig3_6)
    assert r.ok and r.status == "ok" and r.t_end == 10.0
    assert r.t[0] == 0.0 and r.t[-1] == 10.0 and r.rows == 1001
    assert r["u2"].shape == (1001,) and "u2" in r and "nope" not in r
    assert r.data.shape == (1001, len(r.columns))
    assert not r.data.flags.writeable and not r["u1"].flags.writeable
    copy = r.as_dict()
    copy["u1"][0] = 42.0  # copies are writable, the result is untouched
    assert r["u1"][0] == 0.0
    with pytest.raises(KeyError, match="no column 'nope'"):
        r["nope"]
    assert r.name == "fig3_6" and r.source == str(fig3_6)
    assert r.metadata["integrator"]["method"] == "dopri5"
    assert r.metadata["integrator"]["steps"] > 0 and r.metadata["integrator"]["rhs_evaluations"] > 0
    assert "thrust_law: modified-nonnegative" in r.resolved_yaml
    assert r.config["controller"]["gains"]["c12"] == 2.0
    assert set(r.metrics) >= {"cost_mu", "cost_u1", "cost_u2", "cost_total", "settle_time"}
    assert "fig3_6" in repr(r)


def test_files_written_like_the_cli(fig3_6, run_cli, tmp_path):
    proc, csv, summary = run_cli(fig3_6)
    r = vtolkit.simulate(fig3_6)
    r.to_csv(tmp_path / "py.csv")
    r.write_summary(tmp_path / "py.json")
    assert (tmp_path / "py.csv").read_bytes() == csv.read_bytes()
    assert (tmp_path / "py.json").read_bytes() == summary.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


def test_path_string_and_dict_forms_are_identical(fig3_6):
    text = fig3_6.read_text()
    forms = {
        "path": vtolkit.simulate(fig3_6),
        "str path": vtolkit.simulate(str(fig3_6)),
        "yaml string": vtolkit.simulate(text),
        "dict": vtolkit.simulate(yaml.safe_load(text)),
    }
    ref = forms["path"]
    for name, r in forms.items():
        assert r.columns == ref.columns, name
        np.testing.assert_array_equal(r.data, ref.data, err_msg=name)
        assert r.metrics == ref.metrics, name
        assert r.metadata["integrator"] == ref.metadata["integrator"], name
        assert r.config["controller"] == ref.config["controller"], name
    assert forms["yaml string"].source == "<string>"
    assert forms["dict"].source == "<dict>"


def test_dict_with_numpy_values():
    s = {"model": {"type": "pvtol", "epsilon": np.float64(0.0)},
         "controller": {"type": "cascade", "gains": {"c11": np.int64(1)}},
         "initial_state": {"lambda_x": np.float32(0.5), "theta": np.pi},
         "simulation": {"duration": 2}}
    r = vtolkit.simulate(s)
    assert r.ok and r["lambda_x"][0] == 0.5 and r["theta"][0] == np.pi


def test_overrides_dotted_and_nested_agree(fig3_6):
    dotted = vtolkit.simulate(fig3_6, **{"controller.thrust_law": "conventional",
                                         "simulation.duration": 4})
    nested = vtolkit.simulate(fig3_6, controller={"thrust_law": "conventional"},
                              simulation={"duration": 4.0})
    as_text = vtolkit.simulate(fig3_6, **{"controller.thrust_law": "conventional",
                                          "simulation.duration": "4"})
    for r in (nested, as_text):
        np.testing.assert_array_equal(r.data, dotted.data)
        assert r.metrics == dotted.metrics
    assert dotted.t[-1] == 4.0
    assert dotted.config["controller"]["thrust_law"] == "conventional"
    base = vtolkit.simulate(fig3_6, simulation={"duration": 4})
    assert base.metrics["cost_u1"] != dotted.metrics["cost_u1"]
    # at t = 0 the conventional law demands u1 = k1 > 0 of the inverted vehicle, the modified 0
    assert dotted["u1"][0] == dotted["k1"][0] > 0 and base["u1"][0] == 0.0


def test_override_values_become_yaml(fig3_6):
    r = vtolkit.simulate(fig3_6, simulation={"duration": 1, "locate_events": False,
                                             "rtol": 1e-7, "max_steps": 100000})
    sim = r.config["simulation"]
    assert sim["locate_events"] is False and sim["rtol"] == 1e-7 and sim["max_steps"] == 100000
    assert r.metadata["integrator"]["locate_events"] is False


def test_a_failed_run_is_a_result_not_an_exception(fig3_6):
    r = vtolkit.simulate(fig3_6, simulation={"max_steps": 5})
    assert r.status == "max_steps" and not r.ok
    assert r.t_end < 10 and r.rows >= 1


@pytest.mark.parametrize("content,sets,key", [
    ("model: {type: pvtol}\ncontroller: {type: cascade, thrust_lw: conventional}\n"
     "initial_state: {}\nsimulation: {duration: 1}\n", (), "controller.thrust_lw"),
    ("model: {type: pvtol, gravity: -1}\ncontroller: {type: cascade}\n"
     "initial_state: {}\nsimulation: {duration: 1}\n", (), "model.gravity"),
    ("model: {type: pvtol}\ncontroller: {type: cascade}\ninitial_state: {x: 1, lambda_y: 2}\n"
     "simulation: {duration: 1}\n", (), "initial_state.x"),
    ("model: {type: pvtol}\ncontroller: {type: cascade}\ninitial_state: {}\n"
     "simulation: {duration: 1, sample_period: 2}\n", (), "simulation.sample_period"),
    ("model: {type: pvtol\ncontroller: [\n", (), ""),
    (None, ("controller.thrust_law=bogus",), "controller.thrust_law"),
    (None, ("simulation.duration=abc",), "simulation.duration"),
    (None, ("model.gravity.x=1",), "model.gravity.x"),
])
def test_errors_carry_the_cli_message(content, sets, key, tmp_path, run_cli, fig3_6):
    scenario = fig3_6
    if content is not None:
        scenario = tmp_path / "bad.yaml"
        scenario.write_text(content)
    proc, csv, summary = run_cli(scenario, *sets)
    assert proc.returncode == 2
    assert not csv.exists() and not summary.exists()
    cli_message = proc.stderr.strip()
    with pytest.raises(vtolkit.ScenarioError) as info:
        vtolkit.simulate(str(scenario), **sets_as_kwargs(sets))
    e = info.value
    assert isinstance(e, ValueError)
    assert str(e) == cli_message
    assert e.key == key
    assert cli_message.startswith(f"{e.file}:{e.line}:{e.column}: ")
    assert cli_message.endswith(e.message)
    clone = pickle.loads(pickle.dumps(e))
    assert (str(clone), clone.file, clone.line, clone.column, clone.key, clone.message) == \
        (str(e), e.file, e.line, e.column, e.key, e.message)


def test_missing_file_and_string_errors(tmp_path, run_cli):
    missing = tmp_path / "missing.yaml"
    proc, _, _ = run_cli(missing)
    with pytest.raises(vtolkit.ScenarioError) as info:
        vtolkit.simulate(missing)
    assert str(info.value) == proc.stderr.strip()
    assert info.value.file == str(missing) and info.value.line == 1

    text = ("model: {type: pvtol}\ncontroller:\n  type: cascade\n  virtual_control: curved\n"
            "initial_state: {}\nsimulation: {duration: 1}\n")
    with pytest.raises(vtolkit.ScenarioError) as info:
        vtolkit.simulate(text)
    e = info.value
    assert (e.file, e.line, e.column, e.key) == ("<string>", 4, 20, "controller.virtual_control")
    assert 'unknown value "curved"' in e.message
    bad = yaml.safe_load(text)
    with pytest.raises(vtolkit.ScenarioError) as info:
        vtolkit.simulate(bad)
    assert info.value.file == "<dict>" and info.value.key == "controller.virtual_control"


def test_bad_arguments():
    with pytest.raises(TypeError, match="scenario"):
        vtolkit.simulate(42)
    with pytest.raises(vtolkit.ScenarioError, match="malformed key path"):
        vtolkit.simulate("x.yaml", **{"a=b": 1})
    with pytest.raises(vtolkit.ScenarioError, match="malformed key path"):
        vtolkit.simulate("x.yaml", **{"controller..thrust_law": 1})


def test_threads_run_in_parallel_and_agree(fig3_6):
    """The GIL is released while C++ runs: another Python thread keeps running meanwhile, and
    results from a thread pool are identical to serial ones."""
    long_run = {"simulation": {"integrator": "rk4", "fixed_step": 1e-3, "duration": 600,
                               "sample_period": 1}}
    done = threading.Event()
    timing = {}

    def work():
        t0 = time.perf_counter()
        vtolkit.simulate(fig3_6, **long_run)
        timing["run"] = time.perf_counter() - t0
        done.set()

    worker = threading.Thread(target=work)
    last = time.perf_counter()
    worker.start()
    longest_gap = 0.0
    while not done.is_set():  # the main thread must not stall for the whole run
        now = time.perf_counter()
        longest_gap = max(longest_gap, now - last)
        last = now
    worker.join()
    assert timing["run"] > 0.05
    assert longest_gap < 0.5 * timing["run"], (longest_gap, timing["run"])

    laws = ["conventional", "modified", "modified-nonnegative", "weighted"] * 2
    serial = [vtolkit.simulate(fig3_6, controller={"thrust_law": law}) for law in laws]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda law: vtolkit.simulate(fig3_6, controller={"thrust_law": law}), laws))
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a.data, b.data)
        assert a.metrics == b.metrics
