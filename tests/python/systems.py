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
