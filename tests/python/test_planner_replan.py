"""The Planner FMU's time-optimal mode in the loop (issue #17, systems/planner_replan.ssd): the
two-link arm with gravity (100 kg x 1 m, 60 kg x 0.8 m) driven by CT-PD through two hydraulic
joints along a time-optimal plan (torque within 0.9 x the joints' capacity, joint speed 0.8
rad/s for the valves' flow, between-grid-safe, 400 segments, from t = 0.5 s). At 0.6 s actuator
A of joint 1 loses its supply.

Measured: the joint's monitor calls it supply_lost at 0.602 s, capacity 4200 -> 2100 N.m, the
planner replans in the next step (0.603 s) from its own state and the arm reaches the goal
(2.5e-9 rad at 3 s); the commanded torque exceeds the new capacity by at most 34 N.m (1.6 %,
for 55 ms after the replan: the lone actuator delivers ~1790 N.m of the plan's 1890 while
the arm moves fast, and the feedback makes up the rest). The quintic of the healthy plan's duration (0.59 s)
commands up to 3769 N.m against the 2100 left, and its joint 1 error peaks at 0.126 rad
(time-optimal: 0.013)."""

import json

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT, fmu_path, harness
from replan_figure import FAULT, events, figure, run

GOAL = np.radians(23.0)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("replan")
    return d, run(d), run(d, "quintic")


def test_the_fault_is_detected_capacity_halves_and_the_plan_is_replanned(runs):
    _, sim, _ = runs
    t = sim["time"]
    detected, replanned = events(sim)
    assert FAULT < detected <= FAULT + 0.005, detected
    assert detected < replanned <= detected + 0.002, (detected, replanned)
    assert np.all(sim["joint1.capacity"][t < FAULT] == 4200.0) and np.all(sim["joint1.capacity"][t >= detected] == 2100.0)
    for other in ("joint1.diagnosis_B", "joint2.diagnosis_A", "joint2.diagnosis_B"):
        assert np.all(sim[other] == 0), other
    # Status: tracking, replanned once, done at the goal.
    assert set(np.unique(sim["reference.status"][t < replanned])) == {0}
    assert sim["reference.replans"][-1] == 1 and sim["reference.status"][-1] == 4
    for j in (1, 2):
        assert sim[f"reference.y_r_{j}"][-1] == pytest.approx(GOAL, abs=1e-12)
        assert abs(sim[f"plant.theta_{j}"][-1] - GOAL) < 1e-6
    # The replanned motion keeps the new limit: its own torque (at every 1 ms point, the plan is
    # between-grid-safe) within 0.9 x 2100, and the commanded torque within the capacity but
    # for the feedback's transient at the fault (the lone actuator delivers ~1790 N.m of the
    # plan's 1890 while the arm moves fast, so the feedback adds up to 34 N.m over the capacity,
    # for 55 ms).
    after = t >= replanned
    assert np.abs(sim["reference.tau_ff_1"][after]).max() <= 0.9 * 2100 * (1 + 1e-9)
    over = np.abs(sim["ctpd.tau_1"][after]) - sim["joint1.capacity"][after]
    assert over.max() < 0.02 * 2100, over.max()
    assert np.all(over[t[after] > replanned + 0.1] <= 0)


def test_the_fixed_duration_quintic_violates_the_new_limit(runs):
    _, sim, quintic = runs
    t = quintic["time"]
    after = t >= FAULT + 0.005
    over = np.abs(quintic["ctpd.tau_1"][after]) - quintic["joint1.capacity"][after]
    assert over.max() > 1000.0, over.max()
    error = lambda s: np.abs(s["plant.theta_1"] - s["reference.y_r_1"]).max()  # noqa: E731
    assert error(quintic) > 5 * error(sim), (error(quintic), error(sim))


def test_the_figure_is_drawn(runs):
    d, sim, quintic = runs
    figure(sim, quintic, d / "replan.png")
    assert (d / "replan.png").stat().st_size > 10_000


def test_the_fmu_trajectory_is_the_library_plan(tmp_path):
    """Nothing fails: the Planner FMU alone in fmpy against `harness plan` on the same arm, path
    and limits, the plan's (s, sd, sdd) evaluated here: constant sdd per segment."""
    limits = {"torque": [0.9 * 3000.0, 0.9 * 600.0], "velocity": [0.8, 0.8]}
    problem = {"arm": {"m": [100.0, 60.0], "l": [1.0, 0.8], "g": 9.81}, "path": {"waypoints": [[0.0, 0.0], [GOAL, GOAL]]},
               "limits": limits, "grid": {"segments": 400}, "mode": "between_grid_safe"}
    f = tmp_path / "p.json"
    f.write_text(json.dumps(problem))
    r = harness("plan", "--problem", f)
    assert r.returncode == 0, r.stderr
    p = json.loads(r.stdout)["plan"]
    s, sd, sdd, tp = map(np.array, (p["s"], p["sd"], p["sdd"], p["t"]))
    start = {"profile": 10, "goal_1": GOAL, "goal_2": GOAL, "m_1": 100.0, "m_2": 60.0, "g": 9.81, "t_start": 0.5,
             "tau_max_1": 3000.0, "tau_max_2": 600.0, "velocity_max_1": 0.8, "velocity_max_2": 0.8, "between_grid_safe": True,
             "segments": 400}  # profile 10 = time_optimal (fmpy takes an enumeration's value)
    res = simulate_fmu(fmu_path("fmi2", "Planner"), start_values=start, stop_time=1.5, output_interval=1e-3,
                       output=["y_r_1", "y_r_1_dot", "y_r_1_ddot", "plan_duration"])
    assert res["plan_duration"][0] == pytest.approx(p["duration"], rel=1e-12)
    tau = res["time"] - 0.5
    i = np.clip(np.searchsorted(tp, tau, side="right") - 1, 0, len(sdd) - 1)
    dt = np.clip(tau - tp[i], 0.0, None)
    s_t = np.where(tau <= 0, 0.0, np.where(tau >= p["duration"], 1.0, s[i] + sd[i] * dt + 0.5 * sdd[i] * dt**2))
    sd_t = np.where((tau <= 0) | (tau >= p["duration"]), 0.0, sd[i] + sdd[i] * dt)
    assert np.abs(res["y_r_1"] - GOAL * s_t).max() < 1e-12
    assert np.abs(res["y_r_1_dot"] - GOAL * sd_t).max() < 1e-11
