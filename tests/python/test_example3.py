"""Example 3 of SAND97-0522 (two-link flexible robot, Tables 6-7) run from SSP by the harness,
on the plant re-derived from Table 6 (the printed one cannot be simulated), with the cost of
EQ 24 (sum of the integrals of q_i^2, here over [2, 4] s; the report does not give its window).

Measured (Gauss-Seidel, 1 ms): Table 7's parameters (C* transposed, as EQ 7 needs) do not
track: theta1 = 1.227 rad and theta2 = 0.328 rad at 4 s for a 0 -> 1 rad command on both,
J = 1.46e-8. A consistent design (pseudo-inverse C*, C B and C N from the rigid-body joint
inertia, W = 4, A = 2, phi = 0.5) is within 1.2e-4 rad of both goals from 3 s on (4.5e-6 at
4 s), J = 1.14e-10."""

import numpy as np
import pytest

from systems import run_system

OBSERVE = "reference.y_r_1,reference.y_r_2,plant.theta_1,plant.theta_2,plant.q1,plant.q2,plant.energy"


def run(tmp_path, name, *args):
    return run_system(tmp_path, name, OBSERVE, extra=args, name=name)


def eq24(sim, t0=2.0, tf=4.0):
    t = sim["time"]
    m = (t >= t0 - 1e-12) & (t <= tf + 1e-12)
    return sum(np.trapezoid(sim[q][m] ** 2, t[m]) for q in ("plant.q1", "plant.q2"))


def test_table_7_does_not_track_on_the_re_derived_robot(tmp_path):
    sim = run(tmp_path, "example3_ofsmc")
    assert sim["reference.y_r_1"][-1] == 1.0 and sim["reference.y_r_2"][-1] == 1.0
    assert sim["plant.theta_1"][-1] == pytest.approx(1.227, abs=0.005)
    assert sim["plant.theta_2"][-1] == pytest.approx(0.328, abs=0.005)
    assert eq24(sim) == pytest.approx(1.46e-8, rel=0.05)


def test_a_consistent_design_tracks_both_joints_within_a_hundredth_of_a_radian_by_4_s(tmp_path):
    sim = run(tmp_path, "example3_consistent")
    late = sim["time"] >= 3.0
    for joint in (1, 2):
        error = np.abs(sim[f"plant.theta_{joint}"][late] - sim[f"reference.y_r_{joint}"][late])
        assert error.max() < 2e-4, (joint, error.max())
        assert error[-1] < 1e-5
    # During the slew the tracking error stays small too, and the links barely bend.
    assert np.abs(sim["plant.theta_1"] - sim["reference.y_r_1"]).max() < 0.01
    assert eq24(sim) == pytest.approx(1.14e-10, rel=0.05)
    assert eq24(sim) < eq24(run(tmp_path, "example3_ofsmc")) / 100
