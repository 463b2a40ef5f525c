"""The reference docs' relative links lead somewhere: every `[text](path)` of every committed
Markdown file (README.md, benchmarks/README.md, studies/README.md, docs/*.md, the findings
summaries studies/results/<study>/findings_<setting>/summary.md, ...) names a file of the
repository, and
every `#anchor` into a Markdown file names one of its headings (GitHub's slug: lower case,
punctuation dropped, spaces to hyphens). A figure or result a page shows must be committed
with it."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
LOCAL = {"runs", "build", ".venv"}  # git-ignored folders of a working copy
LINK = re.compile(r"\]\(([^)\s]+)\)")
EXTERNAL = re.compile(r"^[a-z][a-z0-9+.-]*:")


def slug(heading: str) -> str:
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def headings(page: Path) -> set[str]:
    """Slugs of the page's headings (lines in code fences are not headings)."""
    prose = re.sub(r"(?ms)^```.*?^```", "", page.read_text())
    return {slug(h) for h in re.findall(r"^#+ (.*)$", prose, re.MULTILINE)}


def tracked() -> set[Path] | None:
    """The files git tracks (None outside a git checkout: then the disk decides)."""
    out = subprocess.run(
        ["git", "-C", str(REPO), "ls-files", "-z"], capture_output=True, text=True, check=False
    )
    if out.returncode != 0:
        return None
    return {(REPO / f).resolve() for f in out.stdout.split("\0") if f}


def pages() -> list[Path]:
    """Every committed Markdown file (outside a git checkout: every one on disk but in the
    working copy's local folders)."""
    files = tracked()
    if files is None:
        files = {p for p in REPO.rglob("*.md") if not LOCAL & set(p.relative_to(REPO).parts)}
    return sorted(p for p in files if p.suffix == ".md")


PAGES = pages()


def exists(path: Path, files: set[Path] | None) -> bool:
    if files is None or path.is_dir():
        return path.exists()
    return path in files


def links(page: Path) -> list[str]:
    return [t for t in LINK.findall(page.read_text()) if not EXTERNAL.match(t)]


def test_the_slug_follows_githubs_rule() -> None:
    assert slug("Fill: the paper's counts or the paper's fill") == (
        "fill-the-papers-counts-or-the-papers-fill"
    )
    assert slug("Time step and accuracy") == "time-step-and-accuracy"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_names_a_file_and_a_heading(page: Path) -> None:
    broken, files = [], tracked()
    for target in links(page):
        path, _, anchor = target.partition("#")
        doc = (page.parent / path).resolve() if path else page
        if not exists(doc, files):
            broken.append(f"{target}: no committed file {doc}")
        elif anchor and doc.suffix == ".md" and anchor not in headings(doc):
            broken.append(f"{target}: no heading #{anchor} in {doc.name}")
    assert not broken, "\n".join(broken)
