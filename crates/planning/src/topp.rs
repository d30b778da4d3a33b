//! Time-optimal path parameterisation by reachability analysis (TOPP-RA: Pham & Pham 2018), and
//! the planner that owns every buffer.
//!
//! On a grid s_0 < … < s_N, x = ṡ² is piecewise linear and u = s̈ constant on each segment:
//! x(s_i + σ) = x_i + 2σ u_i. The constraints of stage i are slabs in (u_i, x_i), taken at
//! sample points σ of segment i: one, σ = 0, in the *collocation* mode (toppra's default); M + 1
//! of them, σ = kΔ_i/M, in the *between-grid-safe* mode, where the torque of the actual motion
//! is a u + b (x_i + 2σu) + c with a, b, c at s_i + σ. The safe mode then replays the plan at 4M
//! points per segment through the full inverse dynamics and tightens the slabs of any segment
//! whose torque still exceeds a limit (what the M samples cannot see), and solves again.
//!
//! Backward pass: K_N = {0} (rest at the goal), K_i = the x_i for which some u_i meets stage i
//! and lands in K_{i+1}, exact per stage by eliminating u ([`Eliminate`]). Forward pass: from the
//! start speed, the largest u_i that stays controllable. Both are O(N).

use crate::eliminate::Eliminate;
use crate::stage::{Sample, Stages};
use crate::{effort, Error, JointPath};
use arm_dynamics::planar::PlanarArm;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// The ceiling of x = ṡ² in the backward pass: a stage whose set reaches it has no binding
/// limit (reported as [`Error::Unbounded`] if the forward pass gets there).
const X_BIG: f64 = 1e12;

/// Actuator limits. An infinite entry is no limit (a locked joint's brake takes its torque).
#[derive(Clone, Debug, PartialEq)]
pub struct Limits<const N: usize> {
    /// |τ_i| ≤ torque_i [N·m].
    pub torque: SVector<f64, N>,
    /// |θ̇_i| ≤ velocity_i [rad/s].
    pub velocity: Option<SVector<f64, N>>,
}

/// The grid on the path.
#[derive(Clone, Debug, PartialEq)]
pub enum Grid {
    /// N equal segments.
    Uniform(usize),
    /// These path positions, increasing, from the path's start to its end.
    Points(Vec<f64>),
}

/// Where the limits are kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// At the grid points only (toppra's collocation scheme).
    Collocation,
    /// Along the whole motion: constraints at `subsamples` + 1 points of each segment, checked
    /// at 4 × `subsamples` points by replay and tightened where needed.
    BetweenGridSafe { subsamples: usize },
}

/// What a plan minimises.
#[derive(Clone, Debug, PartialEq)]
pub enum Objective<const N: usize> {
    /// The duration T.
    Time,
    /// ∫ (1 + Σ w_i (τ_i / τ_max,i)²) dt (Dohrmann & Robinett's time + effort).
    TimeEffort { weights: SVector<f64, N> },
}

/// A timed path: at grid point i the path position s_i, speed² x_i = ṡ² and time t_i; on
/// segment i the path acceleration u_i = s̈.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub s: Vec<f64>,
    pub x: Vec<f64>,
    pub u: Vec<f64>,
    pub t: Vec<f64>,
    /// T [s].
    pub duration: f64,
    /// The objective's value: T, or ∫ (1 + Σ w (τ/τ_max)²) dt [s].
    pub cost: f64,
    /// Newton iterations of the time + effort solve (0 for time-optimal).
    pub iterations: usize,
    /// Solves of the safe mode (1 when no segment needed tightening).
    pub rounds: usize,
}

impl Plan {
    /// (s, ṡ, s̈) at time t of the plan: on segment i s̈ = u_i is constant, so s and ṡ are
    /// exact quadratics in time. Before 0 its start; from T on at rest at its end.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let n = self.u.len();
        if n == 0 || self.t.len() != n + 1 || self.x.len() != n + 1 {
            return (self.s.first().copied().unwrap_or(0.0), 0.0, 0.0);
        }
        if t >= self.duration {
            return (self.s[n], self.x[n].max(0.0).sqrt(), 0.0);
        }
        if t < 0.0 {
            return (self.s[0], self.x[0].max(0.0).sqrt(), 0.0);
        }

