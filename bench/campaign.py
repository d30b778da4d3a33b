"""Fault-campaign throughput of `harness campaign` on the self-repairing arm: every run from the
start or forked from the saved healthy prefix (one per seed and fault time), on 1 and 2 threads,
beside what a user scripts without it: one `harness run` process per run (FMUs loaded and
instantiated every time). Runs: the first --faults faults the FMUs declare x 3 fault times
(0.8, 2.2, 3.8 s) x 1 seed; the script peer runs --script of them. Wall time of the whole
process, loading included. The tables of the four campaign configurations must be equal byte
for byte (checked).

With --fdi-ekf RUNS (issue 23, goal 4) instead: about RUNS runs of the 4-s FDI example
(systems/fdi_ekf.ssd; six sensor and actuator faults x fault times x seeds, and a healthy run per
seed), forked from saved state, on 1 and 2 threads: runs/s, the time 10 000 runs take at that
rate, and the peak memory of the process (per worker: what the second thread adds).

Usage: python bench/campaign.py [--faults 16] [--script 6]
       python bench/campaign.py --fdi-ekf 10000"""
import argparse
import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HARNESS = ROOT / "target" / "release" / "harness"
SSD = ROOT / "systems" / "self_repair.ssd"
TIMES = [0.8, 2.2, 3.8]


def declared_faults(directory):
    """The fault list `harness campaign` enumerates (`--list`: its runs, not run)."""
    spec = Path(directory) / "list.json"
    spec.write_text(json.dumps({"system": str(SSD), "times": [1.0], "metrics": [{"name": "s", "of": "task.status", "reduce": "final"}]}))
    out = subprocess.run([HARNESS, "campaign", spec, "--list"], capture_output=True, text=True, check=True).stdout
    return [line.split(",")[1] for line in out.splitlines()[1:]]


FDI_FAULTS = [("sensors", "fault_tach_1", "zero"), ("sensors", "fault_tach_2", "zero"), ("sensors", "fault_encoder_2", "stuck"),
              ("joint1", "fault_A", "supply_loss"), ("joint2", "fault_B", "leakage"), ("sensors", "fault_tach_2", "bias_jump")]


def run_measured(cmd):
    """Wall time [s] and peak resident memory [MB] of one process."""
    clock = time.perf_counter()
    child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - clock
    if status != 0:
        raise SystemExit(f"{' '.join(map(str, cmd))}: {child.stderr.read().decode()}")
    return wall, usage.ru_maxrss / 1024


def fdi_ekf_campaign(target):
    """Goal 4: the FDI example's campaign on 1 and 2 threads."""
    times = [round(0.5 + 0.3 * i, 2) for i in range(10)]
    seeds = list(range(1, max(1, round(target / (len(FDI_FAULTS) * len(times) + 1))) + 1))
    runs = len(seeds) * (len(FDI_FAULTS) * len(times) + 1)
    with tempfile.TemporaryDirectory() as directory:
        d = Path(directory)
        spec = d / "fdi.json"
        spec.write_text(json.dumps({
            "system": str(ROOT / "systems" / "fdi_ekf.ssd"), "times": times, "seeds": seeds, "seed_variables": ["sensors.seed"],
            "healthy": True, "faults": [{"instance": i, "variable": v, "item": x} for i, v, x in FDI_FAULTS],
            "metrics": [{"name": "isolated", "of": "fdi.isolated", "reduce": "final"},
                        {"name": "isolated_at", "of": "fdi.isolated", "reduce": "first_change"},
                        {"name": "theta_2_max", "of": "plant.theta_2", "reduce": "max"}]}))
        print(f"\nfault campaign, FDI example (4 s at 1 ms, 7 FMUs), {runs} runs forked from saved state (wall time of the process)")
        print("| threads | wall [s] | runs/s | 10 000 runs [s] | peak memory [MB] |\n|---|---|---|---|---|")
        tables, memory = [], []
        for threads in (1, 2):
            out = d / f"{threads}.csv"
            wall, rss = run_measured([HARNESS, "campaign", spec, "--threads", str(threads), "--output", out])
            tables.append(out.read_bytes())
            memory.append(rss)
            print(f"| {threads} | {wall:.2f} | {runs / wall:.1f} | {10000 * wall / runs:.0f} | {rss:.1f} |")
        print(f"memory per worker (what the second adds): {memory[1] - memory[0]:.1f} MB; "
              f"the tables equal byte for byte: {'yes' if tables[0] == tables[1] else 'NO'}")
        if tables[0] != tables[1]:
            raise SystemExit(1)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--faults", type=int, default=16)
    parser.add_argument("--script", type=int, default=6)
    parser.add_argument("--fdi-ekf", type=int, metavar="RUNS", help="the FDI example's campaign of about RUNS runs instead")
    args = parser.parse_args()
    if args.fdi_ekf:
        fdi_ekf_campaign(args.fdi_ekf)
        return
    with tempfile.TemporaryDirectory() as directory:
        d = Path(directory)
        labels = declared_faults(d)[: args.faults]
        faults = [{"instance": a.split(".")[0], "variable": a.split(".")[1].split("=")[0], "item": a.split("=")[1]} for a in labels]
        spec = d / "bench.json"
        spec.write_text(json.dumps({"system": str(SSD), "faults": faults, "times": TIMES, "seeds": [1], "seed_variables": ["sensors.seed"],
                                    "metrics": [{"name": "status", "of": "task.status", "reduce": "final"},
                                                {"name": "miss_4", "of": "task.miss_4", "reduce": "final"}]}))
        runs = len(faults) * len(TIMES)
        print(f"\nfault campaign, self-repairing arm (9 s at 1 ms, 9 FMUs), {runs} runs: runs/s (wall time of the process)")
        print(f"{'':>48}{'1 thread':>12}{'2 threads':>12}")
        tables = {}
        for name, flags in [("from the start", ["--no-fork"]), ("forked from the saved prefix", [])]:
            cells = []
            for threads in (1, 2):
                out = d / f"{len(tables)}.csv"
                clock = time.perf_counter()
                subprocess.run([HARNESS, "campaign", spec, "--threads", str(threads), "--output", out, *flags], capture_output=True, check=True)
                cells.append(runs / (time.perf_counter() - clock))
                tables[(name, threads)] = out.read_bytes()
            print(f"{'harness campaign, ' + name:>48}{cells[0]:>12.2f}{cells[1]:>12.2f}")
        clock = time.perf_counter()
        for i in range(args.script):
            f, t = faults[i % len(faults)], TIMES[i % len(TIMES)]
            scenario = d / "s.json"
            scenario.write_text(json.dumps({"events": [{"time": t, "model": f["instance"], "variable": f["variable"], "action": "override",
                                                        "value": f["item"]}]}))
            subprocess.run([HARNESS, "run", SSD, "--scenario", scenario, "--set", "sensors.seed=1", "--observe", "task.status,task.miss_4",
                            "--output", d / "r.csv", "--quiet"], capture_output=True, check=True)
        print(f"{'scripted: one harness run per run':>48}{args.script / (time.perf_counter() - clock):>12.2f}{'':>12}")
        equal = len(set(tables.values())) == 1
        print(f"the four campaign tables equal byte for byte: {'yes' if equal else 'NO'}")
        if not equal:
            raise SystemExit(1)


if __name__ == "__main__":
    main()
