//! The output feedback sliding mode controller of SAND97-0522 (EQ 4-14), for systems
//! ẍ = N(x, ẋ) + B(x) U, y = C x (EQ 3):
//!
//!   s = W (y − y_r) + (ẏ − ẏ_r)                                              (EQ 4)
//!   U = [C B(x̂)]⁻¹ [−C N(x̂, x̂̇) + ÿ_r − W (ẏ − ẏ_r) − A sat(s/φ)]          (EQ 9, corrected)
//!   x̂ = C* y, x̂̇ = C* ẏ                                                       (EQ 7)
//!
//! Errata followed (ERRATA.md, checked by re-deriving EQ 5): the printed "ẏ_r − W(y − y_r)" in
//! EQ 8/9 is ÿ_r − W(ẏ − ẏ_r); A must be positive for the Lyapunov condition (EQ 13-14), not
//! negative as the text says. φ > 0 replaces sgn(s) by sat(s/φ), the usual boundary layer that
//! stops a sampled loop from chattering; φ = 0 is the pure sign of the report.
//!
//! The law is written once ([`Ofsmc::control`]); the design models (N̂, B̂, C) are data in
//! [`Design`]: the two masses (EQ 18, corrected second row), the one-mode truncation of the
//! beam (Example 2) and the re-derived two-link flexible robot (Example 3). C* is the pseudo-inverse of C (EQ 7) unless `use_pinv` is false, in which
//! case the free `C_star_ij` parameters are used (Tables 5 and 7).

use arm_dynamics::flexible_two_link::{Dynamics, Links};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::{Matrix2, Matrix4, SMatrix, Vector2, Vector4};
use sand97::{appendix_a, table2, table3};
use serde::{Deserialize, Serialize};

/// Largest design: n = 4 coordinates, r = 2 outputs (the two-link robot of Example 3).
pub type CStar = SMatrix<f64, 4, 2>;

fmu_abi::enumeration! {
    /// Which design model the controller cancels.
    pub enum Design: "OfsmcDesign", "The design model (N, B, C of EQ 3) the OFSMC law cancels" {
        /// Example 1: x = [x1, x2], y = x1 (EQ 16-18 with the corrected second row).
        #[default]
        TwoMass = 1 => "two_mass", "Example 1: the two masses (EQ 16-18, corrected)",
        /// Example 2: x = [θ, q1], y = θ, the first mode of EQ 21 (leading 2×2 blocks of A-12..A-15).
        BeamOneMode = 2 => "beam_one_mode", "Example 2: the flexible beam truncated to its first mode (EQ 21)",
        /// Example 3: x = [θ1, q1, θ2, q2], y = [θ1, θ2], the re-derived two-link flexible robot
        /// (`arm_dynamics::flexible_two_link` with Table 6): N = M⁻¹(−c − K x), B = M⁻¹ B_τ.
        TwoLink = 3 => "two_link", "Example 3: the two-link flexible robot re-derived from Table 6",
    }
}

impl Design {
    /// Number of coordinates n and outputs r.
    pub fn size(self) -> (usize, usize) {
        match self {
            Design::TwoMass | Design::BeamOneMode => (2, 1),
            Design::TwoLink => (4, 2),
        }
    }
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Ofsmc {
    pub design: Design,
    pub w: Matrix2<f64>,
    pub a: Matrix2<f64>,
    pub phi: f64,
    pub use_pinv: bool,
    pub c_star: CStar,
    /// Two-mass design model (Table 2).
    pub m1: f64,
    pub m2: f64,
    pub damping: f64,
    pub k_l: f64,
    pub k_nl: f64,
    /// Beam design: if positive, use this C B instead of the model's (B[0] = 4233.8 is the
    /// instantaneous hub gain; 1/J of the rigid body is the consistent choice, see the README).
    pub cb_override: f64,
    /// Two-link design: use the rigid-body joint inertia (the θθ block of M, modes held) for
    /// C B and C N instead of the full M⁻¹, whose flexible part is the instantaneous joint gain.
    pub rigid_cb: bool,
    // Inputs.
    pub y: Vector2<f64>,
    pub y_dot: Vector2<f64>,
    pub y_r: Vector2<f64>,
    pub y_r_dot: Vector2<f64>,
    pub y_r_ddot: Vector2<f64>,
    // Outputs.
    pub u: Vector2<f64>,
    pub s: Vector2<f64>,
    /// The design, checked at initialization (kept in the FMU state like everything else).
    checked: Option<Design>,
    /// The C* in use: the pseudo-inverse of C or the free elements, fixed at initialization.
    c_star_used: CStar,
    /// The two-link design model, prepared at initialization.
    two_link: Option<Dynamics>,
}

/// sat(s/φ), or sgn(s) for φ = 0.
pub fn switching(s: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        (s / phi).clamp(-1.0, 1.0)
    } else if s == 0.0 {
        0.0
    } else {
        s.signum()
    }
}

