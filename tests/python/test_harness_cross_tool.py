"""The harness (our master) against other tools:
- one FMU in the harness equals fmpy.simulate_fmu on the same grid;
- an FMU exported by pythonfmu (another vendor) runs coupled with ours;
- the same SSP of FMI 2.0 FMUs gives the same trajectories in the harness (Jacobi), libcosim
  (libcosimpy) and fmpy's simulate_ssp."""
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT, VERSIONS, fmu_path, harness, read_csv
from peers import run_ecos, run_fmpy, run_libcosim
from systems import ssd

CASES = {
    "TwoMass": ({"z2_dot_0": 0.5, "F": 0.3}, ["x1", "x2", "z1_dot", "z2_dot"]),
    "FlexibleBeam": ({"tau": 0.1, "q1_0": 1e-3}, ["theta", "q1", "q3", "tip_deflection"]),
}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", CASES)
def test_one_fmu_in_the_harness_equals_fmpy_simulate_fmu(tmp_path, version, model):
    start, outputs = CASES[model]
    path = fmu_path(version, model)
    sets = [a for name, value in start.items() for a in ("--set", f"{model}.{name}={value}")]
    run = harness("run", path, "--stop-time", 2.0, "--step-size", 1e-3, "--observe",
                  ",".join(f"{model}.{o}" for o in outputs), "--output", tmp_path / "h.csv", "--quiet", *sets)
    assert run.returncode == 0, run.stderr
    ours = read_csv(tmp_path / "h.csv")
    theirs = simulate_fmu(path, stop_time=2.0, step_size=1e-3, output_interval=1e-3,
                          start_values=start, output=outputs)
    assert np.array_equal(ours["time"], theirs["time"])
    for o in outputs:
        scale = np.abs(theirs[o]).max()
        # fmpy computes each step size as a difference of communication points, the harness
        # uses h itself: the integrators see step sizes that differ in the last bit.
        # Measured: at most 1.6e-12 of the range (FlexibleBeam q3), 0 for TwoMass.
        assert np.abs(ours[o] - theirs[o]).max() <= 1e-11 * scale, o  # bare names, as fmpy's


def test_output_every_records_every_nth_point_and_the_last(tmp_path):
    # 2 s at 1 ms is 2000 steps; every 300th gives 0, 0.3, ..., 1.8, then the end, whose
    # values equal the full record's (a campaign reads its outcome from the last row).
    path = fmu_path("fmi2", "TwoMass")
    args = ["run", path, "--stop-time", 2.0, "--step-size", 1e-3, "--observe", "TwoMass.x1", "--quiet", "--set", "TwoMass.F=0.3"]
    assert harness(*args, "--output", tmp_path / "all.csv").returncode == 0
    run = harness(*args, "--output-every", 300, "--output", tmp_path / "some.csv")
    assert run.returncode == 0, run.stderr
    full, some = read_csv(tmp_path / "all.csv"), read_csv(tmp_path / "some.csv")
    assert np.allclose(some["time"], [0.3 * k for k in range(7)] + [2.0], rtol=0, atol=1e-12)
    picked = [0, 300, 600, 900, 1200, 1500, 1800, 2000]
    assert np.array_equal(some["x1"], full["x1"][picked])


SCALE = '''
from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class Scale(Fmi2Slave):
    """y = a u + b"""

    author = "test"
    description = "Affine map exported by pythonfmu"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.a, self.b, self.u, self.y = 2.0, 1.0, 0.0, 0.0
        self.register_variable(Real("a", causality=Fmi2Causality.parameter, variability="fixed"))
        self.register_variable(Real("b", causality=Fmi2Causality.parameter, variability="fixed"))
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("y", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.y = self.a * self.u + self.b
        return True
'''


