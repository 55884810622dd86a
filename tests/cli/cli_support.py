"""Shared helpers of the command-line tests: the binary under test, how to run it, its files.

ctest runs these with the working directory at the repository root and VTOLKIT_BIN set to the
built CLI; run by hand, `build/release/vtolkit` is used.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "scenarios" / "thesis"


def vtolkit_bin() -> str:
    """Absolute path of the CLI under test (VTOLKIT_BIN, relative to the cwd or the repository)."""
    path = os.environ.get("VTOLKIT_BIN", "build/release/vtolkit")
    if not os.path.isabs(path):
        path = os.path.abspath(path) if os.path.exists(path) else str(REPO / path)
    return path


def run_cli(*args, cwd: str | Path | None = None,
            timeout: float = 60) -> subprocess.CompletedProcess:
    """Run the CLI with `args`; never raises on a non-zero exit status."""
    return subprocess.run([vtolkit_bin(), *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=timeout)


def read_csv(path: str | Path) -> dict[str, np.ndarray]:
    """A run CSV as {column: values}, in file order (header row first)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    data = np.array([[float(v) for v in r] for r in body], dtype=float)
    data = data.reshape(len(body), len(header))
    return {name: data[:, i] for i, name in enumerate(header)}


def csv_header(path: str | Path) -> list[str]:
    with open(path, newline="") as f:
        return next(csv.reader(f))


def read_json(path: str | Path) -> dict:
    with open(path) as f:
        return json.load(f)
