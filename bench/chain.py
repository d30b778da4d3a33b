"""Master overhead, side by side in one run: a chain of N FMUs, 10 s at 1 ms: N Gain FMUs (FMI 2.0,
built with this project's export layer; g1.y -> g2.u -> ... -> gN.u), and with --alltypes also
N AllTypes FMUs (tests/c-fmu/alltypes.c, built here with gcc: C, another exporter's kind of FMU,
an input and an output of every type its FMI version has, one Real/Float64 connected), in FMI 2.0
and 3.0 (libcosim is FMI 2 only), in
- the harness (this project's master, Jacobi; timed inside the process with --timing),
- libcosim (libcosimpy; simulate_until timed),
- ecos (ecospy; step(10000) timed),
- fmpy's Rust container FMU (one doStep over 10 s with a fixed internal step of 1 ms; timed),
- the bare loop (bench/bare.c, built with gcc): the calls a master must make (a set, a doStep,
  a get of each output another FMU reads per step, the chain's last output once at the end) in C
  and nothing else, which is the time inside the FMUs. Below each
  table, every master's own share per FMU-step is its figure minus the bare loop's (issue 23,
  goal 1), with each peer's share over the harness's.

Each number is the best of REPEAT runs, in µs per FMU-step (wall time / (steps · N)). Every
master's result is checked: the chain's last output must equal the first input (all k = 1).
A second table puts each FMU in a process of its own: the harness's workers (`--isolate`) beside
ecos's proxyfmu, with the in-process numbers of both in the same run.

Usage: python bench/chain.py [--sizes 2,8,32] [--isolated-sizes 1,4] [--repeat 3] [--alltypes 16] [--stop 10]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[1]
BARE = "bare loop (C)"
GAIN = ROOT / "dist" / "fmi2" / "Gain.fmu"
HARNESS = ROOT / "target" / "release" / "harness"
STOP, STEP = 10.0, 1e-3
STEPS = round(STOP / STEP)
U0 = 1.0


class Chain(NamedTuple):
    """The FMU a chain is made of and the variables that link it."""
    fmu: Path
    input: str
    output: str
    fmi: int


GAIN_CHAIN = Chain(GAIN, "u", "y", 2)


def check(chain: Chain, n: int, last: float, master: str) -> None:
    """The chain's last output is what it must be: the input for Gains (k = 1); for AllTypes,
    whose Float64 output is its input plus t, about U0 + n STOP (each link's delay takes a step
    or two off, and masters differ in which), so a chain left unconnected is caught."""
    if chain.fmu == GAIN:
        assert last == U0, f"{master}: chain output {last}"
    else:
        assert abs(last - (U0 + n * STOP)) < 0.01 * n * STOP, f"{master}: chain output {last}, not about {U0 + n * STOP}"


def chain_ssd(chain: Chain, n: int, directory: Path) -> Path:
    components = [f'<ssd:Component name="g1" source="{chain.fmu}"><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>'
                  '<ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>'
                  f'<ssv:Parameter name="{chain.input}"><ssv:Real value="{U0}"/></ssv:Parameter>'
                  '</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>']
    components += [f'<ssd:Component name="g{i}" source="{chain.fmu}"/>' for i in range(2, n + 1)]
    connections = [f'<ssd:Connection startElement="g{i}" startConnector="{chain.output}" endElement="g{i + 1}" endConnector="{chain.input}"/>'
                   for i in range(1, n)]
    text = ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
            'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
            'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="chain">'
            f'<ssd:System name="chain"><ssd:Elements>{"".join(components)}</ssd:Elements>'
            f'<ssd:Connections>{"".join(connections)}</ssd:Connections></ssd:System>'
            f'<ssd:DefaultExperiment startTime="0" stopTime="{STOP}"/></ssd:SystemStructureDescription>\n')
    ssd = directory / f"{chain.fmu.stem}{chain.fmi}-chain{n}.ssd"
    ssd.write_text(text)
    ssp = directory / f"{chain.fmu.stem}{chain.fmi}-chain{n}.ssp"
    out = subprocess.run([HARNESS, "export-ssp", ssd, ssp, "--allow-outside-sources", "--step-size", str(STEP)], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stderr)
    return ssp


def harness(chain: Chain, n: int, ssp: Path, work: Path, *extra: str) -> float:
    csv = work / f"h{n}.csv"
    out = subprocess.run([HARNESS, "run", ssp, "--timing", "--quiet", "--observe", f"g{n}.{chain.output}", "--output-every", str(STEPS),
                          "--output", csv, *extra], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stderr)
    last = float(csv.read_text().splitlines()[-1].split(",")[1])
    check(chain, n, last, "harness")
    line = next(l for l in out.stderr.splitlines() if l.startswith("timing:"))
    return float(line.split("=")[-1].split()[0])


def libcosim(chain: Chain, n: int, ssp: Path, work: Path) -> float:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    directory = work / f"lc{n}"
    shutil.rmtree(directory, ignore_errors=True)
    with zipfile.ZipFile(ssp) as z:
        z.extractall(directory)
    execution = CosimExecution.from_ssp_file(str(directory), step_size=round(STEP * 1e9))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    start = time.perf_counter()
    execution.simulate_until(round(STOP * 1e9))
    elapsed = time.perf_counter() - start
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    from fmpy import read_model_description
    vr = next(v.valueReference for v in read_model_description(chain.fmu).modelVariables if v.name == chain.output)
    last = observer.last_real_values(index[f"g{n}"], [vr])[0]
    check(chain, n, last, "libcosim")
    return elapsed * 1e6 / (STEPS * n)


def ecos(chain: Chain, n: int, ssp: Path, work: Path, proxy: bool = False) -> float:
    from ecospy import EcosSimulation
    from ecospy.lib import EcosLib
    EcosLib.set_log_level("err")
    directory = work / f"ecos{n}"
    shutil.rmtree(directory, ignore_errors=True)
    with zipfile.ZipFile(ssp) as z:
        z.extractall(directory)
    if proxy:
        # Each FMU in a proxyfmu process of its own (ecos's isolation). pip drops the executable
        # bit of the proxyfmu binary ecospy ships: give it back.
        import ecospy
        server = Path(ecospy.__file__).parent / "binaries" / "proxyfmu"
        server.chmod(server.stat().st_mode | 0o111)
        ssd = directory / "SystemStructure.ssd"
        ssd.write_text(ssd.read_text().replace('source="resources/', 'source="proxyfmu://localhost?file=resources/'))
    with EcosSimulation(ssp_path=str(directory), step_size=STEP) as sim:
        sim.init()
        # ecos does not apply the components' inline parameter bindings: set the input.
        sim.set_real(f"g1::{chain.input}", U0)
        start = time.perf_counter()
        sim.step(STEPS)
        elapsed = time.perf_counter() - start
        last = sim.get_real(f"g{n}::{chain.output}")
        sim.terminate()
    check(chain, n, last, "ecos")
    return elapsed * 1e6 / (STEPS * n)


def container(chain: Chain, n: int, work: Path) -> float:
    us, last = container_run(chain, n, work)
    check(chain, n, last, "container")
    return us


def container_run(chain: Chain, n: int, work: Path) -> tuple[float, float]:
    """fmpy's container FMU of the chain: µs per FMU-step and the chain's last output."""
    from fmpy import read_model_description
    from fmpy.container_fmu import Configuration
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Connection
    from fmpy.fmi3 import FMU3Slave
    from fmpy import extract
    from fmpy.model_description import CoSimulation, ModelDescription, ModelVariable, Unknown
    gain = read_model_description(chain.fmu)
    var = {v.name: v for v in gain.modelVariables}
    components = [Component(name=f"g{i}", filename=chain.fmu, modelDescription=gain) for i in range(1, n + 1)]
    # The components share one FMU file: give each its own copy so the container extracts n.
    for c in components:
        copy = work / f"{chain.fmu.stem}{chain.fmi}-{c.name}.fmu"
        shutil.copyfile(chain.fmu, copy)
        c.filename = copy
    md = ModelDescription()
    md.fmiVersion = "3.0"
    md.modelName = "Chain"
    md.instantiationToken = "{4f7e1c2a-0000-4000-8000-000000000001}"
    md.coSimulation = CoSimulation()
    md.coSimulation.modelIdentifier = "container_fmu"
    md.coSimulation.fixedInternalStepSize = STEP
    # The container's variables are value references 1, 2, ... in the order of its mappings:
    # 0 is its independent variable time (fmpy's container-fmu tests number them so). With u
    # at 0, reading y returned u's mapping (g1's input), and the Gain chain's check passed on that.
    time_ = ModelVariable(name="time", valueReference=0, type="Float64", causality="independent", variability="continuous")
    u = ModelVariable(name="u", valueReference=1, type="Float64", causality="input", variability="continuous")
    u.start = str(U0)
    y = ModelVariable(name="y", valueReference=2, type="Float64", causality="output", variability="continuous")
    y.initial = "calculated"
    md.modelVariables = [time_, u, y]
    md.outputs = [Unknown(variable=y)]
    connections = [Connection(startElement=components[i], startConnectors=[var[chain.output]], endElement=components[i + 1],
                              endConnectors=[var[chain.input]]) for i in range(n - 1)]
    config = Configuration(parallelDoStep=False, modelDescription=md, components=components, connections=connections,
                           variableMappings={u: [(components[0], var[chain.input])], y: [(components[-1], var[chain.output])]})
    unzipdir = work / f"{chain.fmu.stem}{chain.fmi}-container{n}"
    unzipdir.mkdir(exist_ok=True)
    fmu = work / f"{chain.fmu.stem}{chain.fmi}-container{n}.fmu"
    create_container_fmu(config, unzipdir, fmu)
    # With FMI 2.0 components the container expects the connection type spelled Float64.
    patched = work / f"{chain.fmu.stem}{chain.fmi}-container{n}-patched"
    shutil.rmtree(patched, ignore_errors=True)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(patched)
    cfg_path = patched / "resources" / "container.json"
    cfg = json.loads(cfg_path.read_text())
    for c in cfg["connections"]:
        if c["variableType"] == "Real":
            c["variableType"] = "Float64"
    cfg_path.write_text(json.dumps(cfg, indent=2))
    slave = FMU3Slave(guid=md.instantiationToken, unzipDirectory=str(patched), modelIdentifier="container_fmu", instanceName="chain")
    slave.instantiate()
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    start = time.perf_counter()
    slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=STOP)
    elapsed = time.perf_counter() - start
    last = slave.getFloat64([2])[0]
    slave.terminate()
    slave.freeInstance()
    return elapsed * 1e6 / (STEPS * n), last


def bare(chain: Chain, n: int, ssp: Path, work: Path) -> float:
    """The bare C loop (bench/bare.c): the calls a master must make and nothing else, so its
    figure is the time inside the FMUs, and a master's own share is its figure minus this."""
    us, last = bare_run(chain, n, work)
    check(chain, n, last, "bare loop")
    return us


