"""The three-joint loops (issue #18, first part): ComputedTorquePd3 and Ofsmc3 on RigidArm3 with
gravity (systems/ctpd3_rigid.ssd, systems/ofsmc3_rigid.ssd) against the same loops written here:
Pinocchio's dynamics of the three-link arm (planning_reference.Arm), each law by Pinocchio's
RNEA, held over each 1 ms step as the master holds it, the arm integrated by scipy."""

import numpy as np
from scipy.integrate import solve_ivp

from planning_reference import Arm
from systems import run_system

# RigidArm3's defaults (20, 15, 10 kg x 0.8 m uniform rods), gravity on.
ARM = Arm([20.0, 15.0, 10.0], [0.8, 0.8, 0.8], 9.81)
GOAL = np.array([0.3, -0.2, 0.5])
KP, KD, H, STOP = 100.0, 20.0, 1e-3, 2.0


W, A, PHI = 10.0, 20.0, 0.5


def ctpd(q, v):
    return ARM.torque(q, v, KP * (GOAL - q) - KD * v)


def ofsmc(q, v, a=A):
    """EQ 4 and EQ 9 (corrected) with C = I on the rigid arm; constant reference."""
    s = W * (q - GOAL) + v
    return ARM.torque(q, v, -W * v - a * np.clip(s / PHI, -1.0, 1.0))


def reference_loop(law=ctpd):
    import pinocchio as pin

    q, v = np.zeros(3), np.zeros(3)
    out = [q.copy()]
    for _ in range(round(STOP / H)):
        tau = law(q, v)

        def f(t, y):
            return np.concatenate([y[3:], pin.aba(ARM.model, ARM.data, y[:3], y[3:], tau)])

        y = solve_ivp(f, [0, H], np.concatenate([q, v]), rtol=1e-11, atol=1e-13).y[:, -1]
        q, v = y[:3], y[3:]
        out.append(q.copy())
    return np.array(out)


def test_computed_torque_pd3_on_rigid_arm3_equals_the_loop_written_again(tmp_path):
    sets = [f"ctpd.y_r_{j + 1}={GOAL[j]}" for j in range(3)]
    sim = run_system(tmp_path, "ctpd3_rigid", "plant.theta_1,plant.theta_2,plant.theta_3", sets=sets)
    ours = np.column_stack([sim[f"plant.theta_{j}"] for j in (1, 2, 3)])
    theirs = reference_loop()
    # Both integrate the same held torques at rtol 1e-10 / 1e-11: their difference is the
    # integrators' error (measured 7.7e-16 rad); 1e-8 leaves room for other machines and still
    # catches any difference in the law or the dynamics (a 1 % mass error moves theta by ~1e-4).

    assert ours.shape == theirs.shape
    assert np.abs(ours - theirs).max() < 1e-8, np.abs(ours - theirs).max()
    # And the loop does what CT-PD promises: critically damped at 10 rad/s, at the goal by 2 s.
    assert np.abs(ours[-1] - GOAL).max() < 1e-6


def run_ofsmc(tmp_path, a=A, name="ofsmc"):
    sets = [f"ctpd.y_r_{j + 1}={GOAL[j]}" for j in range(3)] + [f"ctpd.A_{j}={a}" for j in (1, 2, 3)]
    sim = run_system(tmp_path, "ofsmc3_rigid", "plant.theta_1,plant.theta_2,plant.theta_3,ctpd.s_1,ctpd.s_2,ctpd.s_3", sets=sets, name=name)
    return np.column_stack([sim[f"plant.theta_{j}"] for j in (1, 2, 3)]), np.column_stack([sim[f"ctpd.s_{j}"] for j in (1, 2, 3)])


def test_ofsmc3_on_rigid_arm3_equals_the_loop_written_again_and_keeps_the_lyapunov_condition(tmp_path):
    theta, s = run_ofsmc(tmp_path)
    # The same tolerance as the CT-PD loop's, for the same reason.
    assert np.abs(theta - reference_loop(ofsmc)).max() < 1e-8
    assert np.abs(theta[-1] - GOAL).max() < 1e-6
    # EQ 13-14: V = s.s / 2 falls at every step while some |s_i| is outside the boundary layer
    # (the held torque of a 1 ms step keeps it falling: measured, not assumed), and |s_i| never
    # leaves the layer once inside it.
    v = 0.5 * np.sum(s**2, axis=1)
    outside = np.max(np.abs(s[:-1]), axis=1) > PHI
    assert outside[:5].all() and np.all(np.diff(v)[outside] < 0)
    inside = np.argmax(np.max(np.abs(s), axis=1) <= PHI)
    assert inside > 0 and np.all(np.max(np.abs(s[inside:]), axis=1) <= PHI)


def test_ofsmc3_with_the_reports_sign_of_a_diverges(tmp_path):
    # The text's A < 0 (ERRATA): s grows instead of falling, the arm runs away from the goal.
    theta, s = run_ofsmc(tmp_path, a=-A, name="wrong_sign")
    assert np.abs(s[-1]).max() > 5 * np.abs(s[0]).max()
    assert np.abs(theta[-1] - GOAL).max() > 1.0
