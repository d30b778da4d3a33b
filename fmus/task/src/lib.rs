//! The task of the self-repairing arm: up to [`MAX_GOALS`] end-effector goals in the plane, in
//! order, each with a deadline (s from the start of the run) and one tolerance. The Task is the
//! judge, an external measurement of the end effector (a tracker), and not part of the fault
//! handling: the FDI, the joints' monitors and the planner see only the arm's own sensors.
//!
//! At each communication point, with the tip where the input says: a goal is *reached* once the
//! tip has stayed within `tolerance` of it for `dwell` seconds; the next goal becomes active then,
//! or when the active goal's deadline passes without it (*missed*: the task has failed, and goes
//! on with the next goal). `miss_k` is by how much: the tightest tolerance the tip held goal k to
//! over any `dwell` while it was active (min over windows of the window's largest distance, a
//! sliding maximum), so that a tip that swings through the goal misses it by its swing.

use std::collections::VecDeque;

use fmu_abi::{DefaultExperiment, Model, Variable};
use serde::{Deserialize, Serialize};

/// The most goals a task holds (FMI 2 has no arrays: goal_k_x, goal_k_y, deadline_k each).
pub const MAX_GOALS: usize = 4;

fmu_abi::enumeration! {
    /// Where the task stands.
    pub enum TaskStatus: "TaskStatus", "State of the task" {
        #[default]
        Running = 0 => "running", "goals left, none missed",
        Done = 1 => "done", "every goal reached before its deadline",
        Failed = 2 => "failed", "a goal's deadline passed before the tip reached it",
    }
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Task {
    pub goal_count: i32,
    pub goals: [[f64; 2]; MAX_GOALS],
    pub deadlines: [f64; MAX_GOALS],
    pub tolerance: f64,
    pub dwell: f64,
    // Inputs.
    pub tip: [f64; 2],
    // State.
    /// When the active goal became active, and the distances of the last `dwell` seconds that
    /// can still be the window's largest (a monotonic queue: times rising, distances falling).
    since: f64,
    window: VecDeque<(f64, f64)>,
    // Outputs.
    /// 1-based index of the active goal; 0 once every goal is reached or missed.
    pub active: i32,
    pub goal: [f64; 2],
    pub reached_time: [f64; MAX_GOALS],
    pub miss: [f64; MAX_GOALS],
    pub reached: i32,
    pub status: TaskStatus,
    pub task_done: bool,
}

impl Task {
    /// Make goal `k` (0-based) active at time `t`, or none past the last.
    fn activate(&mut self, k: usize, t: f64) {
        (self.since, self.window) = (t, VecDeque::new());
        if k < self.goal_count as usize {
            self.active = k as i32 + 1;
            self.goal = self.goals[k];
        } else {
            self.active = 0;
            if self.status == TaskStatus::Running {
                self.status = TaskStatus::Done;
                self.task_done = true;
            }
        }
    }

    /// Judge the tip at time `t`.
    fn judge(&mut self, t: f64) {
        if self.active == 0 {
            return;
        }
        let k = self.active as usize - 1;
        let distance = (self.tip[0] - self.goals[k][0]).hypot(self.tip[1] - self.goals[k][1]);
        while self.window.back().is_some_and(|(_, d)| *d <= distance) {
            self.window.pop_back();
        }
        self.window.push_back((t, distance));
        while self.window.front().is_some_and(|(at, _)| *at < t - self.dwell - 1e-9) {
            self.window.pop_front();
        }
        // A whole dwell observed: its largest distance is how tightly the goal was held.
        if t - self.since >= self.dwell - 1e-9 {
            let held = self.window.front().map_or(distance, |(_, d)| *d);
            self.miss[k] = if self.miss[k] < 0.0 { held } else { self.miss[k].min(held) };
            if held <= self.tolerance {
                (self.reached_time[k], self.reached) = (t, self.reached + 1);
                self.activate(k + 1, t);
                return;
            }
        }
        if t >= self.deadlines[k] {
            self.status = TaskStatus::Failed;
            self.activate(k + 1, t);
        }
    }
}

impl Model for Task {
    const NAME: &'static str = "Task";
    const DESCRIPTION: &'static str =
        "A sequence of end-effector goals in the plane with a tolerance and deadlines: the active goal, when each was reached, task_done";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<Task>;
        let mut vars =
            vec![V::integer_parameter("goal_count", 1, "Goals in the task (1-4)", |m| &mut m.goal_count).within((1.0, MAX_GOALS as f64))];
        for k in 0..MAX_GOALS {
            let n = k + 1;
            vars.extend([
                V::parameter(format!("goal_{n}_x"), 1.0, "m", format!("Goal {n}, x"), move |m| &mut m.goals[k][0]).within((-100.0, 100.0)),
                V::parameter(format!("goal_{n}_y"), 0.0, "m", format!("Goal {n}, y"), move |m| &mut m.goals[k][1]).within((-100.0, 100.0)),
                V::parameter(format!("deadline_{n}"), 10.0, "s", format!("Goal {n} must be reached by this time"), move |m| {
                    &mut m.deadlines[k]
                })
                .within((0.0, 1e6)),
            ]);
        }
        vars.extend([
            V::parameter("tolerance", 5e-3, "m", "How close the tip must come to a goal", |m| &mut m.tolerance).within((1e-6, 100.0)),
            V::parameter("dwell", 0.1, "s", "How long the tip must stay that close", |m| &mut m.dwell).within((0.0, 1e6)),
            V::input("tip_x", 0.0, "m", "End effector, x (an external tracker)", |m| &mut m.tip[0]),
            V::input("tip_y", 0.0, "m", "End effector, y", |m| &mut m.tip[1]),
            V::integer_output("active", "The active goal (1-based; 0: none left)", |m| &mut m.active).without_feedthrough(),
            V::output("goal_x", "m", "The active goal, x (the last goal's once none is left)", |m| &mut m.goal[0]).without_feedthrough(),
            V::output("goal_y", "m", "The active goal, y", |m| &mut m.goal[1]).without_feedthrough(),
        ]);
        for k in 0..MAX_GOALS {
            let n = k + 1;
            vars.push(
                V::output(format!("reached_{n}_time"), "s", format!("When goal {n} was reached (-1: not yet, or missed)"), move |m| {
                    &mut m.reached_time[k]
                })
                .without_feedthrough(),
            );
            vars.push(
                V::output(
                    format!("miss_{n}"),
                    "m",
                    format!("The tightest tolerance the tip held goal {n} to over a dwell while it was active (-1: not yet judged)"),
                    move |m| &mut m.miss[k],
                )
                .without_feedthrough(),
            );
        }
        vars.extend([
            V::integer_output("goals_reached", "Goals reached so far", |m| &mut m.reached).without_feedthrough(),
            V::enumeration_output("status", "State of the task", |m| &mut m.status).without_feedthrough(),
            V::boolean_output("task_done", "Every goal reached before its deadline", |m| &mut m.task_done).without_feedthrough(),
        ]);
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        let count = self.goal_count;
        if !(1..=MAX_GOALS as i32).contains(&count) {
            return Err(format!("goal_count = {count} must be in 1..={MAX_GOALS}"));
        }
        if !(self.tolerance > 0.0 && self.dwell >= 0.0) {
            return Err(format!("tolerance = {} m must be positive and dwell = {} s not negative", self.tolerance, self.dwell));
        }
        let used = &self.deadlines[..count as usize];
        if used.windows(2).any(|w| !(w[1] >= w[0])) || self.goals[..count as usize].iter().flatten().any(|x| !x.is_finite()) {
            return Err(format!("the deadlines {used:?} must not decrease and the goals must be finite"));
        }
        (self.reached_time, self.miss, self.reached) = ([-1.0; MAX_GOALS], [-1.0; MAX_GOALS], 0);
        (self.status, self.task_done) = (TaskStatus::Running, false);
        self.activate(0, self.since);
        Ok(())
    }

    fn set_start_time(&mut self, time: f64) {
        self.since = time;
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        let _ = step;
        self.judge(time);
        Ok(())
    }
}