        let i = self.t.partition_point(|&ti| ti <= t).clamp(1, n) - 1;
        let tau = t - self.t[i];
        let sd0 = self.x[i].max(0.0).sqrt();
        let s = (self.s[i] + sd0 * tau + 0.5 * self.u[i] * tau * tau).min(self.s[i + 1]);
        (s, (sd0 + self.u[i] * tau).max(0.0), self.u[i])
    }
}

/// What a replan found.

#[derive(Clone, Debug, PartialEq)]
pub enum Replan<const N: usize> {
    /// The arm can still stop at the goal: the plan is the optimal remainder.
    Reached,
    /// It cannot: the plan is the hardest braking the new limits allow, along the path and past
    /// its end, stopping at `stop_s`, `overshoot_s` beyond the goal, where the joints are
    /// `overshoot_theta` [rad] from the goal configuration.
    CannotStop { stop_s: f64, overshoot_s: f64, overshoot_theta: SVector<f64, N> },
    /// Not even braking keeps the new limits from this state (at path position `s`).
    CannotBrake { s: f64, why: String },
}

/// Plans and replans one path on one arm; buffers grow at the first plan and are reused.
#[derive(Clone, Debug)]
pub struct Planner<const N: usize> {
    arm: PlanarArm<N>,
    path: JointPath<N>,
    mode: Mode,
    objective: Objective<N>,
    base: Vec<f64>,
    limits: Limits<N>,
    samples: Vec<Sample<N>>,
    margin: Vec<SVector<f64, N>>,
    k: Vec<(f64, f64)>,
    stage_lp: Eliminate,
    effort: effort::Work,
    plan: Plan,
}

fn check_positive<const N: usize>(what: &str, v: &SVector<f64, N>) -> Result<(), Error> {
    for (j, value) in v.iter().enumerate() {
        if value.is_nan() {
            return Err(Error::NonFinite(format!("{what} of joint {}", j + 1)));
        }
        if !(*value > 0.0) {
            return Err(Error::Input(format!("{what} of joint {} is {value}: it must be positive (infinite: no limit)", j + 1)));
        }
    }
    Ok(())
}

/// The most stages a plan may take (grid segments, times subsamples between grid points): a
/// bound on a plan's memory and time, so that a wrong number is an error, not a failed
/// allocation. A 200-segment plan of the three-joint arm takes about 3 ms.
pub const MAX_STAGES: usize = 1_000_000;

impl<const N: usize> Planner<N> {
    pub fn new(arm: PlanarArm<N>, path: JointPath<N>, grid: Grid, mode: Mode, objective: Objective<N>) -> Result<Self, Error> {
        arm.check().map_err(|e| Error::Input(format!("arm: {e}")))?;
        if !arm.g.is_finite() || arm.m.iter().chain(&arm.l).chain(&arm.lc).chain(&arm.inertia).any(|v| !v.is_finite()) {
            return Err(Error::NonFinite("arm parameters".into()));
        }
        if arm.friction.iter().any(|&b| b != 0.0) {
            // B θ' ṡ is linear in ṡ, not in ṡ²: the stage problem would not be linear.
            return Err(Error::Input(
                "arm: joint friction must be 0 for planning (the friction torque B θ̇ is not of the form a s̈ + b ṡ² + c)".into(),
            ));
        }
        // Before the grid is built: a wrong segment count must not become an allocation.
        let segments = match &grid {
            Grid::Uniform(n) => *n,
            Grid::Points(p) => p.len().saturating_sub(1),
        };
        let per_segment = match mode {
            Mode::BetweenGridSafe { subsamples } => subsamples,
            Mode::Collocation => 1,
        };
        if segments.saturating_mul(per_segment) > MAX_STAGES {
            return Err(Error::Input(format!(
                "grid: {segments} segments of {per_segment} stages each, more than the {MAX_STAGES} stages a plan may take"
            )));
        }
        let (s0, s1) = (path.start(), path.end());
        let base = match grid {
            Grid::Uniform(n) if n >= 1 => (0..=n).map(|i| s0 + (s1 - s0) * i as f64 / n as f64).collect(),
            Grid::Uniform(_) => return Err(Error::Input("grid: at least 1 segment".into())),
            Grid::Points(p) => {
                if p.len() < 2 {
                    return Err(Error::Input(format!("grid: {} points (need at least 2)", p.len())));
                }
                if let Some(i) = p.iter().position(|v| !v.is_finite()) {
                    return Err(Error::NonFinite(format!("grid point {i}")));
                }
                if let Some(i) = (1..p.len()).find(|&i| !(p[i] > p[i - 1])) {
                    return Err(Error::Input(format!("grid: points must increase, point {i} is {} after {}", p[i], p[i - 1])));
                }
                let tol = 1e-12 * (s1 - s0);
                if (p[0] - s0).abs() > tol || (p[p.len() - 1] - s1).abs() > tol {
                    return Err(Error::Input(format!(
                        "grid: must run from the path's start {s0} to its end {s1}, not {} to {}",
                        p[0],
                        p[p.len() - 1]
                    )));
                }
                p
            }
        };
        if let Mode::BetweenGridSafe { subsamples: 0 } = mode {
            return Err(Error::Input("mode: at least 1 subsample per segment".into()));
        }
        if let Objective::TimeEffort { weights } = &objective {
            if let Some(j) = weights.iter().position(|w| !(w.is_finite() && *w >= 0.0)) {
                return Err(Error::Input(format!("weight of joint {} is {}: it must be finite and not negative", j + 1, weights[j])));
            }
        }
        let limits = Limits { torque: SVector::repeat(f64::INFINITY), velocity: None };
        let (samples, margin, k) = (Vec::new(), Vec::new(), Vec::new());
        Ok(Planner {
            arm,
            path,
            mode,
            objective,
            base,
            limits,
            samples,
            margin,
            k,
            stage_lp: Eliminate::default(),
            effort: effort::Work::default(),
            plan: Plan::default(),
        })
    }

