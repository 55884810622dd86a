"""Happy paths of the CLI: `vtolkit list` documents what the parser accepts, `run` writes the CSV
and JSON it promises, the two initial-state coordinate sets describe the same run, --set
overrides act, and a run that fails numerically exits 3 with a time and finite output."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from cli_support import SCENARIOS, csv_header, read_csv, read_json, run_cli

REQUIRED_COLUMNS = ["t", "lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega", "u1", "u2",
                    "k1", "k2", "zeta1", "psi_norm", "x", "vx", "y", "vy"]


def list_output() -> str:
    r = run_cli("list")
    assert r.returncode == 0, r.stderr
    return r.stdout


def component_lines(text: str):
    """(component, parameter line) pairs of `vtolkit list`: headers read "section", "section: type
    NAME (model.type ...)" or "section: model.type M1 | M2"; parameters are indented 4 spaces. The
    component is (section, the type name, else the models it applies to, else "")."""
    current = None
    for line in text.splitlines():
        if line and not line.startswith((" ", "CSV", "Scenario")):
            section, _, rest = line.partition(":")
            rest = rest.strip()
            name = rest.split()[1] if rest.startswith("type ") else rest.removeprefix("model.type ")
            current = (section.strip(), name)
            yield current, None
        elif line.startswith("    ") and not line.startswith("     ") and current is not None:
            yield current, line


def listed_components(text: str) -> dict[tuple[str, str], set[str]]:
    """{(section, component): parameter keys} from `vtolkit list`."""
    components: dict[tuple[str, str], set[str]] = {}
    for current, line in component_lines(text):
        keys = components.setdefault(current, set())
        if line is not None:
            keys.add(line.split()[0])
    return components


def plant_restricted_keys(text: str) -> dict[tuple[str, str], dict[str, set[str]]]:
    """{(section, component): {key: model types}} for the parameters `vtolkit list` marks
    "(model.type M1 | M2 only)": the keys that apply to some of the component's models only."""
    out: dict[tuple[str, str], dict[str, set[str]]] = {}
    for current, line in component_lines(text):
        m = re.search(r"\(model\.type ([^()]*) only\)$", line or "")
        if m:
            out.setdefault(current, {})[line.split()[0]] = {x.strip() for x in m.group(1).split("|")}
    return out


def listed_keys(text: str) -> dict[str, set[str]]:
    """{section: parameter keys of all its components} from `vtolkit list`."""
    sections: dict[str, set[str]] = {}
    for (section, _), keys in listed_components(text).items():
        sections.setdefault(section, set()).update(keys)
    return sections


PVTOL_SCENARIO = {"model": "{type: pvtol}", "controller": "{type: cascade}", "initial_state": "{}",
                  "simulation": "{duration: 1}"}
VTOL6_SCENARIO = {"model": "{type: vtol6}", "controller": "{type: feedback-linearisation}",
                  "initial_state": "{}", "simulation": "{duration: 1}"}


def accepted_keys(tmp_path, section: str, body: str, base=None) -> set[str]:
    """The keys the parser accepts in `section`, from its own "unknown key ... expected one of"
    message (validation and documentation come from the same registry; this checks they agree)."""
    scenario = dict(base or PVTOL_SCENARIO)
    scenario[section] = body
    p = tmp_path / f"{section}.yaml"
    p.write_text("".join(f"{k}: {v}\n" for k, v in scenario.items()))
    r = run_cli("run", p)
    assert r.returncode == 2, r.stderr
    m = re.search(r"expected one of: (.*)$", r.stderr.strip())
    assert m, r.stderr
    return {k.strip() for k in m.group(1).split(",")}


