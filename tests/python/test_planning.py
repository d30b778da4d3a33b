"""Dynamic path planning (crates/planning through `harness plan`) against references that load
none of the project's binaries (planning_reference.py): toppra, the switching-curve construction,
Pinocchio's inverse dynamics, scipy's SLSQP."""

import json

import numpy as np
import pytest

from conftest import harness
from planning_reference import (Arm, Path, effort_cost, effort_slsqp, line, replay, segment_time, switching_time,
                                toppra_time)

# The FDI example's two-link arm: uniform rods of 25 kg x 1 m and 15 kg x 0.8 m, gravity 9.81.
ARM2 = {"m": [25.0, 15.0], "l": [1.0, 0.8], "g": 9.81}
END = np.radians(23.0)
LINE2 = [[0.0, 0.0], [END, END]]
# A curved path: the collocation scheme's torque overshoots between grid points on it.
CURVE2 = [[0.0, 0.0], [0.6, -0.5], [0.4, 0.4]]
# Holding the arm horizontal at s = 0 takes 328.6 N.m at joint 1 and 58.9 N.m at joint 2;
# 400 / 150 N.m both bind on the way.
TAU = [400.0, 150.0]


def solve(tmp_path, problem, *extra):
    f = tmp_path / "problem.json"
    f.write_text(json.dumps(problem))
    r = harness("plan", "--problem", f, *extra)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def problem(waypoints=LINE2, tau=TAU, grid=200, mode="collocation", arm=ARM2, **more):
    g = {"points": list(grid)} if not isinstance(grid, int) else {"segments": grid}
    return {"arm": arm, "path": {"waypoints": waypoints}, "limits": {"torque": list(tau)}, "grid": g, "mode": mode, **more}


def reference_path(waypoints):
    return Path(np.linspace(0.0, 1.0, len(waypoints)), waypoints)


ARM = Arm(ARM2["m"], ARM2["l"], ARM2["g"])
# Grid points crowded at the ends (toppra takes them as given).
CHEBYSHEV = 0.5 - 0.5 * np.cos(np.pi * np.arange(201) / 200)


@pytest.mark.parametrize("waypoints,tau", [(LINE2, TAU), (LINE2, [400.0, 75.0]), (LINE2, [400.0, 400.0]), (CURVE2, TAU)])
def test_minimum_time_equals_toppra_on_its_gridpoints(tmp_path, waypoints, tau):
    ours = solve(tmp_path, problem(waypoints, tau, grid=CHEBYSHEV))["plan"]
    theirs = toppra_time(ARM, reference_path(waypoints), tau, CHEBYSHEV)
    # Both solve the same stage LPs exactly; what is left is toppra's safety margin TINY
    # (lowered to 1e-11 in planning_reference.toppra_time: ~1e-9 relative in T).

    assert abs(ours["duration"] - theirs) < 1e-6 * theirs, (ours["duration"], theirs)
    # The reported T is the segments' times of the reported speeds.
    assert abs(segment_time(ours["s"], ours["sd"]) - ours["duration"]) < 1e-12 * theirs


def test_losing_one_of_two_actuators_on_a_joint(tmp_path):
    """Joint 2's limit halved: binding at 150 N.m, so T grows; at 400 N.m it never binds, so the
    halved 200 N.m does not either and T stays."""
    t = {tuple(tau): solve(tmp_path, problem(tau=tau))["plan"]["duration"] for tau in ([400, 150], [400, 75], [400, 400], [400, 200])}
    assert t[(400, 75)] > 1.05 * t[(400, 150)]
    assert abs(t[(400, 200)] - t[(400, 400)]) < 1e-12 * t[(400, 400)]
    grid = np.linspace(0, 1, 201)
    for tau, ours in t.items():
        assert abs(ours - toppra_time(ARM, line(*LINE2), tau, grid)) < 1e-6 * ours, tau


@pytest.mark.parametrize("mode", ["collocation", "between_grid_safe"])
def test_minimum_time_converges_to_the_switching_curves_as_1_over_n(tmp_path, mode):
    exact, s_switch = switching_time(ARM, line(*LINE2), TAU)
    errors = []
    for n in (100, 1000, 10000):
        p = solve(tmp_path, problem(grid=n, mode=mode))["plan"]
        errors.append((p["duration"] - exact) / exact)
        sdd = np.array(p["sdd"])
        # One switch, where the reference has it (to a segment).
        switches = np.flatnonzero(np.diff(np.sign(sdd)))
        assert len(switches) == 1 and abs(p["s"][switches[0] + 1] - s_switch) <= 1.5 / n, (switches, s_switch)
    print(mode, "relative error of T at N = 1e2, 1e3, 1e4:", errors)
    # First order: each decade of N divides the error by ~10.
    for coarse, fine in zip(errors, errors[1:]):
        assert 7 < coarse / fine < 14, errors
    assert abs(errors[-1]) < 1e-5