def bare_run(chain: Chain, n: int, work: Path) -> tuple[float, float]:
    """The bare loop's µs per FMU-step and the chain's last output."""
    from fmpy import extract, read_model_description
    binary = work / "bare"
    if not binary.exists():
        subprocess.run(["gcc", "-std=c99", "-D_DEFAULT_SOURCE", "-O2", "-Wall", "-Wextra", "-Werror", ROOT / "bench" / "bare.c", "-o", binary,
                        "-ldl"], check=True)
    md = read_model_description(chain.fmu)
    unzipped = work / f"bare-{chain.fmu.stem}{chain.fmi}"
    if not unzipped.exists():
        extract(chain.fmu, unzipped)
    library = next(unzipped.glob(f"binaries/*/{md.coSimulation.modelIdentifier}.so"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    token = md.guid if chain.fmi == 2 else md.instantiationToken
    out = subprocess.run([binary, library, str(chain.fmi), token, str(vr[chain.input]), str(vr[chain.output]), str(n), str(STEPS), str(STEP),
                          str(U0)], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stderr)
    us, last = map(float, out.stdout.split())
    return us, last


def alltypes(version: int, directory: Path) -> Chain:
    """The AllTypes C test FMU of FMI `version`, built with gcc (as the tests build it)."""
    sys.path.insert(0, str(ROOT / "tests" / "python"))
    from conftest import build_c_fmu
    fmu = build_c_fmu("alltypes", "AllTypes", version, directory / f"alltypes{version}")
    return Chain(fmu, "Real_input", "Real_output", 2) if version == 2 else Chain(fmu, "Float64_input", "Float64_output", 3)


def main() -> None:
    global STOP, STEPS
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="2,8,32")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--isolated-sizes", default="1,4")
    parser.add_argument("--alltypes", default="", help="chain sizes of AllTypes C FMUs (FMI 2.0 and 3.0), e.g. 16")
    parser.add_argument("--stop", type=float, default=STOP,
                        help="simulated seconds (10: the issue's chains; 100 takes each process's warm-up out of a 2-FMU chain's figure)")
    args = parser.parse_args()
    STOP, STEPS = args.stop, round(args.stop / STEP)
    for path in (GAIN, HARNESS):
        if not path.exists():
            sys.exit(f"{path} is missing: run `make fmus` first")
    sizes = [int(s) for s in args.sizes.split(",")]
    masters = {
        "harness": lambda c, n, ssp, work: harness(c, n, ssp, work),
        "fmpy container": lambda c, n, ssp, work: container(c, n, work),
        "ecos": ecos,
        "libcosim": libcosim,
        BARE: bare,
    }
    # Each FMU in a process of its own: the harness's workers beside ecos's proxyfmu.
    isolated = {
        "harness": lambda c, n, ssp, work: harness(c, n, ssp, work),
        "harness isolated": lambda c, n, ssp, work: harness(c, n, ssp, work, "--isolate"),
        "ecos": ecos,
        "ecos proxyfmu": lambda c, n, ssp, work: ecos(c, n, ssp, work, proxy=True),
    }
    isolated_sizes = [int(s) for s in args.isolated_sizes.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        table(f"chain of N Gain FMUs (FMI 2.0), {STOP:g} s at {STEP * 1e3:g} ms, best of {args.repeat}", GAIN_CHAIN, masters, sizes, work,
              args.repeat)
        table(f"the same, each FMU in a process of its own ({os.cpu_count()} cores: N workers beside the master)", GAIN_CHAIN, isolated,
              isolated_sizes, work, args.repeat)
        if args.alltypes:
            alltypes_sizes = [int(s) for s in args.alltypes.split(",")]
            for version in (2, 3):
                chain = alltypes(version, work)
                peers = masters if version == 2 else {k: v for k, v in masters.items() if k != "libcosim"}
                table(f"chain of N AllTypes C FMUs (FMI {version}.0; an input and output of every type, one Float64 connected), "
                      f"{STOP:g} s at {STEP * 1e3:g} ms, best of {args.repeat}", chain, peers, alltypes_sizes, work, args.repeat)


def table(title, chain, masters, sizes, work, repeat):
    results = {}
    for n in sizes:
        ssp = chain_ssd(chain, n, work)
        times = {name: [] for name in masters}
        failures = {name: [] for name in masters}
        # Round by round, every master once per round: this machine's slow phases (seconds
        # long, up to 2x) then fall on all of them alike.
        for _ in range(repeat):
            for name, run in masters.items():
                try:
                    times[name].append(run(chain, n, ssp, work))
                except Exception as e:  # a peer that cannot run here is reported, not fatal
                    failures[name].append(f"failed: {type(e).__name__}: {e}"[:60])
        for name in masters:
            # ecos now and then gives a chain output of 0 on a first run: the best of the runs
            # that passed their check counts, a cell fails only when every run did.
            results[(name, n)] = min(times[name]) if times[name] else failures[name][0]
    W = 20  # a cell's width
    print(f"\nµs per FMU-step, {title}")
    header = f"{'master':<18}" + "".join(f"{'N = ' + str(n):>{W}}" for n in sizes)
    print(header)
    print("-" * len(header))
    for name in masters:
        cells = []
        for n in sizes:
            r = results[(name, n)]
            cells.append(f"{r:>{W}.4f}" if isinstance(r, float) else f"  {r}")
        print(f"{name:<18}" + "".join(cells))
    if BARE in masters:
        # Goal 1's figure: each master's own share, its time less the FMUs' (the bare loop's),
        # and how many times the harness's each peer's is.
        print("own share per FMU-step (master - bare loop), and the peer's over the harness's")
        for name in masters:
            if name == BARE:
                continue
            cells = []
            for n in sizes:
                r, b, h = results[(name, n)], results[(BARE, n)], results.get(("harness", n))
                if not isinstance(r, float) or not isinstance(b, float):
                    cells.append(f"{'-':>{W}}")
                    continue
                ratio = f" ({(r - b) / (h - b):.1f}x)" if name != "harness" and isinstance(h, float) and h > b else ""
                cells.append(f"{f'{r - b:.4f}{ratio}':>{W}}")
            print(f"{name:<18}" + "".join(cells))


if __name__ == "__main__":
    main()