def test_list_documents_every_key_the_parser_accepts(tmp_path):
    text = list_output()
    listed = listed_keys(text)
    components = listed_components(text)
    restricted = plant_restricted_keys(text)
    for section, component, body, base in [
            ("model", "pvtol", "{type: pvtol, zzz: 1}", PVTOL_SCENARIO),
            ("controller", "cascade", "{type: cascade, zzz: 1}", PVTOL_SCENARIO),
            ("initial_state", "pvtol", "{zzz: 1}", PVTOL_SCENARIO),
            ("simulation", "", "{duration: 1, zzz: 1}", PVTOL_SCENARIO),
            ("model", "vtol6", "{type: vtol6, zzz: 1}", VTOL6_SCENARIO),
            ("model", "symmetric-vtol", "{type: symmetric-vtol, zzz: 1}", VTOL6_SCENARIO),
            ("controller", "feedback-linearisation", "{type: feedback-linearisation, zzz: 1}",
             VTOL6_SCENARIO),
            ("initial_state", "vtol6 | symmetric-vtol", "{zzz: 1}", VTOL6_SCENARIO)]:
        accepted = accepted_keys(tmp_path, section, body, base)
        model = re.search(r"type: ([a-z0-9-]+)", base["model"]).group(1)
        only = restricted.get((section, component), {})
        # the keys listed for this model (a key marked "model.type X only" is refused elsewhere)
        documented = {k for k in components[(section, component)] if k not in only or model in only[k]}
        assert accepted, section
        assert accepted <= documented, (section, component, accepted - documented)
        assert documented <= accepted | {"type"}, (section, component, documented - accepted)
    # the keys the thesis's simulations need (§3.3.5, §3.4.2), whatever else is added
    must = {
        "model": {"gravity", "epsilon"},
        "controller": {"thrust_law", "weight_ratio", "virtual_control", "gains.c11", "gains.c12",
                       "gains.c21", "gains.c22", "gains.d1", "gains.d2", "epsilon", "gravity"},
        "initial_state": {"lambda_x", "sigma_x", "lambda_y", "sigma_y", "x", "vx", "y", "vy",
                          "theta", "omega"},
        "simulation": {"duration", "sample_period", "integrator", "rtol", "atol", "initial_step",
                       "max_step", "fixed_step", "control_rate", "max_steps",
                       "divergence_threshold", "settle_tolerance"},
    }
    for section, keys in must.items():
        assert keys <= listed[section], (section, keys - listed[section])
    for law in ["conventional", "modified", "modified-nonnegative", "weighted",
                "weighted-nonnegative"]:
        assert law in text
    # the CSV columns it announces are the ones a run writes
    lines = text.strip().splitlines()
    announced = (announced_columns(lines, "CSV columns of every run on it", "model: type pvtol")
                 + announced_columns(lines, "diagnostic columns on pvtol",
                                     "controller: type cascade (model.type pvtol | symmetric-vtol)"))
    assert set(REQUIRED_COLUMNS) <= set(announced)


def test_list_mentions_every_key_of_the_thesis_scenarios():
    import yaml
    listed = listed_keys(list_output())

    def flat(d, prefix=""):
        for k, v in d.items():
            if isinstance(v, dict):
                yield from flat(v, prefix + k + ".")
            else:
                yield prefix + k

    for f in sorted(SCENARIOS.glob("fig3_*.yaml")):
        doc = yaml.safe_load(f.read_text())
        for section in ["model", "controller", "initial_state", "simulation"]:
            for key in flat(doc[section]):
                if key != "type":
                    assert key in listed[section], (f.name, section, key)


def test_run_writes_csv_and_summary(tmp_path):
    csv_path, json_path = tmp_path / "a.csv", tmp_path / "a.json"
    r = run_cli("run", SCENARIOS / "fig3_6.yaml", "-o", csv_path, "--summary", json_path, "-q")
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""  # -q
    header = csv_header(csv_path)
    assert set(REQUIRED_COLUMNS) <= set(header), set(REQUIRED_COLUMNS) - set(header)
    assert len(header) == len(set(header))
    d = read_csv(csv_path)
    # sample_period 0.01 over 10 s: 1001 samples t_k = k/100 (k integer, no accumulation)
    assert len(d["t"]) == 1001
    np.testing.assert_allclose(d["t"], np.arange(1001) / 100, rtol=0, atol=1e-12)
    for name, v in d.items():
        assert np.all(np.isfinite(v)), name
    # the scenario's initial state, exactly (eps = 0: CG and control point coincide)
    assert (d["lambda_x"][0], d["lambda_y"][0], d["theta"][0]) == (0.0, -1.0, math.pi)
    np.testing.assert_array_equal(d["x"], d["lambda_x"])
    np.testing.assert_array_equal(d["y"], d["lambda_y"])
    s = read_json(json_path)
    assert s["status"] == "ok" and s["t_end"] == 10.0
    for k in ["cost_mu", "cost_u1", "cost_u2", "peak_mu", "initial_u1", "turns"]:
        assert isinstance(s["metrics"][k], float), k
    assert s["metrics"]["initial_u1"] == 0.0  # (3.62) at theta = pi
    # the same run without -q prints its summary to stdout
    r2 = run_cli("run", SCENARIOS / "fig3_6.yaml")
    assert r2.returncode == 0 and "status ok" in r2.stdout


