"""Example 3 of SAND97-0522 (two-link flexible robot, Tables 6-7) run from SSP by the harness,
on the plant re-derived from Table 6 (the printed one cannot be simulated), with the cost of
EQ 24 (sum of the integrals of q_i^2, here over [2, 4] s; the report does not give its window),
each run checked against the same loop written again in numpy (two_link.py: the robot's
Lagrangian from Table 6 and the kinematics, the OFSMC law, RK4), with no binary of the project.

Measured (Gauss-Seidel, 1 ms): Table 7's parameters (C* transposed, as EQ 7 needs) do not
track: theta1 = 1.227 rad and theta2 = 0.328 rad at 4 s for a 0 -> 1 rad command on both,
J = 1.46e-8. A consistent design (pseudo-inverse C*, C B and C N from the rigid-body joint
inertia, W = 4, A = 2, phi = 0.5) is within 1.2e-4 rad of both goals from 3 s on (4.5e-6 at
4 s), J = 1.14e-10."""

import numpy as np
import pytest

import closed_loop as cl
import two_link as tl
from systems import run_system

OBSERVE = "reference.y_r_1,reference.y_r_2,plant.theta_1,plant.theta_2,plant.q1,plant.q2,plant.energy"


def run(tmp_path, name, *args):
    return run_system(tmp_path, name, OBSERVE, extra=args, name=name)


def eq24(sim, t0=2.0, tf=4.0):
    t = sim["time"]
    m = (t >= t0 - 1e-12) & (t <= tf + 1e-12)
    return sum(np.trapezoid(sim[q][m] ** 2, t[m]) for q in ("plant.q1", "plant.q2"))


ROBOT = tl.Robot()
REFERENCES = [cl.profile("quintic", 1.0, 2.0)] * 2


def test_the_python_robot_is_consistent_with_its_own_lagrangian():
    # Its velocity terms c(x, x') equal the Christoffel symbols of its M(x), by differences.
    x, v = np.array([0.3, 0.02, 0.7, -0.03]), np.array([0.8, -0.5, 1.2, 0.9])
    _, c = ROBOT.mass_and_bias(x, v)
    h = 1e-6
    dm = [(ROBOT.mass_and_bias(x + h * e, v)[0] - ROBOT.mass_and_bias(x - h * e, v)[0]) / (2 * h) for e in np.eye(4)]
    christoffel = [sum((dm[i][k, j] - 0.5 * dm[k][i, j]) * v[i] * v[j] for i in range(4) for j in range(4)) for k in range(4)]
    assert np.allclose(c, christoffel, rtol=1e-6, atol=1e-9)
    # Table 6's stiffness (E I int phi''^2) with the -1.32 normalisation.
    assert ROBOT.k == pytest.approx([5188.3, 82.29], rel=1e-4)


def assert_same_loop(sim, law):
    """The harness's loop and the numpy one. RK4 at 1 ms is within 8e-7 rad of RK4 at 0.5 ms
    (measured), the FMU integrates at rtol 1e-10: 3e-6 on the angles, 1e-6 on the modes."""
    t, x = tl.run(ROBOT, law, REFERENCES)
    assert np.array_equal(sim["time"], t)
    for i, name in enumerate(["plant.theta_1", "plant.q1", "plant.theta_2", "plant.q2"]):
        assert np.abs(sim[name] - x[:, i]).max() < (3e-6 if "theta" in name else 1e-6), name


def test_table_7_does_not_track_on_the_re_derived_robot(tmp_path):
    sim = run(tmp_path, "example3_ofsmc")
    table7 = [[1.153, 0], [2.83e-6, 0], [0, 1.105], [0, 1.06e-4]]  # EQ 7's C*, Table 7's transposed
    assert_same_loop(sim, tl.ofsmc(ROBOT, np.diag([10, 10]), np.diag([10, 10]), 0.0, table7))
    assert sim["reference.y_r_1"][-1] == 1.0 and sim["reference.y_r_2"][-1] == 1.0
    assert sim["plant.theta_1"][-1] == pytest.approx(1.227, abs=0.005)
    assert sim["plant.theta_2"][-1] == pytest.approx(0.328, abs=0.005)
    assert eq24(sim) == pytest.approx(1.46e-8, rel=0.05)


def test_a_consistent_design_tracks_both_joints_within_a_hundredth_of_a_radian_by_4_s(tmp_path):
    sim = run(tmp_path, "example3_consistent")
    assert_same_loop(sim, tl.ofsmc(ROBOT, np.diag([4, 4]), np.diag([2, 2]), 0.5, [[1, 0], [0, 0], [0, 1], [0, 0]], rigid_cb=True))
    late = sim["time"] >= 3.0
    for joint in (1, 2):
        error = np.abs(sim[f"plant.theta_{joint}"][late] - sim[f"reference.y_r_{joint}"][late])
        assert error.max() < 2e-4, (joint, error.max())
        assert error[-1] < 1e-5
    # During the slew the tracking error stays small too, and the links barely bend.
    assert np.abs(sim["plant.theta_1"] - sim["reference.y_r_1"]).max() < 0.01
    assert eq24(sim) == pytest.approx(1.14e-10, rel=0.05)
    assert eq24(sim) < eq24(run(tmp_path, "example3_ofsmc")) / 100
