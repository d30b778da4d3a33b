//! Joint references for an arm of N joints (Planner: the two-link arm, Planner3: the three-link
//! one; FMI 2 has no arrays, so one FMU per joint count from this crate). Fixed profiles: from `start_i` at `t_start` to
//! `goal_i` at `t_start + duration` along a step, a cubic (zero end rates) or a quintic (zero
//! end rates and accelerations). Outputs y_r, ẏ_r, ÿ_r per joint, as the OFSMC (EQ 4-9) and
//! computed-torque controllers need.
//!
//! `time_optimal` (the report's Path Planning, the `planning` crate): the straight joint-space
//! line from start to goal (through up to two via points, a natural spline) timed from rest at
//! `t_start` under |τ_i| ≤ `torque_margin` · min(`tau_max_i`, `available_torque_i`) on the arm of
//! the same parameters as RigidArm<N> (bind both from one .ssv). Inputs `available_torque_i`
//! (connect HydraulicJoint.capacity) and `locked_i`: when a limit drops, the next doStep replans
//! from the reference's own (s, ṡ) — the optimal remainder, or the hardest braking if the arm can
//! no longer stop at the goal (`cannot_stop`); a newly locked joint stops the arm (its brake) and
//! the free joints get a new line to their goals from rest. Outputs also the feed-forward torque
//! τ_ff of the reference motion, the plan's duration, a replan count and a status.

use arm_dynamics::planar::{PlanarArm, UNIFORM_LINKS};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::SVector;
use planning::{Ends, Grid, JointPath, Limits, Mode, Objective, Plan, Replan};
use serde::{Deserialize, Serialize};

fmu_abi::enumeration! {
    /// The shape of a point-to-point reference; the values are the polynomial degrees (the
    /// numbers of the first interface, still valid).
    pub enum Profile: "Profile", "Shape of the point-to-point reference" {
        Step = 0 => "step", "jump to the goal at t_start",
        Cubic = 3 => "cubic", "clamped cubic 3u^2 - 2u^3: zero end rates",
        #[default]
        Quintic = 5 => "quintic", "10u^3 - 15u^4 + 6u^5: zero end rates and accelerations",
        TimeOptimal = 10 => "time_optimal", "fastest motion along the path under the torque limits, replanned when they drop",
    }
}

fmu_abi::enumeration! {
    /// Where the time-optimal plan stands.
    pub enum PlanStatus: "PlanStatus", "State of the time-optimal plan" {
        #[default]
        Tracking = 0 => "tracking", "following the first plan",
        Replanned = 1 => "replanned", "following a plan made after a limit dropped or a joint locked",
        CannotStop = 2 => "cannot_stop", "braking: the arm can no longer stop at the goal within the limits",
        Infeasible = 3 => "infeasible", "no motion keeps the limits: the reference holds where it is",
        Done = 4 => "done", "at rest at the goal",
    }
}

fmu_abi::enumeration! {
    /// Where the time-optimal mode's goal comes from.
    pub enum GoalSource: "GoalSource", "Where the time-optimal goal comes from" {
        #[default]
        Joints = 0 => "joints", "the parameters goal_i, one motion",
        Task = 1 => "task", "tip goals from the inputs goal_x, goal_y, goal_index (a Task FMU), three links",
    }
}

/// The time-optimal mode's plan and what it was made for (serialized with the FMU state).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TimeOptimal<const N: usize> {
    pub arm: PlanarArm<N>,
    pub uniform_links: bool,
    pub tau_max: SVector<f64, N>,
    pub velocity_max: SVector<f64, N>,
    pub torque_margin: f64,
    pub segments: i32,
    pub between_grid_safe: bool,
    pub via_count: i32,
    pub via: [SVector<f64, N>; 2],
    pub goal_source: GoalSource,
    pub replan: bool,
    /// Inputs.
    pub available: SVector<f64, N>,
    pub locked: SVector<bool, N>,
    pub tip_goal: [f64; 2],
    pub goal_index: i32,
    /// Measured joint angles (task goals: where a locked joint stopped).
    pub measured: SVector<f64, N>,
    /// The task goal the plan in use goes to (0: none yet), and where the reference rests when
    /// there is no path.
    planned_index: i32,
    rest: SVector<f64, N>,
    /// The plan in use, its path, its time origin, the limits and locks it was made for.
    plan: Plan,
    path: Option<JointPath<N>>,
    origin: f64,
    limits: SVector<f64, N>,
    locks: SVector<bool, N>,
    /// Where the reference holds after `infeasible`.
    hold: Option<f64>,
    /// The library's planner (its buffers): rebuilt after an FMU state is restored.
    #[serde(skip)]
    planner: Option<planning::Planner<N>>,
    /// Outputs.
    pub tau_ff: SVector<f64, N>,
    pub duration: f64,
    pub replans: i32,
    pub status: PlanStatus,
}

