"""Example 1 of SAND97-0522 (two masses, Tables 2-3) run from SSP by the harness: PD (EQ 20)
against OFSMC (EQ 4, 9 corrected), each number checked against an independent linear analysis.

Measured (Gauss-Seidel, 1 ms): step of x1's reference to 1 m: PD overshoot 1.51 % (the report
claims 5.5 %, which no reading reproduces, see ERRATA.md), OFSMC (phi = 0.5) 0.004 %. Mass 2
kicked to 0.5 m/s: x2 still swings 0.049 m after 20 s under PD (its flexible mode decays at
0.0114 1/s in continuous time, 0.0065 1/s when F is held over 1 ms steps) but 0.0023 m under OFSMC with phi = 0.5: the OFSMC's better disturbance rejection
holds, for a boundary layer outside the unstable band below."""

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

import closed_loop as cl
import reference as ref
from systems import run_system

PD, OFSMC = "example1_pd", "example1_ofsmc"
W, A, KP, KD = 1.9, 0.4, 5.0, 7.0


def run(tmp_path, system, *sets, name="out"):
    return run_system(tmp_path, system, "plant.x1,plant.x2", sets, name=name)


def independent(law, goal=1.0, kick=0.0, stop=20.0):
    """The same loop written again (closed_loop.py): Newton's two masses, the law, 1 ms steps
    with the force held, RK4 on 2 substeps (within 1e-10 m of 4 substeps, measured)."""
    t, z, u, r = cl.run(cl.two_mass, cl.two_mass_output, law, cl.profile("step", goal, 1.0), [0, 0, 0, kick], stop, 1e-3, 2)
    return {"time": t, "plant.x1": 0.5 * (z[:, 0] + z[:, 1]), "plant.x2": z[:, 0] - z[:, 1]}


def assert_same(sim, other, tolerance=1e-8):
    """The harness's loop equals the independent one: the plant FMU integrates at rtol 1e-10,
    RK4 is within 1e-10 m; 1e-8 m leaves room for the discontinuous sign law (phi = 0) only."""
    assert np.array_equal(sim["time"], other["time"])
    for name in ("plant.x1", "plant.x2"):
        assert np.abs(sim[name] - other[name]).max() < tolerance, name


def closed_loop_matrix(kp, kd):
    """Linear (K_nl = 0) two masses in z1, z2 under F = kp (y_r - x1) - kd x1_dot."""
    m1, m2, c, k = ref.M1, ref.M2, ref.C, ref.K_L
    # State [z1, z2, z1', z2']; x1 = (z1 + z2)/2.
    a = np.zeros((4, 4))
    a[0, 2] = a[1, 3] = 1
    spring = np.array([[-k, k, -c, c], [k, -k, c, -c]])
    feedback = np.array([-kp / 2, -kp / 2, -kd / 2, -kd / 2])
    a[2] = (spring[0] + feedback) / m1
    a[3] = spring[1] / m2
    b = np.array([0, 0, kp / m1, 0])
    return a, b


def characteristic(kp, kd):
    """Closed-loop characteristic polynomial of the same loop, derived by hand from Y/F =
    (m2 s^2 + 2Cs + 2K) / (2 s^2 (m1 m2 s^2 + (m1 + m2)(Cs + K)))."""
    m1, m2, c, k = ref.M1, ref.M2, ref.C, ref.K_L
    return [2 * m1 * m2, 2 * (m1 + m2) * c + kd * m2, 2 * (m1 + m2) * k + 2 * c * kd + kp * m2, 2 * k * kd + 2 * c * kp, 2 * k * kp]


def settling(t, x, target, band=0.02):
    """First time after which x stays within band * target of target."""
    outside = np.where(np.abs(x - target) > band * abs(target))[0]
    return t[outside[-1] + 1]


