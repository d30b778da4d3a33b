"""The harness in the FMI cross-check rules' run mode: input signals (`--input <Model>_in.csv`),
an options file (`--ref-opt <Model>_ref.opt`), a tolerance given to the FMUs (`--rtol`), and a
single FMU's columns named bare, checked against fmpy running the same FMUs on the same files
(fmpy's cross-check validation and its own input interpolation)."""
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.util import read_csv as fmpy_csv

from conftest import VERSIONS, fmu_path, harness

OPT = "StartTime, 0.0\nStopTime, 2.0\nStepSize, 0.001\nRelTol, 1e-6\n"


def run(tmp_path, fmu, *args, name="out"):
    out = tmp_path / f"{name}.csv"
    result = harness("run", fmu, "--output", out, "--quiet", *args)
    assert result.returncode == 0, result.stderr
    return np.genfromtxt(out, delimiter=",", names=True, deletechars=""), result


@pytest.mark.parametrize("version", VERSIONS)
def test_a_run_from_the_rules_files_equals_fmpys_and_passes_its_validation(tmp_path, version):
    # TwoMass driven by a force with a ramp and a jump (a time written twice), from
    # TwoMass_in.csv and TwoMass_ref.opt as the rules lay them out.
    (tmp_path / "in.csv").write_text('"time","F"\n0,0\n1,1\n1,2\n2,2\n')
    (tmp_path / "ref.opt").write_text(OPT)
    fmu = fmu_path(version, "TwoMass")
    ours, _ = run(tmp_path, fmu, "--input", tmp_path / "in.csv", "--ref-opt", tmp_path / "ref.opt", "--observe", "x1,x2,z2_dot")
    assert ours.dtype.names == ("time", "x1", "x2", "z2_dot"), "a single FMU's columns are bare"
    assert len(ours) == 2001 and ours["time"][-1] == 2.0
    theirs = simulate_fmu(fmu, stop_time=2.0, step_size=1e-3, output_interval=1e-3, relative_tolerance=1e-6,
                          input=fmpy_csv(str(tmp_path / "in.csv")), output=["x1", "x2", "z2_dot"])
    assert validate_result(result=theirs, reference=ours, t_start=0.0, t_stop=2.0) is None
    for name in ("x1", "x2", "z2_dot"):
        # The same FMU given the same inputs at the same points (fmpy interpolates as the
        # rules say): measured 2.6e-13 m; 1e-9 of the range leaves room for the last bits of
        # fmpy's float time.
        assert np.abs(theirs[name] - ours[name]).max() <= 1e-9 * np.ptp(ours[name]), name
    assert np.ptp(ours["x1"]) > 0.1, "the force moves the masses"


def test_inputs_are_interpolated_as_the_rules_say(tmp_path):
    # The Planner's inputs as it sees them (inputs are observable): a continuous Real linear
    # between rows, the later of two rows at one time from that time on; a discrete Boolean
    # held from the last row at or before the time; the first row before, the last after.
    (tmp_path / "in.csv").write_text('"time","available_torque_1","locked_1"\n0.1,5,0\n0.3,9,0\n0.3,2,1\n0.35,4,0\n0.5,4,1\n')
    ours, _ = run(tmp_path, fmu_path("fmi2", "Planner"), "--input", tmp_path / "in.csv", "--stop-time", 0.6, "--step-size", 0.01,
                  "--observe", "available_torque_1,locked_1")
    t = np.round(np.arange(61) * 0.01, 12)
    torque = np.interp(t, [0.1, 0.3], [5, 9])
    torque[t >= 0.3] = np.interp(t[t >= 0.3], [0.3, 0.35], [2, 4])
    locked = np.select([t >= 0.5, t >= 0.35, t >= 0.3], [1, 0, 1], 0)
    assert np.allclose(ours["time"], t, rtol=0, atol=1e-12)
    assert np.abs(ours["available_torque_1"] - torque).max() <= 1e-12
    assert np.array_equal(ours["locked_1"], locked), "Booleans are written 0 and 1"


def test_the_tolerance_reaches_the_fmu_as_fmpys_does(tmp_path):
    # FlexibleBeam's integrator takes the importer's tolerance (toleranceDefined) over its rtol
    # parameter: at 1e-3 its modes differ from the default 1e-10 run, and equal fmpy's run
    # given the same relative_tolerance.
    fmu = fmu_path("fmi2", "FlexibleBeam")
    args = ["--set", "tau=0.1", "--set", "FlexibleBeam.q1_0=1e-3", "--stop-time", 2, "--step-size", 0.01, "--observe", "q1"]
    loose, _ = run(tmp_path, fmu, *args, "--rtol", 1e-3, name="loose")
    tight, _ = run(tmp_path, fmu, *args, name="tight")
    assert np.abs(loose["q1"] - tight["q1"]).max() > 1e-6, "the tolerance changes the integration"
    theirs = simulate_fmu(fmu, stop_time=2.0, step_size=0.01, output_interval=0.01, relative_tolerance=1e-3,
                          start_values={"tau": 0.1, "q1_0": 1e-3}, output=["q1"])
    # Same FMU, same tolerance, same points: measured equal to the last bits.
    assert np.abs(theirs["q1"] - loose["q1"]).max() <= 1e-12


