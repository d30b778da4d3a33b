"""Where the loop's time goes (issue 23, goal 3's budget): callgrind's instruction count of each
system's stepping, per FMU and per tick, beside what the goal's real-time factor allows.

The count is callgrind's over `Simulation::step` alone (every tick's set, doStep and get calls
and the coupling between them; reading, loading, initialization and the observer are left
out), with each system's fault scenario and one variable observed. It is the same on every run,
where wall time swings by ±30 % on this machine. The libm and libc calls an FMU makes are its
own (the inclusive cost of each call from its object). The budget converts the goal into
instructions: this machine's rate (the run's instructions over its pinned `--timing` stepping
time, best of REPEAT; that time also holds the observer, which the count leaves out, so the rate
and the budget lean low) times the time a tick may take, 1 ms / factor. Beside it, Amdahl's
bound: the real-time factor the system would reach if its two largest FMUs cost nothing and the
rest stayed as it is.

Needs valgrind (`make valgrind`). Usage: python bench/budget.py [--repeat 5] [--systems fdi_ekf,self_repair]
"""
import argparse
import collections
import re
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from loop import HARNESS, PROBE, ROOT, SYSTEMS, harness  # noqa: E402

# Goal 3's real-time factors.
GOAL = {"fdi_ekf.ssd": 1000, "self_repair.ssd": 300}
RUNTIME = ("libm.so", "libc.so", "ld-linux")


def shared_object(path):
    """An object's file name: `EkfFdi.so`, `harness`, `libm.so.6`."""
    return path.strip().rsplit("/", 1)[-1]


def per_object(callgrind_out):
    """Self instructions per object, with each runtime library's cost moved to the FMUs that
    call it (a call's inclusive cost) and the rest to the harness, and the total."""
    own = collections.Counter()
    runtime_calls = collections.Counter()
    ob = cob = None
    call = False
    for line in open(callgrind_out):
        if line.startswith("ob="):
            ob = shared_object(line[3:])
        elif line.startswith("cob="):
            cob = shared_object(line[4:])
        elif line.startswith("calls="):
            call = True
        elif line[:1].isdigit() or line[:1] in "+-*":
            cost = int(line.split()[-1])
            if call:
                # The line after `calls=` is the call's inclusive cost, already in the callee's self.
                if cob and cob.startswith(RUNTIME) and not ob.startswith(RUNTIME) and ob != "harness":
                    runtime_calls[ob] += cost
                call, cob = False, None
            else:
                own[ob] += cost
    total = sum(own.values())
    runtime = sum(c for o, c in own.items() if o.startswith(RUNTIME))
    attributed = sum(runtime_calls.values())
    # The FMUs' calls into the runtime call nothing back, so their inclusive costs are part of
    # its self cost; the rest is the harness's (its own calls' inclusive costs hold the whole
    # program: `main` is one of them).
    assert attributed <= runtime, f"the FMUs' runtime calls {attributed} are more than the runtime's {runtime}"
    merged = collections.Counter({o: c for o, c in own.items() if not o.startswith(RUNTIME)})
    merged.update(runtime_calls)
    merged["harness"] += runtime - attributed
    return merged, total


def callgrind(out, *run):
    """`harness run RUN` under callgrind, counting `Simulation::step` only, into `out`."""
    return [str(a) for a in ("valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--compress-strings=no",
                             "--compress-pos=no", "--collect-atstart=no", "--toggle-collect=harness::execution::Simulation::step",
                             HARNESS, "run", *run, "--quiet", "--no-supervisor")]


def profile(system, scenario, repeat):
    with tempfile.TemporaryDirectory() as tmp:
        out, csv = Path(tmp) / "callgrind.out", Path(tmp) / "o.csv"
        cmd = callgrind(out, ROOT / "systems" / system, "--scenario", ROOT / "systems" / scenario, "--observe", PROBE, "--output", csv)
        result = subprocess.run(cmd, capture_output=True, text=True)
        if result.returncode != 0:
            raise SystemExit(f"{' '.join(map(str, cmd))}\n{result.stderr}")
        objects, total = per_object(out)
        if total == 0:
            raise SystemExit("callgrind counted nothing in harness::execution::Simulation::step (renamed?)")
        stepping = min(harness(system, scenario, "--observe", PROBE, "--output", csv)[0] for _ in range(repeat))
    return objects, total, stepping


def label(obj):
    return "the harness (coupling: the ticks' calls and the values between them)" if obj == "harness" else obj.removesuffix(".so")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--systems", default="fdi_ekf,self_repair")
    args = parser.parse_args()
    wanted = args.systems.split(",")
    for name, system, scenario, stop, _ in SYSTEMS:
        if system.removesuffix(".ssd") not in wanted:
            continue
        ticks = round(stop / 1e-3)  # both systems step at 1 ms
        objects, total, stepping = profile(system, scenario, args.repeat)
        rate = total / (stepping * 1e9)
        budget = rate * 1e6 / GOAL[system]
        print(f"\n{name}: callgrind of the stepping, instructions per tick ({ticks} ticks; libm and libc with their callers)")
        print("| object | per tick | share |\n|---|---|---|")
        for obj, count in objects.most_common():
            print(f"| {label(obj)} | {count / ticks:.0f} | {100 * count / total:.1f} % |")
        print(f"| **all** | **{total / ticks:.0f}** | |")
        print(f"| goal 3's budget at {GOAL[system]}x real time ({rate:.1f} instructions per ns: {total / 1e6:.1f} M in "
              f"{stepping * 1e3:.1f} ms, best of {args.repeat}) | {budget:.0f} | {100 * budget * ticks / total:.0f} % of now |")
        # Amdahl's bound: the factor with the two largest FMUs free, the rest as they are.
        largest = [o for o, _ in objects.most_common() if o != "harness"][:2]
        rest = sum(c for o, c in objects.items() if o not in largest) / ticks
        print(f"with {' and '.join(map(label, largest))} free, the rest's {rest:.0f} instructions a tick "
              f"allow at most {rate * 1e6 / rest:.0f}x real time (the goal: {GOAL[system]}x)")
        print(f"the harness's own share: {objects['harness'] / ticks / len(re.findall('<ssd:Component ', (ROOT / 'systems' / system).read_text())):.0f}"
              " instructions per FMU-step")


if __name__ == "__main__":
    main()