impl Ofsmc {
    /// C of the design (y = C x), r × n in the top-left of a 2 × 4.
    fn c(design: Design) -> SMatrix<f64, 2, 4> {
        let mut c = SMatrix::<f64, 2, 4>::zeros();
        c[(0, 0)] = 1.0;
        if design == Design::TwoLink {
            c[(1, 2)] = 1.0;
        }
        c
    }

    /// N(x, ẋ) and B(x) of the design model; `mass_bias` is the two-link M(x) and c(x, ẋ).
    fn model(
        &self,
        design: Design,
        x: &Vector4<f64>,
        x_dot: &Vector4<f64>,
        mass_bias: Option<&(Matrix4<f64>, Vector4<f64>)>,
    ) -> (Vector4<f64>, SMatrix<f64, 4, 2>) {
        let mut n = Vector4::zeros();
        let mut b = SMatrix::<f64, 4, 2>::zeros();
        match design {
            Design::TwoMass => {
                let (m1, m2) = (self.m1, self.m2);
                let f = self.k_l * x[1] + self.k_nl * x[1].powi(3) + self.damping * x_dot[1];
                n[0] = -0.5 * (m2 - m1) / (m1 * m2) * f;
                // Erratum: EQ 18 prints half of this row.
                n[1] = -(m1 + m2) / (m1 * m2) * f;
                b[(0, 0)] = 1.0 / (2.0 * m1);
                b[(1, 0)] = 1.0 / m1;
            }
            Design::BeamOneMode => {
                let (k, kc, d) = (appendix_a::K_LIN, appendix_a::K_CENT, appendix_a::D);
                let w2 = x_dot[0] * x_dot[0];
                for i in 0..2 {
                    n[i] = -(0..2).map(|j| (k[i][j] + kc[i][j] * w2) * x[j] + d[i][j] * x_dot[j]).sum::<f64>();
                    b[(i, 0)] = appendix_a::B[i];
                }
            }
            Design::TwoLink => {
                if let (Some(d), Some((m, bias))) = (&self.two_link, mass_bias) {
                    // ẍ = M⁻¹(B_τ τ − c − K x): N is the τ = 0 part, B the rest.
                    if let Some(inverse) = m.try_inverse() {
                        n = inverse * d.force(x, x_dot, bias, [0.0, 0.0]);
                        b.set_column(0, &inverse.column(0));
                        b.set_column(1, &inverse.column(2));
                    }
                }
            }
        }
        (n, b)
    }

