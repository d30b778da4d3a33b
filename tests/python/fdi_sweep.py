"""A sweep of the FDI example (systems/fdi_ekf.ssd): noise level x fault x fault time x seeds, for
both EkfFdi schemes, each run a harness run with a scenario. Per scheme, noise and fault: the
detection delay (median, max), missed detections, false alarms and wrong isolations.

    python tests/python/fdi_sweep.py [--seeds 20] [--out out/fdi_sweep.md]     (make fdi-sweep)

Definitions: a run *detects* when EkfFdi isolates a sensor (it does so at its first flag); the
delay is the isolation time less the fault time; *missed*: nothing isolated at or after the
fault; *false alarm*: a sensor isolated before the fault (after arming); *wrong*: the isolated
sensor is not the one that failed."""
import argparse
import concurrent.futures
import csv
import json
import os
import statistics
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HARNESS = os.environ.get("HARNESS", str(ROOT / "target" / "release" / "harness"))
SENSORS = ["encoder_1", "tach_1", "encoder_2", "tach_2"]

# (label, sensor, fault item, fault_bias or None)
FAULTS = [
    ("tach 2 dead", "tach_2", "zero", None),
    ("tach 2 bias 0.05 rad/s", "tach_2", "bias_jump", 0.05),
    ("tach 2 bias 0.2 rad/s", "tach_2", "bias_jump", 0.2),
    ("encoder 1 stuck", "encoder_1", "stuck", None),
    ("encoder 1 bias 0.005 rad", "encoder_1", "bias_jump", 0.005),
    ("encoder 1 bias 0.02 rad", "encoder_1", "bias_jump", 0.02),
]
# Sensor noise (encoder rad, tach rad/s); the filters are told the same.
NOISE = {"nominal": (1e-4, 1e-3), "x10": (1e-3, 1e-2)}
# (label, --set values)
SCHEMES = [
    ("report", ["fdi.scheme=report"]),
    ("reduced filters", ["fdi.scheme=reduced_filters"]),
    ("reduced filters, exact start", ["fdi.scheme=reduced_filters", "fdi.initial_error_angle=0", "fdi.initial_error_rate=0"]),
]
TIMES = [1.0, 2.5]


FDI_OUTPUTS = ["fdi.isolated", "fdi.isolation_time", "fdi.detection_time"]


def last_row(system, events, sets, work, name, observe=FDI_OUTPUTS):
    """One harness run of `system` (systems/<system>.ssd) with scenario `events` and `--set`
    values: the `observe` variables at the end of the run, by name."""
    scenario = work / f"s{name}.json"
    scenario.write_text(json.dumps({"events": events}))
    out = work / f"o{name}.csv"
    cmd = [HARNESS, "run", str(ROOT / "systems" / f"{system}.ssd"), "--scenario", str(scenario), "--observe", ",".join(observe),
           "--output-every", "100000", "--output", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(result.stderr)
    header, *rows = list(csv.reader(open(out)))
    return {k: float(v) for k, v in zip(header, rows[-1])}


def isolation(row):
    """(isolated sensor index or None, isolation time, detection time) from a run's last row."""
    isolated = int(row["fdi.isolated"])
    return (isolated - 1, row["fdi.isolation_time"], row["fdi.detection_time"]) if isolated > 0 else (None, None, None)


def one(case):
    """Run one case; (isolated sensor index or None, isolation time or None)."""
    scheme_sets, noise, fault, time, seed, work = case
    _, sensor, item, bias = fault
    events = [{"time": time, "model": "sensors", "variable": f"fault_{sensor}", "action": "override", "value": item}]
    enc, tach = NOISE[noise]
    sets = list(scheme_sets) + [f"sensors.seed={seed}", f"fdi.sigma_encoder={enc}", f"fdi.sigma_tach={tach}"]
    sets += [f"sensors.{s}_noise={enc if s.startswith('encoder') else tach}" for s in SENSORS]
    if bias is not None:
        sets.append(f"sensors.{sensor}_fault_bias={bias}")
    return isolation(last_row("fdi_ekf", events, sets, work, abs(hash(case[:5]))))[:2]


def sweep(seeds, times=TIMES, faults=FAULTS, noises=tuple(NOISE), schemes=SCHEMES, workers=2):
    """{(scheme, noise, fault label): [(true sensor, fault time, isolated, time)]}."""
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        cases = [(tuple(sets), noise, fault, t, seed, work) for _, sets in schemes for noise in noises for fault in faults
                 for t in times for seed in range(1, seeds + 1)]
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            outcomes = list(pool.map(one, cases))
    results = {}
    labels = {tuple(sets): label for label, sets in schemes}
    for (sets, noise, fault, t, _, _), (isolated, at) in zip(cases, outcomes):
        results.setdefault((labels[sets], noise, fault[0]), []).append((SENSORS.index(fault[1]), t, isolated, at))
    return results


def summarise(runs):
    """(delay median [ms], delay max [ms], missed, false alarms, wrong) of a list of runs."""
    delays, missed, false, wrong = [], 0, 0, 0
    for sensor, t, isolated, at in runs:
        if isolated is None:
            missed += 1
        elif at < t - 1e-9:
            false += 1
        else:
            delays.append(1e3 * (at - t))
            wrong += isolated != sensor
    med = statistics.median(delays) if delays else float("nan")
    return med, (max(delays) if delays else float("nan")), missed, false, wrong


def table(results, seeds):
    runs_per = len(TIMES) * seeds
    lines = [f"Each row: {runs_per} runs ({len(TIMES)} fault times x {seeds} seeds). Delay in ms from the fault to the isolation.", "",
             "| scheme | noise | fault | delay median | delay max | missed | false alarms | wrong isolations |",
             "|---|---|---|---|---|---|---|---|"]
    for (scheme, noise, fault), runs in results.items():
        med, mx, missed, false, wrong = summarise(runs)
        lines.append(f"| {scheme} | {noise} | {fault} | {med:.0f} | {mx:.0f} | {missed} | {false} | {wrong} |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "fdi_sweep.md")
    parser.add_argument("--docs", action="store_true", help="also rewrite the table in the documentation's pages")
    args = parser.parse_args()
    text = table(sweep(args.seeds), args.seeds)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    if args.docs:
        from docs_blocks import write_block
        write_block("fdi-sweep", text)


if __name__ == "__main__":
    main()