/// Zeros; the table's starts are applied by `Model::new`.
impl<const N: usize> Default for TimeOptimal<N> {
    fn default() -> Self {
        let (zero, no) = (SVector::zeros(), SVector::from_element(false));
        TimeOptimal {
            arm: PlanarArm::default(),
            uniform_links: true,
            tau_max: zero,
            velocity_max: zero,
            torque_margin: 0.0,
            segments: 0,
            between_grid_safe: false,
            via_count: 0,
            via: [zero; 2],
            goal_source: GoalSource::Joints,
            replan: true,
            available: zero,
            locked: no,
            tip_goal: [0.0; 2],
            goal_index: 0,
            measured: zero,
            planned_index: 0,
            rest: zero,
            plan: Plan::default(),
            path: None,
            origin: 0.0,
            limits: zero,
            locks: no,
            hold: None,
            planner: None,
            tau_ff: zero,
            duration: 0.0,
            replans: 0,
            status: PlanStatus::Tracking,
        }
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlannerN<const N: usize> {
    pub start: SVector<f64, N>,
    pub goal: SVector<f64, N>,
    pub t_start: f64,
    pub duration: f64,
    pub profile: Profile,
    pub optimal: TimeOptimal<N>,
    time: f64,
    pub y_r: SVector<f64, N>,
    pub y_r_dot: SVector<f64, N>,
    pub y_r_ddot: SVector<f64, N>,
}

/// Zeros; the table's starts are applied by `Model::new`.
impl<const N: usize> Default for PlannerN<N> {
    fn default() -> Self {
        let zero = SVector::zeros();
        PlannerN {
            start: zero,
            goal: zero,
            t_start: 0.0,
            duration: 0.0,
            profile: Profile::Quintic,
            optimal: TimeOptimal::default(),
            time: 0.0,
            y_r: zero,
            y_r_dot: zero,
            y_r_ddot: zero,
        }
    }
}

/// The two-joint FMU.
pub type Planner = PlannerN<2>;
/// The three-joint FMU.
pub type Planner3 = PlannerN<3>;

/// Normalised profile s(τ), ds/dτ, d²s/dτ² for τ in [0, 1].
pub fn profile(kind: Profile, tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    match kind {
        Profile::Cubic if tau < 1.0 => (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t), 6.0 - 12.0 * t),
        Profile::Quintic if tau < 1.0 => {
            (t.powi(3) * (10.0 - 15.0 * t + 6.0 * t * t), 30.0 * t * t * (1.0 - t).powi(2), 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t))
        }
        _ => (if tau >= 0.0 { 1.0 } else { 0.0 }, 0.0, 0.0),
    }
}

