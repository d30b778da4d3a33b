//! The slewing flexible link of Example 2 (SAND97-0522, EQ 21, Appendix A, Tables 4-5):
//!
//!   ẍ = −(K_lin + K_cent θ̇²) x − D ẋ + B τ,   x = [θ, q1, q2, q3],
//!
//! a hub angle θ and three clamped-free quadratic-mode coordinates, with centrifugal
//! stiffening K_cent θ̇². The defaults are the printed matrices A-12..A-15; every entry is a
//! parameter. What the printed matrices imply (checked in this crate's tests and README):
//! - the first flexible mode of K_lin is 4.375 Hz (the text says 4.5 Hz), then 14.22 and
//!   46.19 Hz;
//! - they do not follow from Table 4: they imply a hub inertia of about 0.165 kg·m² (1.5 × the
//!   ρwhL³/3 = 0.110 of the bare link), modal masses of about 0.16 instead of 1, and about 2 %
//!   modal damping rather than the stated 0.2 %.
//!
//! `tip_deflection` = Σ c_i φ_i(L) q_i with the corrected, A-11-normalised mode shapes of
//! [`modes`] and amplitudes c_i derived from the matrices in use ([`sand97::rebuild::implied`]):
//! the printed matrices are of a beam 1.5 × as heavy as Table 4's whose q_i are 0.327 × A-11's,
//! so c_i = 0.327; `tip_normalisation = unit_modal_mass` takes A-11 as written (c_i = 1).
//! `matrices = table4` replaces the printed matrices by Appendix A rebuilt from Table 4.

pub use sand97::modes;
use sand97::rebuild::{self, Link};

fmu_abi::enumeration! {
    /// Where EQ 21's matrices come from.
    pub enum Matrices: "BeamMatrices", "Where the matrices of EQ 21 come from" {
        /// A-12..A-15 as printed (or as the K_lin_ij ... parameters set them).
        #[default]
        Printed = 1 => "printed", "A-12..A-15 as printed, or as the K_lin, K_cent, D and B parameters set them",
        /// Appendix A rebuilt from Table 4's rho, E, w, h, L and zeta (`sand97::rebuild`).
        Table4 = 2 => "table4", "Appendix A rebuilt from Table 4 (rho, E, w, h, L, zeta) and the clamped-free modes",
    }
}

fmu_abi::enumeration! {
    /// How a modal coordinate becomes a tip deflection.
    pub enum TipNormalisation: "TipNormalisation", "How the modal coordinates scale the tip deflection" {
        /// c_i from the matrices in use: the mass matrix they imply (0.327 for the printed ones).
        #[default]
        FromMatrices = 1 => "from_matrices", "mode amplitudes derived from the mass matrix the matrices in use imply",
        /// A-11 as written: unit modal mass on Table 4's link (c_i = 1).
        UnitModalMass = 2 => "unit_modal_mass", "A-11 as written: unit modal mass on Table 4's link",
    }
}

use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::{Matrix4, SVector, Vector4};
use ode::Integrator;
use serde::{Deserialize, Serialize};

pub use sand97::appendix_a::{B, D, K_CENT, K_LIN};
use sand97::table4;

type State = SVector<f64, 8>;

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct FlexibleBeam {
    pub k_lin: Matrix4<f64>,
    pub k_cent: Matrix4<f64>,
    pub d: Matrix4<f64>,
    pub b: Vector4<f64>,
    /// Table 4: density [kg/m³], Young's modulus [Pa], width [m], thickness [m], length [m]
    /// (the mode shapes and the rebuild), and the modal damping ratio.
    pub rho: f64,
    pub e: f64,
    pub width: f64,
    pub thickness: f64,
    pub length: f64,
    pub zeta: f64,
    pub matrices: Matrices,
    pub tip_normalisation: TipNormalisation,
    /// Initial [θ, q1, q2, q3] and their rates.
    pub x0: Vector4<f64>,
    pub x_dot0: Vector4<f64>,
    pub rtol: f64,
    pub tau: f64,
    state: State,
    solver: Integrator,
    phi_tip: [f64; 3],
    pub x: Vector4<f64>,
    pub x_dot: Vector4<f64>,
    pub tip_deflection: f64,
    pub tip_deflection_rate: f64,
}