def test_cg_and_control_point_initial_states_give_the_same_run(tmp_path):
    """eps = 0.2: the control point is lambda = (x - eps sin th, y + eps cos th),
    sigma = (vx - eps w cos th, vy - eps w sin th) (docs/thesis-errata.md#2.25, corrected (2.25)); the same vehicle
    given either way is the same run."""
    eps, lx, sx, ly, sy, th, w = 0.2, 0.5, 0.1, -0.3, 0.2, 0.7, -0.4
    x, vx = lx + eps * math.sin(th), sx + eps * w * math.cos(th)
    y, vy = ly - eps * math.cos(th), sy + eps * w * math.sin(th)
    common = ("model: {type: pvtol, epsilon: 0.2}\n"
              "controller: {type: cascade, thrust_law: conventional}\n"
              "simulation: {duration: 5, sample_period: 0.05}\n")
    cp = tmp_path / "cp.yaml"
    cp.write_text(common + f"initial_state: {{lambda_x: {lx!r}, sigma_x: {sx!r}, lambda_y: {ly!r}, "
                           f"sigma_y: {sy!r}, theta: {th!r}, omega: {w!r}}}\n")
    cg = tmp_path / "cg.yaml"
    cg.write_text(common + f"initial_state: {{x: {x!r}, vx: {vx!r}, y: {y!r}, vy: {vy!r}, "
                           f"theta: {th!r}, omega: {w!r}}}\n")
    for p in (cp, cg):
        r = run_cli("run", p, "-o", p.with_suffix(".csv"), "-q")
        assert r.returncode == 0, r.stderr
    a, b = read_csv(cp.with_suffix(".csv")), read_csv(cg.with_suffix(".csv"))
    assert a.keys() == b.keys()
    for name in a:  # the inputs differ by rounding of the conversion only
        np.testing.assert_allclose(a[name], b[name], rtol=0,
                                   atol=1e-9 * (1 + np.abs(a[name]).max()), err_msg=name)
    # both coordinate sets in the CSV, related by the transform
    np.testing.assert_allclose(a["x"], a["lambda_x"] + eps * np.sin(a["theta"]), atol=1e-12)
    np.testing.assert_allclose(a["y"], a["lambda_y"] - eps * np.cos(a["theta"]), atol=1e-12)
    w, th_ = a["omega"], a["theta"]
    np.testing.assert_allclose(a["vx"], a["sigma_x"] + eps * w * np.cos(th_), atol=1e-12)
    np.testing.assert_allclose(a["vy"], a["sigma_y"] + eps * w * np.sin(th_), atol=1e-12)
    assert (a["x"][0], a["vx"][0]) != (a["lambda_x"][0], a["sigma_x"][0])  # eps really acts


def test_set_overrides(tmp_path):
    base = SCENARIOS / "fig3_6.yaml"
    j0, j1 = tmp_path / "0.json", tmp_path / "1.json"
    assert run_cli("run", base, "--summary", j0, "-q").returncode == 0
    r = run_cli("run", base, "--summary", j1, "-q", "--set", "controller.thrust_law=conventional")
    assert r.returncode == 0, r.stderr
    s0, s1 = read_json(j0), read_json(j1)
    # (3.19)/(3.23): the conventional law demands k1 = 2 at t = 0; (3.62) gives 0
    assert s0["metrics"]["initial_u1"] == 0.0 and s1["metrics"]["initial_u1"] == 2.0
    assert "thrust_law: conventional" in s1["scenario"]["resolved"]
    # several overrides, a nested key that the file does not have, and a new value for a number
    c = tmp_path / "c.csv"
    r = run_cli("run", base, "-o", c, "-q", "--set", "simulation.duration=2",
                "--set", "simulation.sample_period=0.5", "--set", "initial_state.lambda_x=0.25",
                "--set", "controller.gains.c11=3")
    assert r.returncode == 0, r.stderr
    d = read_csv(c)
    np.testing.assert_array_equal(d["t"], [0, 0.5, 1, 1.5, 2])
    assert d["lambda_x"][0] == 0.25
    # a_dx = -c11 lambda_x - c12 sigma_x = -3 * 0.25 at t = 0
    assert d["ad_x"][0] == pytest.approx(-0.75, abs=1e-15)
    # the later of two overrides of one key wins
    r = run_cli("run", base, "-o", c, "-q", "--set", "simulation.duration=2",
                "--set", "simulation.duration=1")
    assert r.returncode == 0 and read_csv(c)["t"][-1] == 1.0


