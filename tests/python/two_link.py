"""Example 3's two-link flexible robot written again in numpy, from Table 6 and the kinematics
of B-3 / A-16, for the independent closed loops of test_example3.py:

- one clamped-free mode per link (corrected A-10, its root from scipy's brentq) scaled to a tip
  value of -1.32 (the normalisation FlexibleTwoLink uses; the report gives none), and its
  quadratic mode g = -1/2 int_0^chi phi'^2 (A-2 corrected);
- link 1's points at R(theta1) (chi + g q1^2, phi q1); link 2's at link 1's deflected tip, turned
  by theta2 from link 1's undeformed axis;
- T = 1/2 sum int mu |r'|^2 dchi by numpy's Gauss-Legendre nodes, so M = sum int mu J^T J and the
  velocity terms c = sum int mu J^T (J' x'), V = 1/2 sum k_i q_i^2 with k_i = E I int phi''^2.

test_example3.py checks c against the Christoffel symbols of M by differences (a second route to
the same terms) before it uses them. Points are complex numbers x + i y in link 1's frame, whose
rotation drops out of every inner product."""
import numpy as np
from scipy.optimize import brentq

RHO, E = (2700.0, 2700.0), (70e9, 70e9)
L, W, H = (0.463, 0.489), (0.152, 0.0762), (4.76e-3, 1.59e-3)
PHI_TIP = -1.32
NODES = 24


def mode(length):
    """phi, phi', phi'' of the first clamped-free mode, scaled to PHI_TIP at the tip."""
    bl = brentq(lambda x: np.cos(x) * np.cosh(x) + 1, 1, 2.5)
    b = bl / length
    s, c = np.sin(bl) + np.sinh(bl), np.cos(bl) + np.cosh(bl)
    f = lambda x: s * (np.cos(b * x) - np.cosh(b * x)) - c * (np.sin(b * x) - np.sinh(b * x))
    scale = PHI_TIP / f(length)
    d1 = lambda x: scale * b * (-s * (np.sin(b * x) + np.sinh(b * x)) - c * (np.cos(b * x) - np.cosh(b * x)))
    d2 = lambda x: scale * b * b * (-s * (np.cos(b * x) + np.cosh(b * x)) + c * (np.sin(b * x) + np.sinh(b * x)))
    return lambda x: scale * f(x), d1, d2


def nodes(length, n=NODES):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * length * (x + 1), 0.5 * length * w