impl<const N: usize> Model for PlannerN<N> {
    const NAME: &'static str = match N {
        2 => "Planner",
        3 => "Planner3",
        _ => "PlannerN",
    };
    const DESCRIPTION: &'static str = match N {
        2 => "Point-to-point joint references: step, cubic or quintic, two joints",
        _ => "Point-to-point joint references: step, cubic, quintic or time-optimal with replanning",
    };
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V<const N: usize> = Variable<PlannerN<N>>;
        let mut vars = Vec::new();
        for i in 0..N {
            let n = i + 1;
            vars.push(
                V::parameter(format!("start_{n}"), 0.0, "", format!("Reference of joint {n} before t_start"), move |m| &mut m.start[i])
                    .within((-100.0, 100.0)),
            );
            vars.push(
                V::parameter(format!("goal_{n}"), 1.0, "", format!("Reference of joint {n} from t_start + duration on"), move |m| {
                    &mut m.goal[i]
                })
                .within((-100.0, 100.0)),
            );
        }
        vars.push(V::parameter("t_start", 0.0, "s", "Start of the motion", |m| &mut m.t_start).within((0.0, 1e6)));
        vars.push(
            V::parameter("duration", 2.0, "s", "Duration of the motion (ignored by the step)", |m| &mut m.duration).within((1e-3, 1e6)),
        );
        vars.push(V::enumeration_parameter("profile", Profile::Quintic, "Shape of the reference from start to goal", |m| &mut m.profile));
        let whose = format!("Arm (time_optimal; the RigidArm{N} names)");
        vars.extend(V::parameters_of(PlanarArm::<N>::parameters(), &whose, |m: &mut Self| &mut m.optimal.arm));
        vars.push(V::boolean_parameter("uniform_links", true, UNIFORM_LINKS, |m| &mut m.optimal.uniform_links));
        vars.push(
            V::parameter("torque_margin", 0.9, "", "Fraction of each torque limit the plan may use (the rest is the feedback's)", |m| {
                &mut m.optimal.torque_margin
            })
            .within((0.01, 1.0)),
        );
        vars.push(
            V::integer_parameter("segments", 200, "Path segments of the time-optimal plan", |m| &mut m.optimal.segments)
                .within((1.0, 100_000.0)),
        );
        vars.push(V::boolean_parameter("between_grid_safe", false, "Keep the limits between grid points too", |m| {
            &mut m.optimal.between_grid_safe
        }));
        vars.push(
            V::integer_parameter("via_count", 0, "Via points of the path (0-2; 0: the straight line)", |m| &mut m.optimal.via_count)
                .within((0.0, 2.0)),
        );
        for k in 0..2 {
            for i in 0..N {
                let (kn, n) = (k + 1, i + 1);
                vars.push(
                    V::parameter(format!("via_{kn}_{n}"), 0.0, "rad", format!("Via point {kn}, joint {n}"), move |m| {
                        &mut m.optimal.via[k][i]
                    })
                    .within((-100.0, 100.0)),
                );
            }
        }
        for i in 0..N {
            let n = i + 1;
            vars.push(
                V::parameter(format!("tau_max_{n}"), 1e3, "N.m", format!("Torque limit of joint {n}"), move |m| &mut m.optimal.tau_max[i])
                    .within((1e-3, 1e7)),
            );
            vars.push(
                V::parameter(format!("velocity_max_{n}"), 0.0, "rad/s", format!("Speed limit of joint {n} (0: none)"), move |m| {
                    &mut m.optimal.velocity_max[i]
                })
                .within((0.0, 1e3)),
            );
            vars.push(V::input(
                format!("available_torque_{n}"),
                1e9,
                "N.m",
                format!("Torque joint {n} can deliver now (HydraulicJoint.capacity)"),
                move |m| &mut m.optimal.available[i],
            ));
            vars.push(V::boolean_input(format!("locked_{n}"), false, format!("Joint {n} is locked by its brake"), move |m| {
                &mut m.optimal.locked[i]
            }));
        }
        for i in 0..N {
            let n = i + 1;
            vars.push(V::output(format!("y_r_{n}"), "", format!("Reference of joint {n}"), move |m| &mut m.y_r[i]));
            vars.push(V::output(format!("y_r_{n}_dot"), "", format!("Rate of the reference of joint {n}"), move |m| &mut m.y_r_dot[i]));
            vars.push(V::output(format!("y_r_{n}_ddot"), "", format!("Acceleration of the reference of joint {n}"), move |m| {
                &mut m.y_r_ddot[i]
            }));
            vars.push(
                V::output(format!("tau_ff_{n}"), "N.m", format!("Torque of the reference motion at joint {n} (time_optimal)"), move |m| {
                    &mut m.optimal.tau_ff[i]
                })
                .without_feedthrough(),
            );
        }
        vars.push(
            V::output("plan_duration", "s", "Duration of the plan in use (time_optimal)", |m| &mut m.optimal.duration)
                .without_feedthrough(),
        );
        vars.push(V::integer_output("replans", "Replans so far (time_optimal)", |m| &mut m.optimal.replans).without_feedthrough());
        vars.push(V::enumeration_output("status", "State of the time-optimal plan", |m| &mut m.optimal.status).without_feedthrough());
        // Added after the first release: last but for the three-joint inputs, so that every
        // earlier value reference of the two-joint Planner stays.
        vars.push(V::boolean_parameter(
            "replan",
            true,
            "Replan when a joint's capacity drops or it locks (off: the plans stay those for the arm as it started)",
            |m| &mut m.optimal.replan,
        ));
        if N == 3 {
            // Tip goals need the redundant arm's inverse kinematics (planning::nearest_configuration).
            vars.extend([
                V::enumeration_parameter("goal_source", GoalSource::Joints, "Where the time-optimal goal comes from", |m| {
                    &mut m.optimal.goal_source
                }),
                V::input("goal_x", 0.0, "m", "Tip goal, x (goal_source = task; Task.goal_x)", |m| &mut m.optimal.tip_goal[0]),
                V::input("goal_y", 0.0, "m", "Tip goal, y (Task.goal_y)", |m| &mut m.optimal.tip_goal[1]),
                V::integer_input("goal_index", 0, "Which goal (Task.active): a new value starts a motion to it; 0: none", |m| {
                    &mut m.optimal.goal_index
                }),
            ]);
            for i in 0..N {
                let n = i + 1;
                vars.push(V::input(
                    format!("y_{n}"),
                    0.0,
                    "rad",
                    format!("Measured angle of joint {n} (task goals: where it locked)"),
                    move |m| &mut m.optimal.measured[i],
                ));
            }
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        if self.profile == Profile::TimeOptimal {
            return self.optimal.initialize(self.start, self.goal);
        }
        if self.profile != Profile::Step && !(self.duration > 0.0) {
            return Err(format!("duration = {} s must be positive for a smooth profile", self.duration));
        }
        Ok(())
    }

    fn set_start_time(&mut self, time: f64) {
        self.time = time;
    }

    fn update_outputs(&mut self) {
        if self.profile == Profile::TimeOptimal {
            (self.y_r, self.y_r_dot, self.y_r_ddot) = self.optimal.reference(self.time - self.t_start);
            return;
        }
        let step = self.profile == Profile::Step;
        let tau = if step { self.time - self.t_start } else { (self.time - self.t_start) / self.duration };
        let (s, ds, dds) = profile(self.profile, tau);
        let rate = if step { 0.0 } else { 1.0 / self.duration };
        for i in 0..N {
            let span = self.goal[i] - self.start[i];
            self.y_r[i] = self.start[i] + span * s;
            self.y_r_dot[i] = span * ds * rate;
            self.y_r_ddot[i] = span * dds * rate * rate;
        }
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        if self.profile == Profile::TimeOptimal && time >= self.t_start {
            self.optimal.replan_if_needed(time - self.t_start, self.goal)?;
        }
        self.time = time + step;
        Ok(())
    }
}

