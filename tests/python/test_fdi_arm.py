"""The FDI example's arm and controller (issue #5, first part): computed torque + PD on the rigid
two-link arm, both joints 0 -> 23 degrees over 3 s (systems/fdi_ctpd_rigid.ssd).

With the controller's model equal to the plant, the joint errors obey e'' + Kd e' + Kp e = 0:
an initial offset of joint 1 decays as e0 (1 + w t) exp(-w t), w = 10 rad/s, whatever the
reference does. Measured (Gauss-Seidel, 1 ms): within 2.1e-5 rad of that curve (the 1 ms hold
of the torque); from rest on the reference the peak error is 3.0e-6 rad, the final 1.8e-9 rad,
and the torques peak at 12.3 and 3.2 N.m."""

import numpy as np

from systems import run_system

SYSTEM = "fdi_ctpd_rigid"
OBSERVE = "reference.y_r_1,reference.y_r_2,plant.theta_1,plant.theta_2,ctpd.tau_1,ctpd.tau_2"


def run(tmp_path, *sets):
    return run_system(tmp_path, SYSTEM, OBSERVE, sets)


def test_healthy_slew_to_23_degrees_tracks_both_joints(tmp_path):
    sim = run(tmp_path)
    goal = np.radians(23)
    assert sim["reference.y_r_1"][-1] == goal
    for j in (1, 2):
        error = np.abs(sim[f"plant.theta_{j}"] - sim[f"reference.y_r_{j}"])
        assert error.max() < 5e-6, (j, error.max())
        assert abs(sim[f"plant.theta_{j}"][-1] - goal) < 1e-8
    # The torques stay far below a hydraulic actuator's 2100 N.m.
    assert max(np.abs(sim["ctpd.tau_1"]).max(), np.abs(sim["ctpd.tau_2"]).max()) < 50


def test_an_initial_error_decays_like_the_critically_damped_pd(tmp_path):
    sim = run(tmp_path, "plant.theta_1_0=0.01")
    t = sim["time"]
    error = sim["reference.y_r_1"] - sim["plant.theta_1"]
    expected = -0.01 * (1 + 10 * t) * np.exp(-10 * t)
    assert np.abs(error - expected).max() < 3e-5, np.abs(error - expected).max()
