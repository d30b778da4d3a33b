"""Figure 7 of SAND97-0522: open-loop hub angle and tip deflection of the flexible beam for a
bang-bang hub torque (+0.1 N·m for 1 s, -0.1 N·m for 1 s, then none), simulated in fmpy.

Usage: python scripts/figure7.py FMU OUT_DIR  (writes OUT_DIR/figure7.csv and figure7.png)
"""
import sys
from pathlib import Path

import matplotlib
import numpy as np
from fmpy import simulate_fmu

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

OUTPUTS = ["tau", "theta", "theta_dot", "q1", "q2", "q3", "tip_deflection"]


def main(fmu: str, out_dir: str) -> None:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    torque = np.array([(0.0, 0.1), (1.0, 0.1), (1.0, -0.1), (2.0, -0.1), (2.0, 0.0), (4.0, 0.0)],
                      dtype=[("time", np.float64), ("tau", np.float64)])
    result = simulate_fmu(fmu, stop_time=4.0, output_interval=1e-3, input=torque, output=OUTPUTS)
    names = ["time"] + OUTPUTS
    with open(out / "figure7.csv", "w") as f:
        f.write(",".join(f'"{n}"' for n in names) + "\n")
        for row in result:
            f.write(",".join(repr(float(row[n])) for n in names) + "\n")

    fig, (hub, tip) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    hub.plot(result["time"], result["theta"])
    hub.set_ylabel("hub angle θ [rad]")
    hub.set_title("FlexibleBeam, bang-bang hub torque ±0.1 N·m (SAND97-0522 Fig. 7)")
    tip.plot(result["time"], 1e3 * result["tip_deflection"])
    tip.set_ylabel("tip deflection [mm]")
    tip.set_xlabel("time [s]")
    for ax in (hub, tip):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "figure7.png", dpi=120)
    print(f"{out / 'figure7.csv'}: {len(result)} rows; max hub angle {result['theta'].max():.4f} rad, "
          f"max |tip deflection| {1e3 * np.abs(result['tip_deflection']).max():.3f} mm")
    print(out / "figure7.png")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