def test_pd_overshoot_and_flexible_mode_damping_match_the_linear_analysis(tmp_path):
    a, _ = closed_loop_matrix(KP, KD)
    # Two derivations of the closed-loop poles agree.
    assert np.allclose(np.sort_complex(np.linalg.eigvals(a)), np.sort_complex(np.roots(characteristic(KP, KD))))
    poles = np.roots(characteristic(KP, KD))
    flexible = poles[np.argmax(np.abs(poles.imag))]
    assert flexible.real == pytest.approx(-0.0114, abs=2e-4) and abs(flexible.imag) == pytest.approx(10.02, abs=0.01)
    # The sampled loop exactly: the linear plant over one 1 ms step with F held (matrix
    # exponential), F = Kp (y_r - x1) - Kd x1' from the state at the start of the step, which
    # is what the harness's Gauss-Seidel order does. A 1 cm step keeps K_nl x2^3 negligible.
    step, h = 0.01, 1e-3
    plant, force = closed_loop_matrix(0.0, 0.0)[0], np.array([0, 0, 1 / ref.M1, 0])
    big = expm(np.block([[plant, force[:, None]], [np.zeros((1, 5))]]) * h)
    phi, gamma = big[:4, :4], big[:4, 4]
    x, x1 = np.zeros(4), []
    for _ in range(20001):
        x1.append(0.5 * (x[0] + x[1]))
        f = KP * (step - 0.5 * (x[0] + x[1])) - KD * 0.5 * (x[2] + x[3])
        x = phi @ x + gamma * f
    predicted = (max(x1) - step) / step
    sim = run(tmp_path, PD, f"pd.y_r_1={step}")
    overshoot = (sim["plant.x1"].max() - step) / step
    assert overshoot == pytest.approx(predicted, rel=1e-3), (overshoot, predicted)
    assert overshoot == pytest.approx(0.0148, abs=0.0005)  # 1.5 %, not the report's 5.5 %
    # Settling into a 2 % band: the same in the sampled linear loop and in the co-simulation.
    t_lin = np.arange(len(x1)) * h
    assert settling(sim["time"], sim["plant.x1"], step) == pytest.approx(settling(t_lin, np.array(x1), step), abs=2e-3)
    assert settling(sim["time"], sim["plant.x1"], step) == pytest.approx(6.51, abs=0.01)
    # Kicked mass 2 (small kick: linear): x2 rings at the flexible pole of the sampled loop.
    # Holding F over 1 ms steps takes 43 % of the little damping the continuous loop has.
    gains = np.array([KP / 2, KP / 2, KD / 2, KD / 2])
    sampled = np.log(np.linalg.eigvals(phi - np.outer(gamma, gains)).astype(complex)) / h
    ringing = sampled[np.argmax(np.abs(sampled.imag))]
    assert ringing.real == pytest.approx(-0.00652, abs=1e-4)
    kick = run(tmp_path, PD, "plant.z2_dot_0=0.05", "pd.y_r_1=0", name="kick")
    tk, x2 = kick["time"], kick["plant.x2"]
    early, late = np.abs(x2[(tk > 2) & (tk < 4)]).max(), np.abs(x2[(tk > 17) & (tk < 19)]).max()
    assert np.log(early / late) / 15 == pytest.approx(-ringing.real, rel=0.03)


def test_the_printed_second_row_of_eq_18_makes_the_pd_loop_unstable():
    """ERRATA: EQ 18's second row is half of Newton's. With it, the PD loop of Table 3 has a pole
    in the right half-plane (linear analysis of the printed model, K_nl = 0)."""
    m1, m2, c, k = ref.M1, ref.M2, ref.C, ref.K_L

    def poles(half):
        # x = [x1, x2, x1', x2']; x1'' = F/(2 m1) + (m1 - m2)/(2 m1 m2) f, x2'' = F/m1 - (m1 + m2)/(m1 m2) f,
        # f = k x2 + c x2'; the printed row has half of the x2'' line.
        g = 0.5 if half else 1.0
        a = np.zeros((4, 4))
        a[0, 2] = a[1, 3] = 1
        a[2, 1], a[2, 3] = (m1 - m2) / (2 * m1 * m2) * k, (m1 - m2) / (2 * m1 * m2) * c
        a[3, 1], a[3, 3] = -g * (m1 + m2) / (m1 * m2) * k, -g * (m1 + m2) / (m1 * m2) * c
        b = np.array([0, 0, 1 / (2 * m1), g / m1])
        a = a - np.outer(b, [KP, 0, KD, 0])  # F = -Kp x1 - Kd x1' about the goal
        return np.linalg.eigvals(a)

    # The corrected row gives the poles of the z1, z2 derivation above (a second derivation).
    assert np.allclose(np.sort_complex(poles(half=False)), np.sort_complex(np.linalg.eigvals(closed_loop_matrix(KP, KD)[0])))
    assert poles(half=False).real.max() < 0
    assert poles(half=True).real.max() > 0.05, poles(half=True)


