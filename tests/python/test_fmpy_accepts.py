"""Every FMU, both FMI versions: fmpy's validator and fmu-manipulation-toolbox's `fmutool -check`
find no problem, simulate_fmu runs the default experiment, an FMU state restored in fmpy
reproduces a run to the last bit, and fmpy reads every number parameter's declared range."""
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import MODELS, VERSIONS, fmu_path
from fmu_driver import Driver

CASES = [(v, m) for v in VERSIONS for m in MODELS]

# A run that moves every state: (start values, input name, input value).
EXCITATION = {
    "TwoMass": ({"z2_dot_0": 0.5}, "F", 1.0),
    "FlexibleBeam": ({"q1_0": 1e-3}, "tau", 0.1),
    "Gain": ({"k": 2.5}, "u", 3.0),
    "Pd": ({"Kp_1": 2.0}, "y_r_1", 1.0),
    "Planner": ({"duration": 1.0}, None, None),
    "Ofsmc": ({"phi": 0.5}, "y_r_1", 0.2),
    "FlexibleTwoLink": ({"q1_0": 0.01}, "tau_1", 0.1),
    "RigidTwoLink": ({"theta_2_dot_0": 0.5}, "tau_1", 10.0),
    "RigidArm2": ({"theta_2_dot_0": 0.5, "g": 9.81}, "tau_1", 10.0),
    "RigidArm3": ({"theta_3_dot_0": 0.5, "g": 9.81}, "tau_2", 10.0),
    "ComputedTorquePd": ({"Kp_1": 50.0}, "y_r_1", 0.2),
    "JointSensors": ({"tach_1_noise": 2e-3}, "theta_1_dot", 1.0),
    "HydraulicJoint": ({"k_i": 80.0}, "torque_command", 500.0),
    "EkfFdi": ({"q_accel": 0.02}, "tau_1", 5.0),
    "ComputedTorquePd3": ({"Kp_3": 50.0, "g": 9.81}, "y_r_3", 0.2),
    "Ofsmc3": ({"phi": 0.3}, "y_r_2", 0.2),
    "JointSensors3": ({"tach_3_noise": 2e-3}, "theta_3_dot", 1.0),
    "EkfFdi3": ({"q_accel": 0.02, "g": 9.81}, "tau_3", 5.0),
    "Planner3": ({"duration": 1.0, "goal_3": -0.5}, None, None),
    "Task": ({"tolerance": 0.01}, "tip_x", 1.0),
}
# Models whose outputs change in time under that excitation (the others are static maps).
MOVING = {"TwoMass", "FlexibleBeam", "Planner", "FlexibleTwoLink", "RigidTwoLink", "RigidArm2", "RigidArm3", "JointSensors", "JointSensors3", "HydraulicJoint", "EkfFdi", "EkfFdi3",
          "Planner3"}


def test_every_fmu_of_the_workspace_is_tested():
    assert len(MODELS) >= 14 and set(MODELS) == set(EXCITATION), "a new FMU needs an excitation here"


@pytest.mark.parametrize("version,model", CASES)
def test_validate_reports_no_problem(version, model):
    assert validate_fmu(fmu_path(version, model)) == []


def fmutool_check(path):
    """`fmutool -input PATH -check`: (passed, its log). It passes with the schema's and the
    standard's semantic checks clean."""
    fmutool = Path(sys.executable).parent / "fmutool"
    result = subprocess.run([fmutool, "-input", path, "-check"], capture_output=True, text=True, timeout=120)
    log = result.stdout + result.stderr
    passed = "seems to be compliant" in log and "No semantic error" in log and "ERROR" not in log
    return passed, log


@pytest.mark.parametrize("version,model", CASES)
def test_fmutool_check_finds_no_error(version, model):
    passed, log = fmutool_check(fmu_path(version, model))
    assert passed, log[-2000:]


def test_fmutool_check_finds_a_name_used_twice(tmp_path):
    # The check above can fail: Gain with its output renamed to its input's name.
    with zipfile.ZipFile(fmu_path("fmi2", "Gain")) as z:
        z.extractall(tmp_path / "g")
    md = tmp_path / "g" / "modelDescription.xml"
    text = md.read_text()
    assert 'name="y" valueReference="5"' in text
    md.write_text(text.replace('name="y" valueReference="5"', 'name="u" valueReference="5"'))
    shutil.make_archive(str(tmp_path / "bad"), "zip", tmp_path / "g")
    passed, log = fmutool_check(tmp_path / "bad.zip")
    assert not passed and "Name 'u' is used by several variables" in log, log[-2000:]