def test_diverging_run_exits_3_with_a_time_and_finite_output(tmp_path):
    """Gains with poles at -100 (c11 = 10^4, c12 = 200, ...) and fixed-step RK4 at h = 0.1:
    h*lambda = -10 lies outside RK4's stability interval (about -2.79), so the discrete loop
    blows up within a few steps."""
    p = tmp_path / "diverge.yaml"
    p.write_text("model: {type: pvtol}\n"
                 "controller: {type: cascade, thrust_law: conventional,"
                 " gains: {c11: 10000, c12: 200, c21: 10000, c22: 200, d1: 10000, d2: 200}}\n"
                 "initial_state: {lambda_x: 1, lambda_y: -1, theta: 1}\n"
                 "simulation: {duration: 5, integrator: rk4, fixed_step: 0.1}\n")
    c, j = tmp_path / "d.csv", tmp_path / "d.json"
    r = run_cli("run", p, "-o", c, "--summary", j, "-q")
    assert r.returncode == 3, (r.returncode, r.stderr)
    m = re.search(r"simulation (diverged|singular) at t = ([0-9.eE+-]+) s", r.stderr)
    assert m, r.stderr
    t_fail = float(m.group(2))
    assert 0 < t_fail < 5
    s = read_json(j)
    assert s["status"] == m.group(1)
    assert s["t_end"] == pytest.approx(t_fail, rel=1e-6)
    d = read_csv(c)
    assert len(d["t"]) >= 1
    for name, v in d.items():
        assert np.all(np.isfinite(v)), name
    assert d["t"][-1] <= s["t_end"] + 1e-12  # the CSV holds the run up to the failure
    text = c.read_text().lower()
    assert "nan" not in text and "inf" not in text


def test_singular_start_exits_3_at_time_zero(tmp_path):
    """lambda_y = 1 at rest: a_d = (0, -c21 * 1) = (0, -g), so F = a_d - g_vec = 0 and k1 = 0:
    the inversion (3.19)-(3.20) is singular at t = 0."""
    p = tmp_path / "singular.yaml"
    p.write_text("model: {type: pvtol}\ncontroller: {type: cascade}\ninitial_state: {lambda_y: 1}\n"
                 "simulation: {duration: 1}\n")
    c, j = tmp_path / "s.csv", tmp_path / "s.json"
    r = run_cli("run", p, "-o", c, "--summary", j, "-q")
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert re.search(r"simulation singular at t = 0 s", r.stderr), r.stderr
    s = read_json(j)
    assert s["status"] == "singular" and s["t_end"] == 0.0
    assert set(REQUIRED_COLUMNS) <= set(csv_header(c))
    for name, v in read_csv(c).items():
        assert np.all(np.isfinite(v)), name


def announced_columns(lines, header_start, after):
    """The comma-separated line below the first line starting with `header_start` that follows
    the line `after` in `vtolkit list`."""
    i = lines.index(after)
    j = next(k for k in range(i, len(lines)) if lines[k].strip().startswith(header_start))
    return lines[j + 1].strip().split(",")


def test_6dof_run_writes_the_columns_list_announces(tmp_path):
    lines = list_output().strip().splitlines()
    # the plant's columns (listed with the model), then the controller's (listed with it)
    announced = (announced_columns(lines, "CSV columns of every run on it", "model: type vtol6")
                 + announced_columns(lines, "diagnostic columns on vtol6",
                                     "controller: type feedback-linearisation (model.type pvtol | vtol6 | symmetric-vtol)"))
    csv_path = tmp_path / "fig2_7.csv"
    r = run_cli("run", SCENARIOS / "fig2_7.yaml", "-o", csv_path, "-q")
    assert r.returncode == 0, r.stderr
    assert csv_header(csv_path) == announced
    data = read_csv(csv_path)
    # Fig. 2.7: the CG converges on the linear response while the thrust goes negative
    assert min(data["T_z"]) < 0
    assert max(data["tilt"]) > 2.0
    assert np.all(np.abs(data["qw"] ** 2 + data["qx"] ** 2 + data["qy"] ** 2 + data["qz"] ** 2 - 1) < 1e-12)