    /// The law of EQ 4 and EQ 9 (corrected) for the current inputs: (U, s).
    pub fn control(&self, design: Design) -> (Vector2<f64>, Vector2<f64>) {
        let (_, r) = design.size();
        let c = Self::c(design);
        let x_hat = self.c_star_used * self.y;
        let x_hat_dot = self.c_star_used * self.y_dot;
        let mass_bias = match design {
            Design::TwoLink => self.two_link.as_ref().map(|d| d.mass_and_bias(&x_hat, &x_hat_dot)),
            _ => None,
        };
        let (n, b) = self.model(design, &x_hat, &x_hat_dot, mass_bias.as_ref());
        let e_dot = self.y_dot - self.y_r_dot;
        let s = self.w * (self.y - self.y_r) + e_dot;
        let (mut cb, cn) = match (design, &mass_bias) {
            (Design::TwoLink, Some((m, bias))) if self.rigid_cb => {
                // Joint space with the modes held: M_θθ θ̈ = τ − c_θ.
                let joint = Matrix2::new(m[(0, 0)], m[(0, 2)], m[(2, 0)], m[(2, 2)]);
                let inverse = joint.try_inverse().unwrap_or_else(Matrix2::identity);
                (inverse, inverse * -Vector2::new(bias[0], bias[2]))
            }
            _ => (c * b, c * n),
        };
        let mut rhs = -cn + self.y_r_ddot - self.w * e_dot;
        let mut sat = Vector2::zeros();
        for i in 0..r {
            sat[i] = switching(s[i], self.phi);
        }
        rhs -= self.a * sat;
        if design == Design::BeamOneMode && self.cb_override > 0.0 {
            cb[(0, 0)] = self.cb_override;
        }
        // Unused channels: identity in C B, zero command.
        for i in r..2 {
            cb[(i, i)] = 1.0;
            rhs[i] = 0.0;
        }
        let u = cb.try_inverse().map(|inv| inv * rhs).unwrap_or_else(Vector2::zeros);
        let mut s_out = s;
        for i in r..2 {
            s_out[i] = 0.0;
        }
        (u, s_out)
    }
}

