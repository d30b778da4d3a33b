"""Plan time of `harness plan` (crates/planning) beside toppra in the same run: the two-link arm
(25 kg x 1 m, 15 kg x 0.8 m, g = 9.81) on the line (0, 0) -> (23 deg, 23 deg) under 400 / 150 N.m,
N uniform segments. Ours: the fastest of --repeat plans on one planner (buffers reused), timed
inside the process; toppra: its Python interface from path to parameterisation (setup included,
as a user calls it), seidel solver, collocation. The durations T are printed: they must agree.
O(N): the time ratio per decade of N is printed (<= 12 expected).

Usage: python bench/plan.py [--sizes 100,1000,10000,100000] [--repeat 20]"""
import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
import planning_reference as ref  # noqa: E402

HARNESS = ROOT / "target" / "release" / "harness"
END = float(np.radians(23.0))
TAU = [400.0, 150.0]


def ours(n, mode, objective, repeat, directory):
    problem = {"arm": {"m": [25.0, 15.0], "l": [1.0, 0.8], "g": 9.81}, "path": {"waypoints": [[0.0, 0.0], [END, END]]},
               "limits": {"torque": TAU}, "grid": {"segments": n}, "mode": mode, "objective": objective}
    f = Path(directory) / "plan.json"
    f.write_text(json.dumps(problem))
    out = subprocess.run([HARNESS, "plan", "--problem", f, "--summary", "--repeat", str(repeat)], capture_output=True, text=True, check=True)
    p = json.loads(out.stdout)["plan"]
    return p["plan_seconds"], p["duration"]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="100,1000,10000,100000")
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    sizes = [int(n) for n in args.sizes.split(",")]
    arm, path = ref.Arm([25.0, 15.0], [1.0, 0.8], 9.81), ref.line([0.0, 0.0], [END, END])
    print("\ntime-optimal path parameterisation, two-link arm, plan time [ms] (ratio to the previous size)")
    header = ["N", "collocation", "between-grid-safe", "time+effort", "toppra", "T ours [s]", "T toppra [s]"]
    print("".join(f"{h:>22}" for h in header))
    previous = None
    ref.toppra_time(arm, path, TAU, np.linspace(0.0, 1.0, 11))  # imports and first calls, untimed

    with tempfile.TemporaryDirectory() as directory:
        for n in sizes:
            rep = max(10, args.repeat * 25000 // n)
            row = [ours(n, "collocation", "time", rep, directory), ours(n, "between_grid_safe", "time", rep, directory),
                   ours(n, "collocation", "time_effort", max(3, rep // 10), directory)]
            clock = time.perf_counter()
            t_toppra = ref.toppra_time(arm, path, TAU, np.linspace(0.0, 1.0, n + 1))
            row.append((time.perf_counter() - clock, t_toppra))
            times = [r[0] for r in row]
            cells = [f"{n:>22}"]
            for k, t in enumerate(times):
                ratio = f" ({t / previous[k]:.1f}x)" if previous else ""
                cells.append(f"{t * 1e3:>14.3f}{ratio:>8}")
            cells += [f"{row[0][1]:>22.9f}", f"{t_toppra:>22.9f}"]
            print("".join(cells))
            assert abs(row[0][1] - t_toppra) < 1e-6 * t_toppra, (row[0][1], t_toppra)
            previous = times


if __name__ == "__main__":
    main()
