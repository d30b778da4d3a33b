"""Example 2 of SAND97-0522 (flexible beam, Tables 4-5) run from SSP by the harness, with the
cost J of EQ 22 (alpha = beta = 1, over [2, 4] s) computed from the harness's results.

Measured (Gauss-Seidel): with Table 5 (W = 100.07, A = 100.04, free C* = [0.694, -0.00651],
CB = B[1] = 4233.8) the hub reaches 0.343 rad at 2 s instead of 1 rad (0.891 at 4 s), J = 0.318:
the report's controller cannot make the slew. A consistent design (CB = 1/J of the rigid body,
pseudo-inverse C*, W = 8, A = 4, phi = 0.3, 0.1 ms steps) is within 0.2 % of 1 rad at 2 s with
J = 1.49e-4."""

import numpy as np
import pytest

import reference as ref
from systems import run_system

OBSERVE = "plant.theta,plant.q1,reference.y_r_1,ofsmc.u_1"


def run(tmp_path, name, *sets):
    return run_system(tmp_path, name, OBSERVE, sets, name=name)


def cost(sim, t0=2.0, tf=4.0):
    """EQ 22: alpha int (theta_ref - theta)^2 dt + beta int q1^2 dt, alpha = beta = 1."""
    t = sim["time"]
    m = (t >= t0 - 1e-12) & (t <= tf + 1e-12)
    error = sim["reference.y_r_1"][m] - sim["plant.theta"][m]
    return np.trapezoid(error ** 2, t[m]) + np.trapezoid(sim["plant.q1"][m] ** 2, t[m])


def at(sim, name, time):
    return sim[name][np.argmin(np.abs(sim["time"] - time))]


def rigid_body_inertia():
    """From K_lin = M^-1 K_s and B = M^-1 e1 (see fmus/flexible-beam/README.md)."""
    k = ref.K_LIN[0, 1:] / ref.B[1:]
    m_inv = np.column_stack([ref.B] + [ref.K_LIN[:, j] / k[j - 1] for j in (1, 2, 3)])
    return np.linalg.inv((m_inv + m_inv.T) / 2)[0, 0]


def test_the_reports_beam_controller_cannot_make_the_slew(tmp_path):
    sim = run(tmp_path, "example2_ofsmc")
    assert at(sim, "reference.y_r_1", 2.0) == 1.0
    assert at(sim, "plant.theta", 2.0) == pytest.approx(0.343, abs=0.002)
    assert at(sim, "plant.theta", 4.0) == pytest.approx(0.891, abs=0.002)
    assert cost(sim) == pytest.approx(0.318, abs=0.002)


def test_a_consistent_design_tracks_within_one_percent_and_lowers_j(tmp_path):
    assert 1 / rigid_body_inertia() == pytest.approx(6.068, rel=1e-3)
    report = cost(run(tmp_path, "example2_ofsmc"))
    sim = run(tmp_path, "example2_consistent")
    assert abs(at(sim, "plant.theta", 2.0) - 1.0) < 0.01
    assert abs(sim["plant.theta"][-1] - 1.0) < 0.002
    assert cost(sim) == pytest.approx(1.49e-4, rel=0.02)
    assert cost(sim) < report / 1000
    # The free C* of Table 5 is what stalls the slew: its C2* term feeds K_lin[1,2] C2* y =
    # 172 y into C N(x_hat), a bias far larger than the pull of A.
    stalled = run(tmp_path, "example2_consistent", "ofsmc.use_pinv=false", "ofsmc.C_star_11=0.694", "ofsmc.C_star_21=-0.00651")
    assert at(stalled, "plant.theta", 2.0) < 0.05
    assert ref.K_LIN[0, 1] * 0.00651 == pytest.approx(172.6, abs=0.1)
