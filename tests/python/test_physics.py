"""The plants against independent integrations of the report's equations (reference.py)."""
import numpy as np
import pytest
from fmpy import simulate_fmu
from scipy.integrate import solve_ivp

import reference as ref
from conftest import VERSIONS, fmu_path

H = 1e-3


def bang_bang():
    """Figure 7's input: +0.1 N·m for 1 s, -0.1 N·m for 1 s, then coasting to 4 s."""
    signal = np.array([(0.0, 0.1), (1.0, 0.1), (1.0, -0.1), (2.0, -0.1), (2.0, 0.0), (4.0, 0.0)],
                      dtype=[("time", np.float64), ("tau", np.float64)])
    return signal


def beam_reference(times, matrices=(ref.K_LIN, ref.K_CENT, ref.D, ref.B)):
    y = np.zeros(8)
    states = []
    for (t0, t1, tau) in [(0.0, 1.0, 0.1), (1.0, 2.0, -0.1), (2.0, 4.0, 0.0)]:
        grid = times[(times >= t0 - 1e-12) & (times <= t1 + 1e-12)]
        sol = solve_ivp(ref.beam_rhs(tau, matrices), (t0, t1), y, method="DOP853", rtol=1e-12, atol=1e-14,
                        t_eval=grid, dense_output=False)
        chunk = sol.y.T
        states.append(chunk if not states else chunk[1:])
        y = sol.y[:, -1]
    return np.vstack(states)


@pytest.mark.parametrize("version", VERSIONS)
def test_figure_7_bang_bang_matches_an_independent_integration_of_eq_21(version):
    names = ["theta", "q1", "q2", "q3", "theta_dot", "q1_dot", "q2_dot", "q3_dot", "tip_deflection"]
    result = simulate_fmu(fmu_path(version, "FlexibleBeam"), stop_time=4.0, output_interval=H,
                          input=bang_bang(), output=names)
    times = result["time"]
    assert len(times) == 4001
    expected = beam_reference(times)
    got = np.column_stack([result[n] for n in names[:8]])
    # The FMU integrates at rtol 1e-10, the reference at 1e-12; measured: at most 3.8e-9 of
    # each state's range (theta within 5e-11 rad).
    scale = np.abs(expected).max(axis=0)
    error = np.abs(got - expected).max(axis=0)
    assert np.all(error <= 3e-8 * scale), dict(zip(names, error / scale))
    # Tip deflection is sum c_i phi_i(L) q_i: the corrected, normalised mode shapes, scaled by
    # the amplitudes c_i the printed matrices imply (derived here independently, by scipy).
    s, c, c_from_couplings = ref.tip_amplitudes()
    # The printed matrices are of a link 1.5 x as heavy as Table 4's, and both readings of c_i
    # (modal masses, hub couplings) agree to 3 %: c = 0.327, a third of A-11's scale.
    assert s == pytest.approx(1.502, abs=0.005)
    assert np.allclose(c, 0.327, atol=0.002) and np.allclose(c_from_couplings, c, rtol=0.03)
    tip = expected[:, 1:4] @ (c * ref.tip_values())
    assert np.abs(result["tip_deflection"] - tip).max() <= 1e-7 * np.abs(tip).max()
    # Positive torque makes the tip lag behind the hub at first; the largest deflection of the
    # slew is 5.2 cm (A-11 as written would say 15.9 cm).
    assert result["tip_deflection"][50] < 0
    assert np.abs(tip).max() == pytest.approx(0.0520, abs=2e-4)
    a11 = simulate_fmu(fmu_path(version, "FlexibleBeam"), stop_time=4.0, output_interval=H, input=bang_bang(),
                       start_values={"tip_normalisation": 2}, output=["tip_deflection"])
    # The c_i differ by 0.5 % between the modes, so A-11's trajectory scaled by c_1 is within
    # 0.5 % of the largest deflection.
    assert np.abs(a11["tip_deflection"] * c[0] - result["tip_deflection"]).max() < 5e-3 * np.abs(tip).max()


