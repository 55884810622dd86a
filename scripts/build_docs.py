#!/usr/bin/python3
"""Build the docs site: Doxygen XML of include/vtolkit/ (no graphs), then Sphinx with breathe (the
C++ API), MyST (docs/*.md, the README) and autodoc (the Python module). Warnings are errors in
both. Used by `make docs` and the ctest entry `docs_site`.

    scripts/build_docs.py [--out build/docs]     # the site: OUT/html/index.html
"""

import argparse
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]

DOXYFILE = """\
PROJECT_NAME = vtolkit
INPUT = {root}/include/vtolkit
STRIP_FROM_PATH = {root}/include
STRIP_FROM_INC_PATH = {root}/include
RECURSIVE = YES
FILE_PATTERNS = *.hpp
OUTPUT_DIRECTORY = {out}/doxygen
GENERATE_XML = YES
GENERATE_HTML = NO
GENERATE_LATEX = NO
EXTRACT_ALL = YES
HAVE_DOT = NO
CLASS_GRAPH = NO
COLLABORATION_GRAPH = NO
INCLUDE_GRAPH = NO
INCLUDED_BY_GRAPH = NO
AUTOLINK_SUPPORT = NO
MARKDOWN_SUPPORT = YES
ENABLE_PREPROCESSING = YES
MACRO_EXPANSION = YES
PREDEFINED = VTOLKIT_ALWAYS_INLINE=inline
QUIET = YES
WARN_IF_UNDOCUMENTED = NO
WARN_AS_ERROR = FAIL_ON_WARNINGS
"""


def check_cpp_page():
    """docs/api/cpp.md must list every public header (a new header gets a section)."""
    page = (ROOT / "docs" / "api" / "cpp.md").read_text()
    missing = [str(h.relative_to(ROOT / "include")) for h in sorted((ROOT / "include" / "vtolkit").rglob("*.hpp"))
               if f".. doxygenfile:: {h.relative_to(ROOT / 'include')}" not in page]
    if missing:
        sys.exit("docs/api/cpp.md: no doxygenfile section for " + ", ".join(missing))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "build" / "docs"), help="output directory (default build/docs)")
    ap.add_argument("--python-dir", help="the vtolkit package's parent directory to document "
                    "(default: the source tree's python/)")
    args = ap.parse_args()
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    check_cpp_page()
    doxyfile = out / "Doxyfile"
    doxyfile.write_text(DOXYFILE.format(root=ROOT, out=out))
    subprocess.run(["doxygen", str(doxyfile)], check=True)
    env = dict(os.environ, VTOLKIT_DOXYGEN_XML=str(out / "doxygen" / "xml"))
    if args.python_dir:
        env["VTOLKIT_PYTHON_DIR"] = str(pathlib.Path(args.python_dir).resolve())
    subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-E", "-b", "html",
                    "-d", str(out / "doctrees"), str(ROOT / "docs"), str(out / "html")],
                   check=True, env=env)
    print(f"docs: {out / 'html' / 'index.html'}")


if __name__ == "__main__":
    try:
        main()
    except subprocess.CalledProcessError as e:
        sys.exit(f"build_docs: {e.cmd[0] if e.cmd[0] != sys.executable else 'sphinx-build'} failed (exit {e.returncode})")