def test_a_result_over_the_rules_size_cap_is_named_with_the_thinning_that_fits(tmp_path):
    (tmp_path / "ref.opt").write_text("StartTime, 0.0\nStopTime, 40.0\nStepSize, 0.001\nRelTol, 1e-6\n")
    fmu = fmu_path("fmi2", "FlexibleBeam")
    _, result = run(tmp_path, fmu, "--ref-opt", tmp_path / "ref.opt", name="big")
    assert (tmp_path / "big.csv").stat().st_size > 10**6
    assert "over the cross-check rules' 1 MB" in result.stderr, result.stderr
    every = result.stderr.split("--output-every ")[1].split(")")[0]
    thin, _ = run(tmp_path, fmu, "--ref-opt", tmp_path / "ref.opt", "--output-every", every, name="thin")
    assert (tmp_path / "thin.csv").stat().st_size <= 10**6
    assert thin["time"][-1] == 40.0, "the last point is kept"


@pytest.mark.parametrize("text, message", [
    ('"time","nothere"\n0,1\n', 'column "nothere" is not an input of Gain (its inputs: u)'),
    ('"time","u"\n0,1\n1,2\n0.5,3\n', "in.csv:4: time 0.5 is before the row above's 1"),
    ('"time","u"\n0,one\n', 'in.csv:2: u: "one" is not a finite number'),
])
def test_a_bad_input_file_is_named_with_its_line(tmp_path, text, message):
    (tmp_path / "in.csv").write_text(text)
    result = harness("run", fmu_path("fmi2", "Gain"), "--input", tmp_path / "in.csv", "--output", tmp_path / "o.csv", "--quiet")
    assert result.returncode != 0 and message in result.stderr, result.stderr


def test_a_bad_options_file_is_named(tmp_path):
    (tmp_path / "ref.opt").write_text("StartTime, 0.0\nStopTime, 1.0\nStepSize, 0.01\n")
    result = harness("run", fmu_path("fmi2", "Gain"), "--ref-opt", tmp_path / "ref.opt", "--output", tmp_path / "o.csv", "--quiet")
    assert result.returncode != 0 and "ref.opt: RelTol is missing" in result.stderr, result.stderr


@pytest.fixture(scope="module")
def artefacts(tmp_path_factory):
    """`make crosscheck-artefacts` into a temporary folder (the xtask binary the workspace build
    made, the FMUs of FMU_DIST): the model folders by (FMI version, model)."""
    import subprocess
    from conftest import DIST, ROOT
    out = tmp_path_factory.mktemp("crosscheck")
    result = subprocess.run([str(ROOT / "target" / "release" / "xtask"), "crosscheck-artefacts", str(DIST), str(out)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return {(d.parts[-6], d.name): d for d in out.glob("fmus/*/cs/*/SelfRepairingArm/*/*")}


def test_every_fmu_ships_in_the_cross_check_layout_and_passes_fmpys_validation(artefacts):
    import zipfile
    from fmpy.cross_check.validate_vendor_repo import read_csv as rules_csv, validate_test_fmu
    from fmpy.util import read_ref_opt_file
    from conftest import MODELS
    assert sorted(artefacts) == sorted((v, m) for v in ("2.0", "3.0") for m in MODELS)
    for (version, model), folder in sorted(artefacts.items()):
        assert validate_test_fmu(str(folder)) == [], (version, model)
        opts = read_ref_opt_file(str(folder / f"{model}_ref.opt"))
        reference = rules_csv(str(folder / f"{model}_ref.csv"))
        assert 2 <= len(reference.dtype.names) <= 11, "time and at most 10 variables, as the rules recommend"
        inputs = folder / f"{model}_in.csv"
        theirs = simulate_fmu(str(folder / f"{model}.fmu"), start_time=opts["StartTime"], stop_time=opts["StopTime"],
                              step_size=opts["StepSize"], output_interval=opts["StepSize"], relative_tolerance=opts["RelTol"],
                              input=fmpy_csv(str(inputs)) if inputs.exists() else None, output=list(reference.dtype.names[1:]))
        assert validate_result(result=theirs, reference=reference, t_start=opts["StartTime"], t_stop=opts["StopTime"]) is None, model
        for name in reference.dtype.names[1:]:
            # fmpy importing the artefact reproduces the harness's reference point for point:
            # measured 8.3e-11 of the range at most (HydraulicJoint at its RelTol 1e-8).
            ours = np.interp(reference["time"], theirs["time"], theirs[name].astype(float))
            assert np.abs(ours - reference[name]).max() <= 1e-9 * (np.ptp(reference[name]) or 1), (version, model, name)
        with zipfile.ZipFile(folder / f"{model}.fmu") as z:
            assert z.read(f"documentation/{model}_ref.csv") == (folder / f"{model}_ref.csv").read_bytes()
            page = z.read("documentation/index.html").decode()
        assert f"<h1>{model}</h1>" in page and f'href="{model}_ref.csv"' in page


def test_an_artefacts_inputs_are_what_its_model_sees_in_a_shipped_experiment(artefacts):
    # Pd's first system is example1_pd: its reference input y_r_1 is the bound step to 1 m and
    # y_1 the plant's x1, which rises towards it; Gain is in no system: its input ramps 0 to 1.
    pd = np.genfromtxt(artefacts[("2.0", "Pd")] / "Pd_in.csv", delimiter=",", names=True)
    assert np.all(pd["y_r_1"] == 1.0) and pd["y_1"][0] == 0.0 and 0.9 < pd["y_1"][-1] < 1.1
    gain = np.genfromtxt(artefacts[("3.0", "Gain")] / "Gain_in.csv", delimiter=",", names=True)
    assert list(gain["u"]) == [0.0, 1.0]
