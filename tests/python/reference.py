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


def beam_rhs(tau, matrices=(K_LIN, K_CENT, D, B)):
    k_lin, k_cent, d, b = matrices

    def f(t, y):
        x, v = y[:4], y[4:]
        a = -(k_lin + k_cent * v[0] ** 2) @ x - d @ v + b * tau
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


# Table 4.
RHO, E, WIDTH, THICKNESS, LENGTH = 2700.0, 70e9, 0.0762, 0.0016, 1.0
M_O = RHO * WIDTH * THICKNESS
EI = E * WIDTH * THICKNESS ** 3 / 12


def modes(m_o=M_O, length=LENGTH):
    """The corrected A-10 shapes, A-11-normalised by quadrature: [(phi, phi', phi'')] as
    functions of chi, for the first three clamped-free modes."""
    from scipy.integrate import quad
    from scipy.optimize import brentq
    out = []
    for lo, hi in [(1, 2.5), (4, 5), (7, 8.5)]:
        bl = brentq(lambda x: np.cos(x) * np.cosh(x) + 1, lo, hi)
        b = bl / length
        s, c = np.sin(bl) + np.sinh(bl), np.cos(bl) + np.cosh(bl)
        shape = lambda x, b=b, s=s, c=c: s * (np.cos(b * x) - np.cosh(b * x)) - c * (np.sin(b * x) - np.sinh(b * x))
        d1 = lambda x, b=b, s=s, c=c: b * (-s * (np.sin(b * x) + np.sinh(b * x)) - c * (np.cos(b * x) - np.cosh(b * x)))
        d2 = lambda x, b=b, s=s, c=c: b * b * (-s * (np.cos(b * x) + np.cosh(b * x)) + c * (np.sin(b * x) + np.sinh(b * x)))
        norm = np.sqrt(m_o * quad(lambda x: shape(x) ** 2, 0, length, epsabs=1e-14)[0])
        out.append((lambda x, f=shape, n=norm: f(x) / n, lambda x, f=d1, n=norm: f(x) / n, lambda x, f=d2, n=norm: f(x) / n))
    return out


def tip_values(m_o=M_O, length=LENGTH):
    """phi_i(L) of the corrected A-10 shapes, mass-normalised by quadrature (A-11)."""
    return np.array([phi(length) for phi, _, _ in modes(m_o, length)])


def implied_mass_matrix(k_lin=K_LIN, b=B):
    """The M that K_lin = M^-1 K_s and B = M^-1 e1 (K_s diagonal) imply: column j of M^-1 is
    K_lin[:, j] / k_j with k_j = K_lin[0, j] / B[j]."""
    k = k_lin[0, 1:] / b[1:]
    m_inv = np.column_stack([b] + [k_lin[:, j] / k[j - 1] for j in (1, 2, 3)])
    return np.linalg.inv((m_inv + m_inv.T) / 2)


def tip_amplitudes(k_lin=K_LIN, b=B):
    """If the q_i multiply c_i phi_i on a link of mass per length s m_o: M_00 = s m_o L^3 / 3,
    M_ii = s c_i^2 (modal masses) and M_0i = s c_i m_o int chi phi_i (hub couplings). Returns s,
    c from the modal masses, c from the couplings."""
    from scipy.integrate import quad
    m = implied_mass_matrix(k_lin, b)
    s = m[0, 0] / (M_O * LENGTH ** 3 / 3)
    coupling = np.array([M_O * quad(lambda x: x * phi(x), 0, LENGTH)[0] for phi, _, _ in modes()])
    return s, np.sqrt(np.diag(m)[1:] / s), m[0, 1:] / (s * coupling)


def rebuild(zeta=0.002):
    """Appendix A rebuilt from Table 4 (A-6..A-9 with the errata), by scipy quadrature:
    K_lin, K_cent, D, B of EQ 21 for a link with no hub beyond itself."""
    from scipy.integrate import quad
    shapes = modes()
    m = np.eye(4)
    m[0, 0] = M_O * LENGTH ** 3 / 3
    ks, ds, kc = np.zeros((4, 4)), np.zeros((4, 4)), np.zeros((4, 4))
    for i, (phi, d1, d2) in enumerate(shapes):
        m[0, i + 1] = m[i + 1, 0] = M_O * quad(lambda x: x * phi(x), 0, LENGTH)[0]
        omega2 = EI * quad(lambda x: d2(x) ** 2, 0, LENGTH, limit=200)[0]
        ks[i + 1, i + 1], ds[i + 1, i + 1] = omega2, 2 * zeta * np.sqrt(omega2)
        for j, (_, e1, _) in enumerate(shapes):
            # -m_o int (phi_i phi_j + 2 chi g_ij), g_ij' = -phi_i' phi_j' / 2, by parts.
            kc[i + 1, j + 1] = -(i == j) + M_O * quad(lambda x: d1(x) * e1(x) * (LENGTH ** 2 - x * x) / 2, 0, LENGTH, limit=200)[0]
    inv = np.linalg.inv(m)
    return inv @ ks, inv @ kc, inv @ ds, inv[:, 0], m, ks