    pub fn path(&self) -> &JointPath<N> {
        &self.path
    }

    pub fn arm(&self) -> &PlanarArm<N> {
        &self.arm
    }

    /// The last plan (a braking profile after [`Replan::CannotStop`]).
    pub fn last(&self) -> &Plan {
        &self.plan
    }

    /// The motion from rest at the path's start to rest at its end.
    pub fn plan(&mut self, limits: &Limits<N>) -> Result<&Plan, Error> {
        self.set_limits(limits)?;
        self.set_grid(None);
        if let Start::TooFast { k_hi } = self.solve(0.0, true)? {
            // From rest this means the goal cannot be reached at rest at all.
            return Err(Error::Infeasible {
                point: 0,
                s: self.plan.s[0],
                why: format!("rest is outside the set {k_hi} from which the arm can stop at the goal"),
            });
        }
        Ok(&self.plan)
    }

    /// From the planner's own state (s, ṡ) on the path, under new limits: the time-optimal
    /// remainder to rest at the goal (whatever the objective: a replan is an emergency), or the
    /// hardest braking if that cannot be done.
    pub fn replan(&mut self, s: f64, sd: f64, limits: &Limits<N>) -> Result<Replan<N>, Error> {
        if !(s.is_finite() && sd.is_finite()) {
            return Err(Error::NonFinite(format!("replan state s = {s}, sd = {sd}")));
        }
        let (s0, s1) = (self.path.start(), self.path.end());
        if !(s >= s0 && s < s1) || sd < 0.0 {
            return Err(Error::Input(format!("replan state s = {s}, sd = {sd}: s must be in [{s0}, {s1}) and sd not negative")));
        }
        self.set_limits(limits)?;
        self.set_grid(Some(s));
        let x0 = sd * sd;
        match self.solve(x0, false)? {
            Start::Controllable => Ok(Replan::Reached),
            Start::TooFast { .. } => Ok(self.brake(x0)),
        }
    }

    /// Replay the last plan through the full inverse dynamics at `per_segment` points of each
    /// segment: the largest |τ_i| / τ_max,i − 1 (≤ 0 when every limit is kept), its segment
    /// and joint (0-based).
    pub fn replay(&self, per_segment: usize) -> (f64, usize, usize) {
        let mut worst = (f64::NEG_INFINITY, 0, 0);
        for i in 0..self.plan.u.len() {
            self.replay_segment(i, per_segment, |tau| {
                for j in 0..N {
                    let r = tau[j].abs() / self.limits.torque[j] - 1.0;
                    if r > worst.0 {
                        worst = (r, i, j);
                    }
                }
            });
        }
        worst
    }

