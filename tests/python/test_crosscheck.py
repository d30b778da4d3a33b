"""Cross-tool validation as a product:
- the harness in the FMI cross-check rules' run mode: input signals (`--input <Model>_in.csv`),
  an options file (`--ref-opt <Model>_ref.opt`), a tolerance given to the FMUs (`--rtol`), a
  single FMU's columns named bare, checked against fmpy running the same FMUs on the same files;
- `make crosscheck-artefacts`: every FMU in the rules' layout, passing fmpy's validation;
- `harness crosscheck`: a system in the harness, libcosim, ecos and fmpy, the alignment inferred,
  disagreements named with their causes."""
import re
import shutil
import time
import zipfile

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


@pytest.mark.parametrize("version", VERSIONS)
def test_the_tolerance_reaches_the_fmu_as_fmpys_does(tmp_path, version):
    # FlexibleBeam's integrator takes the importer's tolerance (toleranceDefined: FMI 2.0's
    # fmi2SetupExperiment, FMI 3.0's fmi3EnterInitializationMode) over its rtol parameter: at
    # 1e-3 its modes differ from the default 1e-10 run, and equal fmpy's run given the same
    # relative_tolerance.
    fmu = fmu_path(version, "FlexibleBeam")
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


def crosscheck(tmp_path, system, *args):
    """`harness crosscheck` with this interpreter (which has the peers' packages): its exit code,
    stderr and JSON report."""
    import json
    import sys
    report = tmp_path / "report"
    result = harness("crosscheck", system, "--python", sys.executable, "--report", report, *args)
    summary = json.loads((report / "report.json").read_text()) if (report / "report.json").exists() else None
    return result, summary, report


def by_tool(summary):
    return {t["tool"]: t for t in summary["tools"]}


def test_crosscheck_of_example1_agrees_in_every_tool_and_infers_ecos_extra_pass(tmp_path):
    from conftest import ROOT
    result, summary, report = crosscheck(tmp_path, ROOT / "systems" / "example1_pd.ssd")
    assert result.returncode == 0, result.stderr
    tools = by_tool(summary)
    assert {t: tools[t]["status"] for t in tools} == {"libcosim": "agrees", "ecos": "agrees", "fmpy": "agrees"}
    shifts = {t: {a["signal"]: a["shift"] for a in tools[t]["signals"]} for t in tools}
    # Known by construction: libcosim and fmpy row for row here (README: fmpy's two offsets
    # cancel on a loop at rest); ecos shows the direct-feedthrough pd.u_1 one row early.
    assert set(shifts["libcosim"].values()) == {0} and set(shifts["fmpy"].values()) == {0}
    assert shifts["ecos"]["pd.u_1"] == 1 and shifts["ecos"]["plant.x1"] == 0
    assert "| plant.x1 | pass" in (report / "report.md").read_text()


def test_crosscheck_names_the_binding_two_tools_leave_out(tmp_path):
    from conftest import ROOT
    result, summary, report = crosscheck(tmp_path, ROOT / "systems" / "example3_consistent.ssd", "--observe", "plant.theta_1,ofsmc.u_1")
    assert result.returncode != 0 and "libcosim, ecos did not agree" in result.stderr, result.stderr
    tools = by_tool(summary)
    for tool in ("libcosim", "ecos"):
        assert tools[tool]["status"] == "disagrees"
        assert f"ofsmc.design = two_link is an FMI 2 Enumeration, which {tool} leaves out: it runs with the start value two_mass" in tools[tool]["causes"]
        assert (report / f"{tool}-plant_theta_1.png").exists()
    # fmpy sets the enumeration and agrees; its labels are one step early (its row i is ours i + 1).
    assert tools["fmpy"]["status"] == "agrees" and tools["fmpy"]["shift"] == 1 and tools["fmpy"]["label_offset"] == -1
    page = (report / "report.html").read_text()
    assert '<img src="libcosim-plant_theta_1.png"' in page and "<b>FAIL" in page


def closed_loop_here(tmp_path):
    """TwoMass under F = -5 x1 from a Gain, built in the test (outside systems/)."""
    from systems import ssd
    path = tmp_path / "loop.ssd"
    path.write_text(ssd([("plant", fmu_path("fmi2", "TwoMass"), {"z2_dot_0": 0.5}), ("ctrl", fmu_path("fmi2", "Gain"), {"k": -5.0})],
                        [("plant.x1", "ctrl.u"), ("ctrl.y", "plant.F")], 2.0))
    return path


def test_crosscheck_of_a_system_built_here_agrees_and_a_planted_binding_is_found(tmp_path):
    loop = closed_loop_here(tmp_path)
    result, summary, _ = crosscheck(tmp_path, loop, "--allow-outside-sources", "--step-size", 1e-3)
    assert result.returncode == 0, result.stderr
    assert all(t["status"] == "agrees" for t in summary["tools"])
    # A wrong binding in ecos's run only: it disagrees on the loop's signals and says why.
    result, summary, _ = crosscheck(tmp_path, loop, "--allow-outside-sources", "--step-size", 1e-3, "--set-for", "ecos:ctrl.k=-4")
    assert result.returncode != 0
    tools = by_tool(summary)
    assert tools["libcosim"]["status"] == tools["fmpy"]["status"] == "agrees"
    failing = {a["signal"] for a in tools["ecos"]["signals"] if not a["pass"]}
    assert {"plant.x1", "ctrl.y"} <= failing, failing
    assert "--set-for changed ctrl.k=-4 in this tool's run only" in tools["ecos"]["causes"]