impl FlexibleBeam {
    /// EQ 21 as a first-order system in [x, ẋ].
    pub fn derivative(&self, y: &State, tau: f64) -> State {
        let x = y.fixed_rows::<4>(0);
        let v = y.fixed_rows::<4>(4);
        let theta_dot = v[0];
        let a = -(self.k_lin + self.k_cent * (theta_dot * theta_dot)) * x - self.d * v + self.b * tau;
        let mut dy = State::zeros();
        dy.fixed_rows_mut::<4>(0).copy_from(&v);
        dy.fixed_rows_mut::<4>(4).copy_from(&a);
        dy
    }
}

const COORDINATES: [&str; 4] = ["theta", "q1", "q2", "q3"];

/// One parameter per entry of a 4×4 matrix, named `<name>_<row><column>` (1-based), starting
/// at the printed matrix `start`, each within `range(row, column)`.
fn matrix_parameters(
    name: &'static str,
    start: [[f64; 4]; 4],
    unit: &'static str,
    what: &'static str,
    range: impl Fn(usize, usize) -> (f64, f64),
    matrix: fn(&mut FlexibleBeam) -> &mut Matrix4<f64>,
) -> Vec<Variable<FlexibleBeam>> {
    let entries = (0..4).flat_map(|i| (0..4).map(move |j| (i, j)));
    entries
        .map(|(i, j)| {
            let (r, c) = (i + 1, j + 1);
            Variable::parameter(format!("{name}_{r}{c}"), start[i][j], unit, format!("{name} row {r}, column {c}: {what}"), move |m| {
                &mut matrix(m)[(i, j)]
            })
            .within(range(i, j))
        })
        .collect()
}

/// The printed K_lin and B, for the ranges of their entries.
fn printed() -> (Matrix4<f64>, Vector4<f64>) {
    (Matrix4::from_fn(|i, j| K_LIN[i][j]), Vector4::from_column_slice(&B))
}