    /// The torque of the planned motion at `points` + 1 points of segment i (ends included),
    /// by the full inverse dynamics: ṡ² = x_i + 2σ u_i and s̈ = u_i on the segment.
    fn replay_segment(&self, i: usize, points: usize, mut f: impl FnMut(SVector<f64, N>)) {
        let (p, points) = (&self.plan, points.max(1));
        for k in 0..=points {
            let sigma = (p.s[i + 1] - p.s[i]) * k as f64 / points as f64;
            let [q, dq, ddq] = self.path.eval(p.s[i] + sigma);
            let sd = (p.x[i] + 2.0 * sigma * p.u[i]).max(0.0).sqrt();
            f(self.arm.torque(&q, &(dq * sd), &(dq * p.u[i] + ddq * (sd * sd))));
        }
    }

    fn set_limits(&mut self, limits: &Limits<N>) -> Result<(), Error> {
        check_positive("torque limit", &limits.torque)?;
        if let Some(v) = &limits.velocity {
            check_positive("velocity limit", v)?;
        }
        self.limits.clone_from(limits);
        Ok(())
    }

    fn per_stage(&self) -> usize {
        match self.mode {
            Mode::Collocation => 1,
            Mode::BetweenGridSafe { subsamples } => subsamples + 1,
        }
    }

    /// The grid: the base grid, or from `start` on, the base points after it. Path terms at
    /// every sample, margins cleared.
    fn set_grid(&mut self, start: Option<f64>) {
        let per = self.per_stage();
        let p = &mut self.plan;
        p.s.clear();
        match start {
            None => p.s.extend_from_slice(&self.base),
            Some(s0) => {
                // A base point closer than this to the start would make a degenerate segment.
                let gap = 1e-9 * (self.path.end() - self.path.start());
                p.s.push(s0);
                p.s.extend(self.base.iter().filter(|&&b| b > s0 + gap));
            }
        }
        let n = p.s.len() - 1;
        self.samples.clear();
        let velocity = self.limits.velocity.as_ref();
        for i in 0..n {
            Sample::push_segment(&mut self.samples, &self.arm, &self.path, velocity, p.s[i], p.s[i + 1], per);
        }
        self.samples.push(Sample::at(&self.arm, &self.path, velocity, p.s[n]));
        // Margins only where the safe mode may tighten (empty: none, and no memory traffic).
        self.margin.clear();
        if per > 1 {
            self.margin.resize(n, SVector::zeros());
        }
    }