fmu_abi::export_fmu!(Task);

#[cfg(test)]
mod tests {
    use super::*;

    fn task() -> Task {
        let mut t = Task::new();
        t.goal_count = 2;
        t.goals[..2].copy_from_slice(&[[1.0, 0.0], [0.0, 1.0]]);
        t.deadlines[..2].copy_from_slice(&[2.0, 4.0]);
        (t.tolerance, t.dwell) = (0.005, 0.1);
        t.initialize().unwrap();
        t
    }

    /// Step the task at 1 ms from `from` to `to` with the tip at `tip`.
    fn hold(t: &mut Task, tip: [f64; 2], from: f64, to: f64) {
        let mut k = (from * 1e3).round() as i64;
        while (k as f64) * 1e-3 < to - 1e-12 {
            t.tip = tip;
            t.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            k += 1;
        }
    }

    #[test]
    fn a_goal_is_reached_after_the_dwell_within_the_tolerance() {
        let mut t = task();
        assert_eq!((t.active, t.goal), (1, [1.0, 0.0]));
        // 4.9 mm off (within 5 mm) from 0.5 s: reached at 0.6 s, the judged sample's time.
        hold(&mut t, [0.0, 0.0], 0.0, 0.5);
        hold(&mut t, [1.0 - 0.0049, 0.0], 0.5, 0.65);
        assert_eq!((t.active, t.reached), (2, 1));
        assert!((t.reached_time[0] - 0.6).abs() < 1e-12, "{}", t.reached_time[0]);
        assert!((t.miss[0] - 0.0049).abs() < 1e-12, "held to 4.9 mm over the dwell: {}", t.miss[0]);
        // Leaving the band restarts the dwell: away, 50 ms in, out, then 100 ms in.
        hold(&mut t, [0.0, 0.0], 0.65, 1.0);
        hold(&mut t, [0.0, 1.0], 1.0, 1.05);
        hold(&mut t, [0.0, 1.01], 1.05, 1.1);
        hold(&mut t, [0.0, 1.0], 1.1, 1.25);
        assert!((t.reached_time[1] - 1.2).abs() < 1e-12, "{}", t.reached_time[1]);
        assert_eq!((t.active, t.status, t.task_done), (0, TaskStatus::Done, true));
    }