def fem_beam(n_elements, clamped):
    """Euler-Bernoulli beam of Table 4 by cubic Hermite finite elements: the natural
    frequencies [Hz] with the root clamped, or pinned (free to turn: the hub with no inertia of
    its own), tip free. An independent eigen-solution (no modes, no Lagrangian)."""
    from scipy.linalg import eigh
    le = ref.LENGTH / n_elements
    k_e = ref.EI / le ** 3 * np.array([[12, 6 * le, -12, 6 * le], [6 * le, 4 * le ** 2, -6 * le, 2 * le ** 2],
                                       [-12, -6 * le, 12, -6 * le], [6 * le, 2 * le ** 2, -6 * le, 4 * le ** 2]])
    m_e = ref.M_O * le / 420 * np.array([[156, 22 * le, 54, -13 * le], [22 * le, 4 * le ** 2, 13 * le, -3 * le ** 2],
                                         [54, 13 * le, 156, -22 * le], [-13 * le, -3 * le ** 2, -22 * le, 4 * le ** 2]])
    n = 2 * (n_elements + 1)
    k, m = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_elements):
        i = slice(2 * e, 2 * e + 4)
        k[i, i] += k_e
        m[i, i] += m_e
    keep = slice(2, n) if clamped else slice(1, n)  # clamped: no deflection, no slope; pinned: no deflection
    w2 = eigh(k[keep, keep], m[keep, keep], eigvals_only=True)
    return np.sqrt(np.abs(w2)) / (2 * np.pi)


def test_appendix_a_rebuilt_from_table_4_against_finite_elements_and_the_fmu():
    k_lin, k_cent, d, b, m, ks = ref.rebuild()
    clamped = fem_beam(60, clamped=True)[:3]
    pinned = fem_beam(60, clamped=False)
    pinned = pinned[pinned > 1e-3][:3]
    # The hub held: the modes are the clamped-free beam's (1.316, 8.25, 23.1 Hz).
    assert np.allclose(np.sqrt(np.diag(ks)[1:]) / (2 * np.pi), clamped, rtol=1e-6)
    # The hub free: three clamped-free modes and the rotation span the pinned-free motion; as a
    # Rayleigh-Ritz estimate each frequency is at or above the exact one (5.77, 18.7, 39.0 Hz),
    # the first within 0.02 %.
    ritz = np.sort(np.sqrt(np.abs(np.linalg.eigvals(k_lin))))[1:] / (2 * np.pi)
    assert np.all(ritz >= pinned * (1 - 1e-6)) and ritz[0] == pytest.approx(pinned[0], rel=2e-4)
    # Rotation stiffens the first mode by Southwell's coefficient 1.1933 less the in-plane 1.
    assert (m @ k_cent)[1, 1] + 1 == pytest.approx(1.1933, abs=2e-4)
    # Rows 2-4 of the printed K_cent are this rebuild's; K_lin, D and B are not.
    assert np.allclose(k_cent[1:], ref.K_CENT[1:], rtol=0.005, atol=0.06)  # printed to one decimal
    assert not np.allclose(k_lin, ref.K_LIN, rtol=0.5)
    # The FMU's own rebuild (Gauss-Legendre in Rust) runs Figure 7 as scipy does with this one.
    result = simulate_fmu(fmu_path("fmi3", "FlexibleBeam"), stop_time=4.0, output_interval=H, input=bang_bang(),
                          start_values={"matrices": 2}, output=["theta", "q1", "tip_deflection"])
    expected = beam_reference(result["time"], (k_lin, k_cent, d, b))
    for i, n in enumerate(["theta", "q1"]):
        assert np.abs(result[n] - expected[:, i]).max() <= 3e-8 * np.abs(expected[:, i]).max(), n
    # Figure 7 on the rebuilt beam (reported in README): the lighter link turns further.
    assert expected[:, 0].max() == pytest.approx(0.9231, abs=2e-4)
    assert np.abs(result["tip_deflection"]).max() == pytest.approx(0.0394, abs=2e-4)
    assert np.allclose(result["tip_deflection"], expected[:, 1:4] @ ref.tip_values(), atol=1e-8)


def dominant_frequency(t, x):
    """Frequency [Hz] of the largest FFT peak, refined by a parabola through the peak bins."""
    x = (x - x.mean()) * np.hanning(len(x))
    spectrum = np.abs(np.fft.rfft(x, n=16 * len(x)))
    freqs = np.fft.rfftfreq(16 * len(x), d=t[1] - t[0])
    k = int(np.argmax(spectrum[1:])) + 1
    a, b, c = np.log(spectrum[k - 1:k + 2])
    return freqs[k] + 0.5 * (a - c) / (a - 2 * b + c) * (freqs[1] - freqs[0])