class Robot:
    def __init__(self):
        self.links = []
        self.k = []
        for i in range(2):
            phi, d1, d2 = mode(L[i])
            chi, w = nodes(L[i])
            # g(chi) = -1/2 int_0^chi phi'^2, by Gauss-Legendre on [0, chi] for each node.
            g = np.array([-0.5 * np.sum(wj * d1(xj) ** 2) for xj, wj in (nodes(c) for c in chi)])
            mu = RHO[i] * W[i] * H[i]
            self.links.append((chi, mu * w, phi(chi), g))
            ei = E[i] * W[i] * H[i] ** 3 / 12
            self.k.append(ei * np.sum(w * d2(chi) ** 2))
            if i == 0:
                xe, we = nodes(L[0])
                self.elbow = (phi(L[0]), -0.5 * np.sum(we * d1(xe) ** 2))

    def mass_and_bias(self, x, v):
        """M(x) and c(x, v)."""
        q1, th2, q2 = x[1], x[2], x[3]
        w1, dq1, w2, dq2 = v
        m, c = np.zeros((4, 4)), np.zeros(4)

        def add(weight, j, a):
            # j: 4 x nodes complex, a: nodes complex (J' x', the velocity-dependent acceleration)
            m[:] += np.einsum("n,kn,ln->kl", weight, j.conj(), j).real
            c[:] += np.einsum("n,kn,n->k", weight, j.conj(), a).real

        chi, weight, phi, g = self.links[0]
        p = (chi + g * q1 ** 2) + 1j * phi * q1
        dp = 2 * g * q1 * dq1 + 1j * phi * dq1
        zero = np.zeros_like(p)
        j = np.array([1j * p, 2 * g * q1 + 1j * phi, zero, zero])
        a = -w1 ** 2 * p + 2j * w1 * dp + 2 * g * dq1 ** 2
        add(weight, j, a)
        phi_e, g_e = self.elbow
        tip = (L[0] + g_e * q1 ** 2) + 1j * phi_e * q1
        dtip = 2 * g_e * q1 * dq1 + 1j * phi_e * dq1
        e2 = np.exp(1j * th2)
        chi, weight, phi, g = self.links[1]
        p = (chi + g * q2 ** 2) + 1j * phi * q2
        dp = 2 * g * q2 * dq2 + 1j * phi * dq2
        r = tip + e2 * p
        dr = dtip + e2 * (1j * w2 * p + dp)
        ddr = 2 * g_e * dq1 ** 2 + e2 * (-w2 ** 2 * p + 2j * w2 * dp + 2 * g * dq2 ** 2)
        j = np.array([1j * r, np.full_like(p, 2 * g_e * q1 + 1j * phi_e), 1j * e2 * p, e2 * (2 * g * q2 + 1j * phi)])
        a = -w1 ** 2 * r + 2j * w1 * dr + ddr
        add(weight, j, a)
        return m, c

    def stiffness_force(self, x):
        return np.array([0.0, -self.k[0] * x[1], 0.0, -self.k[1] * x[3]])

    def acceleration(self, x, v, tau):
        m, c = self.mass_and_bias(x, v)
        force = np.array([tau[0], 0.0, tau[1], 0.0]) + self.stiffness_force(x) - c
        return np.linalg.solve(m, force)


def ofsmc(robot, w, a, phi, c_star, rigid_cb=False):
    """EQ 4 and 9 (corrected) for y = [theta1, theta2]: x_hat = C* y, x_hat' = C* y'; the design
    model is the robot itself. With rigid_cb, C B and C N come from the joint block of M (the
    modes held): M_tt theta'' = tau - c_t."""
    w, a, c_star = np.asarray(w), np.asarray(a), np.asarray(c_star)
    sel = [0, 2]

    def law(y, y_dot, r):
        y_r, y_r_dot, y_r_ddot = (np.array([r[0][k], r[1][k]]) for k in range(3))
        x_hat, v_hat = c_star @ y, c_star @ y_dot
        m, c = robot.mass_and_bias(x_hat, v_hat)
        if rigid_cb:
            cb = np.linalg.inv(m[np.ix_(sel, sel)])
            cn = cb @ -c[sel]
        else:
            inv = np.linalg.inv(m)
            n = inv @ (robot.stiffness_force(x_hat) - c)
            cb, cn = inv[np.ix_(sel, sel)], n[sel]
        e, e_dot = y - y_r, y_dot - y_r_dot
        s = w @ e + e_dot
        sat = np.clip(s / phi, -1, 1) if phi > 0 else np.sign(s)
        return np.linalg.solve(cb, -cn + y_r_ddot - w @ e_dot - a @ sat)
    return law


def run(robot, law, references, stop=4.0, step=1e-3, substeps=1):
    """The Gauss-Seidel loop (reference, plant, controller), RK4 on `substeps` per step: times
    and states [theta1, q1, theta2, q2, rates]."""
    n = round(stop / step)
    h = step / substeps
    y = np.zeros(8)

    def f(y, tau):
        return np.concatenate([y[4:], robot.acceleration(y[:4], y[4:], tau)])

    times, states = [], []
    for k in range(n + 1):
        t = k * step
        r = [ref(t) for ref in references]
        tau = law(y[[0, 2]], y[[4, 6]], r)
        times.append(t)
        states.append(y.copy())
        if k == n:
            break
        for _ in range(substeps):
            k1 = f(y, tau)
            k2 = f(y + 0.5 * h * k1, tau)
            k3 = f(y + 0.5 * h * k2, tau)
            k4 = f(y + h * k3, tau)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.array(times), np.array(states)
