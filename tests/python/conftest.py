"""Shared fixtures: where the packaged FMUs are (`make fmus` writes them)."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = pathlib.Path(os.environ.get("FMU_DIST", ROOT / "dist"))
MODELS = ["TwoMass", "FlexibleBeam", "Gain", "Pd", "Planner", "Ofsmc", "FlexibleTwoLink", "RigidTwoLink", "ComputedTorquePd", "JointSensors", "HydraulicJoint", "EkfFdi"]
VERSIONS = ["fmi2", "fmi3"]


def fmu_path(version: str, model: str) -> str:
    path = DIST / version / f"{model}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `make fmus` first")
    return str(path)
