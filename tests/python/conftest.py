"""Shared fixtures: where the packaged FMUs are (`make fmus` writes them), the harness binary."""
import csv
import os
import pathlib
import subprocess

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
