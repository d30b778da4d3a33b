"""The fault-tolerant design problem of SAND97-0522 (EQ 2, ERRATA's sign and labels) written again
with numpy and solved by scipy's SLSQP from many starts: the independent check of `harness design`
(and its peer in bench/design.py). Variables theta_1..theta_n [rad], l_1..l_n; equality
constraints: the end effector at the target, sum l = L; bounds l_i >= l_min, |theta_i| <= pi."""
import numpy as np
from scipy.optimize import minimize


def jacobian(theta, lengths):
    phi = np.cumsum(theta)
    n = len(theta)
    return np.array([[-sum(lengths[i] * np.sin(phi[i]) for i in range(j, n)) for j in range(n)],
                     [sum(lengths[i] * np.cos(phi[i]) for i in range(j, n)) for j in range(n)]])


def sigma(theta, lengths, locked):
    j = np.delete(jacobian(theta, lengths), locked, axis=1)
    return np.linalg.svd(j, compute_uv=False).min()


def points(theta, lengths):
    phi = np.cumsum(theta)
    p = np.zeros(2)
    out = [p.copy()]
    for a, l in zip(phi, lengths):
        p = p + l * np.array([np.cos(a), np.sin(a)])
        out.append(p.copy())
    return out


def hole(theta, lengths, locked):
    """EQ 2 (ERRATA's labels), for three links and one locked joint."""
    l1, l2, l3 = lengths
    t1, t2, t3 = theta
    if locked == [0]:
        return (l2 - l3) ** 2
    if locked == [2]:  # the printed d_2
        return (l1 - np.hypot(l2 * np.cos(t1 + t2) + l3 * np.cos(t1 + t2 + t3), l2 * np.sin(t1 + t2) + l3 * np.sin(t1 + t2 + t3))) ** 2
    return (l3 - np.hypot(l1 * np.cos(t1) + l2 * np.cos(t1 + t2), l1 * np.sin(t1) + l2 * np.sin(t1 + t2))) ** 2  # the printed d_3


def cost(x, w_d):
    theta, lengths = x[:3], x[3:]
    locks = [[0], [1], [2]]
    s = sum(sigma(theta, lengths, c) for c in locks) / np.sqrt(np.sum(lengths ** 2))
    return -s + w_d * sum(hole(theta, lengths, c) for c in locks)


def solve(w_d, starts, seed=1, r=2.0, angle=np.radians(45), total=2.4, l_min=0.024):
    """Best feasible SLSQP result over `starts` random starts: (cost, x)."""
    target = r * np.array([np.cos(angle), np.sin(angle)])
    constraints = [{"type": "eq", "fun": lambda x: points(x[:3], x[3:])[-1] - target},
                   {"type": "eq", "fun": lambda x: np.sum(x[3:]) - total}]
    bounds = [(-np.pi, np.pi)] * 3 + [(l_min, total)] * 3
    rng = np.random.default_rng(seed)
    best = (np.inf, None)
    for _ in range(starts):
        x0 = np.concatenate([rng.uniform(-np.pi, np.pi, 3), rng.dirichlet(np.ones(3)) * total])
        res = minimize(cost, x0, args=(w_d,), method="SLSQP", bounds=bounds, constraints=constraints,
                       options={"ftol": 1e-14, "maxiter": 500})
        feasible = np.abs(points(res.x[:3], res.x[3:])[-1] - target).max() < 1e-9 and abs(np.sum(res.x[3:]) - total) < 1e-9
        if feasible and res.fun < best[0]:
            best = (res.fun, res.x)
    return best
