"""`vtolkit aero fit`: fits the RBF network (thesis 2.58-2.69) to a Re,alpha,CN CSV, reports the
errors and conditioning, writes the model YAML atomically; bad data files and options exit 2 with
one `FILE:LINE:COL: KEY: message` line and write nothing (an existing output file is left as it
was, no temporary file is left behind).

The expected error positions are computed here from the CSV text, not taken from the program.
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import pytest
import yaml

from cli_support import run_cli

MESSAGE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (?P<rest>.*)$")


def truth(re_, alpha):
    u = (math.log(re_) - math.log(1e3)) / (math.log(1e7) - math.log(1e3))
    return math.cos(alpha) ** 2 * (0.8 + 0.3 * math.sin(3 * u))


def write_samples(path: Path, n_re=21, n_alpha=21, header="Re,alpha,CN") -> Path:
    lines = ["# test samples", header]
    for i in range(n_re):
        r = math.exp(math.log(1e3) + (math.log(1e7) - math.log(1e3)) * i / (n_re - 1))
        for j in range(n_alpha):
            a = -math.pi / 2 + math.pi * j / (n_alpha - 1)
            lines.append(f"{r!r},{a!r},{truth(r, a)!r}")
    path.write_text("\n".join(lines) + "\n")
    return path


def network_value(model, re_, alpha):
    """CN of a model file, evaluated independently of the C++ (rbf_network.hpp's formulas)."""
    s = math.sin(alpha)
    ns, nr = model["centres"]
    ps, pr = model.get("pad", [0, 0])
    ks, kr = model["width"]
    lo, hi = model["re_range"]
    xi = (s + 1) / 2
    eta = (math.log(re_) - math.log(lo)) / (math.log(hi) - math.log(lo))
    total = 0.0
    for i in range(ns):
        ci = (i - ps) / (ns - 1 - 2 * ps)
        for j in range(nr):
            cj = (j - pr) / (nr - 1 - 2 * pr)
            total += model["weights"][i][j] * math.exp(-0.5 * ((xi - ci) ** 2 / ks ** 2 + (eta - cj) ** 2 / kr ** 2))
    return total * (1 - s * s if model["basis"] == "cross-flow" else 1.0)


def test_fit_reports_errors_and_writes_a_model(tmp_path):
    data = write_samples(tmp_path / "d.csv")
    out = tmp_path / "model.yaml"
    r = run_cli("aero", "fit", data, "--centres", "8x10", "--pad", "2", "-o", out)
    assert r.returncode == 0, r.stderr
    assert "441 points (21 distinct Re, 21 distinct alpha)" in r.stdout
    assert "warning" not in r.stdout
    assert re.search(r"cond\(G\) [0-9.e+]+", r.stdout)
    assert "held out" in r.stdout and "final model, all points" in r.stdout
    rms = float(re.search(r"final model, all points\s+rms (\S+)", r.stdout).group(1))
    assert rms < 1e-4
    model = yaml.safe_load(out.read_text())
    assert model["type"] == "rbf" and model["basis"] == "cross-flow"
    assert model["centres"] == [8, 10] and len(model["weights"]) == 8
    assert all(len(row) == 10 for row in model["weights"])
    assert model["fit"]["points"] == 441
    # the written weights reproduce the surface (independent evaluation)
    for re_, a in [(2.2e3, 0.3), (4e5, -1.1), (9e6, 0.05)]:
        assert abs(network_value(model, re_, a) - truth(re_, a)) < 2e-3
    assert not [p for p in os.listdir(tmp_path) if ".tmp." in p]


def test_ill_conditioned_fit_warns(tmp_path):
    data = write_samples(tmp_path / "d.csv")
    r = run_cli("aero", "fit", data, "--centres", "6x21", "--pad", "2")
    assert r.returncode == 0, r.stderr
    assert "warning: cond(G) > 1e8" in r.stdout
    assert "21 distinct Re values for 21 centres" in r.stdout


def test_fit_options(tmp_path):
    data = write_samples(tmp_path / "d.csv")
    r = run_cli("aero", "fit", data, "--centres", "6x8", "--basis", "thesis", "--ridge", "1e-6",
                "--holdout", "0", "--solver", "qr", "--pad", "1", "--width", "1.2",
                "--re-range", "1e3:1e7", "--re-scale", "log")
    assert r.returncode == 0, r.stderr
    assert "basis thesis" in r.stdout and "QR" in r.stdout and "ridge 1e-06" in r.stdout
    assert "held out" not in r.stdout


def check_bad(tmp_path, args, file, line, col, key, fragment, make_output=True):
    out = tmp_path / "model.yaml"
    if make_output:
        out.write_text("previous\n")
        before = out.stat().st_mtime_ns
    r = run_cli("aero", "fit", *args, "-o", out)
    assert r.returncode == 2, (r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    m = MESSAGE.match(lines[0])
    assert m, lines[0]
    assert m["file"] == str(file)
    assert (int(m["line"]), int(m["col"])) == (line, col), lines[0]
    assert m["rest"].startswith(f"{key}: "), lines[0]
    assert fragment in m["rest"], lines[0]
    if make_output:
        assert out.read_text() == "previous\n" and out.stat().st_mtime_ns == before
    assert not [p for p in os.listdir(tmp_path) if ".tmp." in p]


def position(text, line_no, token):
    line = text.splitlines()[line_no - 1]
    return line_no, line.index(token) + 1


@pytest.mark.parametrize("case", ["missing-column", "nonfinite", "not-a-number", "short-row",
                                  "degrees", "negative-re", "too-few"])
def test_bad_data_files(tmp_path, case):
    data = write_samples(tmp_path / "d.csv", n_re=6, n_alpha=6)
    text = data.read_text()
    lines = text.splitlines()
    if case == "missing-column":
        text = text.replace("Re,alpha,CN", "Re,alpha,C_N")
        expect = (2, 1, "header", "missing column 'CN'")
    elif case == "nonfinite":
        lines[5] = lines[5].rsplit(",", 1)[0] + ",nan"
        text = "\n".join(lines) + "\n"
        expect = (*position(text, 6, "nan"), "CN", "finite")
    elif case == "not-a-number":
        parts = lines[7].split(",")
        lines[7] = ",".join([parts[0], "0.1rad", parts[2]])
        text = "\n".join(lines) + "\n"
        expect = (*position(text, 8, "0.1rad"), "alpha", "expected a number")
    elif case == "short-row":
        lines[4] = ",".join(lines[4].split(",")[:2])
        text = "\n".join(lines) + "\n"
        expect = (5, len(lines[4]) + 1, "row", "has 2 fields")
    elif case == "degrees":
        parts = lines[3].split(",")
        lines[3] = ",".join([parts[0], "30", parts[2]])
        text = "\n".join(lines) + "\n"
        expect = (*position(text, 4, ",30,"), "alpha", "degrees")
        expect = (expect[0], expect[1] + 1, *expect[2:])
    elif case == "negative-re":
        lines[9] = "-" + lines[9]
        text = "\n".join(lines) + "\n"
        expect = (10, 1, "Re", "Re > 0")
    else:  # 36 points for 8x8 = 64 centres: points at the last data line
        expect = (len(lines), 1, "data", "need at least as many points as centres")
    data.write_text(text)
    check_bad(tmp_path, [data, "--centres", "8x8"] if case == "too-few" else [data], data, *expect)


def test_unreadable_and_empty_files(tmp_path):
    missing = tmp_path / "none.csv"
    r = run_cli("aero", "fit", missing)
    assert r.returncode == 2
    assert r.stderr.startswith(f"{missing}:1:1: cannot read the data file"), r.stderr
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    check_bad(tmp_path, [empty], empty, 1, 1, "header", "empty file")
    only_header = tmp_path / "h.csv"
    only_header.write_text("# nothing yet\nRe,alpha,CN\n")
    check_bad(tmp_path, [only_header], only_header, 2, 1, "data", "no data rows")


@pytest.mark.parametrize("args,key,fragment", [
    (["--centres", "8"], "--centres", "expected NxM"),
    (["--centres", "1x8"], "--centres", "2 to 64"),
    (["--centres", "4x4", "--pad", "2"], "--pad", "pad <="),
    (["--ridge", "-1"], "--ridge", ">= 0"),
    (["--holdout", "1"], "--holdout", "[0, 1)"),
    (["--basis", "spline"], "--basis", "cross-flow, thesis"),
    (["--re-range", "1e7:1e3"], "--re-range", "LO < HI"),
])
def test_bad_options(tmp_path, args, key, fragment):
    data = write_samples(tmp_path / "d.csv", n_re=6, n_alpha=6)
    check_bad(tmp_path, [data, *args], "<command line>", 1, 1, key, fragment)


def test_unwritable_output_is_bad_input(tmp_path):
    data = write_samples(tmp_path / "d.csv", n_re=6, n_alpha=6)
    r = run_cli("aero", "fit", data, "--centres", "6x6", "-o", tmp_path / "no" / "m.yaml")
    assert r.returncode == 2
    assert "no directory" in r.stderr
