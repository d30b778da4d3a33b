"""Independent closed loops: the report's controllers and plants written again here, from the
equations (EQ 4, 9 with the errata; EQ 15-20; EQ 21 with the printed matrices), and the sampled
loop the harness's Gauss-Seidel order makes, without any of the project's binaries:

    u_k = law(y(t_k), reference(t_k)),  the plant integrated over [t_k, t_k+1] with u_k held.

The plants are integrated with classical Runge-Kutta 4 on `substeps` equal substeps of each
communication step, in plain Python floats (faster than numpy for states this small). Its error
is estimated by halving the substep (`error_estimate`), so that each test can argue its
tolerance from a number rather than a guess."""
import math

import numpy as np

import reference as ref


# ---------------------------------------------------------------- references (the Planner's profiles)
def profile(kind, goal, duration):
    """y_r, y_r', y_r'' at t of a point-to-point reference from 0 at t = 0 to `goal` at `duration`."""
    def at(t):
        if kind == "step":
            return (goal, 0.0, 0.0)
        u = min(max(t / duration, 0.0), 1.0)
        if t >= duration:
            return (goal, 0.0, 0.0)
        if kind == "cubic":  # the clamped cubic: zero end rates
            s, ds, dds = u * u * (3 - 2 * u), 6 * u * (1 - u), 6 - 12 * u
        else:  # quintic: zero end rates and accelerations
            s, ds, dds = u ** 3 * (10 - 15 * u + 6 * u * u), 30 * u * u * (1 - u) ** 2, 60 * u * (1 - u) * (1 - 2 * u)
        return (goal * s, goal * ds / duration, goal * dds / duration ** 2)
    return at


# ---------------------------------------------------------------- controllers
def sat(s, phi):
    """sat(s/phi), the boundary layer; the pure sign for phi = 0."""
    if phi > 0:
        return max(-1.0, min(1.0, s / phi))
    return 0.0 if s == 0 else math.copysign(1.0, s)


def ofsmc(w, a, phi, cb, cn):
    """EQ 4 and EQ 9 (corrected, ERRATA.md) for one output: cn(y, y') is C N(x_hat) of the design
    model, cb its C B. U = (C B)^-1 [-C N + y_r'' - W (y' - y_r') - A sat(s/phi)]."""
    def law(y, y_dot, r):
        y_r, y_r_dot, y_r_ddot = r
        e, e_dot = y - y_r, y_dot - y_r_dot
        s = w * e + e_dot
        return (-cn(y, y_dot) + y_r_ddot - w * e_dot - a * sat(s, phi)) / cb
    return law


def pd(kp, kd):
    """EQ 20: u = Kp (y_r - y) + Kd (y_r' - y')."""
    return lambda y, y_dot, r: kp * (r[0] - y) + kd * (r[1] - y_dot)


def two_mass_ofsmc(w=1.9, a=0.4, phi=0.5):
    """Example 1's design: y = x1, C* = pinv(C) = [1, 0]^T, so x_hat = [y, 0]: the spring
    estimate is zero and C N = 0; C B = 1/(2 m1) (corrected EQ 18)."""
    return ofsmc(w, a, phi, 1 / (2 * ref.M1), lambda y, y_dot: 0.0)


def beam_ofsmc(w, a, phi, c_star=(1.0, 0.0), cb=None):
    """Example 2's design: the first-mode truncation of EQ 21, x_hat = C* y, x_hat' = C* y';
    C N = -sum_j (K_lin[0][j] + K_cent[0][j] x_hat_0'^2) x_hat_j + D[0][j] x_hat_j' over the first
    two coordinates; C B = B[0], unless given (the consistent design's 1/J)."""
    k, kc, d = ref.K_LIN, ref.K_CENT, ref.D

    def cn(y, y_dot):
        x = (c_star[0] * y, c_star[1] * y)
        v = (c_star[0] * y_dot, c_star[1] * y_dot)
        return -sum((k[0, j] + kc[0, j] * v[0] ** 2) * x[j] + d[0, j] * v[j] for j in range(2))
    return ofsmc(w, a, phi, ref.B[0] if cb is None else cb, cn)


# ---------------------------------------------------------------- plants
def two_mass(state, force):
    """Newton's laws for z1, z2 (EQ 15, ERRATA: EQ 18's second row is half of this); state
    [z1, z2, z1', z2']."""
    z1, z2, v1, v2 = state
    x2, x2_dot = z1 - z2, v1 - v2
    f = ref.K_L * x2 + ref.K_NL * x2 ** 3 + ref.C * x2_dot
    return (v1, v2, (force - f) / ref.M1, f / ref.M2)


def two_mass_output(state):
    """y = x1 = (z1 + z2)/2 and its rate (EQ 16)."""
    return 0.5 * (state[0] + state[1]), 0.5 * (state[2] + state[3])


def beam_plant(k_lin=ref.K_LIN, k_cent=ref.K_CENT, d=ref.D, b=ref.B):
    """EQ 21 (the printed A-12..A-15 unless given); state [theta, q1, q2, q3, and their rates]."""
    k, kc, dd, bb = (np.asarray(m).tolist() for m in (k_lin, k_cent, d, b))

    def f(state, tau):
        x, v = state[:4], state[4:]
        w2 = v[0] * v[0]
        acc = tuple(-sum((k[i][j] + kc[i][j] * w2) * x[j] + dd[i][j] * v[j] for j in range(4)) + bb[i] * tau for i in range(4))
        return tuple(v) + acc
    return f


beam = beam_plant()


def beam_output(state):
    return state[0], state[4]


# ---------------------------------------------------------------- the sampled loop
def rk4(f, y, u, h):
    k1 = f(y, u)
    k2 = f([a + 0.5 * h * b for a, b in zip(y, k1)], u)
    k3 = f([a + 0.5 * h * b for a, b in zip(y, k2)], u)
    k4 = f([a + h * b for a, b in zip(y, k3)], u)
    return [a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4)]


def run(plant, output, law, reference, y0, stop, step, substeps):
    """The loop of the harness's Gauss-Seidel order (reference, plant, controller): the
    trajectory as arrays (time, states, commands, reference values)."""
    n = round(stop / step)
    h = step / substeps
    y = list(y0)
    times, states, commands, refs = [], [], [], []
    for k in range(n + 1):
        t = k * step
        r = reference(t)
        u = law(*output(y), r)
        times.append(t)
        states.append(y)
        commands.append(u)
        refs.append(r[0])
        if k == n:
            break
        for _ in range(substeps):
            y = rk4(plant, y, u, h)
    return np.array(times), np.array(states), np.array(commands), np.array(refs)


def error_estimate(quantity, plant, output, law, reference, y0, stop, step, substeps):
    """|quantity(run at substeps) - quantity(run at 2 substeps)|: the integration error of the
    coarser run is about 16/15 of it (RK4)."""
    coarse = quantity(run(plant, output, law, reference, y0, stop, step, substeps))
    fine = quantity(run(plant, output, law, reference, y0, stop, step, 2 * substeps))
    return coarse, abs(coarse - fine) * 16 / 15


def eq22(trajectory, t0=2.0, tf=4.0):
    """EQ 22 with alpha = beta = 1: trapezoidal integrals of (theta_ref - theta)^2 and q1^2."""
    t, x, _, r = trajectory
    m = (t >= t0 - 1e-12) & (t <= tf + 1e-12)
    return np.trapezoid((r[m] - x[m, 0]) ** 2, t[m]) + np.trapezoid(x[m, 1] ** 2, t[m])
