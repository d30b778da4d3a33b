"""Example 2 of SAND97-0522 (flexible beam, Tables 4-5) run from SSP by the harness, with the
cost J of EQ 22 (alpha = beta = 1, over [2, 4] s) computed from the harness's results, each
number checked against the same closed loop written again in closed_loop.py (EQ 21 and the
corrected EQ 9 in plain Python, RK4) with no binary of the project.

The report's reference "is generated from a spline fit" of 0 to 1 rad: the clamped cubic
3u^2 - 2u^3 (zero end rates) is that spline, and systems/example2_ofsmc.ssd uses it; the quintic
is the smoother option (`--set reference.profile=quintic`).

Measured (Gauss-Seidel, 1 ms): with Table 5 (W = 100.07, A = 100.04, free C* = [0.694, -0.00651],
CB = B[1] = 4233.8) the hub reaches 0.356 rad at 2 s instead of 1 rad (0.904 at 4 s), J = 0.298
(quintic: 0.343, 0.891, 0.318): the report's controller cannot make the slew. On the beam rebuilt
from Table 4 (`plant.matrices=table4`, lighter than the printed one) it gets further: 0.490 rad,
1.020 rad, J = 0.120. A consistent design (CB = 1/J of the rigid body, pseudo-inverse C*, W = 8,
A = 4, phi = 0.3, 0.1 ms steps, quintic) is within 0.2 % of 1 rad at 2 s with J = 1.49e-4."""

import numpy as np
import pytest

import closed_loop as cl
import reference as ref
from systems import run_system

OBSERVE = "plant.theta,plant.q1,reference.y_r_1,ofsmc.u_1"
TABLE5 = dict(w=100.07, a=100.04, phi=0.0, c_star=(0.694, -0.00651))


def run(tmp_path, name, *sets, tag=None):
    return run_system(tmp_path, name, OBSERVE, sets, name=tag or name)


def cost(sim, t0=2.0, tf=4.0):
    """EQ 22: alpha int (theta_ref - theta)^2 dt + beta int q1^2 dt, alpha = beta = 1."""
    t = sim["time"]
    m = (t >= t0 - 1e-12) & (t <= tf + 1e-12)
    error = sim["reference.y_r_1"][m] - sim["plant.theta"][m]
    return np.trapezoid(error ** 2, t[m]) + np.trapezoid(sim["plant.q1"][m] ** 2, t[m])


def at(sim, name, time):
    return sim[name][np.argmin(np.abs(sim["time"] - time))]


def independent(law, profile, step=1e-3, substeps=5, plant=cl.beam):
    return cl.run(plant, cl.beam_output, law, cl.profile(profile, 1.0, 2.0), [0.0] * 8, 4.0, step, substeps)


def assert_same_loop(sim, trajectory):
    """The harness's loop and the independent one. The FMU integrates at rtol 1e-10 and RK4 at
    5 substeps of 1 ms is within 2e-11 of RK4 at 10 (measured, theta and q1 alike): so 1e-8 rad
    on theta, 1e-9 on q1 (some 1e-7 of its swing), and the cost to 1e-6 of itself."""
    t, x, u, _ = trajectory
    assert np.array_equal(sim["time"], t)
    assert np.abs(sim["plant.theta"] - x[:, 0]).max() < 1e-8
    assert np.abs(sim["plant.q1"] - x[:, 1]).max() < 1e-9
    assert cost(sim) == pytest.approx(cl.eq22(trajectory), rel=1e-6)


@pytest.mark.parametrize("profile,theta2,theta4,j", [("cubic", 0.3562, 0.9041, 0.2976), ("quintic", 0.3431, 0.8913, 0.3176)])
def test_the_reports_beam_controller_cannot_make_the_slew(tmp_path, profile, theta2, theta4, j):
    sim = run(tmp_path, "example2_ofsmc", f"reference.profile={profile}", tag=profile)
    assert at(sim, "reference.y_r_1", 2.0) == 1.0
    assert_same_loop(sim, independent(cl.beam_ofsmc(**TABLE5), profile))
    # The snapshot of the numbers README quotes, held by the independent loop above.
    assert (at(sim, "plant.theta", 2.0), at(sim, "plant.theta", 4.0), cost(sim)) == pytest.approx((theta2, theta4, j), abs=1e-4)


def test_table_5_on_the_beam_rebuilt_from_table_4(tmp_path):
    sim = run(tmp_path, "example2_ofsmc", "plant.matrices=table4", tag="rebuilt")
    k_lin, k_cent, d, b, _, _ = ref.rebuild()
    assert_same_loop(sim, independent(cl.beam_ofsmc(**TABLE5), "cubic", plant=cl.beam_plant(k_lin, k_cent, d, b)))
    assert (at(sim, "plant.theta", 2.0), at(sim, "plant.theta", 4.0), cost(sim)) == pytest.approx((0.4904, 1.0199, 0.1195), abs=1e-4)


def test_a_consistent_design_tracks_within_one_percent_and_lowers_j(tmp_path):
    # C B of the consistent design: 1/J of the rigid body the printed matrices imply.
    assert 1 / ref.implied_mass_matrix()[0, 0] == pytest.approx(6.068, rel=1e-3)
    sim = run(tmp_path, "example2_consistent")
    # 0.1 ms steps: one RK4 substep each (its error against two: below 1e-11 rad, measured).
    trajectory = independent(cl.beam_ofsmc(8.0, 4.0, 0.3, cb=6.068), "quintic", step=1e-4, substeps=1)
    assert_same_loop(sim, trajectory)
    assert abs(at(sim, "plant.theta", 2.0) - 1.0) < 0.01
    assert abs(sim["plant.theta"][-1] - 1.0) < 0.002
    assert cost(sim) == pytest.approx(1.4895e-4, rel=1e-3)
    # The free C* of Table 5 is what stalls the slew: its C2* term feeds K_lin[1,2] C2* y =
    # 172 y into C N(x_hat), a bias far larger than the pull of A.
    stalled = run(tmp_path, "example2_consistent", "ofsmc.use_pinv=false", "ofsmc.C_star_11=0.694", "ofsmc.C_star_21=-0.00651",
                  tag="stalled")
    assert at(stalled, "plant.theta", 2.0) < 0.05
    assert ref.K_LIN[0, 1] * 0.00651 == pytest.approx(172.6, abs=0.1)