def test_a_pythonfmu_fmu_couples_with_ours(tmp_path):
    (tmp_path / "Scale.py").write_text(SCALE)
    build = subprocess.run([os.sys.executable, "-m", "pythonfmu", "build", "-f", "Scale.py", "-d", "."],
                           cwd=tmp_path, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    (tmp_path / "s.ssd").write_text(ssd(
        [("gain", fmu_path("fmi2", "Gain"), {"k": 3.0, "u": 1.0}), ("scale", tmp_path / "Scale.fmu", {"a": 2.0, "b": 1.0})],
        [("gain.y", "scale.u")], 0.01))
    # pythonfmu's binary expects the host to have libpython loaded and its package importable.
    libpython = Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("INSTSONAME")
    env = dict(os.environ, LD_PRELOAD=str(libpython), PYTHONPATH=sysconfig.get_paths()["purelib"])
    run = harness("run", tmp_path / "s.ssd", "--allow-outside-sources", "--step-size", 1e-3, "--output", tmp_path / "out.csv", "--quiet", env=env)
    assert run.returncode == 0, run.stderr
    out = read_csv(tmp_path / "out.csv")
    # Jacobi: scale.y = 2 * gain.y(t_k) + 1 = 7 from the first step on; it starts at its own 0.
    assert out["gain.y"][0] == 3.0
    assert out["scale.y"][0] == 0.0
    assert np.all(out["scale.y"][1:] == 7.0)
    # Without libpython preloaded, the harness says what is missing and how to fix it.
    plain = harness("run", tmp_path / "s.ssd", "--allow-outside-sources", "--step-size", 1e-3, "--quiet")
    assert plain.returncode != 0
    assert "undefined symbol: _Py" in plain.stderr and "needs libpython" in plain.stderr and "LD_PRELOAD" in plain.stderr, plain.stderr



def closed_loop(tmp_path):
    """TwoMass under proportional force feedback F = -5 x1 from a Gain, mass 2 kicked (FMI 2.0),
    written by the harness as an .ssp that all three tools read."""
    (tmp_path / "loop.ssd").write_text(ssd(
        [("plant", fmu_path("fmi2", "TwoMass"), {"z2_dot_0": 0.5}), ("ctrl", fmu_path("fmi2", "Gain"), {"k": -5.0})],
        [("plant.x1", "ctrl.u"), ("ctrl.y", "plant.F")], 2.0))
    export = harness("export-ssp", tmp_path / "loop.ssd", tmp_path / "loop.ssp", "--allow-outside-sources", "--step-size", 1e-3)
    assert export.returncode == 0, export.stderr
    return tmp_path / "loop.ssp"


def test_the_same_ssp_runs_alike_in_the_harness_libcosim_and_fmpy(tmp_path):
    ssp = closed_loop(tmp_path)
    names = ["plant.x1", "plant.x2", "ctrl.y"]
    run = harness("run", ssp, "--output", tmp_path / "h.csv", "--observe", ",".join(names), "--quiet")
    assert run.returncode == 0, run.stderr
    ours = read_csv(tmp_path / "h.csv")
    assert len(ours["time"]) == 2001 and ours["time"][-1] == 2.0
    assert np.abs(ours["plant.x1"]).max() > 0.01, "the loop moves"

    cosim = run_libcosim(ssp, tmp_path / "unpacked", names)
    n = len(cosim["time"])
    assert n >= 2000
    assert np.allclose(cosim["time"], ours["time"][:n], rtol=0, atol=1e-12)
    for name in names:
        # Same Jacobi semantics. libcosim's communication points are integer nanoseconds, ours
        # start + k h: the FMU sees times that differ in the last bit. Measured: 1.9e-13 of the
        # range at most (ctrl.y), the first difference at step 9.
        diff = np.abs(cosim[name] - ours[name][:n]).max()
        assert diff <= 1e-12 * np.abs(ours[name]).max(), (name, diff)

    # fmpy's simulate_ssp ignores the components' parameter bindings and takes one set for the
    # whole system: the export ships it (resources/parameters.ssv, instance.variable names).
    theirs = run_fmpy(ssp)
    # fmpy labels the outputs after the step from t with t, and its float time sum takes one
    # step more (2001 steps, last label 1.9999999999998905): compare row i with our row i + 1.
    assert len(theirs) == 2001
    for name in names:
        diff = np.abs(theirs[name][:2000] - ours[name][1:2001]).max()
        # Its communication points are a running float sum: step sizes differ in the last bits.
        assert diff <= 1e-15, (name, diff)


def test_every_shipped_system_declares_its_connectors_units_as_the_fmus_do():
    # Independent of the harness's reader: fmpy reads each FMU's units and their definitions;
    # every Real connector of an FMU variable with a unit names that unit, defined in the SSD's
    # <ssd:Units> with the FMU's base-unit exponents, factor and offset.
    import xml.etree.ElementTree as ET
    from fmpy import read_model_description
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription", "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    keys = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"]
    checked = 0
    for ssd in sorted((ROOT / "systems").glob("*.ssd")):
        root = ET.parse(ssd).getroot()
        defined = {}
        for unit in root.findall("ssd:Units/ssc:Unit", ns):
            b = unit.find("ssc:BaseUnit", ns).attrib
            defined[unit.get("name")] = ([int(b.get(k, 0)) for k in keys], float(b.get("factor", 1)), float(b.get("offset", 0)))
        for component in root.iter(f"{{{ns['ssd']}}}Component"):
            md = read_model_description(str(ssd.parent / component.get("source")))
            fmu_units = {u.name: u.baseUnit for u in md.unitDefinitions}
            units = {v.name: v.unit or (v.declaredType.unit if v.declaredType else None) for v in md.modelVariables}
            for connector in component.findall("ssd:Connectors/ssd:Connector", ns):
                real = connector.find("ssc:Real", ns)
                if real is None:
                    continue
                want = units[connector.get("name")]
                assert real.get("unit") == want, (ssd.name, component.get("name"), connector.get("name"))
                if want:
                    b = fmu_units[want]
                    assert defined[want] == ([getattr(b, k) for k in keys], b.factor, b.offset), (ssd.name, want)
                    checked += 1
    assert checked > 500, checked


def test_a_system_that_needs_gauss_seidel_is_exported_with_the_jacobi_step_it_needs(tmp_path):
    # fdi_hydraulic (stiff pressure loops) runs Gauss-Seidel at 1 ms. The exporter halves the
    # step until Jacobi stays stable over 2 s and records it; checked here by running the
    # exported SSP under Jacobi at that step (stable: bounded as the Gauss-Seidel run) and at
    # twice it (runs away or fails), independently of the exporter's own criterion's code.
    out = tmp_path / "h.ssp"
    result = harness("export-ssp", ROOT / "systems" / "fdi_hydraulic.ssd", out)
    assert result.returncode == 0, result.stderr
    assert "recorded as jacobiStepSize" in result.stderr, result.stderr
    with zipfile.ZipFile(out) as z:
        text = z.read("SystemStructure.ssd").decode()
    step = float(text.split('jacobiStepSize="')[1].split('"')[0])
    assert step == 0.000125, step

    def run(algorithm, h):
        csv_out = tmp_path / f"{algorithm}{h}.csv"
        r = harness("run", out, "--algorithm", algorithm, "--step-size", h, "--stop-time", 2, "--observe", "joint2.torque",
                    "--output", csv_out, "--quiet")
        return r.returncode == 0 and np.abs(read_csv(csv_out)["joint2.torque"]).max()

    reference = run("gauss-seidel", 0.001)
    assert reference and reference < 10
    stable = run("jacobi", step)
    assert stable and abs(stable - reference) < 0.05 * reference, (stable, reference)
    unstable = run("jacobi", 2 * step)
    assert unstable is False or unstable > 10 * reference, unstable

    # libcosim runs the exported file at that step (125 000 ns, exact) as the harness does.
    names = ["plant.theta_1", "plant.theta_2", "joint1.torque", "joint2.torque", "joint1.P_A"]
    r = harness("run", out, "--algorithm", "jacobi", "--step-size", step, "--stop-time", 2, "--observe", ",".join(names),
                "--output", tmp_path / "h.csv", "--quiet")
    assert r.returncode == 0, r.stderr
    ours = read_csv(tmp_path / "h.csv")
    cosim = run_libcosim(out, tmp_path / "unpacked", names, stop=2.0, step=step)
    n = len(cosim["time"])
    assert n >= 16000
    for name in names:
        # Measured 4.8e-12 of the range at most (joint2.torque): the FMUs see times that
        # differ in the last bits (integer nanoseconds against start + k h), and the joints'
        # adaptive integrators amplify that a little.
        assert np.abs(cosim[name] - ours[name][:n]).max() <= 1e-9 * np.ptp(ours[name]), name


def test_every_shipped_and_exported_ssd_passes_pyssp_standards_checks(tmp_path):
    # pyssp-standard (another reader): the SSP 1.0 schema (XSD) and its connection rules (no
    # unallowed or ambiguous connection, no connector missing from the system).
    from pyssp_standard.ssd import SSD
    exported = tmp_path / "example1_pd.ssp"
    assert harness("export-ssp", ROOT / "systems" / "example1_pd.ssd", exported).returncode == 0
    with zipfile.ZipFile(exported) as z:
        (tmp_path / "exported.ssd").write_bytes(z.read("SystemStructure.ssd"))
    files = sorted((ROOT / "systems").glob("*.ssd")) + [tmp_path / "exported.ssd"]
    for path in files:
        with SSD(path) as ssd:
            ssd.__check_compliance__()  # raises on a schema violation
            warnings = ssd.check_connections(connector_not_in_system=True)
        assert warnings == [], (path.name, warnings[:3])
    assert len(files) == 17


def test_the_same_ssp_runs_alike_in_ecos_given_its_parameter_set(tmp_path):
    # ecos applies only the parameter set named at start-up; every set the harness writes is
    # named "parameters", so naming it applies every component's bindings (not naming it applies
    # none: k stays 1). ecos sets and gets once more after each step, so a direct-feedthrough
    # output (ctrl.y = k u) already shows the new input: its row k is our row k + 1; the
    # plant's outputs agree row for row.
    ssp = closed_loop(tmp_path)
    names = ["plant.x1", "plant.x2", "ctrl.y", "ctrl.k"]
    run = harness("run", ssp, "--output", tmp_path / "h.csv", "--observe", ",".join(names[:3]), "--quiet")
    assert run.returncode == 0, run.stderr
    ours = read_csv(tmp_path / "h.csv")
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path / "e")
    assert run_ecos(tmp_path / "e", names, parameter_set=None)[0, 3] == 1.0, "without the set's name ecos applies no binding"
    theirs = run_ecos(tmp_path / "e", names)
    assert theirs[0, 3] == -5.0
    for j, name in enumerate(names[:2]):
        # Same arithmetic up to the last bits of ecos's time sum: measured 1.1e-15 of the range.
        assert np.abs(theirs[:, j] - ours[name]).max() <= 1e-12 * np.abs(ours[name]).max(), name
    assert np.abs(theirs[:-1, 2] - ours["ctrl.y"][1:]).max() <= 1e-12 * np.abs(ours["ctrl.y"]).max()


