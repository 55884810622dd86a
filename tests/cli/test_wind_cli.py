"""Wind from the command line (docs/wind.md): scenarios/realism/turbulence.yaml runs, its wind
columns carry the mean wind, the turbulence and the 1-cosine gust (the gust against its formula,
written out here, with the turbulence off), the run replays byte for byte, and bad wind keys exit 2
naming file, line and key. A few seconds of CPU in all."""

from __future__ import annotations

import math
import re

import numpy as np

from cli_support import REPO, read_csv, run_cli

SCENARIO = REPO / "scenarios" / "realism" / "turbulence.yaml"


def test_turbulence_scenario_runs_and_replays(tmp_path):
    outs = []
    for i in range(2):
        out = tmp_path / f"run{i}.csv"
        r = run_cli("run", SCENARIO, "-o", out, "--set", "simulation.duration=4", timeout=120)
        assert r.returncode == 0, r.stderr
        outs.append(out)
    assert outs[0].read_bytes() == outs[1].read_bytes()
    c = read_csv(outs[0])
    assert np.all(np.isfinite(c["x"]))
    # the wind: the 6 m/s mean along x with moderate turbulence (sigma_u about 2.9 m/s at 10 m) about it
    wx, wz = c["wind_x"], c["wind_z"]
    assert 0 < abs(wx - 6).max() < 15 and np.std(wz) > 0.05
    # the airspeed column is evaluated in that wind
    air = np.sqrt((c["vx"] - wx) ** 2 + (c["vy"] - c["wind_y"]) ** 2 + (c["vz"] - wz) ** 2)
    assert np.allclose(air, c["airspeed"], rtol=1e-9, atol=1e-9)
    # another seed, another realisation
    other = tmp_path / "other.csv"
    r = run_cli("run", SCENARIO, "-o", other, "--set", "simulation.duration=4", "--set", "sensors.seed=2",
                timeout=120)
    assert r.returncode == 0, r.stderr
    assert not np.array_equal(read_csv(other)["wind_x"], wx)


def test_gust_column_follows_the_1_cosine(tmp_path):
    out = tmp_path / "gust.csv"
    r = run_cli("run", SCENARIO, "-o", out, "--set", "model.aero.turbulence.w20=0", timeout=120)
    assert r.returncode == 0, r.stderr
    c = read_csv(out)
    t = c["t"]
    tau = (t - 5.0) / 1.0  # the pulse: 3/2 (1 - cos(pi tau)) for 0 <= tau <= 2, start 5 s, rise 1 s
    expected = np.where((tau > 0) & (tau < 2), 1.5 * (1 - np.cos(math.pi * tau)), 0.0)
    assert np.allclose(c["wind_y"], expected, atol=1e-12)
    assert np.allclose(c["wind_x"], 6.0) and np.allclose(c["wind_z"], 0.0)
    assert abs(c["wind_y"].max() - 3.0) < 1e-9  # the peak at t = 6 s is a sample
    # the vehicle is pushed along the gust and comes back
    i6 = int(np.argmin(abs(t - 7.0)))
    assert c["y"][i6] > 1e-3 and abs(c["y"][-1]) < c["y"][i6]


MESSAGE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<key>[\w.]+): (?P<msg>.+)$")


def test_bad_wind_keys_exit_2_with_file_line_and_key(tmp_path):
    model = ("model:\n  type: symmetric-vtol\n  mass: 2.0\n  inertia: {xx: 0.05, zz: 0.03}\n"
             "  eccentricity: 0.2\n  aero: {type: first-order, %s}\n")
    rest = ("controller: {type: feedback-linearisation, yaw: damp, target: {x: 0, y: 0, z: 0}}\n"
            "initial_state: {x: 0, y: 0, z: 0}\nsimulation: {duration: %s}\n")
    cases = [
        ("gust: {x: 1, rise_time: 0}", "1", "model.aero.gust.rise_time"),
        ("gust: {x: 1, shape: square}", "1", "model.aero.gust.shape"),
        ("turbulence: {w20: 7.7, altitude: 1000}", "1", "model.aero.turbulence.altitude"),
        ("turbulence: {w20: -1}", "1", "model.aero.turbulence.w20"),
        ("turbulence: {w20: 7.7, realisation: 0.5}", "1", "model.aero.turbulence.realisation"),
        ("turbulence: {w20: 7.7, sample_rate: 1000}", "3000", "simulation.duration"),
    ]
    for i, (extra, duration, key) in enumerate(cases):
        path = tmp_path / f"bad{i}.yaml"
        path.write_text(model % extra + rest % duration)
        out = tmp_path / f"bad{i}.csv"
        r = run_cli("run", path, "-o", out)
        assert r.returncode == 2, (extra, r.returncode, r.stderr)
        line = r.stderr.strip().splitlines()[-1]
        m = MESSAGE.match(line)
        assert m, line
        assert m["file"].endswith(path.name) and m["key"] == key, line
        assert not out.exists()
    # a gust needs the drag to act through
    path = tmp_path / "nodrag.yaml"
    path.write_text((model % "gust: {x: 1}").replace("type: first-order, ", "type: none, ") + rest % "1")
    r = run_cli("run", path, "-o", tmp_path / "nodrag.csv")
    assert r.returncode == 2 and "model.aero.gust.x" in r.stderr and "aero.type" in r.stderr, r.stderr