def test_crosscheck_infers_the_delays_a_chain_has_by_design(tmp_path):
    # Planner (quintic, no feedthrough) -> Gain -> Gain. Every tool couples by Jacobi, one step
    # per connection, as the harness does: libcosim row for row. fmpy labels a step's outputs
    # with its start: one row, every signal (the source starts at 0, as fmpy's connections do).
    from systems import ssd
    path = tmp_path / "chain.ssd"
    path.write_text(ssd([("reference", fmu_path("fmi2", "Planner"), {"goal_1": 1.0, "duration": 1.0}),
                         ("g1", fmu_path("fmi2", "Gain"), {"k": 2.0}), ("g2", fmu_path("fmi2", "Gain"), {"k": 3.0})],
                        [("reference.y_r_1", "g1.u"), ("g1.y", "g2.u")], 1.5))
    result, summary, _ = crosscheck(tmp_path, path, "--allow-outside-sources", "--step-size", 1e-3, "--tools", "harness,libcosim,fmpy",
                                    "--observe", "reference.y_r_1,g1.y,g2.y")
    assert result.returncode == 0, result.stderr
    tools = by_tool(summary)
    assert [a["shift"] for a in tools["libcosim"]["signals"]] == [0, 0, 0]
    assert [a["shift"] for a in tools["fmpy"]["signals"]] == [1, 1, 1]


def test_crosscheck_of_one_fmu_gives_every_tool_the_set_values(tmp_path):
    result, summary, _ = crosscheck(tmp_path, fmu_path("fmi2", "TwoMass"), "--set", "F=0.3", "--stop-time", 2, "--observe", "x1,x2")
    assert result.returncode == 0, result.stderr
    tools = by_tool(summary)
    assert tools["ecos"]["status"] == "skipped", "ecos runs systems only"
    for tool in ("libcosim", "fmpy"):
        assert tools[tool]["status"] == "agrees"
        # The force moved the masses in every run (the band is mostly relative to the range).
        assert tools[tool]["signals"][0]["allowed"] > 1e-7


def test_crosscheck_of_a_system_gives_every_tool_the_set_values(tmp_path):
    # Example 1 with its step at 0.5 m instead of 1: the peers get it as a binding of the SSP
    # they read (had they kept 1 m, x1 would disagree by about 0.5 m).
    from conftest import ROOT
    result, summary, _ = crosscheck(tmp_path, ROOT / "systems" / "example1_pd.ssd", "--set", "pd.y_r_1=0.5", "--stop-time", 5,
                                    "--observe", "plant.x1")
    assert result.returncode == 0, result.stderr
    assert all(t["status"] == "agrees" for t in summary["tools"])
    with zipfile.ZipFile(tmp_path / "report" / "system.ssp") as z:
        text = z.read("SystemStructure.ssd").decode()
    assert '<ssv:Real value="0.5"/>' in text and '<ssv:Real value="1.0"/>' not in text, "the set value replaces the binding"


def test_a_system_name_that_climbs_out_names_a_report_folder_inside_the_working_one(tmp_path):
    # The default report folder is crosscheck-<system name>: a name with "/../" must not become
    # a path out of the working folder (nor run a script written there).
    import sys
    from conftest import ROOT
    source = (ROOT / "systems" / "example1_pd.ssd").read_text()
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    ssd = work / "sys.ssd"
    text = re.sub(r'(<ssd:SystemStructureDescription[^>]*\bname=")[^"]*"', r'\1/../../escaped"', source, count=1)
    text = re.sub(r'(<ssd:System\b[^>]*\bname=")[^"]*"', r'\1/../../escaped"', text, count=1)
    ssd.write_text(text)
    (work / "fmus").mkdir()
    for fmu in re.findall(r'source="fmus/([^"]+)"', text):
        shutil.copy(ROOT / "systems" / "fmus" / fmu, work / "fmus" / fmu)
    result = harness("crosscheck", ssd, "--tools", "harness,fmpy", "--python", sys.executable, "--stop-time", "0.1", cwd=work)
    made = [p.name for p in work.iterdir() if p.is_dir() and p.name != "fmus"]
    assert made == ["crosscheck-_.._.._escaped"], (made, result.stderr)
    assert not (tmp_path / "escaped").exists() and not (tmp_path / "a" / "escaped").exists()


def test_a_peer_that_hangs_is_killed_at_the_peer_timeout_and_reported(tmp_path):
    """The misbehaving C FMU hangs in fmpy's run only (`--set-for`): killed after
    --peer-timeout, the report says so, and the cross-check ends instead of waiting for ever."""
    from conftest import build_c_fmu
    fmu = build_c_fmu("misbehave", "Misbehave", 3, tmp_path / "fmu")
    clock = time.monotonic()
    result, summary, report = crosscheck(tmp_path, fmu, "--tools", "harness,fmpy", "--set-for", "fmpy:mode=7",
                                         "--peer-timeout", 3, "--stop-time", 1, "--step-size", 0.1)
    assert time.monotonic() - clock < 30
    assert result.returncode != 0 and by_tool(summary)["fmpy"]["status"] == "failed", result.stderr
    assert "killed by the harness: fmpy ran longer than --peer-timeout 3 s" in (report / "fmpy.log").read_text()
    assert not [p for p in report.iterdir() if p.name.startswith(".fmpy-output")], "the capture file is removed"
