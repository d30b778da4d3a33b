"""Do detection and replacement survive link flexibility? systems/self_repair_flexible.ssd (Example
3's flexible robot, OFSMC on joint sensors, scaled hydraulic joints, the two-joint FDI bank on the
links' rigid-body model) with both links' Young's modulus scaled (the modal frequencies scale as
its square root), healthy and with the faults of systems/self_repair_flexible.json (tachometer 2
dead at 1.0 s, joint 1 actuator A supply lost at 1.5 s).

    python tests/python/flexible_sweep.py [--out out/flexible_sweep.md]
"""
import argparse
import tempfile
from pathlib import Path

from fdi_sweep import ROOT, last_row

SYSTEM = "self_repair_flexible"
FAULTS = [{"time": 1.0, "model": "sensors", "variable": "fault_tach_2", "action": "override", "value": "zero"},
          {"time": 1.5, "model": "joint1", "variable": "fault_A", "action": "override", "value": "supply_loss"}]
STIFFNESS = [1.0, 0.3, 0.1, 0.03, 0.01]
SENSORS = ["none", "encoder_1", "tach_1", "encoder_2", "tach_2"]
OBSERVE = ["fdi.isolated", "fdi.isolation_time", "joint1.diagnosis_A", "plant.theta_1", "plant.theta_2",
           "reference.y_r_1", "reference.y_r_2"]


def one(factor, faulted, work):
    """(isolated sensor name, isolation time, final tracking error [rad], joint 1 A diagnosed)."""
    e = 70e9 * factor
    row = last_row(SYSTEM, FAULTS if faulted else [], [f"plant.E_1={e}", f"plant.E_2={e}"], work, f"{factor}-{faulted}", OBSERVE)
    error = max(abs(row[f"plant.theta_{j}"] - row[f"reference.y_r_{j}"]) for j in (1, 2))
    return SENSORS[int(row["fdi.isolated"])], row["fdi.isolation_time"], error, row["joint1.diagnosis_A"] == 1


def sweep(factors=STIFFNESS):
    with tempfile.TemporaryDirectory() as tmp:
        return {(f, faulted): one(f, faulted, Path(tmp)) for f in factors for faulted in (False, True)}


def table(results):
    lines = ["| E / E_table6 | run | isolated | at [s] | joint 1 A | final error [rad] |", "|---|---|---|---|---|---|"]
    for (factor, faulted), (sensor, at, error, supply) in results.items():
        when = f"{at:.3f}" if at >= 0 else "-"
        lines.append(f"| {factor} | {'faults' if faulted else 'healthy'} | {sensor} | {when} | {'supply_lost' if supply else 'healthy'} | {error:.2e} |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "flexible_sweep.md")
    args = parser.parse_args()
    text = table(sweep())
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
