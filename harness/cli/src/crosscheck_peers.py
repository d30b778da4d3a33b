"""Runs one other master on a system for `harness crosscheck` (embedded in the harness binary and
written beside its report): libcosim (libcosimpy), ecos (ecospy) or fmpy, from Python packages
the interpreter has.

    python crosscheck_peers.py TOOL SSP STOP STEP NAMES OUT.csv [instance.variable=value ...]

SSP is an .ssp the harness exported (or an .fmu: fmpy and libcosim). NAMES is a file of
instance.variable names, one per line (bare for an FMU). OUT.csv gets "time" and those columns,
one row per communication point as the tool gives them: the harness infers the alignment. The
assignments change one value in this tool's run only (after initialization for ecos). The
tool's own log goes to stdout and stderr; exit code 3 means the tool is not installed."""
import csv
import sys
import tempfile
import zipfile

NS = 10**9  # libcosim's time is integer nanoseconds


def libcosim(model, stop, step, names, sets):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.WARNING)
    if model.endswith(".fmu"):
        from libcosimpy.CosimSlave import CosimLocalSlave
        execution = CosimExecution.from_step_size(step_size=round(step * NS))
        instance = model.rsplit("/", 1)[-1][:-4]
        execution.add_local_slave(CosimLocalSlave(fmu_path=model, instance_name=instance))
        names = [f"{instance}.{n}" for n in names]
        sets = [(f"{instance}.{k}", v) for k, v in sets]
    else:
        folder = tempfile.mkdtemp()
        with zipfile.ZipFile(model) as z:
            z.extractall(folder)
        execution = CosimExecution.from_ssp_file(folder, step_size=round(step * NS))
    index = {s.name.decode(): s.index for s in execution.slave_infos()}

    def ref(name):
        instance, variable = name.split(".", 1)
        refs = {v.name.decode(): v.reference for v in execution.slave_variables(index[instance])}
        return index[instance], refs[variable]

    for name, value in sets:
        execution.real_initial_value(*ref(name), float(value))
    observer = CosimObserver.create_time_series(buffer_size=round(stop / step) + 2)
    execution.add_observer(observer)
    refs = [ref(n) for n in names]
    for r in refs:
        observer.start_time_series(*r, CosimVariableType.REAL)
    ok = execution.simulate_until(round(stop * NS))
    columns, times = [], None
    for slave, reference in refs:
        t, _, values = observer.time_series_real_samples(slave, reference, from_step=0, sample_count=round(stop / step) + 1)
        times = [x / NS for x in t]
        columns.append(values)
    rows = [[t, *(c[i] for c in columns)] for i, t in enumerate(times)]
    return rows, ok


def ecos(model, stop, step, names, sets):
    from ecospy import EcosSimulation
    from ecospy.lib import EcosLib
    EcosLib.set_log_level("warn")
    folder = tempfile.mkdtemp()
    with zipfile.ZipFile(model) as z:
        z.extractall(folder)
    rows = []
    with EcosSimulation(ssp_path=folder, step_size=step) as sim:
        sim.init(parameter_set="parameters")
        for name, value in sets:
            sim.set_real(name.replace(".", "::", 1), float(value))
        for i in range(round(stop / step) + 1):
            if i:
                sim.step(1)
            rows.append([sim.get_time(), *(sim.get_real(n.replace(".", "::", 1)) for n in names)])
        sim.terminate()
    return rows, True


def fmpy(model, stop, step, names, sets):
    if model.endswith(".fmu"):
        from fmpy import simulate_fmu
        result = simulate_fmu(model, stop_time=stop, step_size=step, output_interval=step, output=names,
                              start_values={k: float(v) for k, v in sets})
    else:
        from fmpy.ssp.simulation import simulate_ssp
        from fmpy.ssp.ssd import read_ssv
        with zipfile.ZipFile(model) as z:
            shipped = "resources/parameters.ssv" in z.namelist()
        parameters = read_ssv(model, resource="resources/parameters.ssv") if shipped else None
        for name, value in sets:
            for p in parameters.parameters if parameters else []:
                if p.name == name:
                    p.value = float(value)
        result = simulate_ssp(model, stop_time=stop, step_size=step, parameter_set=parameters)
    return [[row["time"], *(float(row[n]) for n in names)] for row in result], True


def main():
    tool, model, stop, step, names_file, out = sys.argv[1:7]
    sets = [a.split("=", 1) for a in sys.argv[7:]]
    names = [n.strip() for n in open(names_file) if n.strip()]
    run = {"libcosim": libcosim, "ecos": ecos, "fmpy": fmpy}[tool]
    try:
        rows, ok = run(model, float(stop), float(step), names, sets)
    except ImportError as e:
        print(f"{tool} is not installed for {sys.executable}: {e}", file=sys.stderr)
        sys.exit(3)
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", *names])
        w.writerows(rows)
    if not ok:
        print(f"{tool} reported that the simulation failed", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
