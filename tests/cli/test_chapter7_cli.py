"""Chapter 7 from the command line: full-backstepping (docs/chapter7.md) on
scenarios/chapter7/full_helix.yaml tracks the helix in the 4 m/s wind (the CG-drag plant, so only to
the residual of docs/chapter7.md section 6); the tracking error is recomputed here from the CSV's
control point and reference columns, and V from the logged |z_i| (V = sum 1/2 |z_i|^2). Bad keys
exit 2 with no output."""

from __future__ import annotations

import numpy as np

from cli_support import REPO, read_csv, read_json, run_cli

SCENARIO = REPO / "scenarios" / "chapter7" / "full_helix.yaml"


def test_full_backstepping_tracks_the_helix_in_wind(tmp_path):
    csv, js = tmp_path / "r.csv", tmp_path / "r.json"
    r = run_cli("run", SCENARIO, "-o", csv, "--summary", js, "-q", timeout=120)
    assert r.returncode == 0, r.stderr
    d, s = read_csv(csv), read_json(js)
    assert s["status"] == "ok"
    late = d["t"] >= 20.0
    lam = np.stack([d["lambda_x"], d["lambda_y"], d["lambda_z"]], axis=1)
    ref = np.stack([d["ref_x"], d["ref_y"], d["ref_z"]], axis=1)
    err = np.linalg.norm(lam - ref, axis=1)
    assert err[0] > 2.0          # starts 2 m inside and 1 m low
    assert err[late].max() < 0.05  # measured 3.0e-2 m (the CG/control-point airspeed difference)
    V = 0.5 * sum(d[f"z{i}_norm"] ** 2 for i in range(1, 5))
    assert np.allclose(V, d["lyapunov"], rtol=1e-9, atol=1e-12)
    assert V[late].max() < 1e-2 * V[0]
    assert (d["T_ext"] > 0).all() and (d["condition"] >= 3.0 - 1e-9).all()


def test_a_reference_key_of_another_reference_type_is_refused(tmp_path):
    out = tmp_path / "r.csv"
    r = run_cli("run", SCENARIO, "--set", "controller.reference.time=2", "-o", out)
    assert r.returncode == 2, r.stderr
    assert "reference.time" in r.stderr
    assert not out.exists()
