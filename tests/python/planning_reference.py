"""Independent references for crates/planning (`harness plan`): none of the project's code.

- The planar arm's inverse dynamics by Pinocchio (revolute z joints, links along x, gravity
  along -y), as the arm FMU tests use it.
- toppra (TOPP-RA's reference implementation) on the same path, limits and gridpoints.
- A discretisation-free time-optimal reference: the switching-curve construction of Bobrow and
  Shin & McKay for paths with a single switch (full acceleration from rest, full braking into
  rest at the goal, integrated in time by scipy and intersected).
- The discrete time + effort problem written again, for scipy's SLSQP.
"""

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq, minimize

class Arm:
    """A planar arm of uniform rods in Pinocchio."""

    def __init__(self, m, l, g):
        self.model = pin.Model()
        parent, placement = 0, pin.SE3.Identity()
        for i, (mi, li) in enumerate(zip(m, l)):
            joint = self.model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
            # Only I_zz acts in the plane: the rod's m l^2 / 12 about its centre.
            inertia = np.diag([0.0, mi * li**2 / 12, mi * li**2 / 12])
            self.model.appendBodyToJoint(joint, pin.Inertia(mi, np.array([li / 2, 0, 0]), inertia), pin.SE3.Identity())
            parent, placement = joint, pin.SE3(np.eye(3), np.array([li, 0.0, 0.0]))
        self.model.gravity.linear = np.array([0.0, -g, 0.0])
        self.data = self.model.createData()
        self.l = np.array(l, dtype=float)
        self.n = len(m)

    def torque(self, q, v, a):
        return pin.rnea(self.model, self.data, np.asarray(q, float), np.asarray(v, float), np.asarray(a, float)).copy()

    def terms(self, q, dq, ddq):
        """(a, b, c) of tau = a sdd + b sd^2 + c along a path with theta' = dq, theta'' = ddq."""
        zero = np.zeros(self.n)
        c = self.torque(q, zero, zero)
        return self.torque(q, zero, dq) - c, self.torque(q, dq, ddq) - c, c

    def tip(self, q):
        phi = np.cumsum(q)
        return np.array([np.sum(self.l * np.cos(phi)), np.sum(self.l * np.sin(phi))])


class Path:
    """theta(s) through waypoints at ss by scipy's natural cubic spline (two waypoints: a line)."""

    def __init__(self, ss, waypoints):
        self.ss, self.waypoints = np.asarray(ss, float), np.asarray(waypoints, float)
        self.spline = CubicSpline(self.ss, self.waypoints, bc_type="natural")
        self.s0, self.s1 = self.ss[0], self.ss[-1]
        self.start, self.end = self.waypoints[0], self.waypoints[-1]

    def eval(self, s):
        return self.spline(s), self.spline(s, 1), self.spline(s, 2)


def line(start, end, s0=0.0, s1=1.0):
    return Path([s0, s1], [start, end])


def toppra_time(arm, path, tau, gridpoints, sd_start=0.0):
    """toppra's minimum time on the gridpoints (collocation), from path speed sd_start to rest;
    None if toppra finds the start infeasible."""
    import toppra
    import toppra.algorithm
    import toppra.constraint
    import toppra.algorithm.reachabilitybased.reachability_algorithm as reachability


    toppra.setup_logging("CRITICAL")
    # toppra's forward pass lowers every x_{i+1} by TINY = 1e-8 (rad/s)^2, a margin against its
    # LP solvers' rounding. On the curved path with end-crowded grid points that moves T by
    # 1.3e-6 relative; T converges to ours as TINY falls (1e-9: 1.3e-7, 1e-10: 1.3e-8, 1e-11:
    # 1.3e-9) and with TINY = 0 its seidel solver fails. 1e-11 leaves toppra's scheme as it is.
    reachability.TINY = 1e-11
    spline = toppra.SplineInterpolator(path.ss, path.waypoints, bc_type="natural")
    lim = np.array([[-t, t] for t in tau])
    constraint = toppra.constraint.JointTorqueConstraint(arm.torque, lim, np.zeros(arm.n))
    algo = toppra.algorithm.TOPPRA([constraint], spline, gridpoints=np.asarray(gridpoints), solver_wrapper="seidel")
    sdd, sd, _ = algo.compute_parameterization(sd_start, 0.0)
    if sd is None or np.any(np.isnan(sd)):
        return None
    return segment_time(gridpoints, sd)


