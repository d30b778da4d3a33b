"""Other masters on the harness's systems: libcosim (libcosimpy), ecos (ecospy), fmpy's
simulate_ssp, each recording named `instance.variable` Real outputs at every step.

Run as a script (`python peers.py SSD SSP`), it loads the SSD in libcosim and the SSP in ecos,
steps each 10 ms, and prints one line per tool: libcosim aborts the whole process when it cannot
read a file, so a test runs it in a subprocess of its own and reads the tools' warnings from its
stderr."""
import sys
import zipfile

import numpy as np

NS = 10**9  # libcosim's time is integer nanoseconds


def run_libcosim(ssp, unpack_dir, names, stop=2.0, step=1e-3):
    """libcosim on an .ssp (unpacked to `unpack_dir`): {name: samples} and "time", one row per
    step from t = step (its observer records after each step)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    with zipfile.ZipFile(ssp) as z:
        z.extractall(unpack_dir)
    execution = CosimExecution.from_ssp_file(str(unpack_dir), step_size=round(step * NS))
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    # Its default buffer keeps the last 10 000 samples only.
    observer = CosimObserver.create_time_series(buffer_size=round(stop / step) + 2)
    execution.add_observer(observer)
    refs = {}
    for name in names:
        instance, variable = name.split(".")
        refs[name] = (index[instance], {v.name.decode(): v.reference for v in execution.slave_variables(index[instance])}[variable])
        observer.start_time_series(*refs[name], CosimVariableType.REAL)
    execution.simulate_until(round(stop * NS))
    n = round(stop / step) + 1
    out = {}
    for name, (slave, ref) in refs.items():
        times, _, values = observer.time_series_real_samples(slave, ref, from_step=0, sample_count=n)
        out["time"] = np.array(times) / NS
        out[name] = np.array(values)
    return out


def run_ecos(unpacked, names, stop=2.0, step=1e-3, parameter_set="parameters"):
    """ecos on an unpacked SSP: rows from t = 0, one column per name. ecos applies only the
    parameter set named here."""
    from ecospy import EcosSimulation
    from ecospy.lib import EcosLib
    EcosLib.set_log_level("err")
    rows = []
    with EcosSimulation(ssp_path=str(unpacked), step_size=step) as sim:
        sim.init(parameter_set=parameter_set)
        for i in range(round(stop / step) + 1):
            if i:
                sim.step(1)
            rows.append([sim.get_real(n.replace(".", "::")) for n in names])
        sim.terminate()
    return np.array(rows)


def run_fmpy(ssp, stop=2.0, step=1e-3):
    """fmpy's simulate_ssp with the system-wide set the harness's export ships."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv
    return simulate_ssp(str(ssp), stop_time=stop, step_size=step, parameter_set=read_ssv(str(ssp), resource="resources/parameters.ssv"))


def probe(ssd, ssp):
    """Load `ssd` in libcosim and the unpacked `ssp` in ecos, 10 steps of 1 ms each."""
    from ecospy import EcosSimulation
    from ecospy.lib import EcosLib
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(ssd, step_size=10**6)
    print("libcosim loaded", len(execution.slave_infos()), "stepped", execution.simulate_until(10**7), flush=True)
    EcosLib.set_log_level("warn")
    with EcosSimulation(ssp_path=ssp, step_size=1e-3) as sim:
        sim.init(parameter_set="parameters")
        sim.step(10)
        print("ecos loaded, t =", sim.get_time(), flush=True)
        sim.terminate()


if __name__ == "__main__":
    probe(sys.argv[1], sys.argv[2])