impl<const N: usize> TimeOptimal<N> {
    fn arm_in_use(&self) -> PlanarArm<N> {
        self.arm.in_use(self.uniform_links)
    }

    /// The limits the plan may use now.
    fn effective(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.torque_margin * self.tau_max[i].min(self.available[i]))
    }

    fn limits(&self, torque: SVector<f64, N>) -> Limits<N> {
        let torque = SVector::from_fn(|i, _| if self.locks[i] { f64::INFINITY } else { torque[i] });
        let velocity = (self.velocity_max.iter().any(|v| *v > 0.0))
            .then(|| SVector::from_fn(|i, _| if self.velocity_max[i] > 0.0 { self.velocity_max[i] } else { f64::INFINITY }));
        Limits { torque, velocity }
    }

    fn new_planner(&self, path: JointPath<N>) -> Result<planning::Planner<N>, String> {
        let mode = if self.between_grid_safe { Mode::BetweenGridSafe { subsamples: 8 } } else { Mode::Collocation };
        planning::Planner::new(self.arm_in_use(), path, Grid::Uniform(self.segments as usize), mode, Objective::Time)
            .map_err(|e| e.to_string())
    }

    /// Plan from rest along `path` at time `origin` (relative to t_start).
    fn plan_from_rest(&mut self, path: JointPath<N>, origin: f64) -> Result<(), String> {
        let mut planner = self.new_planner(path.clone())?;
        let limits = self.limits(self.limits);
        planner.plan(&limits).map_err(|e| e.to_string())?;
        self.plan.clone_from(planner.last());
        (self.path, self.planner, self.origin, self.duration, self.hold) = (Some(path), Some(planner), origin, self.plan.duration, None);
        Ok(())
    }

    fn initialize(&mut self, start: SVector<f64, N>, goal: SVector<f64, N>) -> Result<(), String> {
        if !(self.segments >= 1 && (0..=2).contains(&self.via_count)) {
            return Err(format!("segments = {} must be at least 1 and via_count = {} in 0..=2", self.segments, self.via_count));
        }
        if !(self.torque_margin > 0.0 && self.torque_margin <= 1.0) {
            return Err(format!("torque_margin = {} must be in (0, 1]", self.torque_margin));
        }
        (self.locks, self.limits, self.replans, self.status) = (self.locked, self.effective(), 0, PlanStatus::Tracking);
        (self.rest, self.planned_index, self.path, self.planner, self.hold) = (start, 0, None, None, None);
        if self.goal_source == GoalSource::Task {
            // At rest at `start` until the task names a goal.
            self.duration = 0.0;
            return Ok(());
        }
        let k = self.via_count as usize;
        let mut waypoints = vec![start];
        waypoints.extend_from_slice(&self.via[..k]);
        waypoints.push(goal);
        let s: Vec<f64> = (0..waypoints.len()).map(|i| i as f64 / (waypoints.len() - 1) as f64).collect();
        let path = JointPath::spline(&s, &waypoints, Ends::Natural).map_err(|e| format!("path: {e}"))?;
        self.plan_from_rest(path, 0.0).map_err(|e| format!("time-optimal plan: {e}"))
    }

    /// (s, ṡ, s̈) of the reference at time t after t_start: on the plan, or held.
    fn path_state(&self, t: f64) -> (f64, f64, f64) {
        match self.hold {
            Some(s) => (s, 0.0, 0.0),
            None => self.plan.at(t - self.origin),
        }
    }

    /// (θ_r, θ̇_r, θ̈_r) at time t after t_start; τ_ff and the status on the way.
    fn reference(&mut self, t: f64) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        let (s, sd, sdd) = self.path_state(t);
        let Some(path) = &self.path else {
            // At rest: the feed-forward holds the arm against gravity.
            self.tau_ff = self.arm_in_use().torque(&self.rest, &SVector::zeros(), &SVector::zeros());
            return (self.rest, SVector::zeros(), SVector::zeros());
        };
        let [q, dq, ddq] = path.eval(s);
        let (v, a) = (dq * sd, dq * sdd + ddq * (sd * sd));
        self.tau_ff = self.arm_in_use().torque(&q, &v, &a);
        if self.hold.is_none()
            && t - self.origin >= self.plan.duration
            && matches!(self.status, PlanStatus::Tracking | PlanStatus::Replanned)
        {
            self.status = PlanStatus::Done;
        }
        (q, v, a)
    }

    /// At time t (after t_start): replan if a limit dropped or a joint newly locked.
    /// Where the reference is at time t (after t_start).
    fn here(&self, t: f64) -> SVector<f64, N> {
        match &self.path {
            Some(path) => path.eval(self.path_state(t).0)[0],
            None => self.rest,
        }
    }

    /// Task goals: a motion from rest at the reference's present configuration to the joint
    /// configuration that puts the tip at `tip_goal` (the nearest one on the healthy arm; with a
    /// joint locked, the two free joints' nearer branch). None reachable: the reference rests.
    fn plan_to_tip(&mut self, t: f64) -> Result<(), String> {
        let (mut here, goal, arm) = (self.here(t), nalgebra::Vector2::from(self.tip_goal), self.arm_in_use());
        let locked: Vec<usize> = (0..N).filter(|&i| self.locks[i]).collect();
        // A locked joint is where its encoder says, not where its reference was.
        for &j in &locked {
            here[j] = self.measured[j];
        }
        let target = match locked[..] {
            [] => planning::nearest_configuration(&arm, &here, goal).map_err(|e| e.to_string())?,
            [joint] => match planning::around_locked_joint(&arm, &here, joint, goal).map_err(|e| e.to_string())? {
                planning::Locked::Path { goal, .. } => Some(goal),
                planning::Locked::Unreachable { .. } => None,
            },
            _ => None,
        };
        let moving = |q: &SVector<f64, N>| (q - here).amax() > 1e-9;
        let planned = match target {
            Some(q) if moving(&q) => JointPath::line(here, q).map_err(|e| e.to_string()).and_then(|p| self.plan_from_rest(p, t)).is_ok(),
            _ => false,
        };
        self.status = match target {
            _ if planned && self.replans == 0 => PlanStatus::Tracking,
            _ if planned => PlanStatus::Replanned,
            Some(q) if !moving(&q) => PlanStatus::Done,
            // Out of reach, or no motion within the limits: rest where it is.
            _ => PlanStatus::Infeasible,
        };
        if !planned {
            (self.path, self.planner, self.rest, self.duration) = (None, None, here, 0.0);
        }
        Ok(())
    }

    fn replan_if_needed(&mut self, t: f64, goal: SVector<f64, N>) -> Result<(), String> {
        let task = self.goal_source == GoalSource::Task;
        if task && self.goal_index > 0 && self.goal_index != self.planned_index {
            self.planned_index = self.goal_index;
            if self.replan {
                self.locks = self.locked;
                self.limits = self.effective().inf(&self.limits);
            }
            return self.plan_to_tip(t);
        }
        if !self.replan {
            // The plans stay those made for the arm as it was at the start.
            return Ok(());
        }
        let now = self.effective();
        let dropped = (0..N).any(|i| now[i] < self.limits[i] * (1.0 - 1e-9));
        let newly_locked = (0..N).any(|i| self.locked[i] && !self.locks[i]);
        // At rest at the goal, or holding after `infeasible`: nothing left to replan.
        if !(dropped || newly_locked) || matches!(self.status, PlanStatus::Infeasible | PlanStatus::Done) {
            return Ok(());
        }
        self.limits = now.inf(&self.limits);
        self.locks = self.locked;
        self.replans += 1;
        let (s, sd, _) = self.path_state(t);
        let Some(path) = &self.path else { return Ok(()) };
        if newly_locked && task {
            // The brake has stopped the arm: the same tip goal with the free joints.
            return self.plan_to_tip(t);
        }
        if newly_locked {
            // The brake has stopped the arm: a new line from here to the goals of the free joints.
            let here = path.eval(s)[0];
            let target = SVector::from_fn(|i, _| if self.locks[i] { here[i] } else { goal[i] });
            return match JointPath::line(here, target).map_err(|e| e.to_string()).and_then(|p| self.plan_from_rest(p, t)) {
                Ok(()) => {
                    self.status = PlanStatus::Replanned;
                    Ok(())
                }
                Err(_) => {
                    (self.hold, self.status) = (Some(s), PlanStatus::Infeasible);
                    Ok(())
                }
            };
        }
        if self.planner.is_none() {
            self.planner = Some(self.new_planner(path.clone())?);
        }
        let limits = self.limits(self.limits);
        let planner = self.planner.as_mut().ok_or("no planner")?;
        match planner.replan(s, sd, &limits) {
            Ok(Replan::Reached) => self.status = PlanStatus::Replanned,
            Ok(Replan::CannotStop { .. }) => self.status = PlanStatus::CannotStop,
            Ok(Replan::CannotBrake { .. }) | Err(_) => {
                (self.hold, self.status) = (Some(s), PlanStatus::Infeasible);
                return Ok(());
            }
        }
        self.plan.clone_from(planner.last());
        (self.origin, self.duration) = (t, self.plan.duration);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn profiles_meet_their_boundary_conditions_and_derivatives_are_consistent() {
        for kind in [Profile::Cubic, Profile::Quintic] {
            assert_eq!(profile(kind, 0.0).0, 0.0);
            assert_eq!(profile(kind, 1.0), (1.0, 0.0, 0.0));
            assert!(profile(kind, 0.0).1.abs() < 1e-15);
            let h = 1e-6;
            for tau in [0.1, 0.37, 0.5, 0.9] {
                let (s0, d0, a0) = profile(kind, tau);
                let (s1, d1, _) = profile(kind, tau + h);
                assert!(((s1 - s0) / h - d0).abs() < 1e-4, "kind {kind} tau {tau}");
                assert!(((d1 - d0) / h - a0).abs() < 1e-3, "kind {kind} tau {tau}");
            }
        }
        assert_eq!(profile(Profile::Quintic, 0.0).2, 0.0, "the quintic starts without a jerk in acceleration");
        assert_eq!(profile(Profile::Step, -0.1).0, 0.0);
        assert_eq!(profile(Profile::Step, 0.0).0, 1.0);
    }

    #[test]
    fn planner_slews_both_joints_in_the_given_time() {
        let mut p = Planner { goal: Vector2::new(1.0, -0.5), duration: 2.0, ..Planner::new() };
        p.initialize().unwrap();
        p.do_step(0.0, 1.0).unwrap();
        p.update_outputs();
        assert!((p.y_r[0] - 0.5).abs() < 1e-15 && (p.y_r[1] + 0.25).abs() < 1e-15, "midway");
        assert!((p.y_r_dot[0] - 30.0 / 16.0 / 2.0).abs() < 1e-12, "peak rate 15/8 over the 2 s");
        p.do_step(1.0, 1.5).unwrap();
        p.update_outputs();
        assert_eq!((p.y_r, p.y_r_dot), (Vector2::new(1.0, -0.5), Vector2::zeros()));
    }
}