    /// The stages' constraints on the present grid.
    fn stages(&self) -> Stages<'_, N> {
        Stages { s: &self.plan.s, samples: &self.samples, margin: &self.margin, torque: &self.limits.torque, per: self.per_stage() }
    }

    /// Plan from x_0 = `x0` at the grid's first point; in the safe mode, replay and tighten.
    /// `TooFast` (nothing planned) when the arm cannot stop at the goal from x0.
    fn solve(&mut self, x0: f64, from_rest: bool) -> Result<Start, Error> {
        let rounds = if matches!(self.mode, Mode::BetweenGridSafe { .. }) { 5 } else { 1 };
        for round in 1..=rounds {
            self.stages().check_gravity()?;
            self.backward()?;
            let (lo, hi) = self.k[0];
            if x0 > hi * (1.0 + 1e-12) + 1e-300 {
                return Ok(Start::TooFast { k_hi: hi });
            }
            if x0 < lo * (1.0 - 1e-12) {
                return Err(Error::Infeasible {
                    point: 0,
                    s: self.plan.s[0],
                    why: format!("the path speed squared {x0} is below the {lo} the limits need"),
                });
            }
            self.forward(x0)?;
            if let (Objective::TimeEffort { weights }, true) = (&self.objective, from_rest) {
                let weights = *weights;
                self.minimise_effort(&weights)?;
            }
            self.plan.rounds = round;
            if round == rounds || !self.tighten() {
                break;
            }
        }
        Ok(Start::Controllable)
    }

    fn backward(&mut self) -> Result<(), Error> {
        let n = self.plan.s.len() - 1;
        self.k.clear();
        self.k.resize(n + 1, (0.0, 0.0));
        for i in (0..n).rev() {
            let two_delta = 2.0 * (self.plan.s[i + 1] - self.plan.s[i]);
            let (lo, hi) = self.k[i + 1];
            let mut lp = std::mem::take(&mut self.stage_lp);
            lp.start(two_delta, lo, hi, X_BIG);
            let ok = self.stages().each_slab(i, |slab| lp.add(slab));
            let range = lp.x_range();
            self.stage_lp = lp;
            match (ok, range) {
                (true, Some(r)) => self.k[i] = r,
                _ => {
                    return Err(Error::Infeasible {
                        point: i,
                        s: self.plan.s[i],
                        why: "no path acceleration within the limits reaches a speed from which the arm can stop at the goal".into(),
                    })
                }
            }
        }
        Ok(())
    }

    /// The range of u the slabs of stage i allow at x (None if some slab fails whatever u).
    fn u_range(stages: &Stages<N>, i: usize, x: f64) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let feasible = stages.each_slab(i, |slab| {
            let (a, b) = (slab.lo - slab.nx * x, slab.hi - slab.nx * x);
            if slab.nu.abs() <= 1e-12 * slab.nx.abs() {
                // A bound on x alone: x came from the controllable set, so it holds up to rounding.
                return a <= 1e-9 * a.abs().max(1.0) && b >= -1e-9 * b.abs().max(1.0);
            }
            let (p, q) = if slab.nu > 0.0 { (a / slab.nu, b / slab.nu) } else { (b / slab.nu, a / slab.nu) };
            (lo, hi) = (lo.max(p), hi.min(q));
            true
        });
        feasible.then_some((lo, hi))
    }

    /// The greedy forward pass: the largest controllable u at each stage, then the times.
    fn forward(&mut self, x0: f64) -> Result<(), Error> {
        let n = self.plan.s.len() - 1;
        let (mut x, mut u) = (std::mem::take(&mut self.plan.x), std::mem::take(&mut self.plan.u));
        x.clear();
        u.clear();
        x.push(x0);
        for i in 0..n {
            let s = &self.plan.s;
            let two_delta = 2.0 * (s[i + 1] - s[i]);
            let (lo, hi) = self.k[i + 1];
            let xi = x[i];
            let (_, slab_hi) = Self::u_range(&self.stages(), i, xi).unwrap_or((0.0, f64::INFINITY));
            let next = (xi + two_delta * slab_hi.min((hi - xi) / two_delta)).clamp(lo, hi);
            if next >= 0.5 * X_BIG {
                self.plan.x = x;
                self.plan.u = u;
                return Err(Error::Unbounded { point: i + 1, s: s[i + 1] });
            }
            u.push((next - xi) / two_delta);
            x.push(next);
        }
        self.plan.x = x;
        self.plan.u = u;
        self.times()
    }

    /// t_i from x: on a segment of constant s̈, Δt = 2Δs / (ṡ_i + ṡ_{i+1}).
    fn times(&mut self) -> Result<(), Error> {
        let p = &mut self.plan;
        p.t.clear();
        p.t.push(0.0);
        for i in 0..p.x.len() - 1 {
            let speeds = p.x[i].sqrt() + p.x[i + 1].sqrt();
            if !(speeds > 0.0) {
                return Err(Error::Infeasible { point: i, s: p.s[i], why: "the path speed stays zero on a whole segment".into() });
            }
            let dt = 2.0 * (p.s[i + 1] - p.s[i]) / speeds;
            p.t.push(p.t[i] + dt);
        }
        p.duration = p.t[p.t.len() - 1];
        p.cost = p.duration;
        p.iterations = 0;
        Ok(())
    }

    /// Safe mode: replay each segment at 4M points; tighten the limits of a segment by 1.2 × its
    /// excess. True if any segment was tightened.
    fn tighten(&mut self) -> bool {
        let Mode::BetweenGridSafe { subsamples } = self.mode else { return false };
        let mut changed = false;
        for i in 0..self.plan.u.len() {
            let mut excess: SVector<f64, N> = SVector::zeros();
            self.replay_segment(i, 4 * subsamples, |tau| {
                for j in 0..N {
                    // Within 1e-9 of the limit is met (the replay test asks for 1e-6).
                    excess[j] = excess[j].max(tau[j].abs() - self.limits.torque[j] * (1.0 + 1e-9));
                }
            });
            for j in 0..N {
                if excess[j] > 0.0 {
                    self.margin[i][j] += 1.2 * (excess[j] + 1e-9 * self.limits.torque[j]);
                    changed = true;
                }
            }
        }
        changed
    }

    fn minimise_effort(&mut self, weights: &SVector<f64, N>) -> Result<(), Error> {
        let scale = weights.component_div(&self.limits.torque.component_mul(&self.limits.torque));
        let mut x = std::mem::take(&mut self.plan.x);
        let mut work = std::mem::take(&mut self.effort);
        let result = effort::minimise(&mut work, &self.stages(), scale, &mut x);
        (self.plan.x, self.effort) = (x, work);
        let (cost, iterations) = result?;
        let p = &mut self.plan;
        let n = p.s.len() - 1;
        p.u.clear();
        p.u.extend((0..n).map(|i| (p.x[i + 1] - p.x[i]) / (2.0 * (p.s[i + 1] - p.s[i]))));
        self.times()?;
        self.plan.cost = cost;
        self.plan.iterations = iterations;
        Ok(())
    }

    /// The hardest braking from x0 at the grid's start, on past the goal (the path's end
    /// pieces extended, the last spacing repeated) until the arm stops.
    fn brake(&mut self, x0: f64) -> Replan<N> {
        let n = self.plan.s.len() - 1;
        let step = self.plan.s[n] - self.plan.s[n.saturating_sub(1)];
        let max_stages = 100 * (n + 1);
        let mut grid = std::mem::take(&mut self.plan.s);
        let (mut x, mut u) = (std::mem::take(&mut self.plan.x), std::mem::take(&mut self.plan.u));
        x.clear();
        u.clear();
        x.push(x0);
        let mut stopped = None;
        for i in 0..max_stages {
            if i + 1 == grid.len() {
                grid.push(grid[i] + step);
            }
            match self.hardest_braking(grid[i], grid[i + 1], x[i]) {
                Err(why) => {
                    stopped = Some(Replan::CannotBrake { s: grid[i], why });
                    break;
                }
                Ok(decel) => {
                    u.push(decel);
                    let next = x[i] + 2.0 * (grid[i + 1] - grid[i]) * decel;
                    if next <= 0.0 {
                        // Stops inside this segment, σ* = x_i / (−2u) after its start.
                        grid[i + 1] = grid[i] + x[i] / (-2.0 * decel);
                        x.push(0.0);
                        let overshoot_theta = self.path.eval(grid[i + 1])[0] - self.path.eval(self.path.end())[0];
                        stopped =
                            Some(Replan::CannotStop { stop_s: grid[i + 1], overshoot_s: grid[i + 1] - self.path.end(), overshoot_theta });
                        break;
                    }
                    x.push(next);
                }
            }
        }
        grid.truncate(x.len());
        u.truncate(x.len() - 1);
        (self.plan.s, self.plan.x, self.plan.u) = (grid, x, u);
        // A profile cut short by CannotBrake may end at rest on its first point: no times then.
        if self.times().is_err() {
            self.plan.t.clear();
        }
        stopped.unwrap_or_else(|| Replan::CannotBrake {
            s: self.plan.s[self.plan.s.len() - 1],
            why: format!("the arm does not stop within {max_stages} segments"),
        })
    }

    /// The largest deceleration the limits allow on the segment [s0, s1] entered at ṡ² = x.
    fn hardest_braking(&mut self, s0: f64, s1: f64, x: f64) -> Result<f64, String> {
        let per = self.per_stage();
        let grid = [s0, s1];
        self.samples.clear();
        let velocity = self.limits.velocity.as_ref();
        Sample::push_segment(&mut self.samples, &self.arm, &self.path, velocity, s0, s1, per);
        self.samples.push(Sample::at(&self.arm, &self.path, velocity, s1));
        let stages = Stages { s: &grid, samples: &self.samples, margin: &[], torque: &self.limits.torque, per };
        stages.check_gravity().map_err(|e| e.to_string())?;
        match Self::u_range(&stages, 0, x) {
            Some((lo, hi)) if lo <= hi && lo < 0.0 => Ok(lo),
            Some((lo, hi)) if lo <= hi => {
                Err(format!("the limits allow no deceleration at s = {s0:.6} (the least path acceleration is {lo:.6})"))
            }
            _ => Err(format!("no path acceleration keeps the limits at path speed {:.6} at s = {s0:.6}", x.sqrt())),
        }
    }
}

