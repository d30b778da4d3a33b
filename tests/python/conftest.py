"""Shared fixtures: where the packaged FMUs are (`make fmus` writes them)."""
import os
import pathlib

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
