"""Independent reference solutions: the report's equations written again in numpy and
integrated with scipy's DOP853 at tight tolerances. Nothing here uses the FMUs' code."""
import numpy as np
from scipy.integrate import solve_ivp

# Appendix A, A-12..A-15 (printed).
K_LIN = np.array([[0, 26507.5, 165886.7, 465452.9],
                  [0, 26466.4, 165383.4, 464041.0],
                  [0, 4222.9, 27970.6, 74150.5],
                  [0, 1505.0, 9418.6, 38528.2]])
K_CENT = np.array([[0, 26.1, 133.3, 131.9],
                   [0, 26.2, 132.2, 130.7],
                   [0, 3.5, 26.7, 21.2],
                   [0, 0.7, 7.7, 24.3]])
D = np.diag([0.0, 0.3, 1.6, 4.4])
B = np.array([4233.8, 4221.0, 674.5, 240.4])

# Table 2.
M1, M2, C, K_L, K_NL = 1.0, 0.1, 0.2, 8.0, 50.0


def beam_rhs(tau):
    def f(t, y):
        x, v = y[:4], y[4:]
        a = -(K_LIN + K_CENT * v[0] ** 2) @ x - D @ v + B * tau
        return np.concatenate([v, a])
    return f


def two_mass_rhs(force):
    def f(t, z):
        x2, x2_dot = z[0] - z[1], z[2] - z[3]
        coupling = K_L * x2 + K_NL * x2 ** 3 + C * x2_dot
        return [z[2], z[3], (force - coupling) / M1, coupling / M2]
    return f


def zero_order_hold(rhs_of_input, y0, times, inputs):
    """Integrate piecewise over [times[k], times[k+1]] with inputs[k] held; return states at times."""
    y = np.array(y0, dtype=float)
    out = [y.copy()]
    for k in range(len(times) - 1):
        sol = solve_ivp(rhs_of_input(inputs[k]), (times[k], times[k + 1]), y,
                        method="DOP853", rtol=1e-12, atol=1e-14)
        y = sol.y[:, -1]
        out.append(y.copy())
    return np.array(out)


def tip_values(m_o=2700 * 0.0762 * 0.0016, length=1.0):
    """phi_i(L) of the corrected A-10 shapes, mass-normalised by quadrature (A-11)."""
    from scipy.integrate import quad
    from scipy.optimize import brentq
    values = []
    for lo, hi in [(1, 2.5), (4, 5), (7, 8.5)]:
        bl = brentq(lambda x: np.cos(x) * np.cosh(x) + 1, lo, hi)
        b = bl / length
        shape = lambda x: ((np.sin(bl) + np.sinh(bl)) * (np.cos(b * x) - np.cosh(b * x))
                           - (np.cos(bl) + np.cosh(bl)) * (np.sin(b * x) - np.sinh(b * x)))
        norm = np.sqrt(m_o * quad(lambda x: shape(x) ** 2, 0, length, epsabs=1e-14)[0])
        values.append(shape(length) / norm)
    return np.array(values)
