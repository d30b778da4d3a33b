#!/usr/bin/env python3
"""Offline check of the documentation's internal links: README.md and every page of the site
(docs/, mdBook's source folder).

- a relative link must name a file that exists; from a site page it must stay inside docs/
  (a link out of the book is broken in the built site), and an image must be there too;
- a `#fragment` must be a heading of the target page, with mdBook's (and GitHub's) ids;
- `{{#include FILE}}` is read as mdBook reads it, the included text checked as the page's own;
- every page of docs/ is in SUMMARY.md (mdBook builds only those), and every entry exists.

External links (http, https, mailto) are not fetched: there is no network here. Prints each
broken link with its file and line, and exits 1 if there is one."""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
INCLUDE = re.compile(r"\{\{#include ([^}\s]+)\}\}")
FENCE = re.compile(r"^\s*(```|~~~)")


def rel(path: Path) -> str:
    """The path as messages show it: from the repository's root where it is inside."""
    try:
        return str(path.resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def expand(path: Path, text: str) -> str:
    """The page's text with its includes inlined, as mdBook does."""
    return INCLUDE.sub(lambda m: (path.parent / m.group(1)).read_text(), text)


def slug(heading: str) -> str:
    """mdBook's heading id: lower case, markup dropped, spaces to '-', alphanumerics, '-' and '_'."""
    text = re.sub(r"`([^`]*)`", r"\1", heading)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"<[^>]+>", "", text).strip().lower()
    return "".join("-" if c == " " else c for c in text if c.isalnum() or c in "-_ ")


def anchors(path: Path) -> set:
    ids, seen = set(), {}
    in_code = False
    for line in expand(path, path.read_text()).splitlines():
        if FENCE.match(line):
            in_code = not in_code
            continue
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m and not in_code:
            base = slug(m.group(1))
            n = seen.get(base, 0)
            ids.add(base if n == 0 else f"{base}-{n}")
            seen[base] = n + 1
    return ids


def links(path: Path):
    """(line number, target) of every Markdown link outside code blocks and spans."""
    in_code = False
    for number, line in enumerate(expand(path, path.read_text()).splitlines(), 1):
        if FENCE.match(line):
            in_code = not in_code
            continue
        if in_code:
            continue
        for m in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
            yield number, m.group(1)


def check(pages) -> list:
    problems = []
    cache = {}
    for page in pages:
        in_book = DOCS.resolve() in page.resolve().parents
        for number, target in links(page):
            where = f"{rel(page)}:{number}"
            if re.match(r"^[a-z]+:", target):
                continue
            file, _, fragment = target.partition("#")
            resolved = (page.parent / file).resolve() if file else page
            if not resolved.exists():
                problems.append(f"{where}: {target}: no such file")
                continue
            if in_book and DOCS.resolve() not in resolved.parents and resolved != DOCS.resolve():
                problems.append(f"{where}: {target}: leaves the site (docs/): name the file in `code` instead")
                continue
            if fragment:
                if resolved.suffix != ".md":
                    problems.append(f"{where}: {target}: a fragment of a file that is not a page")
                    continue
                if resolved not in cache:
                    cache[resolved] = anchors(resolved)
                if fragment not in cache[resolved]:
                    problems.append(f"{where}: {target}: {rel(resolved)} has no heading #{fragment}")
    return problems


def summary_problems() -> list:
    summary = DOCS / "SUMMARY.md"
    listed = {(DOCS / t).resolve() for _, t in links(summary)}
    problems = [f"docs/SUMMARY.md: {rel(p)} does not exist" for p in listed if not p.exists()]
    for page in DOCS.rglob("*.md"):
        if page.resolve() not in listed and page != summary:
            problems.append(f"{rel(page)}: not in docs/SUMMARY.md, so the site leaves it out")
    return problems


def main() -> int:
    pages = [ROOT / "README.md", *sorted(DOCS.rglob("*.md"))]
    problems = check(pages) + summary_problems()
    for p in problems:
        print(p)
    print(f"{len(pages)} pages, {sum(1 for p in pages for _ in links(p))} links: {len(problems)} broken")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
