"""The FDI example's loop without FDI (issue #5): planner, computed torque + PD, two redundant
hydraulic joints, the rigid arm, encoders and tachometers (systems/fdi_hydraulic.ssd), both
joints 0 -> 23 degrees in 3 s, Gauss-Seidel at 1 ms, sensor seed 1.

Measured:
- healthy: peak tracking error 1.06e-4 rad (joint 1) and 4.63e-4 rad (joint 2), 1.3e-5 rad at 4 s;
- joint 2's actuator A loses its supply at 1.5 s: the joint's own monitor (issue #17: supply
  transducer below half of P_s for 2 samples) calls it `supply_lost` at 1.502 s, and redundancy
  management (bypass, actuator B takes the whole command less A's residue) follows that decision:
  the joint 2 error after 1.5 s peaks at 7.09e-3 rad (the 2 ms in which A's chamber drains before
  the bypass opens; with the injected fault read directly, as before issue #17, it was 3.54e-4)
  and the manoeuvre completes (1.0e-6 rad at 4 s; capacity left 2100 N.m); without management
  the peak is 9.76e-2 rad (13.8 x) and 2.6e-2 rad remain at 4 s;
- the joint 2 tachometer reads zero from 1.5 s (no FDI yet): the joint 2 error grows to 0.67 rad,
  which the EKF bank of issue #6 must cure."""

import numpy as np
import pytest

from conftest import ROOT
from systems import run_system

SYSTEM = "fdi_hydraulic"
OBSERVE = ("reference.y_r_1,reference.y_r_2,plant.theta_1,plant.theta_2,joint2.torque,joint2.capacity,sensors.tach_2,"
           "joint2.diagnosis_A,joint2.diagnosis_B,joint1.diagnosis_A,joint1.diagnosis_B")


def run(tmp_path, *args, name="out"):
    sim = run_system(tmp_path, SYSTEM, OBSERVE, extra=args, name=name)
    sim["error_1"] = np.abs(sim["plant.theta_1"] - sim["reference.y_r_1"])
    sim["error_2"] = np.abs(sim["plant.theta_2"] - sim["reference.y_r_2"])
    return sim


def test_healthy_slew_with_hydraulic_joints_and_sensors(tmp_path):
    sim = run(tmp_path)
    assert sim["reference.y_r_2"][-1] == pytest.approx(np.radians(23))
    assert sim["error_1"].max() == pytest.approx(1.06e-4, rel=0.05)
    assert sim["error_2"].max() == pytest.approx(4.63e-4, rel=0.05)
    assert sim["error_2"][-1] < 5e-5
    assert sim["joint2.capacity"][-1] == 4200.0


def test_a_supply_loss_on_joint_2_is_absorbed_by_the_redundant_actuator(tmp_path):
    loss = ["--scenario", ROOT / "systems" / "joint2_supply_loss.json"]
    managed = run(tmp_path, *loss, name="managed")
    unmanaged = run(tmp_path, *loss, "--set", "joint2.redundancy=false", name="unmanaged")
    time = managed["time"]
    after = time >= 1.5
    # The monitor's decision (1 = supply_lost) on the right actuator, 2 samples after the fault,
    # and no other decision anywhere.
    decided = time[managed["joint2.diagnosis_A"] == 1]
    assert decided[0] == pytest.approx(1.502) and np.all(managed["joint2.diagnosis_A"][time >= decided[0]] == 1)
    for other in ("joint2.diagnosis_B", "joint1.diagnosis_A", "joint1.diagnosis_B"):
        assert np.all(managed[other] == 0), other
    assert managed["joint2.capacity"][-1] == 2100.0 and managed["joint2.capacity"][time < 1.5].min() == 4200.0
    assert managed["error_2"][after].max() == pytest.approx(7.09e-3, rel=0.05)
    assert managed["error_2"][-1] < 1e-5, "the manoeuvre completes"
    factor = unmanaged["error_2"][after].max() / managed["error_2"][after].max()
    assert factor == pytest.approx(13.8, rel=0.1)
    assert unmanaged["error_2"][-1] > 1e-2


def test_a_dead_tachometer_makes_joint_2_lose_track(tmp_path):
    sim = run(tmp_path, "--scenario", ROOT / "systems" / "tach2_dead.json")
    after = sim["time"] >= 1.5
    assert np.all(sim["sensors.tach_2"][sim["time"] > 1.5] == 0.0)
    assert sim["error_2"][~after].max() < 1e-3
    assert sim["error_2"][after].max() == pytest.approx(0.666, rel=0.05)
