"""What recording costs (issue 23, goal 2): systems/fdi_ekf.ssd stepped for STOP seconds,
recording every output to CSV, one column to CSV, and one column kept in memory only, each the
best of REPEAT runs of its stepping time (`harness run --timing`: loading and initialization
apart; the time until the last row is flushed). The goal: every output at most 1.5x the run that
writes nothing.

Two settings, interleaved round by round:
- on one core (`taskset -c 1`): the ratio is what recording costs in CPU time;
- on the machine's two cores, as a user runs it.
In each: the default, where the run's process copies each row into memory shared with the
supervising process, which formats and writes it (so an FMU that kills the run costs no row),
beside `--no-supervisor`, one process where a writer thread (`--writer auto`, on more than one
core) or the stepping thread (`--writer inline`, and on one core) formats the rows.

Usage: python bench/recording.py [--stop 40] [--repeat 5] [--rounds 1]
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
ONE_CORE = ["taskset", "-c", "1"] if shutil.which("taskset") else None

NOTHING = ["--observe", "plant.theta_1"]
CASES = [
    # (setting, recording, pinned, arguments)
    ("one core", "nothing written (one column observed)", True, NOTHING),
    ("one core", "one column to CSV", True, [*NOTHING, "--output", "OUT"]),
    ("one core", "every output to CSV (the default: the supervisor writes)", True, ["--output", "OUT"]),
    ("one core", "every output to CSV, --no-supervisor (the stepping thread writes)", True, ["--output", "OUT", "--no-supervisor"]),
    ("two cores", "nothing written (one column observed)", False, NOTHING),
    ("two cores", "every output to CSV (the default: the supervisor writes)", False, ["--output", "OUT"]),
    ("two cores", "every output to CSV, --no-supervisor (a writer thread)", False, ["--output", "OUT", "--no-supervisor"]),
    ("two cores", "every output to CSV, --no-supervisor --writer inline", False, ["--output", "OUT", "--no-supervisor", "--writer", "inline"]),
]


def stepping(stop, repeat, pinned, args):
    """The best stepping time [s] of `repeat` runs, and the CSV's size [bytes] (0: none)."""
    best, size = float("inf"), 0
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.csv"
        for _ in range(repeat):
            pin = ONE_CORE if pinned and ONE_CORE else []
            cmd = [*pin, HARNESS, "run", SYSTEM, "--stop-time", str(stop), "--timing", "--quiet", *[str(a).replace("OUT", str(out)) for a in args]]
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
    parser.add_argument("--rounds", type=int, default=1, help="rounds of every case, interleaved; the best of all")
    args = parser.parse_args()
    if ONE_CORE is None:
        print("note: no taskset here, so the one-core rows run on every core the process may use")
    best = [(float("inf"), 0)] * len(CASES)
    for _ in range(args.rounds):
        for i, (_, _, pinned, extra) in enumerate(CASES):
            seconds, size = stepping(args.stop, args.repeat, pinned, extra)
            best[i] = (min(best[i][0], seconds), size)
    print(f"\nrecording fdi_ekf.ssd for {args.stop:g} s at 1 ms (stepping time, best of {args.repeat * args.rounds})")
    print("| cores | recording | stepping [s] | x nothing | CSV [MB] |\n|---|---|---|---|---|")
    base = {}
    for (setting, name, _, _), (seconds, size) in zip(CASES, best):
        base.setdefault(setting, seconds)
        print(f"| {setting} | {name} | {seconds:.3f} | {seconds / base[setting]:.2f} | {size / 1e6:.1f} |")


if __name__ == "__main__":
    main()