def test_a_limit_below_the_gravity_torque_is_an_error_naming_joint_and_point(tmp_path):
    for tau, joint in (([300.0, 150.0], 1), ([400.0, 50.0], 2)):
        f = tmp_path / "p.json"
        f.write_text(json.dumps(problem(tau=tau)))
        r = harness("plan", "--problem", f)
        assert r.returncode != 0
        assert f"joint {joint} needs" in r.stderr and "path point 0 (s = 0.000000)" in r.stderr, r.stderr
    f.write_text(json.dumps(problem(waypoints=[[0.1, 0.2], [0.1, 0.2]])))
    r = harness("plan", "--problem", f)
    assert r.returncode != 0 and "singular path" in r.stderr, r.stderr
    f.write_text(json.dumps(problem(tau=[400.0, -1.0])))
    r = harness("plan", "--problem", f)
    assert r.returncode != 0 and "torque limit of joint 2" in r.stderr, r.stderr


def test_between_grid_safe_keeps_every_limit_on_the_whole_motion(tmp_path):
    path = reference_path(CURVE2)
    found = {}
    for mode in ("collocation", "between_grid_safe"):
        p = solve(tmp_path, problem(CURVE2, grid=50, mode=mode))["plan"]
        # Pinocchio's torque at 16 sub-samples per segment (the planner checked 32 of its own).
        found[mode] = (replay(ARM, path, TAU, p["s"], p["sd"], p["sdd"], 16), p["duration"])
    print("replayed max |tau| / tau_max - 1 and T:", found)
    assert found["between_grid_safe"][0] <= 1e-6
    assert found["collocation"][0] > 0.1, "collocation overshoots between grid points on this path"
    assert found["collocation"][1] < found["between_grid_safe"][1] < 1.05 * found["collocation"][1]


def test_time_optimal_is_bang_bang(tmp_path):
    p = solve(tmp_path, problem())["plan"]
    s, sd, sdd = map(np.array, (p["s"], p["sd"], p["sdd"]))
    switch = np.flatnonzero(np.diff(np.sign(sdd)))[0]
    path = line(*LINE2)
    for i in range(len(sdd)):
        if abs(i - switch) <= 1:
            continue
        q, dq, ddq = path.eval(s[i])
        t = ARM.torque(q, dq * sd[i], dq * sdd[i] + ddq * sd[i] ** 2)
        assert np.max(np.abs(t) / TAU) > 1 - 1e-6, (i, t)


def test_time_plus_effort_equals_scipy_slsqp(tmp_path):
    w = np.array([1.0, 1.0])
    p = solve(tmp_path, problem(objective="time_effort", weights=list(w)))["plan"]
    s, x = np.array(p["s"]), np.array(p["sd"]) ** 2
    path = line(*LINE2)
    assert abs(effort_cost(ARM, path, np.array(TAU), w, s, x) - p["cost"]) < 1e-10 * p["cost"]
    # SLSQP from the time-optimal speeds scaled down: its own start, not ours.
    fast = solve(tmp_path, problem())["plan"]
    theirs, _, slack = effort_slsqp(ARM, path, TAU, w, s, 0.6 * np.array(fast["sd"][1:-1]) ** 2)
    print("time + effort: ours", p["cost"], "SLSQP", theirs, "T", p["duration"], "Newton iterations", p["iterations"])
    assert slack > -1e-6
    assert abs(p["cost"] - theirs) < 1e-4 * theirs
    assert p["duration"] > fast["duration"]
    # Ours keeps the collocation limits.
    assert replay(ARM, path, TAU, s, np.sqrt(x), p["sdd"], 0) <= 1e-9


def mid_path(tmp_path, i, new_tau, mode="collocation"):
    first = solve(tmp_path, problem(mode=mode))["plan"]
    s, sd = first["s"][i], first["sd"][i]
    out = solve(tmp_path, problem(mode=mode, replan={"s": s, "sd": sd, "limits": {"torque": new_tau}}))
    return s, sd, out["replan"]


def test_replan_from_mid_path_reaches_the_goal_when_it_can(tmp_path):
    s, sd, r = mid_path(tmp_path, 100, [400.0, 75.0])
    assert r["status"] == "reached" and r["plan"]["s"][0] == s and abs(r["plan"]["sd"][0] - sd) < 1e-12
    grid = np.array(r["plan"]["s"])
    theirs = toppra_time(ARM, line(line(*LINE2).eval(s)[0], LINE2[1], s, 1.0), [400.0, 75.0], grid, sd_start=sd)
    assert abs(r["plan"]["duration"] - theirs) < 1e-6 * theirs


