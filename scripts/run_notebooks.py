#!/usr/bin/python3
"""Execute the notebooks (notebooks/*.ipynb) with `jupyter nbconvert --execute`, writing the
executed copies to OUT (the ctest entry `notebooks`: the build tree). The committed notebooks must
have no outputs and no execution counts (their outputs belong to a build, not to the repository).

    scripts/run_notebooks.py --out build/release/notebooks [NOTEBOOK ...]

The module must be importable (PYTHONPATH=build/release/python: source scripts/env.sh).
"""

import argparse
import os
import pathlib
import subprocess
import sys
import time

import nbformat

ROOT = pathlib.Path(__file__).resolve().parents[1]


def check_clean(path):
    nb = nbformat.read(path, as_version=4)
    dirty = [i for i, c in enumerate(nb.cells)
             if c.cell_type == "code" and (c.get("outputs") or c.get("execution_count") is not None)]
    if dirty:
        sys.exit(f"{path}: cells {dirty} have outputs; commit notebooks cleared "
                 "(jupyter nbconvert --clear-output --inplace NOTEBOOK)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="directory for the executed notebooks")
    ap.add_argument("--timeout", type=int, default=300, help="seconds per cell (default 300)")
    ap.add_argument("notebooks", nargs="*", help="default: every notebooks/*.ipynb")
    args = ap.parse_args()
    books = [pathlib.Path(p).resolve() for p in args.notebooks] or sorted((ROOT / "notebooks").glob("*.ipynb"))
    if not books:
        sys.exit("run_notebooks: no notebooks")
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, VTOLKIT_SOURCE_DIR=str(ROOT), MPLBACKEND=os.environ.get("MPLBACKEND", "Agg"))
    failed = []
    for nb in books:
        check_clean(nb)
        t0 = time.monotonic()
        r = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                            f"--ExecutePreprocessor.timeout={args.timeout}", "--output-dir", str(out),
                            str(nb)], env=env, cwd=nb.parent, capture_output=True, text=True)
        status = "ok" if r.returncode == 0 else f"FAILED (exit {r.returncode})"
        print(f"{nb.name}: {status} in {time.monotonic() - t0:.1f} s -> {out / nb.name}")
        if r.returncode != 0:
            print(r.stderr[-4000:], file=sys.stderr)
            failed.append(nb.name)
    if failed:
        sys.exit("run_notebooks: failed: " + ", ".join(failed))


if __name__ == "__main__":
    main()
