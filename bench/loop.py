"""The loop itself (issue 23, goal 3): how fast the FDI example and the self-repairing arm step,
and how far the fast settings are from a tight reference run.

Speed: each system stepped with one variable observed, pinned to one core, the best of REPEAT
runs of its stepping time (`harness run --timing`; reading, loading and initialization are
reported apart), as a real-time factor. Each row is a lever that can be switched at run time,
beside the default, in the same run.

Accuracy: the default run against a reference with the tight settings (the filters' Jacobian by
central differences at every RK4 stage, HydraulicJoint at rtol 1e-10 (its default pair, Verner's 7(6)) with its open
bypasses integrated rather than at their flow balance, the arm at 1e-12). The
bounds were fixed before the study: 1e-6 rad on the arm's joint angles, 1e-3 of range on the
torques and on the FDI metrics. The same comparison for the old default (central differences at
every stage, the joints at 1e-8 by Dormand-Prince, the bypasses integrated) says how much of a deviation is the system's own sensitivity
rather than the speed-up; each with the encoders quantised (as shipped) and not.

For scale (no peer runs the loop with its scenario): each system healthy, exported as an SSP
(`harness export-ssp`), in the harness under Gauss-Seidel at its own 1 ms, then under Jacobi at
the step where Jacobi is stable (the export's `jacobiStepSize`), beside libcosim (FMI 2 only) and
ecos at that step. Stepping time only, the best of REPEAT, pinned to one core; the peers' load
and initialization apart. Each peer's last θ1 is checked against the harness's Jacobi run (the
same system at the same step) where the export says the peers apply every binding.

Usage: python bench/loop.py [--repeat 7] [--no-accuracy] [--no-peers]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
HARNESS = Path(os.environ.get("HARNESS", ROOT / "target" / "release" / "harness"))
PIN = ["taskset", "-c", "1"] if shutil.which("taskset") else []
BOUNDS = {"angle": 1e-6, "torque": 1e-3, "metric": 1e-3}

# (label, system, scenario, stop [s], its joints' instance names)
SYSTEMS = [
    ("fdi_ekf (7 FMUs, tach 2 dies at 1.5 s)", "fdi_ekf.ssd", "tach2_dead.json", 4.0, ["joint1", "joint2"]),
    ("self_repair (9 FMUs, the demo's faults)", "self_repair.ssd", "self_repair.json", 9.0, ["joint1", "joint2", "joint3"]),
]


def timed(target, *extra):
    """`harness run TARGET --timing` pinned: its stepping time and its set-up time [s]."""
    cmd = [*PIN, HARNESS, "run", target, "--quiet", "--timing", *map(str, extra)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, cmd))}\n{result.stderr}")
    stepping = float(re.search(r"steps x \d+ instances in ([0-9.]+) s", result.stderr).group(1))
    setup = float(re.search(r"initializing took ([0-9.]+) s", result.stderr).group(1))
    return stepping, setup


def harness(system, scenario, *extra):
    return timed(ROOT / "systems" / system, "--scenario", ROOT / "systems" / scenario, *extra)


def sets(pairs):
    return [a for p in pairs for a in ("--set", p)]


def integrated_bypasses(joints):
    return [f"{j}.bypass_quasi_steady=false" for j in joints]


def tight(joints):
    return sets(["fdi.jacobian=central", "fdi.covariance_jacobians=every_stage", "plant.rtol=1e-12", *[f"{j}.rtol=1e-10" for j in joints],
                 *integrated_bypasses(joints)])


def old_default(joints):
    return sets(["fdi.jacobian=central", "fdi.covariance_jacobians=every_stage", *[f"{j}.rtol=1e-8" for j in joints], *integrated_bypasses(joints),
                 *dormand_prince(joints)])


def dormand_prince(joints):
    return [f"{j}.integration=dormand_prince_5" for j in joints]


def speed(repeat):
    print(f"\nthe loop, stepping time on one core (best of {repeat}; one variable observed)")
    print("| system | settings | stepping [s] | x real time | set-up [s] |\n|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o.csv"
        for label, system, scenario, stop, joints in SYSTEMS:
            # The default, then each row takes one more lever back (a later setting of the same
            # variable replaces the earlier one).
            taken_back = {}
            for name, settings in [("default (the joints by Verner's 7(6) pair)", []),
                                   ("the joints by Dormand-Prince 5(4) (the last stop's default)", dormand_prince(joints)),
                                   ("and the open bypasses integrated", integrated_bypasses(joints)),
                                   ("and F by forward differences", ["fdi.jacobian=forward"]),
                                   ("and F at every RK4 stage", ["fdi.covariance_jacobians=every_stage"]),
                                   ("central differences, F at every stage", ["fdi.jacobian=central"])]:
                taken_back.update(setting.split("=", 1) for setting in settings)
                extra = sets(f"{variable}={value}" for variable, value in taken_back.items())
                runs = [harness(system, scenario, "--observe", "plant.theta_1", "--output", out, *extra) for _ in range(repeat)]
                best = min(r[0] for r in runs)
                print(f"| {label} | {name} | {best:.3f} | {stop / best:.0f} | {min(r[1] for r in runs):.3f} |")


def kind(column):
    if re.fullmatch(r"plant\.theta_\d", column):
        return "angle"
    if re.fullmatch(r"(ctpd\.tau_\d|joint\d\.torque)", column):
        return "torque"
    if column.startswith("fdi.metric_"):
        return "metric"
    return None


def deviations(reference, run):
    """Per kind: the worst column and its deviation (absolute for angles, of range otherwise)."""
    worst = {}
    for column in reference.columns:
        k = kind(column)
        if k is None:
            continue
        x, y = reference[column].to_numpy(float), run[column].to_numpy(float)
        d = float(np.max(np.abs(x - y)))
        if k != "angle":
            span = float(np.ptp(x))
            d = d / span if span > 0 else (0.0 if d == 0 else float("inf"))
        if d >= worst.get(k, (-1.0, ""))[0]:
            worst[k] = (d, column)
    return worst


def accuracy():
    """Each system as it is, then with the encoders not quantised (`sensors.resolution=0`): a
    count of 9.6e-5 rad flips on a difference of 1e-10 rad where the arm rests on a count's
    edge, and moves the arm by ~1e-6 rad whatever the numerics; without it the deviations are
    the numerics' own."""
    print("\naccuracy against the tight reference (bounds: 1e-6 rad on joint angles, 1e-3 of range on torques and FDI metrics)")
    print("| system | encoders | run | joint angle [rad] | torque [of range] | FDI metric [of range] | within bounds |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for label, system, scenario, stop, joints in SYSTEMS:
            for encoders, sensors in [("quantised", []), ("not quantised", sets(["sensors.resolution=0"]))]:
                csv = {}
                for name, extra in [("reference", tight(joints)), ("default", []), ("old default", old_default(joints))]:
                    csv[name] = Path(tmp) / f"{name}.csv"
                    harness(system, scenario, "--output", csv[name], *extra, *sensors)
                reference = pd.read_csv(csv["reference"])
                for name in ("default", "old default"):
                    worst = deviations(reference, pd.read_csv(csv[name]))
                    ok = all(worst[k][0] <= BOUNDS[k] for k in BOUNDS)
                    cells = " | ".join(f"{worst[k][0]:.1e} ({worst[k][1]})" for k in ("angle", "torque", "metric"))
                    print(f"| {label} | {encoders} | {name} | {cells} | {'yes' if ok else 'no'} |")


# The peers' rows: the healthy system as an SSP, 1 ms under Gauss-Seidel in the harness and
# the export's Jacobi step everywhere.
PEER_SYSTEMS = [("fdi_ekf", "fdi_ekf.ssd", 4.0), ("self_repair", "self_repair.ssd", 9.0)]
PROBE = "plant.theta_1"


def peer_run(tool, unpacked, stop, step, repeat):
    """One peer on an unpacked SSP, in this process: {"stepping": best [s], "setup": [s],
    "theta_1": the last value}. Run in a subprocess of its own (`--peer`): libcosim aborts its
    process on an FMU it cannot load (FMI 3)."""
    steps = round(stop / step)
    best, setup, last = float("inf"), float("inf"), None
    for _ in range(repeat):
        clock = time.perf_counter()
        if tool == "libcosim":
            from libcosimpy.CosimExecution import CosimExecution
            from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
            from libcosimpy.CosimObserver import CosimObserver
            log_output_level(CosimLogLevel.ERROR)
            execution = CosimExecution.from_ssp_file(str(unpacked), step_size=round(step * 1e9))
            index = {s.name.decode(): s.index for s in execution.slave_infos()}
            instance, variable = PROBE.split(".")
            ref = {v.name.decode(): v.reference for v in execution.slave_variables(index[instance])}[variable]
            observer = CosimObserver.create_last_value()
            execution.add_observer(observer)
            loaded = time.perf_counter()
            # The integer-nanosecond grid: `steps` steps of `step`.
            if not execution.simulate_until(steps * round(step * 1e9)):
                raise SystemExit(f"libcosim stopped at t = {execution.status().current_time / 1e9:g} s (an FMU refused a step or its input)")
            stepped = time.perf_counter()
            last = observer.last_real_values(index[instance], [ref])[0]
        else:
            from ecospy import EcosSimulation
            from ecospy.lib import EcosLib
            EcosLib.set_log_level("err")
            with EcosSimulation(ssp_path=str(unpacked), step_size=step) as sim:
                sim.init(parameter_set="parameters")
                loaded = time.perf_counter()
                sim.step(steps)
                stepped = time.perf_counter()
                last = sim.get_real(PROBE.replace(".", "::"))
                sim.terminate()
        best, setup = min(best, stepped - loaded), min(setup, loaded - clock)
    return {"stepping": best, "setup": setup, "theta_1": last}


def last_value(csv, column):
    return float(pd.read_csv(csv)[column].iloc[-1])


def peers(repeat):
    print(f"\nfor scale: each system healthy, as an SSP (stepping on one core, best of {repeat}; one variable observed)")
    print("| system | master | algorithm, step | stepping [s] | x real time | set-up [s] | last theta_1 against the harness's Jacobi |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, ssd, stop in PEER_SYSTEMS:
            d = Path(tmp) / name
            ssp, unpacked, out = d / "s.ssp", d / "u", d / "o.csv"
            d.mkdir()
            export = subprocess.run([HARNESS, "export-ssp", ROOT / "systems" / ssd, ssp], capture_output=True, text=True)
            if export.returncode != 0:
                raise SystemExit(export.stderr)
            # Bindings the peers leave out (FMI 2 Enumerations away from their start): then they
            # run another system, and their θ1 is not checked.
            left_out = re.findall(r"warning: (\S+) = \S+ is an FMI 2 Enumeration", export.stderr)
            with zipfile.ZipFile(ssp) as z:
                z.extractall(unpacked)
            jacobi = float(re.search(r'jacobiStepSize="([^"]+)"', (unpacked / "SystemStructure.ssd").read_text()).group(1))

            def ours(algorithm, step):
                runs = [timed(ssp, "--algorithm", algorithm, "--step-size", step, "--stop-time", stop, "--observe", PROBE, "--output", out)
                        for _ in range(repeat)]
                return min(r[0] for r in runs), min(r[1] for r in runs), last_value(out, PROBE)

            def row(master, algorithm, step, stepping, setup, check):
                print(f"| {name} | {master} | {algorithm}, {step * 1e3:g} ms | {stepping:.3f} | {stop / stepping:.0f} | {setup:.3f} | {check} |")

            gs = ours("gauss-seidel", 1e-3)
            row("harness", "Gauss-Seidel", 1e-3, *gs[:2], "")
            reference = ours("jacobi", jacobi)
            row("harness", "Jacobi", jacobi, *reference[:2], "")
            versions = {re.search(r'fmiVersion="([^"]+)"', zipfile.ZipFile(f).read("modelDescription.xml").decode()).group(1)
                        for f in (unpacked / "resources").glob("*.fmu")}
            for tool in ("libcosim", "ecos"):
                if tool == "libcosim" and versions != {"2.0"}:
                    print(f"| {name} | {tool} | cannot run it | | | | FMI 2 only; the system has FMI {', '.join(sorted(versions))} FMUs |")
                    continue
                cmd = [*PIN, sys.executable, __file__, "--peer", tool, unpacked, str(stop), str(jacobi), str(repeat)]
                result = subprocess.run(cmd, capture_output=True, text=True)
                if result.returncode != 0:
                    # Informative, as the bench is: a peer that cannot run this system says why.
                    lines = [l for l in (result.stdout + result.stderr).splitlines() if l.strip()]
                    print(f"| {name} | {tool} | cannot run it | | | | {lines[-1][:120] if lines else result.returncode} |")
                    continue
                got = json.loads(result.stdout.splitlines()[-1])
                difference = abs(got["theta_1"] - reference[2])
                if left_out:
                    check = f"{difference:.1e} rad (it leaves out {', '.join(left_out)}: another system)"
                else:
                    # The same FMUs, bindings and step under Jacobi: only the time grid differs
                    # (libcosim's integer nanoseconds, ecos's running sum) and reaches the arm's
                    # adaptive integrator, ~1e-11 on the report's examples (the cross-tool test).
                    assert difference <= 1e-7, f"{tool} on {name}: last theta_1 off the harness's Jacobi run by {difference} rad"
                    check = f"{difference:.1e} rad"
                row(tool, "Jacobi", jacobi, got["stepping"], got["setup"], check)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--peer":
        tool, unpacked, stop, step, repeat = sys.argv[2:]
        print(json.dumps(peer_run(tool, Path(unpacked), float(stop), float(step), int(repeat))))
        return
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--no-accuracy", action="store_true")
    parser.add_argument("--no-peers", action="store_true")
    args = parser.parse_args()
    speed(args.repeat)
    if not args.no_peers:
        peers(args.repeat)
    if not args.no_accuracy:
        accuracy()


if __name__ == "__main__":
    main()