    #[test]
    fn a_passed_deadline_fails_the_task_and_moves_on() {
        let mut t = task();
        // Swinging through goal 1 (2 mm, then 30 mm off, alternating every 60 ms) until its
        // deadline at 2 s: it came within 2 mm but held it only to 30 mm.
        let mut at = 0.0;
        while at < 2.0 {
            hold(&mut t, [1.002, 0.0], at, at + 0.06);
            hold(&mut t, [1.03, 0.0], at + 0.06, at + 0.12);
            at += 0.12;
        }
        assert_eq!((t.active, t.status, t.reached_time[0]), (2, TaskStatus::Failed, -1.0));
        assert!((t.miss[0] - 0.03).abs() < 1e-12, "{}", t.miss[0]);
        hold(&mut t, [0.0, 1.0], 2.001, 2.2);
        assert_eq!((t.active, t.reached, t.task_done), (0, 1, false), "goal 2 reached, the task still failed");
        assert_eq!(t.status, TaskStatus::Failed);
    }

    #[test]
    fn bad_parameters_are_refused_with_what_is_wrong() {
        let mut t = Task::new();
        t.goal_count = 5;
        assert!(t.initialize().unwrap_err().contains("goal_count = 5"));
        t.goal_count = 2;
        t.deadlines[..2].copy_from_slice(&[3.0, 1.0]);
        assert!(t.initialize().unwrap_err().contains("deadlines"));
    }
}
