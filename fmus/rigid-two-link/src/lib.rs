//! The planar two-link rigid arm of SAND97-0522's FDI example (inputs: joint torques; outputs:
//! the true joint angles and rates, which the JointSensors FMU measures). Equations of motion in
//! `arm_dynamics::rigid_two_link`; the report gives no arm data, see there for the defaults.

use arm_dynamics::rigid_two_link::{self, Arm};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::{SVector, Vector2};
use ode::Integrator;
use serde::{Deserialize, Serialize};

type State = SVector<f64, 4>;

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RigidTwoLink {
    pub arm: Arm,
    pub q0: [f64; 2],
    pub v0: [f64; 2],
    pub rtol: f64,
    pub tau: [f64; 2],
    state: State,
    solver: Integrator,
    pub q: [f64; 2],
    pub v: [f64; 2],
    pub energy: f64,
}

impl Model for RigidTwoLink {
    const NAME: &'static str = "RigidTwoLink";
    const DESCRIPTION: &'static str = "Planar two-link rigid arm, joint torques in, joint angles and rates out (SAND97-0522 FDI example)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<RigidTwoLink>;
        let mut vars = V::parameters_of(rigid_two_link::parameters(), "Arm", |m: &mut RigidTwoLink| &mut m.arm);
        vars.extend(V::parameters_of(
            arm_dynamics::initial_state(2, |m: &mut RigidTwoLink, i| &mut m.q0[i], |m, i| &mut m.v0[i]),
            "",
            |m| m,
        ));
        vars.push(V::integrator_tolerance(1e-10, Integrator::RTOL_RANGE, |m| &mut m.rtol));
        for i in 0..2 {
            let n = i + 1;
            vars.push(V::input(format!("tau_{n}"), 0.0, "N.m", format!("Torque at joint {n}"), move |m| &mut m.tau[i]));
        }
        for i in 0..2 {
            let n = i + 1;
            vars.push(V::output(format!("theta_{n}"), "rad", format!("Angle of joint {n} (joint 2 relative to link 1)"), move |m| {
                &mut m.q[i]
            }));
            vars.push(V::output(format!("theta_{n}_dot"), "rad/s", format!("Rate of joint {n}"), move |m| &mut m.v[i]));
        }
        vars.push(V::output("energy", "", "Kinetic plus potential energy [J]", |m| &mut m.energy));
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.arm.check()?;
        self.state = State::new(self.q0[0], self.q0[1], self.v0[0], self.v0[1]);
        self.solver = Integrator::with_rtol(self.rtol)?;
        Ok(())
    }

    fn update_outputs(&mut self) {
        let (q, v) = (Vector2::new(self.state[0], self.state[1]), Vector2::new(self.state[2], self.state[3]));
        (self.q, self.v) = ([q[0], q[1]], [v[0], v[1]]);
        self.energy = self.arm.energy(&q, &v);
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        let (mut solver, mut y) = (self.solver, self.state);
        let tau = Vector2::from(self.tau);
        solver.integrate(
            |_, y| {
                let a = self.arm.acceleration(&Vector2::new(y[0], y[1]), &Vector2::new(y[2], y[3]), &tau);
                State::new(y[2], y[3], a[0], a[1])
            },
            time,
            time + step,
            &mut y,
        )?;
        (self.solver, self.state) = (solver, y);
        Ok(())
    }
}

fmu_abi::export_fmu!(RigidTwoLink);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_motion_without_friction_conserves_energy_also_under_gravity() {
        for g in [0.0, 9.81] {
            let mut m = RigidTwoLink { q0: [0.3, -0.5], v0: [1.0, -2.0], ..RigidTwoLink::new() };
            m.arm.g = g;
            m.initialize().unwrap();
            m.update_outputs();
            let e0 = m.energy;
            for k in 0..3000 {
                m.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            }
            m.update_outputs();
            assert!((m.energy - e0).abs() < 1e-8 * e0.abs().max(1.0), "g = {g}: {e0} -> {}", m.energy);
        }
    }
}