def replay(arm, path, tau, s, sd, sdd, per_segment):
    """max_j |tau_j| / tau_max_j - 1 of the planned motion at per_segment + 1 points of every
    segment (x = sd^2 linear in s on a segment of constant sdd)."""
    worst = -np.inf
    for i in range(len(sdd)):
        for sigma in np.linspace(0.0, s[i + 1] - s[i], per_segment + 1):
            q, dq, ddq = path.eval(s[i] + sigma)
            x = max(sd[i] ** 2 + 2 * sigma * sdd[i], 0.0)
            t = arm.torque(q, dq * np.sqrt(x), dq * sdd[i] + ddq * x)
            worst = max(worst, np.max(np.abs(t) / tau) - 1)
    return worst


def segment_time(s, sd):
    s, sd = np.asarray(s), np.asarray(sd)
    return float(np.sum(2 * np.diff(s) / (sd[:-1] + sd[1:])))


def u_bounds(arm, path, s, x, tau):
    """The path accelerations the torque limits allow at (s, sd^2 = x)."""
    a, b, c = arm.terms(*path.eval(s))
    lo, hi = -np.inf, np.inf
    for j in range(arm.n):
        if abs(a[j]) < 1e-14:
            continue
        p, q = (-tau[j] - b[j] * x - c[j]) / a[j], (tau[j] - b[j] * x - c[j]) / a[j]
        lo, hi = max(lo, min(p, q)), min(hi, max(p, q))
    return lo, hi


def switching_time(arm, path, tau):
    """Minimum time by the switching curves (one switch): accelerate at the largest s_dd from
    rest at s0, brake at the largest deceleration into rest at s1, meet where the speeds agree."""
    opts = dict(rtol=1e-12, atol=1e-14, dense_output=True)

    def accelerate(t, y):
        return [y[1], u_bounds(arm, path, y[0], y[1] ** 2, tau)[1]]

    def brake(t, y):  # reversed time from the goal
        return [-y[1], -u_bounds(arm, path, y[0], y[1] ** 2, tau)[0]]

    def at(s_end):
        def event(t, y):
            return y[0] - s_end
        event.terminal = True
        return event

    fwd = solve_ivp(accelerate, [0, 100], [path.s0, 0.0], events=at(path.s1), **opts)
    bwd = solve_ivp(brake, [0, 100], [path.s1, 0.0], events=at(path.s0), **opts)
    tf, tb = fwd.t[-1], bwd.t[-1]

    def backward_time_at(s):
        return brentq(lambda tau_: bwd.sol(tau_)[0] - s, 0.0, tb, xtol=1e-15)

    def gap(t):
        s, sd = fwd.sol(t)
        return sd - bwd.sol(backward_time_at(s))[1]

    t_switch = brentq(gap, 1e-9, tf, xtol=1e-15)
    s_switch = fwd.sol(t_switch)[0]
    return t_switch + backward_time_at(s_switch), s_switch


def effort_cost(arm, path, tau, w, s, x):
    """The discrete time + effort cost of crates/planning/src/effort.rs, written again."""
    s, x = np.asarray(s), np.asarray(x)
    d = np.diff(s)
    u = (x[1:] - x[:-1]) / (2 * d)
    total = 0.0
    for i in range(len(d)):
        a, b, c = arm.terms(*path.eval(s[i]))
        t = a * u[i] + b * x[i] + c
        total += 2 * d[i] / (np.sqrt(x[i]) + np.sqrt(x[i + 1])) * (1 + np.sum(w * (t / tau) ** 2))
    return total


def effort_slsqp(arm, path, tau, w, s, x_start):
    """The discrete time + effort problem (collocation constraints) by scipy's SLSQP from
    x_start (interior speeds); its cost and speeds. Slow (seconds at N = 200): a reference."""
    s, tau, w = np.asarray(s), np.asarray(tau), np.asarray(w)
    d = np.diff(s)
    abc = [arm.terms(*path.eval(si)) for si in s[:-1]]
    a, b, c = (np.array([t[k] for t in abc]) for k in range(3))

    def full(z):
        return np.concatenate([[0.0], z, [0.0]])

    def torques(z):
        x = full(z)
        u = (x[1:] - x[:-1]) / (2 * d)
        return a * u[:, None] + b * x[:-1, None] + c

    def cost(z):
        x = full(z)
        return np.sum(2 * d / (np.sqrt(x[:-1]) + np.sqrt(x[1:])) * (1 + np.sum(w * (torques(z) / tau) ** 2, axis=1)))

    limits = {"type": "ineq", "fun": lambda z: np.concatenate([(tau - torques(z)).ravel(), (tau + torques(z)).ravel()])}
    r = minimize(cost, x_start, method="SLSQP", constraints=[limits], bounds=[(1e-10, None)] * len(x_start),
                 options={"maxiter": 1000, "ftol": 1e-14})
    return r.fun, full(r.x), np.min(limits["fun"](r.x))
