//! The two-link flexible robot of SAND97-0522 (Example 3, Appendix B, Table 6) as an FMU:
//! x = [θ1, q1, θ2, q2] (EQ 23), inputs τ1, τ2. The equations of motion are re-derived from
//! Table 6 in `arm_dynamics::flexible_two_link` (the printed B-5..B-27 cannot be simulated:
//! their mass matrix is indefinite); this crate integrates them. See README.md for the
//! comparison with the printed coefficients.

use arm_dynamics::flexible_two_link::{Dynamics, Links};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::{SVector, Vector4};
use ode::Integrator;
use serde::{Deserialize, Serialize};

type State = SVector<f64, 8>;

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct FlexibleTwoLink {
    pub links: Links,
    pub x0: [f64; 4],
    pub v0: [f64; 4],
    pub rtol: f64,
    pub tau: [f64; 2],
    dynamics: Option<Dynamics>,
    state: State,
    solver: Integrator,
    pub x: Vector4<f64>,
    pub v: Vector4<f64>,
    pub elbow_deflection: f64,
    pub tip_deflection: f64,
    pub energy: f64,
}

const COORDINATES: [&str; 4] = ["theta_1", "q1", "theta_2", "q2"];

impl Model for FlexibleTwoLink {
    const NAME: &'static str = "FlexibleTwoLink";
    const DESCRIPTION: &'static str =
        "Two-link flexible robot, one clamped-free mode per link, re-derived from Table 6 (SAND97-0522 Example 3, Appendix B)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<FlexibleTwoLink>;
        let mut vars = Vec::new();
        let d = Links::default();
        for i in 0..2 {
            let n = i + 1;
            vars.extend([
                V::parameter(format!("rho_{n}"), d.rho[i], "kg/m3", format!("Density of link {n} (Table 6)"), move |m| &mut m.links.rho[i])
                    .within((1.0, 1e5)),
                V::parameter(format!("E_{n}"), d.e[i], "Pa", format!("Young's modulus of link {n} (Table 6)"), move |m| &mut m.links.e[i])
                    .within((1e3, 1e13)),
                V::parameter(format!("L_{n}"), d.l[i], "m", format!("Length of link {n} (Table 6)"), move |m| &mut m.links.l[i])
                    .within((1e-2, 100.0)),
                V::parameter(format!("w_{n}"), d.w[i], "m", format!("Width of link {n} (Table 6)"), move |m| &mut m.links.w[i])
                    .within((1e-4, 10.0)),
                V::parameter(format!("h_{n}"), d.h[i], "m", format!("Thickness of link {n} (Table 6)"), move |m| &mut m.links.h[i])
                    .within((1e-5, 1.0)),
                V::parameter(
                    format!("phi_tip_{n}"),
                    d.phi_tip[i],
                    "",
                    format!("Tip value of link {n}'s mode shape (normalisation; -1.32 fits the printed M)"),
                    move |m| &mut m.links.phi_tip[i],
                )
                .within((-10.0, 10.0)),
                V::parameter(
                    format!("K_{n}"),
                    d.k_override[i],
                    "",
                    format!("Modal stiffness of link {n}; 0: E I int(phi''^2) from Table 6 (printed: 1271, 20.2)"),
                    move |m| &mut m.links.k_override[i],
                )
                .within((0.0, 1e7)),
                V::parameter(format!("d_{n}"), d.damping[i], "", format!("Modal damping of link {n}: force -d q_dot"), move |m| {
                    &mut m.links.damping[i]
                })
                .within((0.0, 1e4)),
            ]);
        }
        for (i, name) in COORDINATES.iter().enumerate() {
            let (unit, bound) = if i % 2 == 0 { ("rad", 100.0) } else { ("", 1.0) };
            vars.push(
                V::parameter(format!("{name}_0"), 0.0, unit, format!("Initial value of {name}"), move |m| &mut m.x0[i])
                    .within((-bound, bound)),
            );
        }
        for (i, name) in COORDINATES.iter().enumerate() {
            let (unit, bound) = if i % 2 == 0 { ("rad/s", 100.0) } else { ("1/s", 1e3) };
            vars.push(
                V::parameter(format!("{name}_dot_0"), 0.0, unit, format!("Initial rate of {name}"), move |m| &mut m.v0[i])
                    .within((-bound, bound)),
            );
        }
        vars.push(V::integrator_tolerance(1e-10, Integrator::RTOL_RANGE, |m| &mut m.rtol));
        vars.push(V::input("tau_1", 0.0, "N.m", "Torque at joint 1", |m| &mut m.tau[0]));
        vars.push(V::input("tau_2", 0.0, "N.m", "Torque at joint 2", |m| &mut m.tau[1]));
        for (i, name) in COORDINATES.iter().enumerate() {
            let (unit, rate_unit, what) = if i % 2 == 0 { ("rad", "rad/s", "Joint angle") } else { ("", "1/s", "Modal coordinate") };
            vars.push(V::output(*name, unit, format!("{what} {name} (EQ 23)"), move |m| &mut m.x[i]));
            vars.push(V::output(format!("{name}_dot"), rate_unit, format!("Rate of {name}"), move |m| &mut m.v[i]));
        }
        vars.push(V::output("elbow_deflection", "m", "Deflection of link 1's tip, phi_1(L_1) q1", |m| &mut m.elbow_deflection));
        vars.push(V::output("tip_deflection", "m", "Deflection of link 2's tip from its axis, phi_2(L_2) q2", |m| &mut m.tip_deflection));
        vars.push(V::output("energy", "", "Kinetic plus elastic energy [J]", |m| &mut m.energy));
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.dynamics = Some(Dynamics::new(self.links.clone())?);
        self.state = State::from_iterator(self.x0.iter().chain(self.v0.iter()).copied());
        self.solver = Integrator::with_rtol(self.rtol)?;
        Ok(())
    }

    fn update_outputs(&mut self) {
        self.x = self.state.fixed_rows::<4>(0).into_owned();
        self.v = self.state.fixed_rows::<4>(4).into_owned();
        if let Some(d) = &self.dynamics {
            self.elbow_deflection = d.elbow_mode() * self.x[1];
            self.tip_deflection = self.links.phi_tip[1] * self.x[3];
            self.energy = d.energy(&self.x, &self.v);
        }
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        let dynamics = self.dynamics.as_ref().ok_or("not initialized")?;
        let (mut solver, mut y) = (self.solver, self.state);
        let mut failure = None;
        let tau = self.tau;
        solver.integrate(
            |_, y| {
                let (x, v) = (y.fixed_rows::<4>(0).into_owned(), y.fixed_rows::<4>(4).into_owned());
                let a = dynamics.acceleration(&x, &v, tau).unwrap_or_else(|e| {
                    failure = Some(e);
                    Vector4::from_element(f64::NAN)
                });
                State::from_iterator(v.iter().chain(a.iter()).copied())
            },
            time,
            time + step,
            &mut y,
        )?;
        if let Some(e) = failure {
            return Err(e);
        }
        (self.solver, self.state) = (solver, y);
        Ok(())
    }
}

fmu_abi::export_fmu!(FlexibleTwoLink);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_motion_conserves_energy() {
        let mut m = FlexibleTwoLink { x0: [0.0, 0.01, 0.5, -0.02], v0: [1.0, 0.0, -2.0, 0.5], ..FlexibleTwoLink::new() };
        m.initialize().unwrap();
        m.update_outputs();
        let e0 = m.energy;
        for k in 0..2000 {
            m.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        m.update_outputs();
        assert!(e0 > 0.1);
        assert!((m.energy - e0).abs() < 1e-7 * e0, "{e0} -> {}", m.energy);
    }
}