impl Model for Ofsmc {
    const NAME: &'static str = "Ofsmc";
    const DESCRIPTION: &'static str = "Output feedback sliding mode controller (SAND97-0522 EQ 4-14, corrected EQ 9)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<Ofsmc>;
        let mut vars =
            vec![V::enumeration_parameter("design", Design::TwoMass, "The design model the law cancels (Examples 1, 2, 3)", |m| {
                &mut m.design
            })];
        for (name, diagonal, what, field) in [
            ("W", table3::W, "sliding-surface matrix of EQ 4 [1/s]", (|m: &mut Ofsmc| &mut m.w) as fn(&mut Ofsmc) -> &mut Matrix2<f64>),
            ("A", table3::A, "reaching matrix of EQ 9, positive for stability (errata) [1/s]", |m: &mut Ofsmc| &mut m.a),
        ] {
            for i in 0..2 {
                for j in 0..2 {
                    let (r, c) = (i + 1, j + 1);
                    let start = if i == j { diagonal } else { 0.0 };
                    vars.push(
                        V::parameter(format!("{name}_{r}{c}"), start, "", format!("{name} row {r}, column {c}: {what}"), move |m| {
                            &mut field(m)[(i, j)]
                        })
                        .within((-1e4, 1e4))
                        .tunable(),
                    );
                }
            }
        }
        vars.push(
            V::parameter("phi", 0.0, "", "Boundary-layer width: sat(s/phi) replaces sgn(s); 0 is the pure sign", |m| &mut m.phi)
                .within((0.0, 1e3))
                .tunable(),
        );
        vars.push(V::boolean_parameter("use_pinv", true, "C* is the pseudo-inverse of C (EQ 7); false: the C_star parameters", |m| {
            &mut m.use_pinv
        }));
        for i in 0..4 {
            for j in 0..2 {
                let (r, c) = (i + 1, j + 1);
                vars.push(
                    V::parameter(
                        format!("C_star_{r}{c}"),
                        0.0,
                        "",
                        format!("C* row {r}, column {c}: x_hat_{r} gets C*_{r}{c} y_{c} (EQ 7, Tables 5 and 7)"),
                        move |m| &mut m.c_star[(i, j)],
                    )
                    .within((-1e3, 1e3)),
                );
            }
        }
        vars.extend([
            V::parameter("m1", table2::M1, "kg", "Two-mass design: mass 1 (Table 2)", |m| &mut m.m1).within((1e-3, 1e4)),
            V::parameter("m2", table2::M2, "kg", "Two-mass design: mass 2 (Table 2)", |m| &mut m.m2).within((1e-3, 1e4)),
            V::parameter("C", table2::C, "kg/s", "Two-mass design: damping (Table 2)", |m| &mut m.damping).within((0.0, 1e4)),
            V::parameter("K_l", table2::K_L, "N/m", "Two-mass design: linear spring (Table 2)", |m| &mut m.k_l).within((0.0, 1e6)),
            V::parameter("K_nl", table2::K_NL, "N/m3", "Two-mass design: cubic spring (Table 2)", |m| &mut m.k_nl).within((0.0, 1e8)),
            V::parameter("cb_override", 0.0, "", "Beam design: C B used instead of the model's B[1] when positive", |m| &mut m.cb_override)
                .within((0.0, 1e6)),
            V::boolean_parameter("rigid_cb", false, "Two-link design: C B and C N from the rigid-body joint inertia (modes held)", |m| {
                &mut m.rigid_cb
            }),
        ]);
        let mut inputs: Vec<&'static str> = Vec::new();
        for (i, names) in [["y_1", "y_1_dot", "y_r_1", "y_r_1_dot", "y_r_1_ddot"], ["y_2", "y_2_dot", "y_r_2", "y_r_2_dot", "y_r_2_ddot"]]
            .into_iter()
            .enumerate()
        {
            let n = i + 1;
            vars.extend([
                V::input(names[0], 0.0, "", format!("Measured output y_{n}"), move |m| &mut m.y[i]),
                V::input(names[1], 0.0, "", format!("Rate of y_{n}"), move |m| &mut m.y_dot[i]),
                V::input(names[2], 0.0, "", format!("Reference y_r_{n}"), move |m| &mut m.y_r[i]),
                V::input(names[3], 0.0, "", format!("Rate of the reference y_r_{n}"), move |m| &mut m.y_r_dot[i]),
                V::input(names[4], 0.0, "", format!("Acceleration of the reference y_r_{n}"), move |m| &mut m.y_r_ddot[i]),
            ]);
            inputs.extend(names);
        }
        for i in 0..2 {
            let n = i + 1;
            vars.push(V::output(format!("u_{n}"), "", format!("Actuator command U_{n} (EQ 9)"), move |m| &mut m.u[i]).depends_on(&inputs));
            vars.push(V::output(format!("s_{n}"), "", format!("Sliding variable s_{n} (EQ 4)"), move |m| &mut m.s[i]).depends_on(&inputs));
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        let design = self.design;
        if !(self.phi >= 0.0) {
            return Err(format!("phi = {} must not be negative", self.phi));
        }
        if design == Design::TwoMass && !(self.m1 > 0.0 && self.m2 > 0.0) {
            return Err(format!("m1 = {} and m2 = {} must be positive", self.m1, self.m2));
        }
        self.two_link = match design {
            Design::TwoLink => Some(Dynamics::new(Links::default())?),
            _ => None,
        };
        self.c_star_used = if self.use_pinv { Self::c(design).pseudo_inverse(1e-12).unwrap_or_default() } else { self.c_star };
        self.checked = Some(design);
        Ok(())
    }

    fn update_outputs(&mut self) {
        if let Some(design) = self.checked {
            (self.u, self.s) = self.control(design);
        }
    }
}