SHIPPED = sorted((ROOT / "systems").glob("*.ssd"))
SSP_NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription", "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}


def enumeration_bindings(ssd):
    """{(instance, variable): (bound value, the FMU's start value)} for every binding of `ssd` on an
    Enumeration variable, as fmpy reads each FMU; each written as the item's ssv:Integer, its
    name the parameter's description (checked against the FMU's items)."""
    import xml.etree.ElementTree as ET
    from fmpy import read_model_description
    out = {}
    for component in ET.parse(ssd).getroot().iter(f"{{{SSP_NS['ssd']}}}Component"):
        md = read_model_description(str(ssd.parent / component.get("source")))
        variables = {v.name: v for v in md.modelVariables}
        for p in component.iter(f"{{{SSP_NS['ssv']}}}Parameter"):
            v = variables[p.get("name")]
            if v.type != "Enumeration":
                continue
            value = int(p.find("ssv:Integer", SSP_NS).get("value"))
            items = {int(i.value): i.name for i in v.declaredType.items}
            assert items[value] == p.get("description"), (ssd.name, p.get("name"))
            out[(component.get("name"), v.name)] = (value, int(v.start))
    return out


@pytest.mark.parametrize("ssd", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_system_loads_in_libcosim_and_ecos(tmp_path, ssd):
    # libcosim reads the shipped file as it is; ecos reads only SSP packages: export-ssp's.
    # libcosim aborts its process on a file it cannot read (ssc:Enumeration, ssv:Enumeration),
    # so each system is probed in a subprocess.
    ssp = tmp_path / "s.ssp"
    export = harness("export-ssp", ssd, ssp)
    assert export.returncode == 0, export.stderr
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path / "u")
    probe = subprocess.run([sys.executable, ROOT / "tests" / "python" / "peers.py", ssd, tmp_path / "u"], capture_output=True, text=True)
    log = probe.stdout + probe.stderr  # libcosim logs to stdout, ecos to stderr
    assert probe.returncode == 0, log[-3000:]
    assert "libcosim loaded" in log and "ecos loaded" in log, log[-3000:]
    # Neither sets an FMI 2 Enumeration variable: both leave them out and warn, naming the
    # variable, for every binding on one and for no other binding.
    enumerations = enumeration_bindings(ssd)
    assert set(re.findall(r"No such variable: (\w+):(\w+)", log)) == set(enumerations), log[-3000:]
    ecos_ignored = re.findall(r"No variable named '(\w+)' of type \w+ registered for instance '(\w+)'", log)
    assert {(i, v) for v, i in ecos_ignored} == set(enumerations), log[-3000:]
    # Where each such binding is the FMU's start value anyway, libcosim runs the SSD's own
    # experiment, and its first 10 ms step without error.
    if all(bound == start for bound, start in enumerations.values()):
        assert "stepped True" in log, log[-3000:]
    # The export names the others: the bindings these two do not apply.
    warned = set(re.findall(r"warning: (\w+)\.(\w+) = \w+ is an FMI 2 Enumeration, which libcosim and ecos leave out", export.stderr))
    assert warned == {k for k, (bound, start) in enumerations.items() if bound != start}, export.stderr


