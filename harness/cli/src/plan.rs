//! `harness plan`: time a joint-space path under torque limits (the `planning` crate) from a
//! JSON problem; JSON out. Optionally a replan from a mid-path state under new limits, and a
//! new path around a locked joint.
//!
//! ```json
//! { "arm": { "m": [25, 15], "l": [1, 0.8], "g": 9.81 },
//!   "path": { "waypoints": [[0, 0], [0.4, 0.4]] },
//!   "limits": { "torque": [300, 100], "velocity": null },
//!   "grid": { "segments": 1000 }, "mode": "collocation",
//!   "replan": { "s": 0.5, "sd": 1.0, "limits": { "torque": [300, 50] } },
//!   "lock": { "joint": 3, "s": 0.5 } }
//! ```
//! A `null` limit is no limit. Angles in rad, lengths in m, torques in N·m, speeds in rad/s.

use anyhow::{bail, Context, Result};
use arm_dynamics::planar::PlanarArm;
use nalgebra::{SVector, Vector2};
use planning::{around_locked_joint, Ends, Grid, JointPath, Limits, Locked, Mode, Objective, Plan, Planner, Replan};
use serde::Deserialize;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct PlanArgs {
    /// The problem, as JSON (see `harness plan --help` and tests/python/test_planning.py)
    #[arg(long)]
    problem: PathBuf,
    /// Plan this many times on the same planner and report the fastest (buffers reused)
    #[arg(long, default_value_t = 1, value_parser = crate::count())]
    repeat: usize,
    /// Leave the per-point arrays out of the output
    #[arg(long)]
    summary: bool,
    /// The most points per segment the problem's `subsamples` and `replay` may ask for (each
    /// costs an inverse dynamics per segment)
    #[arg(long, default_value_t = 1024, value_parser = crate::count())]
    max_samples: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmSpec {
    m: Vec<f64>,
    l: Vec<f64>,
    #[serde(default)]
    g: f64,
    /// Centre of mass along each link (default: mid-length).
    lc: Option<Vec<f64>>,
    /// Inertia about the centre of mass (default: a uniform rod's, m l² / 12).
    inertia: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PathSpec {
    waypoints: Vec<Vec<f64>>,
    /// Path positions of the waypoints (default: equally spaced on [0, 1]).
    s: Option<Vec<f64>>,
    #[serde(default)]
    ends: Ends,
}

#[derive(Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitSpec {
    torque: Vec<Option<f64>>,
    velocity: Option<Vec<Option<f64>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum GridSpec {
    Segments(usize),
    Points(Vec<f64>),
}

#[derive(Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
enum ModeSpec {
    #[default]
    Collocation,
    BetweenGridSafe,
}

#[derive(Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
enum ObjectiveSpec {
    #[default]
    Time,
    TimeEffort,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReplanSpec {
    s: f64,
    sd: f64,
    limits: LimitSpec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LockSpec {
    /// 1-based.
    joint: usize,
    /// Where on the first plan's path the joint locks.
    s: f64,
    /// Limits of the damaged arm (default: the plan's, with no limit on the locked joint,
    /// whose brake holds it).
    limits: Option<LimitSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Problem {
    arm: ArmSpec,
    path: PathSpec,
    limits: LimitSpec,
    grid: GridSpec,
    #[serde(default)]
    mode: ModeSpec,
    #[serde(default = "eight")]
    subsamples: usize,
    #[serde(default)]
    objective: ObjectiveSpec,
    weights: Option<Vec<f64>>,
    /// Points per segment at which the plan is replayed through the inverse dynamics.
    #[serde(default = "thirty_two")]
    replay: usize,
    replan: Option<ReplanSpec>,
    lock: Option<LockSpec>,
}

fn eight() -> usize {
    8
}

fn thirty_two() -> usize {
    32
}

fn vector<const N: usize>(what: &str, v: &[f64]) -> Result<SVector<f64, N>> {
    if v.len() != N {
        bail!("{what}: {} values for an arm of {N} links", v.len());
    }
    Ok(SVector::from_column_slice(v))
}

fn limits<const N: usize>(what: &str, spec: &LimitSpec) -> Result<Limits<N>> {
    let unlimited = |v: &[Option<f64>]| v.iter().map(|x| x.unwrap_or(f64::INFINITY)).collect::<Vec<f64>>();
    let torque = vector(&format!("{what}.torque"), &unlimited(&spec.torque))?;
    let velocity = spec.velocity.as_ref().map(|v| vector(&format!("{what}.velocity"), &unlimited(v))).transpose()?;
    Ok(Limits { torque, velocity })
}

fn arm<const N: usize>(spec: &ArmSpec) -> Result<PlanarArm<N>> {
    let (m, l): (SVector<f64, N>, SVector<f64, N>) = (vector("arm.m", &spec.m)?, vector("arm.l", &spec.l)?);
    let mut arm = PlanarArm::<N>::uniform(m.into(), l.into());

    arm.g = spec.g;
    if let Some(lc) = &spec.lc {
        arm.lc = vector("arm.lc", lc)?;
    }
    if let Some(i) = &spec.inertia {
        arm.inertia = vector("arm.inertia", i)?;
    }
    Ok(arm)
}

fn plan_json(plan: &Plan, replay: (f64, usize, usize), seconds: f64, summary: bool) -> Value {
    let mut v = json!({
        "duration": plan.duration, "cost": plan.cost, "iterations": plan.iterations, "rounds": plan.rounds,
        "segments": plan.u.len(), "plan_seconds": seconds,
        // Replay: the largest |tau_j| / tau_max_j - 1 over the motion, and where (1-based joint).
        "max_violation": replay.0, "worst_segment": replay.1, "worst_joint": replay.2 + 1,
    });
    if !summary {
        v["s"] = json!(plan.s);
        v["sd"] = json!(plan.x.iter().map(|x| x.max(0.0).sqrt()).collect::<Vec<_>>());
        v["sdd"] = json!(plan.u);
        v["t"] = json!(plan.t);
    }
    v
}

fn solve<const N: usize>(p: &Problem, args: &PlanArgs) -> Result<Value> {
    let arm = arm::<N>(&p.arm)?;
    let waypoints: Vec<SVector<f64, N>> =
        p.path.waypoints.iter().enumerate().map(|(i, w)| vector(&format!("path.waypoints[{i}]"), w)).collect::<Result<_>>()?;
    let k = waypoints.len();
    let s: Vec<f64> = match &p.path.s {
        Some(s) => s.clone(),
        None => (0..k).map(|i| i as f64 / (k.max(2) - 1) as f64).collect(),
    };
    let path = JointPath::spline(&s, &waypoints, p.path.ends).context("path")?;
    let grid = match &p.grid {
        GridSpec::Segments(n) => Grid::Uniform(*n),
        GridSpec::Points(points) => Grid::Points(points.clone()),
    };
    let mode = match p.mode {
        ModeSpec::Collocation => Mode::Collocation,
        ModeSpec::BetweenGridSafe => Mode::BetweenGridSafe { subsamples: p.subsamples },
    };
    let objective = match p.objective {
        ObjectiveSpec::Time => Objective::Time,
        ObjectiveSpec::TimeEffort => Objective::TimeEffort { weights: vector("weights", p.weights.as_deref().unwrap_or(&[1.0; N]))? },
    };
    let lim = limits::<N>("limits", &p.limits)?;
    let mut planner = Planner::new(arm, path.clone(), grid.clone(), mode, objective.clone()).context("planner")?;
    let mut best = f64::INFINITY;
    for _ in 0..args.repeat {
        let start = Instant::now();
        planner.plan(&lim).context("plan")?;
        best = best.min(start.elapsed().as_secs_f64());
    }
    let mut out = json!({ "plan": plan_json(planner.last(), planner.replay(p.replay), best, args.summary) });

    if let Some(r) = &p.replan {
        let new = limits::<N>("replan.limits", &r.limits)?;
        let start = Instant::now();
        let status = planner.replan(r.s, r.sd, &new).context("replan")?;
        let seconds = start.elapsed().as_secs_f64();
        let mut v = json!({ "plan": plan_json(planner.last(), planner.replay(p.replay), seconds, args.summary) });
        match status {
            Replan::Reached => v["status"] = json!("reached"),
            Replan::CannotStop { stop_s, overshoot_s, overshoot_theta } => {
                v["status"] = json!("cannot_stop");
                v["stop_s"] = json!(stop_s);
                v["overshoot_s"] = json!(overshoot_s);
                v["overshoot_theta"] = json!(overshoot_theta.as_slice());
            }
            Replan::CannotBrake { s, why } => {
                v["status"] = json!("cannot_brake");
                v["s"] = json!(s);
                v["why"] = json!(why);
            }
        }
        out["replan"] = v;
    }

    if let Some(l) = &p.lock {
        if l.joint == 0 || l.joint > N {
            bail!("lock.joint: {} is not a joint of an arm of {N} links (1-based)", l.joint);
        }
        let now = path.eval(l.s)[0];
        let goal = arm.tip(&path.eval(path.end())[0]);
        let mut v = json!({ "theta_at_lock": now.as_slice(), "goal_tip": goal.as_slice() });
        match around_locked_joint(&arm, &now, l.joint - 1, Vector2::new(goal.x, goal.y)).context("lock")? {
            Locked::Unreachable { distance, min, max } => {
                v["status"] = json!("unreachable");
                v["distance"] = json!(distance);
                v["reach"] = json!([min, max]);
            }
            Locked::Path { path: new_path, goal: goal_theta } => {
                let damaged = match &l.limits {
                    Some(spec) => limits::<N>("lock.limits", spec)?,
                    None => {
                        let mut d = lim.clone();
                        d.torque[l.joint - 1] = f64::INFINITY;
                        d
                    }
                };
                let mut locked = Planner::new(arm, new_path, grid, mode, objective).context("locked-joint planner")?;
                let start = Instant::now();
                locked.plan(&damaged).context("locked-joint plan")?;
                let seconds = start.elapsed().as_secs_f64();
                v["status"] = json!("path");
                v["goal_theta"] = json!(goal_theta.as_slice());
                v["tip_at_end"] = json!(arm.tip(&goal_theta).as_slice());
                v["plan"] = plan_json(locked.last(), locked.replay(p.replay), seconds, args.summary);
            }
        }
        out["lock"] = v;
    }
    Ok(out)
}

pub fn run(args: PlanArgs) -> Result<()> {
    let text = std::fs::read_to_string(&args.problem).with_context(|| format!("reading {}", args.problem.display()))?;
    let problem: Problem = serde_json::from_str(&text).with_context(|| format!("{}: not a planning problem", args.problem.display()))?;
    for (name, n) in [("subsamples", problem.subsamples), ("replay", problem.replay)] {
        if n == 0 || n > args.max_samples {
            bail!(
                "{}: {name} = {n} must be from 1 to {} points per segment (--max-samples raises it)",
                args.problem.display(),
                args.max_samples
            );
        }
    }
    let out = match problem.arm.m.len() {
        2 => solve::<2>(&problem, &args)?,
        3 => solve::<3>(&problem, &args)?,
        n => bail!("{}: arm.m has {n} links; planning is built for 2 or 3", args.problem.display()),
    };
    println!("{out}");
    Ok(())
}
