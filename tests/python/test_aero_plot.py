"""vtolkit.plot.aero_surfaces / cross_flow_curve (thesis Figs 2.11-2.12) on synthetic grids, and
scripts/plot_aero.py (the `vtolkit reproduce fig2.12 --plot` wrapper). Pure Python: no build."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import vtolkit.plot as vp

REPO = Path(__file__).resolve().parents[2]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def write_surfaces(path, nets=("thesis", "cross_flow"), n=15):
    s = np.linspace(-1, 1, n)
    eta = np.linspace(0, 1, n)
    rows = ["sin_alpha,re,re_normalised,cn_first_order," + ",".join(f"cn_rbf_{k}" for k in nets)]
    for si in s:
        for e in eta:
            first = (1 - si * si) * (1.0 - 0.6 * np.tanh(8 * (e - 0.6)))
            vals = [first + 0.01 * (k + 1) * np.sin(9 * e) for k in range(len(nets))]
            rows.append(",".join(repr(float(v)) for v in [si, 10 ** (3 + 4 * e), e, first, *vals]))
    path.write_text("\n".join(rows) + "\n")
    return path


def write_curve(path):
    re_ = np.logspace(0, 7, 50)
    rows = ["Re,cd_fit_a,cd_fit_b"] + [f"{r!r},{1 + 10 / np.sqrt(r)!r},{0.9 + 10 / np.sqrt(r)!r}" for r in re_]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_aero_surfaces_draws_each_network_and_its_error(tmp_path):
    fig = vp.aero_surfaces(write_surfaces(tmp_path / "s.csv"), write_curve(tmp_path / "c.csv"),
                           write_curve(tmp_path / "t.csv"))
    titles = [ax.get_title() for ax in fig.axes]
    assert any("first-order" in t for t in titles)
    assert sum("RBF network" in t for t in titles) == 2
    errors = [t for t in titles if t.startswith("(b) - (a)") or t.startswith("(c) - (a)")]
    assert len(errors) == 2 and "rms 0.0" in errors[0]
    out = vp.save(fig, tmp_path / "f.png")
    assert Path(out).read_bytes().startswith(PNG_SIGNATURE)


def test_aero_surfaces_without_the_curve_and_one_network(tmp_path):
    fig = vp.aero_surfaces(write_surfaces(tmp_path / "s.csv", nets=("mine",)))
    assert sum("RBF network, mine basis" in ax.get_title() for ax in fig.axes) == 1


def test_bad_inputs_raise_input_error_naming_the_file(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("sin_alpha,re\n0,1\n")
    with pytest.raises(vp.InputError, match="bad.csv: missing column 're_normalised'"):
        vp.aero_surfaces(bad)
    with pytest.raises(vp.InputError, match="cannot read"):
        vp.aero_surfaces(tmp_path / "none.csv")
    partial = write_surfaces(tmp_path / "p.csv")
    partial.write_text("\n".join(partial.read_text().splitlines()[:-3]) + "\n")
    with pytest.raises(vp.InputError, match="full"):
        vp.aero_surfaces(partial)


def test_plot_aero_script(tmp_path):
    script = REPO / "scripts" / "plot_aero.py"
    png = tmp_path / "fig.png"
    r = subprocess.run([sys.executable, script, png, write_surfaces(tmp_path / "s.csv"),
                        write_curve(tmp_path / "c.csv")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert png.read_bytes().startswith(PNG_SIGNATURE)
    r = subprocess.run([sys.executable, script, tmp_path / "x.png", tmp_path / "none.csv"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "none.csv" in r.stderr
    assert not (tmp_path / "x.png").exists()
