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


def beam_reference(times):
    y = np.zeros(8)
    states = []
    for (t0, t1, tau) in [(0.0, 1.0, 0.1), (1.0, 2.0, -0.1), (2.0, 4.0, 0.0)]:
        grid = times[(times >= t0 - 1e-12) & (times <= t1 + 1e-12)]
        sol = solve_ivp(ref.beam_rhs(tau), (t0, t1), y, method="DOP853", rtol=1e-12, atol=1e-14,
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
    # The hub turns: Figure 7 shows a slew of a fraction of a radian.
    assert 0.05 < expected[:, 0].max() < 1.0
    # Tip deflection is phi(L) . q with the corrected, normalised mode shapes.
    tip = expected[:, 1:4] @ ref.tip_values()
    assert np.abs(result["tip_deflection"] - tip).max() <= 1e-7 * np.abs(tip).max()
    # Positive torque makes the tip lag behind the hub at first.
    assert result["tip_deflection"][50] < 0


def test_flexible_mode_frequencies_of_the_printed_linearisation():
    eig = np.linalg.eigvals(ref.K_LIN)
    f = np.sort(np.sqrt(np.abs(eig.real))) / (2 * np.pi)
    assert f[0] < 1e-6
    assert f[1] == pytest.approx(4.3753, abs=1e-3)  # the text says 4.5 Hz
    assert f[2] == pytest.approx(14.2248, abs=1e-3)
    assert f[3] == pytest.approx(46.1882, abs=1e-3)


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
    # Initial q1 deflection with the hub free: the first flexible mode dominates q1.
    result = simulate_fmu(fmu_path(version, "FlexibleBeam"), stop_time=4.0, output_interval=H,
                          start_values={"q1_0": 1e-3}, output=["q1"])
    assert dominant_frequency(result["time"], result["q1"]) == pytest.approx(4.3753, rel=5e-3)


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
