//! The numbers of SAND97-0522, as printed, in one place, and the clamped-free mode shapes of
//! Appendix A (corrected A-10) that both flexible plants use. Other corrections live with the
//! models that apply them (see `docs/errata.md`).

pub mod modes;
pub mod rebuild;

/// Table 2: the two-mass system.
pub mod table2 {
    /// Mass 1 [kg] (driven by F).
    pub const M1: f64 = 1.0;
    /// Mass 2 [kg].
    pub const M2: f64 = 0.1;
    /// Damping [kg/s].
    pub const C: f64 = 0.2;
    /// Linear spring [kg/s²].
    pub const K_L: f64 = 8.0;
    /// Cubic spring [kg/(m² s²)].
    pub const K_NL: f64 = 50.0;
}

/// Table 3: controllers of the two-mass system.
pub mod table3 {
    /// OFSMC reaching gain A [1/s] (the stabilising sign: positive, see the errata on EQ 14).
    pub const A: f64 = 0.4;
    /// OFSMC sliding-surface slope W [1/s].
    pub const W: f64 = 1.9;
    /// PD proportional gain [kg/s²].
    pub const KP: f64 = 5.0;
    /// PD derivative gain [kg/s].
    pub const KD: f64 = 7.0;
}

/// Table 4: the flexible beam.
pub mod table4 {
    /// Density [kg/m³].
    pub const RHO: f64 = 2700.0;
    /// Young's modulus [Pa].
    pub const E: f64 = 70e9;
    /// Length [m].
    pub const L: f64 = 1.0;
    /// Width [m].
    pub const W: f64 = 0.0762;
    /// Thickness [m].
    pub const H: f64 = 0.0016;
}

/// Appendix A, EQ 21: the printed, mass-normalised beam matrices for x = [θ, q1, q2, q3].
pub mod appendix_a {
    /// K_lin (A-12) [1/s²].
    pub const K_LIN: [[f64; 4]; 4] = [
        [0.0, 26507.5, 165886.7, 465452.9],
        [0.0, 26466.4, 165383.4, 464041.0],
        [0.0, 4222.9, 27970.6, 74150.5],
        [0.0, 1505.0, 9418.6, 38528.2],
    ];
    /// K_cent, per θ̇².
    pub const K_CENT: [[f64; 4]; 4] = [[0.0, 26.1, 133.3, 131.9], [0.0, 26.2, 132.2, 130.7], [0.0, 3.5, 26.7, 21.2], [0.0, 0.7, 7.7, 24.3]];
    /// D (A-14) [1/s].
    pub const D: [[f64; 4]; 4] = [[0.0; 4], [0.0, 0.3, 0.0, 0.0], [0.0, 0.0, 1.6, 0.0], [0.0, 0.0, 0.0, 4.4]];
    /// B: acceleration per unit hub torque.
    pub const B: [f64; 4] = [4233.8, 4221.0, 674.5, 240.4];
}

/// Table 5: OFSMC parameters for the beam (Example 2).
pub mod table5 {
    pub const W: f64 = 100.07;
    pub const A: f64 = 100.04;
    pub const C1_STAR: f64 = 0.694;
    pub const C2_STAR: f64 = -0.00651;
}

/// Table 6: the flexible two-link robot (Example 3), links 1 and 2.
pub mod table6 {
    /// Density [kg/m³].
    pub const RHO: [f64; 2] = [2700.0, 2700.0];
    /// Young's modulus [Pa].
    pub const E: [f64; 2] = [70e9, 70e9];
    /// Length [m].
    pub const L: [f64; 2] = [0.463, 0.489];
    /// Width [m].
    pub const W: [f64; 2] = [0.152, 0.0762];
    /// Thickness [m].
    pub const H: [f64; 2] = [4.76e-3, 1.59e-3];
}

/// Appendix B: the printed mass-matrix coefficients of B-5..B-20 at zero deflection, as
/// (constant, coefficient of cos θ2) for x = [θ1, q1¹, θ2, q2¹] (row, column, 0-based), and
/// the stiffness terms of B-22 and B-24 (N = ... − K q).
pub mod appendix_b {
    pub const M: [((usize, usize), f64, f64); 10] = [
        ((0, 0), 0.11, 0.04),
        ((1, 0), -0.26, -0.05),
        ((2, 0), -0.01, 0.02),
        ((3, 0), -0.03, -0.04),
        ((1, 1), 0.67, 0.0),
        ((2, 1), 0.0, -0.05),
        ((3, 1), 0.0, 0.11),
        ((2, 2), 0.01, 0.0),
        ((3, 2), -0.03, 0.0),
        ((3, 3), 0.07, 0.0),
    ];
    /// Modal stiffness of link 1 and link 2 as printed (B-22: −1271 q1¹, B-24: −20.2 q2¹).
    pub const K: [f64; 2] = [1271.0, 20.2];
}