@pytest.mark.parametrize("version,model", CASES)
def test_simulate_default_experiment(version, model):
    path = fmu_path(version, model)
    md = read_model_description(path)
    result = simulate_fmu(path, output_interval=float(md.defaultExperiment.stepSize))
    stop = float(md.defaultExperiment.stopTime)
    assert result["time"][-1] == pytest.approx(stop, abs=1e-12)
    assert len(result) == round(stop / float(md.defaultExperiment.stepSize)) + 1
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name])), name


@pytest.mark.parametrize("version,model", CASES)
def test_fmu_state_round_trip_reproduces_the_run_exactly(version, model):
    start, input_name, input_value = EXCITATION[model]
    outputs = [v.name for v in read_model_description(fmu_path(version, model)).modelVariables
               if v.causality == "output" and v.type in ("Real", "Float64")]
    d = Driver(fmu_path(version, model))
    d.initialize(start)
    if input_name:
        d.set(input_name, input_value)
    h = 1e-3
    for k in range(200):
        d.step(k * h, h)
    state = d.get_state()
    blob = d.serialize(state)

    def run_on():
        rows = []
        for k in range(200, 400):
            d.step(k * h, h)
            rows.append(d.get(*outputs))
        return np.array(rows)

    first = run_on()
    d.set_state(state)
    second = run_on()
    restored = d.deserialize(blob)
    d.set_state(restored)
    third = run_on()
    d.free_state(state)
    d.free_state(restored)
    d.close()
    assert np.array_equal(first, second)
    assert np.array_equal(first, third)
    assert (np.ptp(first, axis=0).max() > 0) == (model in MOVING)


@pytest.mark.parametrize("version", VERSIONS)
def test_reset_returns_to_the_state_after_instantiation(version):
    d = Driver(fmu_path(version, "TwoMass"))
    d.initialize({"z2_dot_0": 0.5})
    for k in range(100):
        d.step(k * 1e-3, 1e-3)
    moved = d.get("x2")[0]
    d.fmu.reset()
    d.initialize({"z2_dot_0": 0.5})
    assert d.get("x2")[0] == 0.0
    for k in range(100):  # time starts at 0 again: a step from 0 is accepted
        d.step(k * 1e-3, 1e-3)
    assert d.get("x2")[0] == moved
    d.close()


def test_simulate_fmu_in_a_loop_leaves_no_library_loaded():
    # An FMU's library holds a reference to itself while an instance lives (fmu-abi's handle.rs:
    # ecos unloads it between two instances otherwise) and gives it back with the last one, so
    # fmpy's loop of extract, load, run, free, unload leaves nothing mapped. A permanent pin
    # (RTLD_NODELETE) would keep one library, and its deleted file, per run.
    def mapped():
        with open("/proc/self/maps") as maps:
            return sum("HydraulicJoint.so" in line for line in maps)

    # At most as many as before: an instance another test left to the garbage collector may be
    # freed meanwhile, never one of these kept.
    before = mapped()
    for _ in range(10):
        simulate_fmu(fmu_path("fmi2", "HydraulicJoint"), stop_time=0.01)
    assert mapped() <= before


@pytest.mark.parametrize("version,model", CASES)
def test_fmpy_reads_every_number_parameter_s_range_and_its_start_lies_in_it(version, model, tmp_path, capsys):
    """fmpy gives every Float64/Real and Int32/Integer parameter's declared min and max; the
    start is within them, and a value past max is refused by the FMU, its message naming the
    parameter. (The instance is freed and its library unloaded here: simulate_fmu leaves both
    behind when a set fails, and a container FMU loaded later in the process then crashed.)"""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave
    path = fmu_path(version, model)
    md = read_model_description(path)
    numbers = [v for v in md.modelVariables if v.causality == "parameter" and v.type in ("Real", "Float64", "Integer", "Int32")]
    assert numbers, model
    for v in numbers:
        assert v.min is not None and v.max is not None, f"{model}.{v.name}"
        assert float(v.min) <= float(v.start) <= float(v.max), f"{model}.{v.name}: {v.start} in [{v.min}, {v.max}]"
    first = next(v for v in numbers if v.type in ("Real", "Float64"))
    beyond = float(first.max) + max(abs(float(first.max)), 1.0)
    unzipped = extract(path, unzipdir=tmp_path / "fmu")
    slave = (FMU2Slave if version == "fmi2" else FMU3Slave)(guid=md.guid, unzipDirectory=unzipped,
                                                           modelIdentifier=md.coSimulation.modelIdentifier, instanceName="range")
    slave.instantiate(loggingOn=True)
    try:
        with pytest.raises(Exception):
            (slave.setReal if version == "fmi2" else slave.setFloat64)([first.valueReference], [beyond])
    finally:
        slave.freeInstance()
        slave.freeLibrary()
    printed = capsys.readouterr().out
    assert first.name in printed and "outside its declared range" in printed, printed
