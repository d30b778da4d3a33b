//! Two masses joined by a hardening spring and a damper, pushed by a force on the first
//! (SAND97-0522, Example 1, EQ 15-18, Table 2).
//!
//! The state is integrated in the masses' own coordinates z1, z2 from Newton's laws:
//!
//!   m1 z1'' = F − F_s − C (z1' − z2'),   m2 z2'' = F_s + C (z1' − z2'),
//!   F_s = K_l x2 + K_nl x2³  (EQ 15),    x2 = z1 − z2  (EQ 17).
//!
//! Erratum: EQ 18's second row is half of what these laws give; the physical form is
//! ẍ2 = F/m1 − (m1 + m2)/(m1 m2)·(K_l x2 + K_nl x2³ + C ẋ2), B = [1/(2 m1); 1/m1]. With the
//! printed row the report's PD loop would be unstable, so this model follows Newton.
//! EQ 16's x1 = (z1 + z2)/2 is the midpoint of the masses (not their centre of mass when
//! m1 ≠ m2); the output keeps the report's definition and its name.

use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::Vector4;
use ode::Integrator;
use sand97::table2;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct TwoMass {
    // Parameters (Table 2) and initial conditions.
    pub m1: f64,
    pub m2: f64,
    pub c: f64,
    pub k_l: f64,
    pub k_nl: f64,
    pub z1_0: f64,
    pub z2_0: f64,
    pub z1_dot_0: f64,
    pub z2_dot_0: f64,
    pub rtol: f64,
    // Input.
    pub force: f64,
    // State [z1, z2, z1', z2'] and its integrator.
    state: Vector4<f64>,
    solver: Integrator,
    // Outputs.
    pub x1: f64,
    pub x1_dot: f64,
    pub x2: f64,
    pub x2_dot: f64,
    pub z1: f64,
    pub z2: f64,
    pub z1_dot: f64,
    pub z2_dot: f64,
}

impl TwoMass {
    /// Time derivative of [z1, z2, z1', z2'] under the force `f`.
    fn derivative(&self, z: &Vector4<f64>, f: f64) -> Vector4<f64> {
        let x2 = z[0] - z[1];
        let x2_dot = z[2] - z[3];
        let coupling = self.k_l * x2 + self.k_nl * x2.powi(3) + self.c * x2_dot;
        Vector4::new(z[2], z[3], (f - coupling) / self.m1, coupling / self.m2)
    }
}

impl Model for TwoMass {
    const NAME: &'static str = "TwoMass";
    const DESCRIPTION: &'static str =
        "Two masses joined by a hardening spring and a damper, force on mass 1 (SAND97-0522 Example 1, EQ 15-18)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<TwoMass>;
        vec![
            V::parameter("m1", table2::M1, "kg", "Mass 1, driven by F (Table 2)", |m| &mut m.m1).within((1e-3, 1e4)),
            V::parameter("m2", table2::M2, "kg", "Mass 2 (Table 2)", |m| &mut m.m2).within((1e-3, 1e4)),
            V::parameter("C", table2::C, "kg/s", "Damping coefficient between the masses (Table 2)", |m| &mut m.c).within((0.0, 1e4)),
            V::parameter("K_l", table2::K_L, "N/m", "Linear spring constant (EQ 15, Table 2)", |m| &mut m.k_l).within((0.0, 1e6)),
            V::parameter("K_nl", table2::K_NL, "N/m3", "Cubic hardening spring constant (EQ 15, Table 2)", |m| &mut m.k_nl)
                .within((0.0, 1e8)),
            V::parameter("z1_0", 0.0, "m", "Initial position of mass 1", |m| &mut m.z1_0).within((-10.0, 10.0)),
            V::parameter("z2_0", 0.0, "m", "Initial position of mass 2", |m| &mut m.z2_0).within((-10.0, 10.0)),
            V::parameter("z1_dot_0", 0.0, "m/s", "Initial velocity of mass 1", |m| &mut m.z1_dot_0).within((-100.0, 100.0)),
            V::parameter("z2_dot_0", 0.0, "m/s", "Initial velocity of mass 2 (the report's disturbance case)", |m| &mut m.z2_dot_0)
                .within((-100.0, 100.0)),
            V::integrator_tolerance(1e-10, Integrator::RTOL_RANGE, |m| &mut m.rtol),
            V::input("F", 0.0, "N", "Force on mass 1 (EQ 15), held over each communication step", |m| &mut m.force),
            V::output("x1", "m", "Midpoint (z1 + z2)/2, the report's 'centre of mass' (EQ 16)", |m| &mut m.x1),
            V::output("x1_dot", "m/s", "Rate of x1", |m| &mut m.x1_dot),
            V::output("x2", "m", "Relative motion z1 - z2 (EQ 17)", |m| &mut m.x2),
            V::output("x2_dot", "m/s", "Rate of x2", |m| &mut m.x2_dot),
            V::output("z1", "m", "Position of mass 1", |m| &mut m.z1),
            V::output("z2", "m", "Position of mass 2", |m| &mut m.z2),
            V::output("z1_dot", "m/s", "Velocity of mass 1", |m| &mut m.z1_dot),
            V::output("z2_dot", "m/s", "Velocity of mass 2", |m| &mut m.z2_dot),
        ]
    }

    fn initialize(&mut self) -> Result<(), String> {
        for (name, value) in [("m1", self.m1), ("m2", self.m2)] {
            if !(value > 0.0) {
                return Err(format!("{name} = {value} kg must be positive"));
            }
        }
        self.state = Vector4::new(self.z1_0, self.z2_0, self.z1_dot_0, self.z2_dot_0);
        self.solver = Integrator::with_rtol(self.rtol)?;
        Ok(())
    }

    fn update_outputs(&mut self) {
        let [z1, z2, v1, v2] = [self.state[0], self.state[1], self.state[2], self.state[3]];
        (self.z1, self.z2, self.z1_dot, self.z2_dot) = (z1, z2, v1, v2);
        self.x1 = 0.5 * (z1 + z2);
        self.x1_dot = 0.5 * (v1 + v2);
        self.x2 = z1 - z2;
        self.x2_dot = v1 - v2;
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        let (mut solver, mut z) = (self.solver, self.state);
        solver.integrate(|_, z| self.derivative(z, self.force), time, time + step, &mut z)?;
        (self.solver, self.state) = (solver, z);
        Ok(())
    }
}

fmu_abi::export_fmu!(TwoMass);