#[cfg(test)]
mod time_optimal {
    use super::*;
    use nalgebra::Vector2;

    /// The FDI example's arm with gravity, both joints 0 → 23°, limits 400 / 150 N.m (after
    /// the 0.9 margin).
    fn planner() -> Planner {
        let mut p = Planner::new();
        p.profile = Profile::TimeOptimal;
        p.goal = Vector2::repeat(23f64.to_radians());
        p.optimal.arm.g = 9.81;
        p.optimal.tau_max = Vector2::new(400.0 / 0.9, 150.0 / 0.9);
        p
    }

    fn library(limits: [f64; 2]) -> planning::Planner<2> {
        let arm = PlanarArm::<2> { g: 9.81, ..PlanarArm::default() };
        let path = JointPath::line(Vector2::zeros(), Vector2::repeat(23f64.to_radians())).unwrap();
        let mut lib = planning::Planner::new(arm, path, Grid::Uniform(200), Mode::Collocation, Objective::Time).unwrap();
        lib.plan(&Limits { torque: Vector2::from(limits), velocity: None }).unwrap();
        lib
    }

    #[test]
    fn a_drop_in_available_torque_replans_from_the_reference_state() {
        let mut p = planner();
        p.initialize().unwrap();
        let mut lib = library([400.0, 150.0]);
        assert!((p.optimal.duration - lib.last().duration).abs() < 1e-12, "{} vs {}", p.optimal.duration, lib.last().duration);
        let h = 1e-3;
        let mut k = 0;
        while (k as f64) * h < 0.4 {
            p.do_step(k as f64 * h, h).unwrap();
            p.update_outputs();
            k += 1;
        }
        // Joint 2 loses one of two actuators: 150 → 75 N.m.
        p.optimal.available[1] = 75.0 / 0.9;
        let t = k as f64 * h;
        let (s, sd, _) = lib.last().at(t);
        p.do_step(t, h).unwrap();
        p.update_outputs();
        assert_eq!((p.optimal.replans, p.optimal.status), (1, PlanStatus::Replanned));
        assert_eq!(lib.replan(s, sd, &Limits { torque: Vector2::new(400.0, 75.0), velocity: None }).unwrap(), Replan::Reached);
        assert!((p.optimal.duration - lib.last().duration).abs() < 1e-12);
        // Run out the remainder: at rest at the goal, done.
        while (k as f64) * h < t + p.optimal.duration + 0.1 {
            k += 1;
            p.do_step(k as f64 * h, h).unwrap();
            p.update_outputs();
        }
        assert_eq!(p.optimal.status, PlanStatus::Done);
        assert!((p.y_r[1] - 23f64.to_radians()).abs() < 1e-12 && p.y_r_dot[1] == 0.0);
    }

