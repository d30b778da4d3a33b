"""Running a system of systems/ through the harness from a test: one place for the command."""
import subprocess

from conftest import ROOT
from conftest import HARNESS, read_csv


def run_system(tmp_path, system, observe, sets=(), extra=(), name="out"):
    """`harness run systems/<system>.ssd` (Gauss-Seidel) observing `observe`, with `--set` for
    each of `sets` and the further CLI arguments `extra`; the recorded columns by name."""
    out = tmp_path / f"{name}.csv"
    cmd = [HARNESS, "run", ROOT / "systems" / f"{system}.ssd", "--algorithm", "gauss-seidel", "--observe", observe,
           "--output", out, "--quiet", *extra]
    for s in sets:
        cmd += ["--set", s]
    result = subprocess.run(list(map(str, cmd)), capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return read_csv(out)


def ssd(components, connections, stop):
    """An SSD of (name, source, {parameter: Real value}) components and ("a.y", "b.u") connections,
    without connectors (the harness reads none; a peer needs the harness's export)."""
    parts = []
    for name, source, params in components:
        binding = ""
        if params:
            values = "".join(f'<ssv:Parameter name="{n}"><ssv:Real value="{v!r}"/></ssv:Parameter>' for n, v in params.items())
            binding = ("<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>"
                       f'<ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>{values}</ssv:Parameters></ssv:ParameterSet>'
                       "</ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>")
        parts.append(f'<ssd:Component name="{name}" source="{source}">{binding}</ssd:Component>')
    links = "".join(f'<ssd:Connection startElement="{a.split(".")[0]}" startConnector="{a.split(".")[1]}" '
                    f'endElement="{b.split(".")[0]}" endConnector="{b.split(".")[1]}"/>' for a, b in connections)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
            'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
            'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="s">'
            f'<ssd:System name="s"><ssd:Elements>{"".join(parts)}</ssd:Elements>'
            f'<ssd:Connections>{links}</ssd:Connections></ssd:System>'
            f'<ssd:DefaultExperiment startTime="0" stopTime="{stop}"/></ssd:SystemStructureDescription>\n')