/// Whether the arm can still stop at the goal from the start speed of a solve.
enum Start {
    Controllable,
    /// x_0 above the largest controllable ṡ², `k_hi`.
    TooFast {
        k_hi: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn two_link() -> (PlanarArm<2>, JointPath<2>) {
        let arm = PlanarArm::<2> { g: 9.81, ..Default::default() };
        let end = 23f64.to_radians();
        (arm, JointPath::line(Vector2::zeros(), Vector2::new(end, end)).unwrap())
    }

    #[test]
    fn a_replan_of_a_thousand_points_reuses_the_buffers() {
        let (arm, path) = two_link();
        let mut planner = Planner::new(arm, path, Grid::Uniform(1000), Mode::Collocation, Objective::Time).unwrap();
        let limits = Limits { torque: Vector2::new(400.0, 150.0), velocity: None };
        let (s, sd) = {
            let p = planner.plan(&limits).unwrap();
            (p.s[500], p.x[500].sqrt())
        };
        let buffers =
            |p: &Planner<2>| (p.plan.s.as_ptr(), p.plan.x.as_ptr(), p.plan.u.as_ptr(), p.plan.t.as_ptr(), p.samples.as_ptr(), p.k.as_ptr());
        let before = buffers(&planner);
        let halved = Limits { torque: Vector2::new(400.0, 75.0), velocity: None };
        assert_eq!(planner.replan(s, sd, &halved).unwrap(), Replan::Reached);
        assert_eq!(planner.last().s.len(), 501);
        assert_eq!(buffers(&planner), before, "no buffer was reallocated");
    }

    #[test]
    fn a_limit_below_gravity_names_the_joint_and_the_point() {
        let (arm, path) = two_link();
        let mut planner = Planner::new(arm, path, Grid::Uniform(10), Mode::Collocation, Objective::Time).unwrap();
        // Joint 2 holds link 2 horizontal at s = 0: 15 kg × 9.81 × 0.4 m = 58.86 N·m.
        let err = planner.plan(&Limits { torque: Vector2::new(400.0, 50.0), velocity: None }).unwrap_err();
        let Error::Gravity { joint, point, torque, .. } = err else { panic!("{err}") };
        assert_eq!((joint, point), (2, 0));
        assert!((torque - 15.0 * 9.81 * 0.4).abs() < 1e-9);
        let nan = planner.plan(&Limits { torque: Vector2::new(f64::NAN, 50.0), velocity: None }).unwrap_err();
        assert!(nan.to_string().contains("joint 1"), "{nan}");
        let rubbing = PlanarArm::<2> { friction: Vector2::new(0.1, 0.0), ..arm };
        assert!(Planner::new(rubbing, planner.path().clone(), Grid::Uniform(10), Mode::Collocation, Objective::Time).is_err());
    }

    #[test]
    fn a_grid_beyond_the_stage_bound_is_refused_before_it_is_built() {
        let (arm, path) = two_link();
        let new = |grid, mode| Planner::new(arm, path.clone(), grid, mode, Objective::Time).map(|_| ()).map_err(|e| e.to_string());
        // usize::MAX segments would be a failed allocation (an abort), not an error.
        let err = new(Grid::Uniform(usize::MAX), Mode::Collocation).unwrap_err();
        assert!(err.contains(&format!("{} segments of 1 stages each, more than the {MAX_STAGES}", usize::MAX)), "{err}");
        // The bound counts the subsamples between grid points too, without overflow.
        let err = new(Grid::Uniform(1000), Mode::BetweenGridSafe { subsamples: usize::MAX }).unwrap_err();
        assert!(err.contains("1000 segments of"), "{err}");
        assert!(new(Grid::Uniform(MAX_STAGES / 4), Mode::BetweenGridSafe { subsamples: 5 }).is_err());
        assert_eq!(new(Grid::Uniform(MAX_STAGES / 4), Mode::BetweenGridSafe { subsamples: 4 }), Ok(()), "at the bound");
    }

    #[test]
    fn a_joint_speed_limit_caps_the_path_speed() {
        let (arm, path) = two_link();
        let mut planner = Planner::new(arm, path, Grid::Uniform(100), Mode::Collocation, Objective::Time).unwrap();
        // θ' = 23° per unit s on both joints: |θ̇| ≤ 0.2 rad/s caps ṡ at 0.2 / 0.4014.
        let cap = 0.2 / 23f64.to_radians();
        let p = planner.plan(&Limits { torque: Vector2::new(400.0, 150.0), velocity: Some(Vector2::new(0.2, 1.0)) }).unwrap();
        let fastest = p.x.iter().fold(0.0f64, |m, x| m.max(x.sqrt()));
        assert!((fastest - cap).abs() < 1e-12 * cap, "{fastest} vs {cap}");
        // Cruising at the cap most of the way: T is a little above 1 / cap.
        assert!(p.duration > 1.0 / cap && p.duration < 1.05 / cap, "{}", p.duration);
    }
}
