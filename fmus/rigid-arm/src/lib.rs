//! A planar rigid arm of N links as an FMU (RigidArm2, RigidArm3, ...): joint torques in, joint
//! angles, rates and the tip position out. The equations of motion are
//! `arm_dynamics::planar::PlanarArm` (recursive Newton-Euler); gravity along −y of the plane is
//! an option (g = 0: a horizontal plane, as the report's FDI example assumes). Links are uniform
//! rods by default (`uniform_links`); with it false, each link's centre of mass `lc_i` and
//! inertia `I_i` are parameters.
//!
//! FMI 2.0 has no arrays and a description is fixed, so each joint count is its own FMU with
//! scalar variables `theta_1..theta_N`, built from this one generic crate (`joints-<N>/`).

use arm_dynamics::planar::{PlanarArm, UNIFORM_LINKS};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::{SMatrix, SVector};
use ode::Dopri5;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RigidArm<const N: usize> {
    pub arm: PlanarArm<N>,
    pub uniform_links: bool,
    pub q0: SVector<f64, N>,
    pub v0: SVector<f64, N>,
    pub rtol: f64,
    pub tau: SVector<f64, N>,
    /// The arm in use: `arm`, made uniform if asked, fixed at initialization.
    model: PlanarArm<N>,
    /// Columns θ and θ̇.
    state: SMatrix<f64, N, 2>,
    solver: Dopri5,
    pub q: SVector<f64, N>,
    pub v: SVector<f64, N>,
    pub tip: [f64; 2],
    pub energy: f64,
}

/// Zeros (`[f64; N]: Default` does not exist for a generic N, so it cannot be derived); the
/// table's starts are applied by `Model::new`.
impl<const N: usize> Default for RigidArm<N> {
    fn default() -> Self {
        let zero = SVector::zeros();
        RigidArm {
            arm: PlanarArm::default(),
            uniform_links: true,
            q0: zero,
            v0: zero,
            rtol: 1e-10,
            tau: zero,
            model: PlanarArm::default(),
            state: SMatrix::zeros(),
            solver: Dopri5::default(),
            q: zero,
            v: zero,
            tip: [0.0; 2],
            energy: 0.0,
        }
    }
}

impl<const N: usize> Model for RigidArm<N> {
    const NAME: &'static str = match N {
        2 => "RigidArm2",
        3 => "RigidArm3",
        _ => "RigidArm",
    };
    const DESCRIPTION: &'static str =
        "Planar rigid arm, joint torques in, joint angles, rates and tip position out; gravity in the plane as an option";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V<const N: usize> = Variable<RigidArm<N>>;
        let mut vars = V::parameters_of(PlanarArm::<N>::parameters(), "Arm", |m: &mut Self| &mut m.arm);
        vars.push(V::boolean_parameter("uniform_links", true, UNIFORM_LINKS, |m| &mut m.uniform_links));
        for i in 0..N {
            let n = i + 1;
            vars.push(V::parameter(format!("theta_{n}_0"), 0.0, "rad", format!("Initial angle of joint {n}"), move |m| &mut m.q0[i]));
            vars.push(V::parameter(format!("theta_{n}_dot_0"), 0.0, "rad/s", format!("Initial rate of joint {n}"), move |m| &mut m.v0[i]));
        }
        vars.push(V::parameter("rtol", 1e-10, "", "Relative tolerance of the internal Dormand-Prince integrator", |m| &mut m.rtol));
        for i in 0..N {
            vars.push(V::input(format!("tau_{}", i + 1), 0.0, "N.m", format!("Torque at joint {}", i + 1), move |m| &mut m.tau[i]));
        }
        for i in 0..N {
            let n = i + 1;
            let relative = if i == 0 { "to the x axis" } else { "relative to the previous link" };
            vars.push(V::output(format!("theta_{n}"), "rad", format!("Angle of joint {n} ({relative})"), move |m| &mut m.q[i]));
            vars.push(V::output(format!("theta_{n}_dot"), "rad/s", format!("Rate of joint {n}"), move |m| &mut m.v[i]));
        }
        vars.push(V::output("tip_x", "m", "Tip of the last link, x", |m| &mut m.tip[0]));
        vars.push(V::output("tip_y", "m", "Tip of the last link, y (gravity along -y)", |m| &mut m.tip[1]));
        vars.push(V::output("energy", "", "Kinetic plus potential energy [J]", |m| &mut m.energy));
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.model = self.arm.in_use(self.uniform_links);
        self.model.check()?;
        self.state.set_column(0, &self.q0);
        self.state.set_column(1, &self.v0);
        self.solver = Dopri5::with_rtol(self.rtol)?;
        Ok(())
    }

    fn update_outputs(&mut self) {
        let (q, v) = (self.state.column(0).into_owned(), self.state.column(1).into_owned());
        let tip = self.model.tip(&q);
        (self.q, self.v, self.tip) = (q, v, [tip.x, tip.y]);
        self.energy = self.model.energy(&q, &v);
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        let (mut solver, model, tau, mut y) = (self.solver, self.model, self.tau, self.state);
        solver.integrate(
            |_, y| {
                let (q, v) = (y.column(0).into_owned(), y.column(1).into_owned());
                SMatrix::from_columns(&[v, model.acceleration(&q, &v, &tau)])
            },
            time,
            time + step,
            &mut y,
        )?;
        self.state = y;
        self.solver = solver;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_motion_without_friction_conserves_energy_also_under_gravity() {
        for g in [0.0, 9.81] {
            let mut m = RigidArm::<3> { q0: SVector::from([0.3, -0.5, 0.8]), v0: SVector::from([1.0, -2.0, 0.5]), ..RigidArm::new() };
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
