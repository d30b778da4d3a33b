"""Fault-campaign throughput of `harness campaign` on the self-repairing arm: every run from the
start or forked from the saved healthy prefix (one per seed and fault time), on 1 and 2 threads,
beside what a user scripts without it: one `harness run` process per run (FMUs loaded and
instantiated every time). Runs: the first --faults faults the FMUs declare x 3 fault times
(0.8, 2.2, 3.8 s) x 1 seed; the script peer runs --script of them. Wall time of the whole
process, loading included. The tables of the four campaign configurations must be equal byte
for byte (checked).

Usage: python bench/campaign.py [--faults 16] [--script 6]"""
import argparse
import json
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


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--faults", type=int, default=16)
    parser.add_argument("--script", type=int, default=6)
    args = parser.parse_args()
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
