"""The repository stands alone: nothing it ships or prints points at documents outside it.

The project's facts about the printed thesis and the numerics live in docs/ (thesis-errata.md,
numerics.md, derivations.md, chapter5.md, equations.md). These tests fail when a tracked file, or
what `vtolkit list` / `vtolkit reproduce --help` print, cites a file that is not in the repository,
and when a `docs/<page>.md#<anchor>` reference names a page or anchor that does not exist.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from cli_support import REPO, run_cli

# Assembled from parts so that this file does not match itself.
OUTSIDE = [
    "NOTES" + ".md",
    "NUMERICS" + ".md",
    "ARCHITECTURE" + ".md",
    "chapters" + "5-7",
    "../" + "shared",
    "/work/" + "shared",
    "shared/" + "thesis",
    "shared/" + "spec",
    "shared/" + "design",
    "the " + "workplace",
]
# A "spec" document cited by section or number, or with a definite article (not CampaignSpec, spec.name).
SPEC_DOC = [r"\bspec(?:'s)?\s+(?:§|sections?\b|\d)", r"\bthe\s+spec\b", r"\bspec's\b"]
# Case matters: docs/numerics.md is ours, the other file name is not.
OUTSIDE_RE = re.compile("|".join([re.escape(s) for s in OUTSIDE] + ["(?i:" + p + ")" for p in SPEC_DOC]))
DOC_REF_RE = re.compile(r"docs/([A-Za-z0-9_.-]+\.md)(?:#([A-Za-z0-9_.§-]+))?")
TEXT_SUFFIXES = {".cpp", ".hpp", ".h", ".py", ".md", ".txt", ".yaml", ".yml", ".sh", ".csv", ".json",
                 ".cmake", ".in", ".cfg", ".toml", ""}


def tracked_text_files() -> list[Path]:
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True, check=True).stdout
        names = [n for n in out.decode().split("\0") if n]
    except (OSError, subprocess.CalledProcessError):  # not a git checkout: walk the tree
        names = [str(p.relative_to(REPO)) for p in REPO.rglob("*")
                 if p.is_file() and not {".git", "build", "out"} & set(p.relative_to(REPO).parts)]
    files = []
    for n in names:
        p = REPO / n
        if p.suffix in TEXT_SUFFIXES and p.is_file():
            files.append(p)
    assert len(files) > 100, "too few files found: is REPO the repository root?"
    return files


def read_text(p: Path) -> str | None:
    try:
        return p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return None  # binary


def outside_references(text: str) -> list[str]:
    hits = []
    for i, line in enumerate(text.splitlines(), 1):
        if OUTSIDE_RE.search(line):
            hits.append(f"{i}: {line.strip()}")
    return hits


def test_the_scan_finds_what_it_looks_for():
    assert outside_references("see " + "NOTES" + ".md") == ["1: see " + "NOTES" + ".md"]
    assert outside_references("(spec " + "chapters" + "5-7.md section 2)")
    assert outside_references("the sp" + "ec's fallback") and outside_references("(sp" + "ec 2.5)")
    assert outside_references("The Sp" + "ec section 3") and outside_references("see " + "NUMERICS" + ".md")
    assert not outside_references("docs/numerics.md#events; run_campaign(spec, o)")
    assert not outside_references("docs/thesis-errata.md#2.47 and CampaignSpec spec; spec.name")


def test_no_tracked_file_points_outside_the_repository():
    bad = []
    for p in tracked_text_files():
        text = read_text(p)
        if text is None:
            continue
        bad += [f"{p.relative_to(REPO)}:{h}" for h in outside_references(text)]
    assert not bad, "references to documents outside the repository:\n" + "\n".join(bad)


@pytest.mark.parametrize("args", [["list"], ["reproduce", "--help"], ["--help"]])
def test_printed_help_points_only_inside_the_repository(args):
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    out = r.stdout + r.stderr
    assert len(out) > 200
    assert not outside_references(out), outside_references(out)


def anchors(page: Path) -> set[str]:
    """Explicit <a id="..."> anchors and GitHub's heading slugs of a Markdown page."""
    text = page.read_text(encoding="utf-8")
    ids = set(re.findall(r'<a id="([^"]+)"', text))
    for m in re.finditer(r"^#+\s+(.*)$", text, re.MULTILINE):
        slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
        ids.add(slug)
    return ids


def test_every_docs_reference_names_an_existing_page_and_anchor():
    cache: dict[str, set[str] | None] = {}
    bad, seen = [], 0
    for p in tracked_text_files():
        text = read_text(p)
        if text is None:
            continue
        for m in DOC_REF_RE.finditer(text):
            page, anchor = m.group(1), m.group(2)
            if page not in cache:
                f = REPO / "docs" / page
                cache[page] = anchors(f) if f.is_file() else None
            seen += 1
            if cache[page] is None:
                bad.append(f"{p.relative_to(REPO)}: docs/{page} does not exist")
            elif anchor and anchor.rstrip(".") not in cache[page]:
                bad.append(f"{p.relative_to(REPO)}: docs/{page} has no anchor #{anchor}")
    assert seen > 20, "too few docs/ references found"
    assert not bad, "\n".join(bad)
