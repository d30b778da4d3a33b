"""The loop itself (issue 23, goal 3): how fast the FDI example and the self-repairing arm step,
and how far the fast settings are from a tight reference run.

Speed: each system stepped with one variable observed, pinned to one core, the best of REPEAT
runs of its stepping time (`harness run --timing`; reading, loading and initialization are
reported apart), as a real-time factor. Each row is a lever that can be switched at run time,
beside the default, in the same run.

Accuracy: the default run against a reference with the tight settings (the filters' Jacobian by
central differences at every RK4 stage, HydraulicJoint at rtol 1e-10 with its open bypasses integrated rather than at their
flow balance, the arm at 1e-12). The
bounds were fixed before the study: 1e-6 rad on the arm's joint angles, 1e-3 of range on the
torques and on the FDI metrics. The same comparison for the old default (central differences at
every stage, the joints at 1e-8, the bypasses integrated) says how much of a deviation is the system's own sensitivity
rather than the speed-up; each with the encoders quantised (as shipped) and not.

Usage: python bench/loop.py [--repeat 7] [--no-accuracy]
"""
import argparse
import os
import re
import shutil
import subprocess
import tempfile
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


def harness(system, scenario, *extra):
    cmd = [*PIN, HARNESS, "run", ROOT / "systems" / system, "--scenario", ROOT / "systems" / scenario, "--quiet", "--timing", *extra]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, cmd))}\n{result.stderr}")
    stepping = float(re.search(r"steps x \d+ instances in ([0-9.]+) s", result.stderr).group(1))
    setup = float(re.search(r"initializing took ([0-9.]+) s", result.stderr).group(1))
    return stepping, setup


def sets(pairs):
    return [a for p in pairs for a in ("--set", p)]


def integrated_bypasses(joints):
    return [f"{j}.bypass_quasi_steady=false" for j in joints]


def tight(joints):
    return sets(["fdi.jacobian=central", "fdi.covariance_jacobians=every_stage", "plant.rtol=1e-12", *[f"{j}.rtol=1e-10" for j in joints],
                 *integrated_bypasses(joints)])


def old_default(joints):
    return sets(["fdi.jacobian=central", "fdi.covariance_jacobians=every_stage", *[f"{j}.rtol=1e-8" for j in joints], *integrated_bypasses(joints)])


def speed(repeat):
    print(f"\nthe loop, stepping time on one core (best of {repeat}; one variable observed)")
    print("| system | settings | stepping [s] | x real time | set-up [s] |\n|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o.csv"
        for label, system, scenario, stop, joints in SYSTEMS:
            # The default, a looser lever not taken, then each row takes one lever back from the
            # row before it.
            for name, extra in [("default (F in closed form at the first and last stages)", []),
                                ("the joints at rtol 1e-7 (not the default)", sets([f"{j}.rtol=1e-7" for j in joints])),
                                ("the open bypasses integrated (the last stop's model)", sets(integrated_bypasses(joints))),
                                ("and F by forward differences", sets(["fdi.jacobian=forward", *integrated_bypasses(joints)])),
                                ("and F at every RK4 stage",
                                 sets(["fdi.jacobian=forward", "fdi.covariance_jacobians=every_stage", *integrated_bypasses(joints)])),
                                ("central differences, F at every stage",
                                 sets(["fdi.jacobian=central", "fdi.covariance_jacobians=every_stage", *integrated_bypasses(joints)]))]:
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


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--no-accuracy", action="store_true")
    args = parser.parse_args()
    speed(args.repeat)
    if not args.no_accuracy:
        accuracy()


if __name__ == "__main__":
    main()
