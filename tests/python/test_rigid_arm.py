"""RigidArm2 and RigidArm3 (the planar n-link arm of arm_dynamics::planar) against Pinocchio, an
independent rigid-body dynamics library: the same arm built as a Pinocchio model, integrated by
scipy with Pinocchio's forward dynamics (ABA), must give the FMU's joint trajectories and energy.

Tolerances: both sides integrate the same smooth ODE with relative tolerance 1e-10 (the FMU's
Dormand-Prince, scipy's DOP853 at 1e-11); inputs are constant, so there is no hold error. Over
2 s the angles of two such integrations agree to ~1e-8 rad; 1e-6 rad leaves margin and would
still catch any error in M, c, G or friction (a wrong inertia term moves θ by > 1e-2 rad here).
"""
import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp

from conftest import VERSIONS, fmu_path
from fmu_driver import Driver


def pinocchio_arm(m, l, lc, inertia, g):
    """A planar chain of revolute-z joints, joint i+1 at the end of link i along its x axis."""
    model = pin.Model()
    parent = 0
    for i in range(len(m)):
        placement = pin.SE3(np.eye(3), np.array([l[i - 1] if i else 0.0, 0.0, 0.0]))
        joint = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint_{i + 1}")
        rot = np.diag([inertia[i], inertia[i], inertia[i]])
        model.appendBodyToJoint(joint, pin.Inertia(m[i], np.array([lc[i], 0.0, 0.0]), rot), pin.SE3.Identity())
        parent = joint
    model.gravity.linear = np.array([0.0, -g, 0.0])
    return model


CASES = {
    # The FDI example's arm with gravity, uniform rods (lc = l/2, I = m l^2 / 12).
    2: dict(m=[25.0, 15.0], l=[1.0, 0.8], uniform=True, b=[0.5, 0.2], tau=[60.0, -15.0], q0=[0.2, 0.4], v0=[0.0, 0.5]),
    # Three links with their own centres of mass and inertias.
    3: dict(m=[20.0, 15.0, 10.0], l=[0.9, 0.8, 0.7], lc=[0.35, 0.45, 0.2], I=[1.6, 0.7, 0.3], uniform=False,
            b=[0.4, 0.3, 0.1], tau=[150.0, 30.0, -5.0], q0=[0.3, -0.5, 0.8], v0=[0.5, 0.0, -1.0]),
}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("n", [2, 3])
def test_joint_trajectories_and_energy_match_pinocchio(version, n):
    case = CASES[n]
    m, l, g = case["m"], case["l"], 9.81
    lc = [x / 2 for x in l] if case["uniform"] else case["lc"]
    inertia = [mi * li * li / 12 for mi, li in zip(m, l)] if case["uniform"] else case["I"]
    model = pinocchio_arm(m, l, lc, inertia, g)
    data = model.createData()
    b, tau = np.array(case["b"]), np.array(case["tau"])

    def rhs(_, y):
        q, v = y[:n], y[n:]
        return np.concatenate([v, pin.aba(model, data, q, v, tau - b * v)])

    T, h = 2.0, 1e-3
    times = np.arange(1, int(round(T / h)) + 1) * h
    ref = solve_ivp(rhs, (0, T), np.concatenate([case["q0"], case["v0"]]), method="DOP853", rtol=1e-11, atol=1e-12, t_eval=times)

    start = {"g": g, "rtol": 1e-10}
    for i in range(n):
        start.update({f"m_{i + 1}": m[i], f"l_{i + 1}": l[i], f"b_{i + 1}": case["b"][i],
                      f"theta_{i + 1}_0": case["q0"][i], f"theta_{i + 1}_dot_0": case["v0"][i]})
        if not case["uniform"]:
            start.update({f"lc_{i + 1}": lc[i], f"I_{i + 1}": inertia[i]})
    d = Driver(fmu_path(version, f"RigidArm{n}"))
    if not case["uniform"]:
        d.fmu.setBoolean([d.vr["uniform_links"]], [False])
    d.initialize(start)
    for i in range(n):
        d.set(f"tau_{i + 1}", tau[i])
    angles = [f"theta_{i + 1}" for i in range(n)]
    got = []
    for k, t in enumerate(times):
        d.step(k * h, h)
        got.append(d.get(*angles, *[a + "_dot" for a in angles], "energy"))
    d.close()
    got = np.array(got)
    assert np.max(np.abs(got[:, :n] - ref.y[:n].T)) < 1e-6, "joint angles"
    assert np.max(np.abs(got[:, n:2 * n] - ref.y[n:].T)) < 1e-5, "joint rates"
    # Energy from Pinocchio's own kinetic + potential energy at the reference states. Its
    # potential is -m g·c (zero at y = 0), the FMU's m g y_c: the same convention.
    energy = np.array([pin.computeMechanicalEnergy(model, data, y[:n], y[n:]) for y in ref.y.T])
    assert np.max(np.abs(got[:, 2 * n] - energy)) < 1e-5 * np.max(np.abs(energy))
    # The motion is not trivial: the arm swings by more than 0.3 rad somewhere.
    assert np.max(np.abs(ref.y[:n].T - np.array(case["q0"]))) > 0.3


@pytest.mark.parametrize("version", VERSIONS)
def test_two_links_reproduce_the_rigid_two_link_fmu(version):
    """RigidArm2 (recursive Newton-Euler) and RigidTwoLink (closed form) are one arm: the same
    run to round-off (1e-9 rad over 2 s: the two formulas differ in the last bits only)."""
    runs = []
    for model in ["RigidArm2", "RigidTwoLink"]:
        d = Driver(fmu_path(version, model))
        d.initialize({"g": 9.81, "theta_1_0": 0.1, "theta_2_dot_0": 1.0, "b_1": 0.3})
        d.set("tau_1", 80.0)
        d.set("tau_2", -10.0)
        rows = []
        for k in range(2000):
            d.step(k * 1e-3, 1e-3)
            rows.append(d.get("theta_1", "theta_2", "theta_1_dot", "theta_2_dot", "energy"))
        d.close()
        runs.append(np.array(rows))
    assert np.max(np.abs(runs[0][:, :4] - runs[1][:, :4])) < 1e-9
    assert np.max(np.abs(runs[0][:, 4] - runs[1][:, 4])) < 1e-9 * np.max(np.abs(runs[1][:, 4]))
