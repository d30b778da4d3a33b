"""Figure of systems/planner_replan.ssd: joint 1's commanded and delivered torque against its
capacity and the plan's limit, before and after actuator A's supply loss, with marks at the
fault, the joint monitor's detection and the replan; the quintic of the same duration beside it.

Usage: python tests/python/replan_figure.py OUT.png   (runs the harness itself)"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from systems import run_system  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "systems" / "planner_replan.json"
FAULT = 0.6
OBSERVE = ("reference.y_r_1,reference.y_r_2,plant.theta_1,plant.theta_2,ctpd.tau_1,joint1.torque,joint1.capacity,"
           "joint1.diagnosis_A,joint2.diagnosis_A,joint2.diagnosis_B,joint1.diagnosis_B,reference.tau_ff_1,reference.tau_ff_2,"
           "reference.replans,reference.status,reference.plan_duration")


def run(directory, profile="time_optimal", scenario=True, name=None):
    extra = ["--scenario", SCENARIO] if scenario else []
    return run_system(Path(directory), "planner_replan", OBSERVE, sets=[f"reference.profile={profile}"], extra=extra,
                      name=name or f"{profile}_{scenario}")


def events(sim):
    t = sim["time"]
    detected = t[np.argmax(sim["joint1.diagnosis_A"] > 0)]
    replanned = t[np.argmax(sim["reference.replans"] > 0)]
    return detected, replanned


def figure(optimal, quintic, path):
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    detected, replanned = events(optimal)
    for ax, sim, title in ((axes[0], optimal, "time-optimal plan, replanned"), (axes[1], quintic, "fixed-duration quintic")):
        t = sim["time"]
        ax.plot(t, sim["ctpd.tau_1"], label="commanded tau_1")
        ax.plot(t, sim["joint1.torque"], label="delivered tau_1", alpha=0.7)
        ax.plot(t, sim["joint1.capacity"], "k--", label="capacity (monitor)")
        ax.plot(t, -sim["joint1.capacity"], "k--")
        ax.plot(t, 0.9 * sim["joint1.capacity"], "k:", label="plan limit (0.9 capacity)")
        ax.axvline(FAULT, color="r", lw=0.8, label="fault")
        ax.axvline(detected, color="m", lw=0.8, ls="--", label="detected")
        if title.startswith("time"):
            ax.axvline(replanned, color="g", lw=0.8, ls="-.", label="replanned")
        ax.set_ylabel("N.m")
        ax.set_title(title)
        ax.set_xlim(0.4, 1.6)
        ax.legend(fontsize=7, loc="lower right")
    axes[1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    out = Path(sys.argv[1])
    out.parent.mkdir(parents=True, exist_ok=True)
    figure(run(out.parent), run(out.parent, "quintic"), out)
    print(out)
