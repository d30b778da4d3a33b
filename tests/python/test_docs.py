"""The documentation as a newcomer meets it: README.md short and free of the project's internal
history, the site's pages free of it too, every internal link and heading resolving, every FMU
archive of both versions carrying its own page, and the numbers README's examples print being the
ones the FMUs give."""
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT, fmu_path

README = ROOT / "README.md"
SITE = sorted((ROOT / "docs").rglob("*.md"))
MODELS = sorted(p.stem for p in (ROOT / "modeldescriptions" / "fmi3").glob("*.xml"))

# Internal history a user has no use for: "stop 46", "this stop", "issue #23", "issues 5 and 6",
# the benchmark issue's goal headings ("Goal 3: the loop"). A task's goals ("goal 1") are the
# report's; a peer's tracker ("libcosim's issue #246") is named without the number.
HISTORY = re.compile(r"\bstops?\s+\d+(?![.\d])|\b(this|last|next|that) stop\b|\bstop (before|after)\b"
                     r"|\bissues?\s*#?\d+|#\d{1,3}\b(?![\w-])|^#+\s*goal\s+\d|\bgoal\s+\d+'s\b", re.I)


def history_in(path):
    lines = path.read_text().splitlines()
    name = path.relative_to(ROOT) if ROOT in path.parents else path
    return [f"{name}:{n}: {line.strip()[:100]}" for n, line in enumerate(lines, 1)
            if HISTORY.search(line.replace("--stop", ""))]


def test_the_readme_is_a_front_page_under_300_lines():
    text = README.read_text()
    assert len(text.splitlines()) < 300
    for needed in ("make demo", "make test", "fmpy", "harness", "docs/"):
        assert needed in text, needed


@pytest.mark.parametrize("page", [README, *SITE], ids=lambda p: str(p.relative_to(ROOT)))
def test_no_page_speaks_in_the_projects_internal_history(page):
    assert history_in(page) == []


def test_the_history_check_finds_what_it_is_for(tmp_path):
    # The pattern above must catch the phrases it exists for, and let ordinary words through.
    page = tmp_path / "p.md"
    page.write_text("measured at stop 43\nas this stop found\nissue #23\n(issues 5 and 6)\n#### Goal 3: the loop\n"
                    "the run stops at the next step\n`--stop-time 20`\ncannot_stop\nbraking stops 0.050 past the goal\n"
                    "goal 1 held 0.5 s\n")
    assert len(history_in(page)) == 5


def test_every_internal_link_and_heading_resolves():
    result = subprocess.run([sys.executable, ROOT / "tests" / "check_links.py"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout
    assert " 0 broken" in result.stdout


def test_the_link_check_finds_a_broken_link(tmp_path, monkeypatch):
    sys.path.insert(0, str(ROOT / "tests"))
    import check_links
    monkeypatch.setattr(check_links, "DOCS", tmp_path)
    (tmp_path / "good.md").write_text("# A page\n\n## Enumerations, flags and counts\n")
    bad = tmp_path / "bad.md"
    bad.write_text("[a](nope.md) [b](good.md#no-such-heading) [c](good.md#enumerations-flags-and-counts)\n"
                   "[d](../outside.md) `[e](in-code.md)`\n")
    (tmp_path.parent / "outside.md").write_text("# Outside\n")
    problems = check_links.check([bad])
    assert len(problems) == 3, problems
    assert "nope.md" in problems[0] and "no-such-heading" in problems[1] and "leaves the site" in problems[2]


def test_every_fmu_has_a_page_in_the_site():
    summary = (ROOT / "docs" / "SUMMARY.md").read_text()
    for model in MODELS:
        assert (ROOT / "docs" / "fmus" / f"{model}.md").exists(), model
        assert f"(fmus/{model}.md)" in summary, model


@pytest.mark.parametrize("version", ["2", "3"])
@pytest.mark.parametrize("model", MODELS)
def test_every_archive_carries_its_page(model, version):
    with zipfile.ZipFile(fmu_path(f"fmi{version}", model)) as z:
        page = z.read("documentation/index.html").decode()
    assert page.startswith("<!DOCTYPE html>") and f"<h1>{model}</h1>" in page
    # The page is made from this version's description: its types and every variable.
    # Every input, output and parameter of this version's description is on it, and every
    # enumeration item a variable can take.
    root = ET.parse(ROOT / "modeldescriptions" / f"fmi{version}" / f"{model}.xml").getroot()
    shown = [v.get("name") for v in root.find("ModelVariables")
             if v.get("causality") in ("input", "output", "parameter", "structuralParameter", "calculatedParameter")]
    assert shown, "a model with no variables to show"
    for name in shown:
        assert f"<code>{name}</code>" in page, name
    for item in root.iter("Item"):
        assert f"<code>{item.get('name')}</code>" in page, item.get("name")
    assert ("Float64" in page) if version == "3" else ("FMI 2.0" in page)


def test_the_readmes_fmpy_example_prints_what_fmpy_gives():
    from fmpy import simulate_fmu
    shown = re.search(r"print\(result\['theta'\]\[-1\]\)\s+# ([\d.]+) rad after 2 s", README.read_text())
    assert shown, "README's fmpy example"
    result = simulate_fmu(fmu_path("fmi3", "FlexibleBeam"), stop_time=2.0, start_values={"tau": 0.1},
                          output=["theta", "tip_deflection"])
    assert f"{result['theta'][-1]:.4f}" == shown.group(1)