impl Model for FlexibleBeam {
    const NAME: &'static str = "FlexibleBeam";
    const DESCRIPTION: &'static str =
        "Slewing flexible link with quadratic modes and centrifugal stiffening (SAND97-0522 Example 2, EQ 21, Appendix A)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<FlexibleBeam>;
        let mut vars = Vec::new();
        // K_lin and B imply the mass matrix the tip's normalisation takes: each entry
        // within the range where, the others printed, that matrix stays positive
        // (`rebuild::implied_range`; only 0.1 % for some, as printed they are near its edge).
        // K_cent and D do not enter it: within about 20 times their largest printed entry.
        // Entries changed together are checked at initialization, and can still make the
        // model unstable together, which the master's finite check stops.
        let (k, b) = printed();
        let implied = move |entry| rebuild::implied_range(&k, &b, entry, 1e7);
        vars.extend(matrix_parameters(
            "K_lin",
            K_LIN,
            "1/s2",
            "mass-normalised linear stiffness (EQ 21, A-12)",
            move |i, j| implied(rebuild::Entry::KLin(i, j)),
            |m| &mut m.k_lin,
        ));
        vars.extend(matrix_parameters(
            "K_cent",
            K_CENT,
            "",
            "centrifugal stiffening per theta_dot^2 (EQ 21, A-13)",
            |_, _| (-1e4, 1e4),
            |m| &mut m.k_cent,
        ));
        vars.extend(matrix_parameters("D", D, "1/s", "mass-normalised material damping (EQ 21, A-14)", |_, _| (-1e3, 1e3), |m| &mut m.d));
        for i in 0..4 {
            vars.push(
                V::parameter(
                    format!("B_{}", i + 1),
                    B[i],
                    "",
                    format!("B row {}: acceleration of {} per unit hub torque (EQ 21, A-15)", i + 1, COORDINATES[i]),
                    move |m| &mut m.b[i],
                )
                .within(rebuild::implied_range(&k, &b, rebuild::Entry::B(i), 1e5)),
            );
        }
        vars.extend([
            V::parameter("rho", table4::RHO, "kg/m3", "Density of the link (Table 4), for the mode shapes", |m| &mut m.rho)
                .within((1.0, 1e5)),
            V::parameter("E", table4::E, "Pa", "Young's modulus of the link (Table 4), for the rebuild", |m| &mut m.e).within((1e3, 1e13)),
            V::parameter("w", table4::W, "m", "Width of the link (Table 4)", |m| &mut m.width).within((1e-4, 10.0)),
            V::parameter("h", table4::H, "m", "Thickness of the link (Table 4)", |m| &mut m.thickness).within((1e-5, 1.0)),
            V::parameter("L", table4::L, "m", "Length of the link (Table 4)", |m| &mut m.length).within((1e-2, 100.0)),
            V::parameter("zeta", 0.002, "", "Modal damping ratio of the rebuild (the report's 0.2 %)", |m| &mut m.zeta).within((0.0, 1.0)),
        ]);
        vars.push(V::enumeration_parameter("matrices", Matrices::Printed, "Where the matrices of EQ 21 come from", |m| &mut m.matrices));
        vars.push(V::enumeration_parameter(
            "tip_normalisation",
            TipNormalisation::FromMatrices,
            "How the modal coordinates scale the tip deflection",
            |m| &mut m.tip_normalisation,
        ));
        for i in 0..4 {
            // EQ 21's quadratic modes hold for small deflections: from 0.1 (11 cm at the tip) for
            // mode 1 to 0.003 for mode 3, each stays finite over a second; beyond, the
            // coupling terms blow up within tenths of a second.
            let (name, unit, bound) = if i == 0 { ("theta", "rad", 100.0) } else { (COORDINATES[i], "", [0.1, 0.01, 0.003][i - 1]) };
            vars.push(
                V::parameter(format!("{name}_0"), 0.0, unit, format!("Initial value of {name}"), move |m| &mut m.x0[i])
                    .within((-bound, bound)),
            );
        }
        for i in 0..4 {
            let (name, unit, bound) = if i == 0 { ("theta", "rad/s", 100.0) } else { (COORDINATES[i], "1/s", [3.0, 1.0, 0.5][i - 1]) };
            vars.push(
                V::parameter(format!("{name}_dot_0"), 0.0, unit, format!("Initial rate of {name}"), move |m| &mut m.x_dot0[i])
                    .within((-bound, bound)),
            );
        }
        vars.push(V::integrator_tolerance(1e-10, Integrator::RTOL_RANGE, |m| &mut m.rtol));
        vars.push(V::input("tau", 0.0, "N.m", "Hub torque (EQ 21), held over each communication step", |m| &mut m.tau));
        vars.push(V::output("theta", "rad", "Hub angle", |m| &mut m.x[0]));
        vars.push(V::output("theta_dot", "rad/s", "Hub angular rate", |m| &mut m.x_dot[0]));
        for i in 1..4 {
            vars.push(V::output(COORDINATES[i], "", format!("Modal coordinate of flexible mode {i} (A-1)"), move |m| &mut m.x[i]));
        }
        for i in 1..4 {
            vars.push(V::output(format!("q{i}_dot"), "1/s", format!("Rate of modal coordinate q{i}"), move |m| &mut m.x_dot[i]));
        }
        vars.push(V::output(
            "tip_deflection",
            "m",
            "Tip deflection from the rotating frame, sum of c_i phi_i(L) q_i (corrected A-10; c_i per tip_normalisation)",
            |m| &mut m.tip_deflection,
        ));
        vars.push(V::output("tip_deflection_rate", "m/s", "Rate of the tip deflection", |m| &mut m.tip_deflection_rate));
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        let link = Link { rho: self.rho, e: self.e, w: self.width, h: self.thickness, l: self.length };
        if !(link.m_o() > 0.0 && self.length > 0.0) {
            return Err(format!("rho, w, h and L must be positive (rho w h = {} kg/m, L = {} m)", link.m_o(), self.length));
        }
        if self.matrices == Matrices::Table4 {
            let m = link.rebuild(self.zeta)?;
            (self.k_lin, self.k_cent, self.d, self.b) = (m.k_lin, m.k_cent, m.d, m.b);
        }
        let amplitudes = match self.tip_normalisation {
            TipNormalisation::FromMatrices => rebuild::implied(&self.k_lin, &self.b, &link)?.amplitudes,
            TipNormalisation::UnitModalMass => nalgebra::Vector3::repeat(1.0),
        };
        for i in 0..3 {
            self.phi_tip[i] = amplitudes[i] * modes::tip_value(i + 1, link.m_o(), self.length);
        }
        self.state.fixed_rows_mut::<4>(0).copy_from(&self.x0);
        self.state.fixed_rows_mut::<4>(4).copy_from(&self.x_dot0);
        self.solver = Integrator::with_rtol(self.rtol)?;
        Ok(())
    }

    fn update_outputs(&mut self) {
        self.x = self.state.fixed_rows::<4>(0).into_owned();
        self.x_dot = self.state.fixed_rows::<4>(4).into_owned();
        self.tip_deflection = (0..3).map(|i| self.phi_tip[i] * self.x[i + 1]).sum();
        self.tip_deflection_rate = (0..3).map(|i| self.phi_tip[i] * self.x_dot[i + 1]).sum();
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        let (mut solver, mut y) = (self.solver, self.state);
        solver.integrate(|_, y| self.derivative(y, self.tau), time, time + step, &mut y)?;
        (self.solver, self.state) = (solver, y);
        Ok(())
    }
}