# Cross-tool trajectories under Jacobi at 1 ms. `ecos_early`: outputs that ecos shows one row
# early (direct feedthrough: ecos sets and gets once more after each step). fmpy's shift: it
# labels a step's outputs with the step's start time (one row late) and starts its connections
# at 0 rather than at the initial outputs (one step late): on Example 1, at rest and time-
# invariant, the two cancel (row i is our row i); Example 3's reference moves with time, so
# only the label shows (its row i is our row i + 1).
CROSS_TOOL = {
    "example1_pd": dict(stop=20.0, names=["plant.x1", "plant.x2", "pd.u_1"], ecos_early=["pd.u_1"], fmpy_shift=0, peers=True),
    # The Ofsmc's design = two_link is an FMI 2 Enumeration, which libcosim and ecos leave out
    # (test above): they would run Example 1's two-mass design on the two-link arm, which is
    # unstable. fmpy sets it (with fmi2SetInteger).
    "example3_consistent": dict(stop=4.0, names=["plant.theta_1", "plant.theta_2", "plant.tip_deflection", "ofsmc.u_1", "ofsmc.u_2"],
                                ecos_early=[], fmpy_shift=1, peers=False),
}


@pytest.mark.parametrize("system", CROSS_TOOL)
def test_the_reports_examples_run_alike_in_the_harness_libcosim_ecos_and_fmpy(tmp_path, system):
    case = CROSS_TOOL[system]
    names, stop = case["names"], case["stop"]
    ssp = tmp_path / "s.ssp"
    assert harness("export-ssp", ROOT / "systems" / f"{system}.ssd", ssp).returncode == 0
    r = harness("run", ssp, "--algorithm", "jacobi", "--stop-time", stop, "--observe", ",".join(names), "--output", tmp_path / "h.csv", "--quiet")
    assert r.returncode == 0, r.stderr
    ours = read_csv(tmp_path / "h.csv")
    assert len(ours["time"]) == round(stop / 1e-3) + 1

    def agree(theirs, name, shift=0, tolerance=1e-9):
        # The issue's bound, 1e-9 of the range. Measured: libcosim 1.6e-11 (Example 1's x2;
        # integer-nanosecond times reach the FMUs' adaptive integrators), ecos 1e-13, fmpy
        # 8.6e-13 (its time is a running float sum).
        n = min(len(theirs), len(ours[name]) - shift)
        assert n >= len(ours[name]) - 2, (name, n)
        diff = np.abs(np.asarray(theirs[:n]) - ours[name][shift:shift + n]).max()
        assert diff <= tolerance * np.ptp(ours[name]), (name, diff / np.ptp(ours[name]))

    fmpy = run_fmpy(ssp, stop=stop)
    for name in names:
        agree(fmpy[name], name, shift=case["fmpy_shift"])
    if case["peers"]:
        cosim = run_libcosim(ssp, tmp_path / "u", names, stop=stop)
        ecos = run_ecos(tmp_path / "u", names, stop=stop)
        for j, name in enumerate(names):
            agree(cosim[name], name)
            agree(ecos[:, j], name, shift=1 if name in case["ecos_early"] else 0)


