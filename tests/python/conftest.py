"""Shared fixtures: where the packaged FMUs are (`make fmus` writes them), the harness binary."""
import csv
import os
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = pathlib.Path(os.environ.get("FMU_DIST", ROOT / "dist"))
# Every packaged FMU (the workspace decides which there are; `make fmus` packages them all).
MODELS = sorted(p.stem for p in (DIST / "fmi2").glob("*.fmu"))
VERSIONS = ["fmi2", "fmi3"]


def fmu_path(version: str, model: str) -> str:
    path = DIST / version / f"{model}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `make fmus` first")
    return str(path)


HARNESS = os.environ.get("HARNESS", str(ROOT / "target" / "release" / "harness"))


def harness(*args, env=None, cwd=None):
    """Run the harness with these arguments (captured, text)."""
    if not pathlib.Path(HARNESS).exists():
        pytest.fail(f"{HARNESS} is missing: run `cargo build --release`")
    return subprocess.run([HARNESS, *map(str, args)], capture_output=True, text=True, env=env, cwd=cwd)


def read_csv(path):
    """A harness CSV of numbers as {column: array}."""
    with open(path) as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


C_FMUS = ROOT / "tests" / "c-fmu"


def build_c_fmu(model, identifier, version, directory, defines=()):
    """Build the C test FMU `model` (tests/c-fmu/<model>.c and <model><version>.xml, whose
    modelIdentifier is `identifier`) for FMI `version` with gcc into `directory`/<identifier>.fmu;
    `defines` are extra -D flags."""
    platform = "x86_64-linux" if version == 3 else "linux64"
    directory.mkdir(parents=True, exist_ok=True)
    binary = directory / f"{identifier}.so"
    gcc = subprocess.run(["gcc", "-std=c99", "-D_DEFAULT_SOURCE", "-O1", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC",
                          "-fvisibility=hidden", f"-DFMI_VERSION={version}", *[f"-D{d}" for d in defines], C_FMUS / f"{model}.c",
                          "-o", binary, "-lm"], capture_output=True, text=True)
    assert gcc.returncode == 0, gcc.stderr
    fmu = directory / f"{identifier}.fmu"
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(C_FMUS / f"{model}{version}.xml", "modelDescription.xml")
        z.write(binary, f"binaries/{platform}/{identifier}.so")
    binary.unlink()
    return fmu