def test_ofsmc_tracks_with_positive_a_and_runs_away_with_the_printed_negative_sign(tmp_path):
    good = run(tmp_path, OFSMC)
    assert_same(good, independent(cl.two_mass_ofsmc(phi=0.5)))
    assert abs(good["plant.x1"][-1] - 1.0) < 1e-4
    # Slower than PD into the 2 % band (7.82 s against 6.49 s for the same 1 m step), but without its overshoot and
    # without the flexible ringing: x2 is down to 1.6e-4 m after 18 s (PD: 0.041 m).
    assert settling(good["time"], good["plant.x1"], 1.0) == pytest.approx(7.82, abs=0.01)
    assert np.abs(good["plant.x2"][good["time"] > 18]).max() < 2e-4
    assert good["plant.x1"].max() - 1.0 < 1e-3, "no overshoot to speak of"
    # The text after EQ 14 asks for A < 0: inside the boundary layer that is a negative
    # stiffness 2 m1 A W / phi, and x1 leaves.
    bad = run(tmp_path, OFSMC, "ofsmc.A_11=-0.4", name="bad")
    assert abs(bad["plant.x1"][-1] - 1.0) > 3.0
    assert_same(bad, independent(cl.two_mass_ofsmc(a=-0.4, phi=0.5)), tolerance=1e-7 * np.abs(bad["plant.x1"]).max())


def boundary_layer_max_real_part(phi):
    # Inside |s| < phi the law is a PD: U = -2 m1 [(W + A/phi) y' + (A W / phi)(y - y_r)].
    g = A / phi
    return np.roots(characteristic(2 * ref.M1 * W * g, 2 * ref.M1 * (W + g))).real.max()


def test_the_boundary_layer_has_an_unstable_band_derived_by_routh_and_seen_in_simulation(tmp_path):
    upper = brentq(boundary_layer_max_real_part, 0.1, 1.0)
    lower = brentq(boundary_layer_max_real_part, 0.01, 0.05)
    assert upper == pytest.approx(0.2535, abs=1e-3) and lower == pytest.approx(0.0307, abs=1e-3)
    assert boundary_layer_max_real_part(0.5) < 0 < boundary_layer_max_real_part(0.1)

    def residual(phi):
        sim = run(tmp_path, OFSMC, f"ofsmc.phi={phi}", "plant.z2_dot_0=0.5", "ofsmc.y_r_1=0", name=f"phi{phi}")
        t, x2 = sim["time"], sim["plant.x2"]
        return np.abs(x2[t < 2]).max(), np.abs(x2[t > 18]).max()

    # README's numbers, each from the independent loop: the kick's x2 after 20 s is 0.0023 m
    # under OFSMC (phi = 0.5) and 0.049 m under PD; below the band (phi = 0.01) the loop ends on
    # a limit cycle of 0.088 m, like the pure sign.
    for law, name, swing in [(cl.two_mass_ofsmc(phi=0.5), "phi0.5", 0.0023), (cl.pd(KP, KD), "pd", 0.049),
                             (cl.two_mass_ofsmc(phi=0.01), "phi0.01", 0.088)]:
        system, sets = (PD, ("pd.y_r_1=0",)) if name == "pd" else (OFSMC, (f"ofsmc.phi={name[3:]}", "ofsmc.y_r_1=0"))
        sim = run(tmp_path, system, *sets, "plant.z2_dot_0=0.5", name=f"kick-{name}")
        other = independent(law, goal=0.0, kick=0.5)
        late = other["time"] > 18
        assert np.abs(other["plant.x2"][late]).max() == pytest.approx(swing, rel=0.05), name
        # The sign law inside a thin layer switches on rounding-level differences: compare the
        # limit cycle's amplitude there, the trajectories elsewhere.
        if name == "phi0.01":
            assert np.abs(sim["plant.x2"][late]).max() == pytest.approx(np.abs(other["plant.x2"][late]).max(), rel=0.02)
        else:
            assert_same(sim, other)

    start, end = residual(0.5)
    assert end < start / 10, "outside the band (phi > 0.2535): x2 dies out"
    start, end = residual(0.3)
    assert end < start / 2, "just above the threshold: slower, but it dies out"
    for phi in (0.2, 0.1):
        start, end = residual(phi)
        assert end > start, f"phi = {phi} is in the unstable band: a limit cycle"
    # Below the band the layer is locally stable, but this kick leaves it (|s| > phi) and the
    # loop chatters on a limit cycle like the pure sign: no better than PD here.
    for phi in (0.01, 0.0):
        start, end = residual(phi)
        assert end > start, f"phi = {phi}: the kick keeps the loop outside its thin layer"
