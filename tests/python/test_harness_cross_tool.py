"""The harness (our master) against other tools:
- one FMU in the harness equals fmpy.simulate_fmu on the same grid;
- an FMU exported by pythonfmu (another vendor) runs coupled with ours;
- the same SSP of FMI 2.0 FMUs gives the same trajectories in the harness (Jacobi), libcosim
  (libcosimpy) and fmpy's simulate_ssp."""
import os
import shutil
import subprocess
import sysconfig
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT, VERSIONS, fmu_path, harness, read_csv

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
        assert np.abs(ours[f"{model}.{o}"] - theirs[o]).max() <= 1e-11 * scale, o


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
    assert np.array_equal(some["TwoMass.x1"], full["TwoMass.x1"][picked])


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


def ssd(components, connections, stop):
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


def run_libcosim(ssp, unpack_dir, names, stop=2.0, step=1e-3):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    with zipfile.ZipFile(ssp) as z:
        z.extractall(unpack_dir)
    ns = 10**9
    execution = CosimExecution.from_ssp_file(str(unpack_dir), step_size=round(step * ns))
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    observer = CosimObserver.create_time_series()
    execution.add_observer(observer)
    refs = {}
    for name in names:
        instance, variable = name.split(".")
        refs[name] = (index[instance], {v.name.decode(): v.reference for v in execution.slave_variables(index[instance])}[variable])
        observer.start_time_series(*refs[name], CosimVariableType.REAL)
    execution.simulate_until(round(stop * ns))
    n = round(stop / step) + 1
    out = {}
    for name, (slave, ref) in refs.items():
        times, _, values = observer.time_series_real_samples(slave, ref, from_step=0, sample_count=n)
        out["time"] = np.array(times) / ns
        out[name] = np.array(values)
    return out


def test_the_same_ssp_runs_alike_in_the_harness_libcosim_and_fmpy(tmp_path):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv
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
    theirs = simulate_ssp(str(ssp), stop_time=2.0, step_size=1e-3, parameter_set=read_ssv(str(ssp), resource="resources/parameters.ssv"))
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
    from ecospy import EcosSimulation
    from ecospy.lib import EcosLib
    EcosLib.set_log_level("err")
    ssp = closed_loop(tmp_path)
    names = ["plant.x1", "plant.x2", "ctrl.y"]
    run = harness("run", ssp, "--output", tmp_path / "h.csv", "--observe", ",".join(names), "--quiet")
    assert run.returncode == 0, run.stderr
    ours = read_csv(tmp_path / "h.csv")
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path / "e")

    def ecos(parameter_set):
        rows = []
        with EcosSimulation(ssp_path=str(tmp_path / "e"), step_size=1e-3) as sim:
            sim.init(parameter_set=parameter_set)
            k = sim.get_real("ctrl::k")
            for i in range(2001):
                if i:
                    sim.step(1)
                rows.append([sim.get_real(n.replace(".", "::")) for n in names])
            sim.terminate()
        return k, np.array(rows)

    assert ecos(None)[0] == 1.0, "without the set's name ecos applies no binding"
    k, theirs = ecos("parameters")
    assert k == -5.0
    for j, name in enumerate(names[:2]):
        # Same arithmetic up to the last bits of ecos's time sum: measured 1.1e-15 of the range.
        assert np.abs(theirs[:, j] - ours[name]).max() <= 1e-12 * np.abs(ours[name]).max(), name
    assert np.abs(theirs[:-1, 2] - ours["ctrl.y"][1:]).max() <= 1e-12 * np.abs(ours["ctrl.y"]).max()
