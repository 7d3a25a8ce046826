"""The README and the docs/ pages: every relative link points at a file that exists, and every
#anchor at a heading of that file (GitHub's slug rule), so the front door's links do not rot."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^```.*?^```", re.M | re.S)


def github_slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(page: Path) -> set[str]:
    text = FENCE.sub("", page.read_text())
    return {github_slug(m.group(1)) for m in re.finditer(r"^#{1,6} (.+)$", text, re.M)}


def links(page: Path) -> list[str]:
    return [m.group(1) for m in LINK.finditer(FENCE.sub("", page.read_text()))]


def test_slug_rule():
    assert github_slug("The humanoid (the paper's Figures 3 and 4)") == "the-humanoid-the-papers-figures-3-and-4"
    assert github_slug("Per-joint nets with delayed Q-learning (`tree_agents.NNDelayedQ`)") == (
        "per-joint-nets-with-delayed-q-learning-tree_agentsnndelayedq"
    )


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_relative_links_resolve(page):
    bad = []
    for target in links(page):
        if re.match(r"[a-z]+:", target):  # http(s), mailto: not checked offline
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            bad.append(f"{target}: no file {dest.relative_to(ROOT)}")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            bad.append(f"{target}: no heading #{anchor} in {dest.name}")
    assert not bad, f"{page.name}: " + "; ".join(bad)


def test_readme_is_a_front_door():
    text = (ROOT / "README.md").read_text()
    assert "make demo" in text and "make test" in text
    assert len(text) < 12_000, "long text belongs in docs/*.md pages"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_no_page_names_a_scratch_folder(page):
    """A reader cannot open a path on the machine the docs were written on (issue 21: humanoid_walk_v1.md
    named its probe scripts there); scripts that matter live in examples/ or benchmarks/."""
    text = page.read_text()
    assert not re.findall(r"/work/\S*", text), re.findall(r"/work/\S*", text)