@pytest.mark.parametrize("version", VERSIONS)
def test_the_fmu_rings_at_the_first_flexible_mode(version):
    # Initial q1 deflection with the hub free: the first flexible mode dominates q1, at the
    # frequency of the printed linearisation (4.375 Hz; the text says 4.5 Hz), derived here from
    # the printed matrix, not from the FMU.
    first = np.sort(np.sqrt(np.abs(np.linalg.eigvals(ref.K_LIN).real)))[1] / (2 * np.pi)
    assert first == pytest.approx(4.3753, abs=1e-3)
    result = simulate_fmu(fmu_path(version, "FlexibleBeam"), stop_time=4.0, output_interval=H,
                          start_values={"q1_0": 1e-3}, output=["q1"])
    assert dominant_frequency(result["time"], result["q1"]) == pytest.approx(first, rel=5e-3)


@pytest.mark.parametrize("version", VERSIONS)
def test_beam_results_do_not_depend_on_the_communication_step(version):
    outputs = ["theta", "q1", "q3"]
    fine = simulate_fmu(fmu_path(version, "FlexibleBeam"), stop_time=2.0, step_size=1e-3,
                        output_interval=1e-3, start_values={"tau": 0.1}, output=outputs)
    coarse = simulate_fmu(fmu_path(version, "FlexibleBeam"), stop_time=2.0, step_size=2e-2,
                          output_interval=2e-2, start_values={"tau": 0.1}, output=outputs)
    fine_at_coarse = fine[::20]
    assert np.array_equal(fine_at_coarse["time"], coarse["time"])
    for n in outputs:
        scale = np.abs(fine[n]).max()
        assert np.abs(fine_at_coarse[n] - coarse[n]).max() <= 1e-7 * scale, n


def two_mass_reference(times, v2):
    sol = solve_ivp(ref.two_mass_rhs(0.0), (times[0], times[-1]), [0, 0, 0, v2], method="DOP853",
                    rtol=1e-12, atol=1e-14, t_eval=times)
    return sol.y.T


@pytest.mark.parametrize("version", VERSIONS)
def test_two_mass_free_response_matches_an_independent_integration(version):
    result = simulate_fmu(fmu_path(version, "TwoMass"), stop_time=10.0, output_interval=H,
                          start_values={"z2_dot_0": 0.5}, output=["z1", "z2", "z1_dot", "z2_dot", "x1", "x2"])
    expected = two_mass_reference(result["time"], 0.5)
    for i, n in enumerate(["z1", "z2", "z1_dot", "z2_dot"]):
        scale = np.abs(expected[:, i]).max()
        # Measured: 1.8e-12 of each state's range.
        assert np.abs(result[n] - expected[:, i]).max() <= 1e-10 * scale, n
    # EQ 16/17 outputs, and momentum m2 v2 shared by the pair at the end: x1_dot -> m2 v2 / (m1 + m2).
    assert np.allclose(result["x1"], 0.5 * (expected[:, 0] + expected[:, 1]), atol=1e-9)
    assert np.allclose(result["x2"], expected[:, 0] - expected[:, 1], atol=1e-9)


def x2_frequency(version, v2):
    result = simulate_fmu(fmu_path(version, "TwoMass"), stop_time=3.0, output_interval=1e-4,
                          step_size=1e-3, start_values={"z2_dot_0": v2}, output=["x2"])
    t, x = result["time"], result["x2"]
    # Upward zero crossings of x2, interpolated; frequency from the first two periods.
    idx = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    crossings = t[idx] - x[idx] * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    return 1.0 / np.mean(np.diff(crossings[:3]))


@pytest.mark.parametrize("version", VERSIONS)
def test_the_hardening_spring_raises_the_frequency_with_amplitude(version):
    small, medium, large = (x2_frequency(version, v2) for v2 in (0.01, 3.0, 10.0))
    # Small amplitude: the linear damped frequency of the relative motion.
    mu = ref.M1 * ref.M2 / (ref.M1 + ref.M2)
    wn = np.sqrt(ref.K_L / mu)
    zeta = ref.C / mu / (2 * wn)
    linear = wn * np.sqrt(1 - zeta ** 2) / (2 * np.pi)
    assert small == pytest.approx(linear, rel=2e-3)
    # Larger swings of x2 stiffen K_l x2 + K_nl x2^3: measured 1.483, 1.535, 1.920 Hz.
    assert small < medium < large
    assert large > 1.25 * small, (small, large)
