//! Optimal fault-tolerant design of a kinematically redundant planar arm (SAND97-0522, EQ 1-2,
//! Table 1, Figures 1-2): the link lengths and the nominal joint angles that keep the workspace
//! large, with small holes, under any locked joint.
//!
//! - [`arm`]: kinematics, EQ 1's Jacobian, sub-Jacobians with joints locked, σ, the holes;
//! - [`problem`]: the cost (ERRATA's sign), constraints, evaluation of a design;
//! - [`search`]: the global search (seeded multi-start Nelder-Mead, mirror images counted once);
//! - [`figure`]: the arm and each locked joint's workspace as a PNG (Figures 1-2).

pub mod arm;
pub mod figure;
pub mod problem;
pub mod search;

pub use problem::{Design, Evaluation, Problem};
pub use search::{nearest_feasible, search, Minimum};

/// Table 1 of the report: case, θ [deg], l, as printed.
pub const TABLE_1: [(u8, [f64; 3], [f64; 3]); 2] =
    [(1, [34.9, 72.2, -84.2], [0.89, 0.60, 0.91]), (2, [37.5, 58.9, -78.2], [0.60, 0.75, 1.06])];