fmu_abi::export_fmu!(Ofsmc);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_mass_law_is_eq_9_with_the_corrected_terms() {
        let mut c = Ofsmc { phi: 0.1, ..Ofsmc::new() };
        c.initialize().unwrap();
        (c.y[0], c.y_dot[0], c.y_r[0], c.y_r_dot[0], c.y_r_ddot[0]) = (0.2, 0.3, 1.0, 0.1, 0.05);
        let (u, s) = c.control(Design::TwoMass);
        let (w, a) = (table3::W, table3::A);
        let s_expected = w * (0.2 - 1.0) + (0.3 - 0.1);
        // x̂ = [y, 0]: the spring force estimate is zero (EQ 19), so U = 2 m1 (ÿ_r − W ė − A sat).
        let u_expected = 2.0 * 1.0 * (0.05 - w * 0.2 - a * (s_expected / 0.1).clamp(-1.0, 1.0));
        assert!((s[0] - s_expected).abs() < 1e-15);
        assert!((u[0] - u_expected).abs() < 1e-12, "{} vs {u_expected}", u[0]);
        assert_eq!((u[1], s[1]), (0.0, 0.0));
    }

    #[test]
    fn free_c_star_feeds_the_beam_model() {
        let mut c = Ofsmc { design: Design::BeamOneMode, use_pinv: false, ..Ofsmc::new() };
        c.c_star[(0, 0)] = 0.694;
        c.c_star[(1, 0)] = -0.00651;
        c.initialize().unwrap();
        c.y[0] = 0.5;
        let (u, _) = c.control(Design::BeamOneMode);
        // ÿ_r = 0, ẏ = 0, s = W(y - 0): U = [−C N(x̂) − A sgn(s)] / B[0] with x̂ = C* y.
        let k = appendix_a::K_LIN;
        let cn = -(k[0][0] * 0.694 * 0.5 + k[0][1] * -0.00651 * 0.5);
        let expected = (-cn - table3::A) / appendix_a::B[0];
        assert!((u[0] - expected).abs() < 1e-12, "{} vs {expected}", u[0]);
    }

    #[test]
    fn switching_is_sign_or_saturation() {
        assert_eq!((switching(-2.0, 0.0), switching(0.0, 0.0), switching(0.3, 0.0)), (-1.0, 0.0, 1.0));
        assert_eq!((switching(0.05, 0.1), switching(-5.0, 0.1)), (0.5, -1.0));
    }

    #[test]
    fn on_its_design_model_the_two_link_law_imposes_the_sliding_dynamics() {
        // With the links undeformed the estimate x_hat = C* y is exact, so the robot, driven by
        // U, must move its joints as EQ 9 intends: y'' = y_r'' - W (y' - y_r') - A sat(s/phi).
        // The robot's acceleration comes from Dynamics::acceleration (a Cholesky solve of
        // M x'' = B tau - c - K x), not from the C B product the law inverts.
        let mut c = Ofsmc { design: Design::TwoLink, phi: 1.0, ..Ofsmc::new() };
        c.w = Matrix2::new(3.0, 0.5, 0.0, 2.0);
        c.a = Matrix2::new(1.5, 0.0, 0.2, 0.7);
        c.initialize().unwrap();
        (c.y, c.y_dot, c.y_r, c.y_r_dot, c.y_r_ddot) =
            (Vector2::new(0.1, -0.2), Vector2::new(0.4, -0.3), Vector2::new(0.3, 0.1), Vector2::new(0.2, 0.0), Vector2::new(0.5, -1.0));
        let (u, s) = c.control(Design::TwoLink);
        let robot = Dynamics::new(Links::default()).unwrap();
        let x = Vector4::new(c.y[0], 0.0, c.y[1], 0.0);
        let v = Vector4::new(c.y_dot[0], 0.0, c.y_dot[1], 0.0);
        let a = robot.acceleration(&x, &v, [u[0], u[1]]).unwrap();
        let e_dot = c.y_dot - c.y_r_dot;
        let sat = Vector2::new(switching(s[0], 1.0), switching(s[1], 1.0));
        let intended = c.y_r_ddot - c.w * e_dot - c.a * sat;
        assert!((Vector2::new(a[0], a[2]) - intended).norm() < 1e-9, "{a} vs {intended}");
        assert!(s[0] == 3.0 * (0.1 - 0.3) + 0.5 * (-0.2 - 0.1) + (0.4 - 0.2), "EQ 4 with a full W");
    }
}
