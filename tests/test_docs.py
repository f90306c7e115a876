"""The README and docs/ as a newcomer meets them: short, with the two set-up
commands, and no link that leads nowhere.

These tests read the repository's files, not the installed package: where the
tests run on a copy outside the checkout (``.ci/run`` copies ``tests/`` away
from the source tree), there is no README beside them and they are skipped.
"""

from __future__ import annotations

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
DOCS = ROOT / "docs"

#: the README's two set-up commands, byte for byte (.ci/run runs the second)
SETUP_COMMANDS = (
    "pip install . && ffplan table",
    'pip install ".[test]" && pytest tests',
)
README_MAX_CHARS = 15_000

pytestmark = pytest.mark.skipif(
    not (README.is_file() and DOCS.is_dir()),
    reason="README.md and docs/ are not beside tests/ (tests run outside the checkout)",
)

# [text](target) and ![alt](target); the target ends at whitespace or ')'
_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_FENCE = re.compile(r"^(```|~~~).*?^\1[ \t]*$", re.S | re.M)
_CODE_SPAN = re.compile(r"`[^`\n]*`")


def relative_links(markdown: str) -> list[str]:
    """Targets of the Markdown links and images in ``markdown`` that are
    relative paths: not URLs, not mail addresses, not in-page anchors.
    Code blocks and code spans are not links."""
    text = _CODE_SPAN.sub("", _FENCE.sub("", markdown))
    targets = []
    for target in _LINK.findall(text):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I) or target.startswith("#"):
            continue
        targets.append(target)
    return targets


def markdown_files() -> list[pathlib.Path]:
    return [README, *sorted(DOCS.glob("*.md"))]


def test_readme_is_at_most_15000_characters():
    text = README.read_text(encoding="utf-8")
    assert len(text) <= README_MAX_CHARS, (
        f"README.md has {len(text)} characters, more than {README_MAX_CHARS}: "
        "move the detail to a page under docs/"
    )


@pytest.mark.parametrize("command", SETUP_COMMANDS)
def test_readme_gives_the_setup_command_on_a_line_of_its_own(command):
    lines = README.read_text(encoding="utf-8").splitlines()
    assert command in lines, f"README.md lacks the set-up line {command!r}"


@pytest.mark.parametrize("page", markdown_files(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_relative_link_points_to_a_file_of_the_repository(page):
    missing = []
    for target in relative_links(page.read_text(encoding="utf-8")):
        path = target.split("#", 1)[0]
        if not path:
            continue
        resolved = (page.parent / path).resolve()
        if ROOT.resolve() not in (resolved, *resolved.parents) or not resolved.exists():
            missing.append(target)
    assert not missing, f"{page.relative_to(ROOT)}: links to nothing in the repository: {missing}"


def test_the_docs_have_links_to_check():
    # the link test above must have something to find: the README links to
    # every page under docs/ and to the worked example's picture
    targets = {t.split("#", 1)[0] for t in relative_links(README.read_text(encoding="utf-8"))}
    pages = {f"docs/{p.name}" for p in DOCS.glob("*.md")}
    assert "docs/img/park-sweep.png" in targets
    assert pages - targets == set(), f"pages the README does not link: {sorted(pages - targets)}"


def test_the_link_finder_finds_links_and_skips_code():
    text = (
        "See [a](docs/a.md#x), ![p](img/p.png) and [web](https://example.org), [in](#here).\n"
        "`[not](code.md)`\n```\n[nor](block.md)\n```\n"
    )
    assert relative_links(text) == ["docs/a.md#x", "img/p.png"]


def test_no_page_refers_to_files_outside_the_repository():
    for page in markdown_files():
        text = page.read_text(encoding="utf-8")
        assert "NOTES.md" not in text and "../shared" not in text, page.name