    #[test]
    fn the_fmu_state_holds_the_plan_and_a_restored_planner_replans() {
        let mut p = planner();
        p.initialize().unwrap();
        let h = 1e-3;
        for k in 0..300 {
            p.do_step(k as f64 * h, h).unwrap();
        }
        // The FMU state as fmu-abi encodes it; the library's buffers are not in it.
        let bytes = postcard::to_stdvec(&p).unwrap();
        let mut restored: Planner = postcard::from_bytes(&bytes).unwrap();
        assert!(restored.optimal.planner.is_none());
        for q in [&mut p, &mut restored] {
            q.optimal.available[1] = 75.0 / 0.9;
            for k in 300..1500 {
                q.do_step(k as f64 * h, h).unwrap();
            }
            q.update_outputs();
        }
        assert_eq!((restored.optimal.replans, restored.optimal.status), (1, PlanStatus::Done));
        assert_eq!((restored.y_r, restored.optimal.duration), (p.y_r, p.optimal.duration));
    }

    #[test]
    fn three_joints_plan_as_the_library_does() {
        let goal = nalgebra::Vector3::new(0.5, -0.3, 0.8);
        let mut p = Planner3::new();
        (p.profile, p.goal, p.optimal.arm.g) = (Profile::TimeOptimal, goal, 9.81);
        p.optimal.tau_max = nalgebra::Vector3::new(800.0, 300.0, 100.0);
        p.initialize().unwrap();
        let arm = PlanarArm::<3> { g: 9.81, ..PlanarArm::default() };
        let path = JointPath::line(nalgebra::Vector3::zeros(), goal).unwrap();
        let mut lib = planning::Planner::new(arm, path, Grid::Uniform(200), Mode::Collocation, Objective::Time).unwrap();
        let limits = Limits { torque: p.optimal.tau_max * 0.9, velocity: None };
        lib.plan(&limits).unwrap();
        assert!((p.optimal.duration - lib.last().duration).abs() < 1e-12, "{} vs {}", p.optimal.duration, lib.last().duration);
        // At the plan's end the reference is the goal, at rest.
        p.do_step(0.0, p.optimal.duration + 0.01).unwrap();
        p.update_outputs();
        assert!((p.y_r - goal).amax() < 1e-12 && p.y_r_dot.amax() == 0.0, "{}", p.y_r);
    }

    #[test]
    fn a_locked_joint_stops_it_and_moves_the_other_to_its_goal() {
        let mut p = planner();
        p.initialize().unwrap();
        let h = 1e-3;
        for k in 0..300 {
            p.do_step(k as f64 * h, h).unwrap();
        }
        p.update_outputs();
        let held = p.y_r[0];
        p.optimal.locked[0] = true;
        p.do_step(0.3, h).unwrap();
        p.update_outputs();
        assert_eq!((p.optimal.replans, p.optimal.status), (1, PlanStatus::Replanned));
        for k in 301..3000 {
            p.do_step(k as f64 * h, h).unwrap();
        }
        p.update_outputs();
        assert_eq!(p.optimal.status, PlanStatus::Done);
        assert!((p.y_r[0] - held).abs() < 1e-15 && (p.y_r[1] - 23f64.to_radians()).abs() < 1e-12, "{:?}", p.y_r);
    }
}
