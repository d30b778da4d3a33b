"""The three-joint FDI bank (EkfFdi3, report scheme) on systems/fdi3_rigid.ssd: each of the six
sensors failed (reads zero, stuck) mid-motion, and healthy runs, over seeds; per case the delay
from the fault to the detection and to the isolation, and the missed, false and wrong isolations.

    python tests/python/fdi3_table.py [--seeds 20] [--out out/fdi3_table.md]     (make fdi3-table)

Definitions as fdi_sweep.py: a *false* isolation is one before the fault (after arming), or any in
a healthy run; *wrong*: the isolated sensor is not the failed one."""
import argparse
import concurrent.futures
import statistics
import tempfile
from pathlib import Path

from fdi_sweep import FDI_OUTPUTS, ROOT, isolation, last_row

SENSORS = [f"{kind}_{j}" for j in (1, 2, 3) for kind in ("encoder", "tach")]
FAULTS = ["zero", "stuck"]
# The slew runs from 0.5 s to 3.0 s; 1.5 s is 40 % of the way, every joint moving.
FAULT_TIME = 1.5
# The goal of systems/fdi3_rigid.ssd (reference.goal_i).
GOAL = (0.8, 1.1, -0.2)
ANGLES = [f"plant.theta_{j}" for j in (1, 2, 3)]


def one(case):
    sensor, fault, seed, work = case
    events = [] if sensor is None else [{"time": FAULT_TIME, "model": "sensors", "variable": f"fault_{sensor}", "action": "override",
                                         "value": fault}]
    row = last_row("fdi3_rigid", events, [f"sensors.seed={seed}"], work, f"{sensor}-{fault}-{seed}", FDI_OUTPUTS + ANGLES)
    # The arm's distance from its goal at the end (4 s), the worst joint [rad].
    return (*isolation(row), max(abs(row[a] - g) for a, g in zip(ANGLES, GOAL)))


def campaign(seeds, sensors=SENSORS, faults=FAULTS, workers=2):
    """{(sensor or None, fault or None): [(isolated index or None, isolation time, detection time, final error)]}."""
    cases = [(s, f, seed) for s in sensors for f in faults for seed in range(1, seeds + 1)]
    cases += [(None, None, seed) for seed in range(1, seeds + 1)]
    with tempfile.TemporaryDirectory() as tmp:
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            outcomes = list(pool.map(one, [c + (Path(tmp),) for c in cases]))
    results = {}
    for (sensor, fault, _), outcome in zip(cases, outcomes):
        results.setdefault((sensor, fault), []).append(outcome)
    return results


def summarise(sensor, runs):
    """Detection delay median and max, isolation delay median and max [ms]; missed, false, wrong;
    the largest final error [rad]."""
    detect, isolate, missed, false, wrong = [], [], 0, 0, 0
    for isolated, at, detected, _ in runs:
        if isolated is None:
            missed += sensor is not None
        elif sensor is None or at < FAULT_TIME - 1e-9:
            false += 1
        else:
            detect.append(1e3 * (detected - FAULT_TIME))
            isolate.append(1e3 * (at - FAULT_TIME))
            wrong += SENSORS[isolated] != sensor

    def stats(xs):
        return (statistics.median(xs), max(xs)) if xs else (float("nan"), float("nan"))

    return (*stats(detect), *stats(isolate), missed, false, wrong, max(run[3] for run in runs))


def table(results, seeds):
    lines = [f"Fault at {FAULT_TIME} s of the 0.5-3.0 s slew; {seeds} seeds per row. Delays in ms from the fault.", "",
             "| failed sensor | fault | detection median | detection max | isolation median | isolation max | missed | false | wrong "
             "| final error max [rad] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (sensor, fault), runs in results.items():
        dm, dx, im, ix, missed, false, wrong, error = summarise(sensor, runs)
        name = sensor.replace("_", " ") if sensor else "none (healthy)"
        lines.append(f"| {name} | {fault or '-'} | {dm:.0f} | {dx:.0f} | {im:.0f} | {ix:.0f} | {missed} | {false} | {wrong} | {error:.1e} |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "fdi3_table.md")
    parser.add_argument("--docs", action="store_true", help="also rewrite the table in the documentation's pages")
    args = parser.parse_args()
    text = table(campaign(args.seeds), args.seeds)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    if args.docs:
        from docs_blocks import write_block
        write_block("fdi3-table", text)


if __name__ == "__main__":
    main()
