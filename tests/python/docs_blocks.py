"""Numbers the documentation shows, kept by the tests that compute them.

A page marks a generated block as

    <!-- begin: NAME (rewritten by ...) -->
    ...
    <!-- end: NAME -->

and the test that computes NAME calls `check_block(NAME, text)`: the block must hold exactly
`text` in every page that has it (README.md and the pages under docs/), so a number in the docs
cannot drift from what the code now gives. With DOCS_UPDATE=1 (`make docs-numbers`) the test
rewrites the blocks instead. A block no page holds is an error too: a test that would keep
nothing."""
import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def pages():
    yield ROOT / "README.md"
    yield from sorted((ROOT / "docs").rglob("*.md"))


def _pattern(name):
    return re.compile(r"(<!-- begin: " + re.escape(name) + r"\b[^>]*-->\n)(.*?)(<!-- end: " + re.escape(name) + r" -->)", re.S)


def check_block(name, text, update=None):
    """Block NAME must hold `text` in every page that has it; with `update` (default: DOCS_UPDATE=1)
    it is rewritten instead."""
    if update is None:
        update = os.environ.get("DOCS_UPDATE") == "1"
    text = text.rstrip("\n") + "\n"
    pattern = _pattern(name)
    found = []
    for page in pages():
        source = page.read_text()
        if not pattern.search(source):
            continue
        found.append(page)
        if update:
            page.write_text(pattern.sub(lambda m: m.group(1) + text + m.group(3), source))
        else:
            shown = pattern.search(source).group(2)
            assert shown == text, (
                f"{page.relative_to(ROOT)}: block {name!r} shows\n{shown}\nbut the code now gives\n{text}\n"
                "(run `make docs-numbers` to rewrite it)")
    assert found, f"no page has the block {name!r}"


def write_block(name, text):
    """Rewrite block NAME in every page that has it (for a `make` target whose run is too long
    for the tests: `make fdi3-table`, `make fdi-sweep`)."""
    check_block(name, text, update=True)
