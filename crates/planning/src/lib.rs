//! Dynamic path planning for the report's arms (SAND97-0522, Path Planning: "if optimal paths
//! are required, then the path planning algorithm must take into account the dynamics of the
//! robot", with planners of O(N) cost in the number of path points N).
//!
//! A joint-space path θ(s) ([`path`]) is timed under per-joint torque limits |τ_i| ≤ τ_max,i
//! and optional joint-speed limits. Along the path τ = a(s) s̈ + b(s) ṡ² + c(s)
//! (`PlanarArm::path_terms`), linear in u = s̈ and x = ṡ², so each grid stage is a small
//! linear problem in (u, x), solved exactly by eliminating u ([`eliminate`]):
//!
//! - [`Planner::plan`] with [`Objective::Time`]: time-optimal, by reachability analysis
//!   (TOPP-RA: controllable sets backward from rest at the goal, then the greedy forward pass);
//! - [`Objective::TimeEffort`]: minimise ∫ (1 + Σ w_i (τ_i / τ_max,i)²) dt, the dynamic
//!   programming setting of Dohrmann & Robinett, by a banded Newton method ([`effort`]);
//! - [`Planner::replan`]: from the planner's own mid-path state (s, ṡ) after the limits change;
//! - [`around_locked_joint`]: a new path to the same tip goal with one joint locked.
//!
//! Two constraint modes: [`Mode::Collocation`] (limits at grid points, toppra's default) and
//! [`Mode::BetweenGridSafe`], whose motion keeps the limits between grid points too.

pub mod effort;
pub mod eliminate;
pub mod lock;
pub mod path;
mod stage;
mod topp;

pub use lock::{around_locked_joint, nearest_configuration, Locked};
pub use path::{Ends, JointPath};
pub use topp::{Grid, Limits, Mode, Objective, Plan, Planner, Replan};

/// Why a plan could not be made. Points are grid indices 0..=N along the path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    #[error("{0}")]
    Input(String),
    #[error("not finite: {0}")]
    NonFinite(String),
    #[error("singular path: {0}")]
    Singular(String),
    #[error(
        "joint {joint} needs {torque:.6} N.m to hold the arm against gravity at path point {point} (s = {s:.6}), above its limit of {limit} N.m"
    )]
    Gravity { joint: usize, point: usize, s: f64, torque: f64, limit: f64 },
    #[error("no path speed keeps the limits at path point {point} (s = {s:.6}): {why}")]
    Infeasible { point: usize, s: f64, why: String },
    #[error(
        "the path speed is unbounded at path point {point} (s = {s:.6}): no torque or speed limit binds there; give joint speed limits"
    )]
    Unbounded { point: usize, s: f64 },
}