fmu_abi::export_fmu!(FlexibleBeam);

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;

    /// Flexible-mode frequencies [Hz] of the linearisation about rest: sqrt of K_lin's eigenvalues.
    fn frequencies(k: &Matrix4<f64>) -> Vec<f64> {
        let mut f: Vec<f64> = k.complex_eigenvalues().iter().map(|l| l.re.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
        f.sort_by(|a, b| a.partial_cmp(b).unwrap());
        f
    }

    #[test]
    fn printed_k_lin_has_a_rigid_mode_and_a_first_flexible_mode_of_4_38_hz() {
        let f = frequencies(&FlexibleBeam::new().k_lin);
        assert!(f[0].abs() < 1e-6, "rigid-body mode: {f:?}");
        // The text says 4.5 Hz; the printed matrix gives 4.375 Hz.
        assert!((f[1] - 4.3753).abs() < 1e-3, "{f:?}");
        assert!((f[2] - 14.2248).abs() < 1e-3, "{f:?}");
        assert!((f[3] - 46.1882).abs() < 1e-3, "{f:?}");
    }

    #[test]
    fn printed_matrices_imply_a_hub_inertia_of_0_165_and_modal_masses_of_0_16() {
        // K_lin = M⁻¹ K_s and B = M⁻¹ e1 with K_s diagonal, so column j of M⁻¹ is
        // K_lin[:, j] / k_j with k_j = K_lin[0, j] / B[j]; then M = (M⁻¹)⁻¹.
        let beam = FlexibleBeam::new();
        let mut m_inv = Matrix4::zeros();
        m_inv.set_column(0, &beam.b);
        for j in 1..4 {
            let k_j = beam.k_lin[(0, j)] / beam.b[j];
            m_inv.set_column(j, &(beam.k_lin.column(j) / k_j));
        }
        let m = ((m_inv + m_inv.transpose()) * 0.5).try_inverse().unwrap();
        let bare_link = 2700.0 * 0.0762 * 0.0016 / 3.0;
        assert!((m[(0, 0)] - 0.1648).abs() < 2e-3, "hub inertia {}", m[(0, 0)]);
        assert!((m[(0, 0)] / bare_link - 1.5).abs() < 0.02);
        for i in 1..4 {
            assert!((m[(i, i)] - 0.16).abs() < 0.005, "modal mass {i}: {}", m[(i, i)]);
        }
    }

    #[test]
    fn derivative_is_eq_21() {
        let mut beam = FlexibleBeam::new();
        beam.initialize().unwrap();
        let y = State::from_column_slice(&[0.1, 1e-3, -2e-4, 5e-5, 0.7, 0.01, 0.0, 0.0]);
        let dy = beam.derivative(&y, 0.1);
        let x = Vector4::new(0.1, 1e-3, -2e-4, 5e-5);
        let v = Vector4::new(0.7, 0.01, 0.0, 0.0);
        let expected = -(beam.k_lin + beam.k_cent * 0.49) * x - beam.d * v + beam.b * 0.1;
        assert!((dy.fixed_rows::<4>(4) - expected).norm() < 1e-9);
        assert_eq!(dy.fixed_rows::<4>(0), v);
    }
}
