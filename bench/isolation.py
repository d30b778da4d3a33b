"""What isolation costs on a whole system: systems/fdi_ekf.ssd (7 FMUs) and systems/self_repair.ssd
(9 FMUs), each exported as an SSP (`harness export-ssp`) and run healthy under Jacobi at the step
the export gives Jacobi (the harness also as shipped: Gauss-Seidel at 1 ms, where each FMU
needs the one before it, so a worker is asked once per FMU and step), one variable observed, in
- the harness: in process, `--isolate=group` (the FMUs dealt to one fewer workers than cores:
  one on this 2-core machine), `--isolate` (a worker for each FMU);
- ecos (ecospy): in process, and each FMU in a proxyfmu process of its own (ecos's isolation).

Each number is the best of REPEAT runs' stepping time, in µs per FMU-step (the harness's
`--timing`; ecos's step() call), under two load conditions: the machine otherwise idle, and
with a second run of the same master and mode stepping beside it all the while (a user's two
runs, a campaign's two threads). The goal: every FMU isolated by group within 8x of the same
system in process when idle; a worker for each FMU no more than 2x slower with a second run
beside it than alone.

Usage: python bench/isolation.py [--stop 2] [--repeat 3]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HARNESS = Path(os.environ.get("HARNESS", ROOT / "target" / "release" / "harness"))
SYSTEMS = [("fdi_ekf", "plant.theta_1", 7), ("self_repair", "plant.theta_1", 9)]
MODES = [
    ("harness", "jacobi", "in process", []),
    ("harness", "jacobi", "--isolate=group", ["--isolate=group"]),
    ("harness", "jacobi", "--isolate (a worker each)", ["--isolate"]),
    ("ecos", "jacobi", "in process", None),
    ("ecos", "jacobi", "proxyfmu (a process each)", None),
    ("harness", "gauss-seidel", "in process", []),
    ("harness", "gauss-seidel", "--isolate=group", ["--isolate=group"]),
    ("harness", "gauss-seidel", "--isolate (a worker each)", ["--isolate"]),
]


def harness_command(ssp, algorithm, step, stop, probe, extra, out):
    return [HARNESS, "run", ssp, "--algorithm", algorithm, "--step-size", str(step), "--stop-time", str(stop), "--observe", probe,
            "--output", out, "--timing", "--quiet", *extra]


def ecos_command(unpacked, step, stop, proxy):
    return [sys.executable, __file__, "--peer", str(unpacked), str(step), str(stop), "proxy" if proxy else "plain"]


def stepping(command, parse):
    """Stepping seconds of one run of `command`."""
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError((result.stderr or result.stdout).strip().splitlines()[-1][:160])
    return parse(result)


def harness_seconds(result):
    return float(re.search(r"in ([0-9.]+) s =", result.stderr).group(1))


def ecos_seconds(result):
    return json.loads(result.stdout.splitlines()[-1])["stepping"]


def best(command, parse, repeat, loaded):
    """The best of `repeat` runs of `command(0)`, alone or with `command(1)` (the same run, its
    own output) running beside them."""
    beside = None
    if loaded:
        # The second run, started over and over until the measured ones are done.
        loop = f"while true; do {' '.join(map(str, command(1)))} >/dev/null 2>&1; done"
        beside = subprocess.Popen(["bash", "-c", loop], start_new_session=True)
        time.sleep(0.5)
    try:
        return min(stepping(command(0), parse) for _ in range(repeat))
    finally:
        if beside:
            os.killpg(beside.pid, 9)
            beside.wait()


def peer(unpacked, step, stop, proxy):
    """ecos on the unpacked SSP (run as a script): its stepping time as JSON."""
    from ecospy import EcosSimulation
    from ecospy.lib import EcosLib
    EcosLib.set_log_level("err")
    unpacked = Path(unpacked)
    if proxy:
        import ecospy
        server = Path(ecospy.__file__).parent / "binaries" / "proxyfmu"
        # pip drops the executable bit of the proxyfmu binary ecospy ships: give it back.
        server.chmod(server.stat().st_mode | 0o111)
        ssd = unpacked / "SystemStructure.ssd"
        ssd.write_text(ssd.read_text().replace('source="resources/', 'source="proxyfmu://localhost?file=resources/'))
    steps = round(float(stop) / float(step))
    with EcosSimulation(ssp_path=str(unpacked), step_size=float(step)) as sim:
        sim.init(parameter_set="parameters")
        start = time.perf_counter()
        sim.step(steps)
        elapsed = time.perf_counter() - start
        sim.terminate()
    print(json.dumps({"stepping": elapsed}))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--stop", type=float, default=2.0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--peer", nargs=4, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.peer:
        unpacked, step, stop, kind = args.peer
        return peer(unpacked, step, stop, kind == "proxy")
    cores = os.cpu_count()
    print(f"\nisolating whole systems, Jacobi at the export's step, {args.stop:g} s, best of {args.repeat} "
          f"({cores} cores; 'beside': a second run of the same master and mode all the while)")
    print("| system | master | coupling, step | FMUs run | µs per FMU-step, idle | × in process | with a second run beside | × idle |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, probe, fmus in SYSTEMS:
            d = Path(tmp) / name
            d.mkdir()
            ssp, unpacked = d / "s.ssp", d / "u"
            export = subprocess.run([HARNESS, "export-ssp", ROOT / "systems" / f"{name}.ssd", ssp], capture_output=True, text=True)
            if export.returncode != 0:
                raise SystemExit(export.stderr)
            with zipfile.ZipFile(ssp) as z:
                z.extractall(unpacked)
            step = float(re.search(r'jacobiStepSize="([^"]+)"', (unpacked / "SystemStructure.ssd").read_text()).group(1))
            base = {}
            for master, algorithm, mode, extra in MODES:
                h = step if algorithm == "jacobi" else 1e-3
                steps = round(args.stop / h)
                if master == "harness":
                    def command(k, extra=extra, algorithm=algorithm, h=h):
                        return harness_command(ssp, algorithm, h, args.stop, probe, extra, d / f"o{k}.csv")
                    parse = harness_seconds
                else:
                    # A copy for each mode: the proxyfmu one rewrites its sources.
                    copy = d / f"u-{mode[:4]}"
                    with zipfile.ZipFile(ssp) as z:
                        z.extractall(copy)
                    def command(k, copy=copy, proxy="proxy" in mode):
                        return ecos_command(copy, step, args.stop, proxy)
                    parse = ecos_seconds
                try:
                    idle = best(command, parse, args.repeat, False) * 1e6 / (steps * fmus)
                    loaded = best(command, parse, args.repeat, True) * 1e6 / (steps * fmus)
                except RuntimeError as e:
                    # Informative, as the bench is: a peer that cannot run this system says why.
                    print(f"| {name} | {master} | {algorithm} | {mode} | cannot run it: {e} | | | |")
                    continue
                base.setdefault((master, algorithm), idle)
                print(f"| {name} | {master} | {algorithm}, {h * 1e3:g} ms | {mode} | {idle:.2f} | {idle / base[master, algorithm]:.1f} "
                      f"| {loaded:.2f} | {loaded / idle:.1f} |", flush=True)


if __name__ == "__main__":
    main()
