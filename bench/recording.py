"""What recording costs (issue 23, goal 2): systems/fdi_ekf.ssd stepped for STOP seconds,
recording every output to CSV, one column to CSV, and one column kept in memory only, each the
best of REPEAT runs of its stepping time (`harness run --timing`: loading and initialization
apart). The goal: every output at most 1.5x the run that writes nothing.

Usage: python bench/recording.py [--stop 40] [--repeat 5]
"""
import argparse
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HARNESS = Path(os.environ.get("HARNESS", ROOT / "target" / "release" / "harness"))
SYSTEM = ROOT / "systems" / "fdi_ekf.ssd"
# Pinned to one core where taskset exists (less noise from the scheduler moving the run).
PIN = ["taskset", "-c", "1"] if shutil.which("taskset") else []


def stepping(stop, repeat, *args):
    """The best stepping time [s] of `repeat` runs, and the CSV's size [bytes] (0: none)."""
    best, size = float("inf"), 0
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.csv"
        for _ in range(repeat):
            cmd = [*PIN, HARNESS, "run", SYSTEM, "--stop-time", str(stop), "--timing", "--quiet", *[str(a).replace("OUT", str(out)) for a in args]]
            result = subprocess.run(cmd, capture_output=True, text=True)
            if result.returncode != 0:
                raise SystemExit(result.stderr)
            best = min(best, float(re.search(r"in ([0-9.]+) s", result.stderr).group(1)))
        size = out.stat().st_size if out.exists() else 0
    return best, size


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--stop", type=float, default=40.0)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    cases = [("nothing written (one column observed)", ["--observe", "plant.theta_1"]),
             ("one column to CSV", ["--observe", "plant.theta_1", "--output", "OUT"]),
             ("every output to CSV (the default)", ["--output", "OUT"])]
    rows = [(name, *stepping(args.stop, args.repeat, *extra)) for name, extra in cases]
    base = rows[0][1]
    print(f"\nrecording fdi_ekf.ssd for {args.stop:g} s at 1 ms (stepping time, best of {args.repeat})")
    print("| recording | stepping [s] | x nothing | CSV [MB] |\n|---|---|---|---|")
    for name, seconds, size in rows:
        print(f"| {name} | {seconds:.3f} | {seconds / base:.2f} | {size / 1e6:.1f} |")


if __name__ == "__main__":
    main()