@pytest.mark.parametrize("mode", ["collocation", "between_grid_safe"])
def test_replan_that_cannot_stop_at_the_goal_says_so_and_brakes_within_the_limits(tmp_path, mode):
    new = [340.0, 75.0]
    s, sd, r = mid_path(tmp_path, 180, new, mode)
    assert r["status"] == "cannot_stop", r
    grid = np.linspace(s, 1.0, 21)
    assert toppra_time(ARM, line(line(*LINE2).eval(s)[0], LINE2[1], s, 1.0), new, grid, sd_start=sd) is None
    b = r["plan"]
    assert b["sd"][-1] == 0.0 and b["s"][-1] == r["stop_s"] and r["overshoot_s"] > 0
    assert np.allclose(r["overshoot_theta"], line(*LINE2).eval(r["stop_s"])[0] - np.array(LINE2[1]), atol=1e-12)
    limit = 1e-6 if mode == "between_grid_safe" else 1e-2
    assert replay(ARM, line(*LINE2), new, b["s"], b["sd"], b["sdd"], 16) <= limit


ARM3 = {"m": [20.0, 15.0, 10.0], "l": [0.8, 0.8, 0.8], "g": 9.81}
LINE3 = [[0.2, 0.5, 0.4], [0.6, 0.3, -0.2]]


def two_link_ik(a, b, r):
    """Both solutions (psi_1, beta) of |a| e(psi_1) + |b| e(psi_1 + beta) = r."""
    l1, l2, d = np.linalg.norm(a), np.linalg.norm(b), np.linalg.norm(r)
    beta = np.arccos((d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2))
    return [(np.arctan2(r[1], r[0]) - np.arctan2(l2 * np.sin(bb), l1 + l2 * np.cos(bb)), bb) for bb in (beta, -beta)]


def test_a_locked_joint_gets_a_new_path_to_the_same_tip_goal(tmp_path):
    arm = Arm(ARM3["m"], ARM3["l"], ARM3["g"])
    out = solve(tmp_path, problem(LINE3, [700.0, 350.0, 150.0], arm=ARM3, lock={"joint": 3, "s": 0.5}))
    lock = out["lock"]
    now, goal = np.array(lock["theta_at_lock"]), np.array(lock["goal_theta"])
    assert lock["status"] == "path"
    assert np.allclose(now, (np.array(LINE3[0]) + np.array(LINE3[1])) / 2, atol=1e-15)
    assert goal[2] == now[2]
    assert np.linalg.norm(arm.tip(goal) - arm.tip(LINE3[1])) < 1e-12
    # The nearer of the two inverse-kinematics branches (joint 1 and the rigid chain of links
    # 2-3 with theta_3 fixed), written here again.
    l = np.array(ARM3["l"])
    chain = np.array([l[1] + l[2] * np.cos(now[2]), l[2] * np.sin(now[2])])
    branches = []
    for psi1, beta in two_link_ik([l[0], 0.0], chain, arm.tip(LINE3[1])):
        q = np.array([psi1, beta - np.arctan2(chain[1], chain[0]), now[2]])
        branches.append(now + (q - now + np.pi) % (2 * np.pi) - np.pi)
    nearest = min(branches, key=lambda q: np.linalg.norm(q - now))
    assert np.allclose(goal, nearest, atol=1e-12) and not np.allclose(goal, max(branches, key=lambda q: np.linalg.norm(q - now)))
    # Timed from rest on the new line; the locked joint's brake has no limit.
    theirs = toppra_time(arm, line(now, goal), [700.0, 350.0, 1e9], np.linspace(0, 1, 201))
    assert abs(lock["plan"]["duration"] - theirs) < 1e-6 * theirs


def test_a_goal_the_damaged_arm_cannot_reach_is_a_status(tmp_path):
    # Stretched out at the goal (tip 2.4 m away); joint 2 locks bent at 0.25 rad: joint 1 to
    # joint 3 is then the rigid |0.8 + 0.8 e^(0.25 i)|, and the reach at most 2.3875 m.
    out = solve(tmp_path, problem([[0.2, 0.5, 0.4], [0.3, 0.0, 0.0]], [700.0, 350.0, 150.0], arm=ARM3, lock={"joint": 2, "s": 0.5}))
    lock = out["lock"]
    assert lock["status"] == "unreachable"
    reach = abs(0.8 + 0.8 * np.exp(0.25j)) + 0.8

    assert abs(lock["reach"][1] - reach) < 1e-12 and abs(lock["distance"] - 2.4) < 1e-12