def test_two_components_of_one_fmu_are_two_instances_in_libcosim_and_ecos(tmp_path):
    # fdi_ekf's joints are two components of HydraulicJoint.fmu. ecos unloads an FMU's library
    # between its instances with the first alive; before the library held a reference to itself
    # while instances live (fmu-abi's handle.rs) the second load handed out the first one's
    # handle again, so ecos ran both joints as one: plant.tau_2 was joint 1's torque and θ1 went
    # the wrong way. Under Jacobi at the export's stable step (0.125 ms), over 0.5 s, both peers
    # follow the harness.
    ssp = tmp_path / "s.ssp"
    export = harness("export-ssp", ROOT / "systems" / "fdi_ekf.ssd", ssp)
    assert export.returncode == 0, export.stderr
    step, stop = 1.25e-4, 0.5
    assert f'jacobiStepSize="{step}"' in zipfile.ZipFile(ssp).read("SystemStructure.ssd").decode()
    names = ["plant.theta_1", "plant.theta_2", "joint1.torque", "joint2.torque"]
    r = harness("run", ssp, "--algorithm", "jacobi", "--step-size", step, "--stop-time", stop, "--observe", ",".join(names),
                "--output", tmp_path / "h.csv", "--quiet")
    assert r.returncode == 0, r.stderr
    ours = read_csv(tmp_path / "h.csv")
    assert np.abs(ours["joint1.torque"] - ours["joint2.torque"]).max() > 1.0, "the joints carry different loads"
    cosim = run_libcosim(ssp, tmp_path / "u", names, stop=stop, step=step)
    ecos = run_ecos(tmp_path / "u", names, stop=stop, step=step)
    for j, name in enumerate(names[:2]):
        # The same FMUs at the same step: the time grids' last bits only (libcosim's integer
        # nanoseconds, ecos's running sum) reach the arm's adaptive integrator. Measured over
        # 4 s: 1.3e-14 and 1.3e-13 rad at the end.
        span, rows = np.ptp(ours[name]), np.rint(cosim["time"] / step).astype(int)
        assert np.abs(cosim[name] - ours[name][rows]).max() <= 1e-9 * span, (name, "libcosim")
        assert np.abs(ecos[:, j] - ours[name]).max() <= 1e-9 * span, (name, "ecos")


