"""The self-repairing arm's run as one picture (make demo): the tip's path in the plane against the
goals and the workspace the damaged arm still reaches; joint angles against their references;
the tracking error; the FDI's tachometer metrics and the isolation; the joints' capacities; a
vertical mark at each fault, detection, isolation and replan.

    python tests/python/self_repair_figure.py RUN.csv OUT.png [SYSTEM.ssd]
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

SSD = Path(__file__).resolve().parents[2] / "systems" / "self_repair.ssd"


def link_lengths(ssd):
    """The plant's l_1..l_3 [m] as the system binds them."""
    values = {}
    for component in ET.parse(ssd).getroot().iter("{http://ssp-standard.org/SSP1/SystemStructureDescription}Component"):
        if component.get("name") == "plant":
            for p in component.iter("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Parameter"):
                real = p.find("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Real")
                if real is not None:
                    values[p.get("name")] = float(real.get("value"))
    return [values[f"l_{i}"] for i in (1, 2, 3)]


def marks(run):
    """(time, label, colour) of each fault, detection, isolation and replan."""
    out = []

    def changes(column):
        v = run[column].to_numpy()
        return [i for i in range(1, len(v)) if v[i] != v[i - 1]]

    for column, label, colour in [
        ("sensors.fault_tach_2", "tach 2 dies", "tab:red"),
        ("fdi.isolated", "tach 2 isolated", "tab:green"),
        ("joint1.fault_A", "joint 1 A: supply lost", "tab:red"),
        ("joint1.diagnosis_A", "monitor: supply_lost", "tab:green"),
        ("joint3.fault_B", "joint 3: both supplies lost", "tab:red"),
        ("joint3.locked", "joint 3 locked", "tab:green"),
        ("reference.replans", "replan", "tab:blue"),
    ]:
        if column in run:
            out += [(run["time"].iloc[i], label, colour) for i in changes(column)]
    return out


def annulus(ax, centre, r_min, r_max, **style):
    t = np.linspace(0, 2 * np.pi, 400)
    for r in (r_min, r_max):
        ax.plot(centre[0] + r * np.cos(t), centre[1] + r * np.sin(t), **style)


def main(csv, png, ssd=SSD):
    run = pd.read_csv(csv)
    l = link_lengths(ssd)
    t = run["time"]
    fig, axes = plt.subplots(3, 2, figsize=(14, 12))
    ax = axes[0, 0]
    ax.plot(run["plant.tip_x"], run["plant.tip_y"], color="k", lw=1.2, label="tip")
    goals = [(run[f"task.goal_x"].iloc[i], run[f"task.goal_y"].iloc[i]) for i in run.index[run["task.active"].diff().fillna(1) != 0]
             if run["task.active"].iloc[i] > 0]
    for k, (x, y) in enumerate(goals):
        ax.add_patch(plt.Circle((x, y), 0.005, color="tab:orange"))
        ax.annotate(f"goal {k + 1}", (x, y), textcoords="offset points", xytext=(6, 6))
    # The reach: the healthy arm's disc, and the damaged arm's annulus about the base once joint
    # 3 is locked at its final angle (links 2 and 3 one rigid link).
    t_full = np.linspace(0, 2 * np.pi, 400)
    ax.plot(sum(l) * np.cos(t_full), sum(l) * np.sin(t_full), color="0.7", lw=0.8, label="healthy reach")
    theta3 = run["plant.theta_3"].iloc[-1]
    l23 = np.hypot(l[1] + l[2] * np.cos(theta3), l[2] * np.sin(theta3))
    annulus(ax, (0.0, 0.0), abs(l[0] - l23), l[0] + l23, color="tab:red", lw=0.8, ls="--")
    ax.plot([], [], color="tab:red", lw=0.8, ls="--", label=f"reach with joint 3 locked at {theta3:.3f} rad")
    ax.set_xlim(-0.2, 2.5)
    ax.set_ylim(-0.2, 2.5)
    ax.set_aspect("equal")
    ax.set_title("end effector in the plane [m]")
    ax.legend(loc="lower left")
    ax = axes[0, 1]
    for j, c in zip((1, 2, 3), ("tab:blue", "tab:orange", "tab:green")):
        ax.plot(t, run[f"plant.theta_{j}"], color=c, label=f"θ{j}")
        ax.plot(t, run[f"reference.y_r_{j}"], color=c, ls="--", lw=0.8)
    ax.set_title("joint angles (dashed: references) [rad]")
    ax.legend()
    ax = axes[1, 0]
    for j in (1, 2, 3):
        ax.semilogy(t, np.abs(run[f"plant.theta_{j}"] - run[f"reference.y_r_{j}"]) + 1e-9, label=f"joint {j}")
    ax.set_title("tracking error |θ − θ_r| [rad]")
    ax.legend()
    ax = axes[1, 1]
    for j in (1, 2, 3):
        ax.plot(t, run[f"fdi.metric_tach_{j}"], label=f"metric tach {j}")
    ax.axhline(0.1, color="k", ls=":", label="threshold")
    ax.plot(t, run["sensors.tach_2"], color="tab:red", lw=0.8, label="tach 2 reading [rad/s]")
    ax.plot(t, run["fdi.use_tach_2"], color="tab:green", lw=0.8, ls="--", label="tach 2 used (replaced)")
    ax.set_title("FDI: tachometer metrics [rad/s]")
    ax.legend(fontsize=8)
    ax = axes[2, 0]
    for j in (1, 2, 3):
        ax.plot(t, run[f"joint{j}.capacity"], label=f"joint {j}")
    ax.set_title("joint capacity [N·m]")
    ax.legend()
    ax = axes[2, 1]
    distance = np.hypot(run["plant.tip_x"] - run["task.goal_x"], run["plant.tip_y"] - run["task.goal_y"])
    ax.semilogy(t, distance + 1e-9, color="k", label="tip to active goal")
    ax.axhline(0.005, color="tab:orange", ls=":", label="tolerance 5 mm")
    ax.set_title("task: distance from the active goal [m]")
    ax.legend(fontsize=8)
    for a in axes.flat[1:]:
        for when, label, colour in marks(run):
            a.axvline(when, color=colour, lw=0.6, alpha=0.7)
        a.set_xlabel("t [s]")
    for when, label, colour in marks(run):
        axes[0, 1].annotate(label, (when, axes[0, 1].get_ylim()[1]), rotation=90, fontsize=7, va="top", color=colour)
    fig.suptitle("The self-repairing arm: a tachometer dies, an actuator loses supply, a joint locks; every goal reached")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:4])