def test_example1_as_an_fmu_manipulation_toolbox_container_runs_as_in_the_harness(tmp_path):
    # Another vendor's composition: fmu-manipulation-toolbox's `fmucontainer` packs TwoMass and
    # Pd into one container FMU (its PARALLEL mode: Jacobi), with Example 1's links and the step
    # reference as a start value, and fmpy runs the container. Measured: equal to the harness's
    # Jacobi run row for row, bit for bit; the bound allows the last bits.
    for model in ("TwoMass", "Pd"):
        shutil.copy(fmu_path("fmi2", model), tmp_path / f"{model}.fmu")
    (tmp_path / "ex1.csv").write_text("\n".join([
        "rule;from_fmu;from_port;to_fmu;to_port",
        "FMU;TwoMass.fmu;;;", "FMU;Pd.fmu;;;",
        "LINK;TwoMass.fmu;x1;Pd.fmu;y_1", "LINK;TwoMass.fmu;x1_dot;Pd.fmu;y_1_dot", "LINK;Pd.fmu;u_1;TwoMass.fmu;F",
        "START;Pd.fmu;y_r_1;1.0;",
        "OUTPUT;TwoMass.fmu;x1;;x1", "OUTPUT;TwoMass.fmu;x2;;x2", "OUTPUT;Pd.fmu;u_1;;u_1"]) + "\n")
    build = subprocess.run([Path(sys.executable).parent / "fmucontainer", "-container", "ex1.csv:0.001", "-fmu-directory", tmp_path],
                           capture_output=True, text=True, cwd=tmp_path)
    assert (tmp_path / "ex1.fmu").exists(), build.stdout + build.stderr
    theirs = simulate_fmu(str(tmp_path / "ex1.fmu"), stop_time=20.0, step_size=1e-3, output_interval=1e-3)
    names = {"x1": "plant.x1", "x2": "plant.x2", "u_1": "pd.u_1"}
    r = harness("run", ROOT / "systems" / "example1_pd.ssd", "--algorithm", "jacobi", "--stop-time", 20, "--observe",
                ",".join(names.values()), "--output", tmp_path / "h.csv", "--quiet")
    assert r.returncode == 0, r.stderr
    ours = read_csv(tmp_path / "h.csv")
    assert len(theirs) == len(ours["time"]) == 20001
    for column, name in names.items():
        assert np.abs(theirs[column] - ours[name]).max() <= 1e-12 * np.ptp(ours[name]), name


def test_an_enumeration_bound_as_an_integer_must_be_one_of_its_items(tmp_path):
    text = (ROOT / "systems" / "fdi_ctpd_rigid.ssd").read_text().replace('source="fmus/', f'source="{ROOT}/systems/fmus/')
    written = '<ssv:Parameter name="profile" description="quintic">\n                    <ssv:Integer value="5"/>'
    assert written in text
    (tmp_path / "bad.ssd").write_text(text.replace(written, written.replace('"5"', '"7"')))
    bad = harness("run", tmp_path / "bad.ssd", "--allow-outside-sources", "--stop-time", 0.01, "--output", tmp_path / "bad.csv", "--quiet")
    assert bad.returncode != 0
    assert "bad.ssd:" in bad.stderr and "reference.profile: 7 is not a value of Profile (0 step, 3 cubic, 5 quintic, 10 time_optimal)" in bad.stderr, bad.stderr
