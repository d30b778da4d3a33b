//! A planar rigid arm of N links as an FMU (RigidArm2, RigidArm3, ...): joint torques in, joint
//! angles, rates and the tip position out. The equations of motion are
//! `arm_dynamics::planar::PlanarArm` (recursive Newton-Euler); gravity along −y of the plane is
//! an option (g = 0: a horizontal plane, as the report's FDI example assumes). Links are uniform
//! rods by default (`uniform_links`); with it false, each link's centre of mass `lc_i` and
//! inertia `I_i` are parameters.
//!
//! Each joint has a brake (`brake_i`, connect HydraulicJoint.locked): engaged, the joint is held
//! at its angle. The lock is a plastic impact on that coordinate: its rate drops to zero and the
//! free joints keep their generalised momentum, (M v)_free, so the arm's kinetic energy can only
//! fall. While held, the free joints move under M_ff θ̈_f = (τ − c − G − B θ̇)_f.
//!
//! FMI 2.0 has no arrays and a description is fixed, so each joint count is its own FMU with
//! scalar variables `theta_1..theta_N`, built from this one generic crate (`joints-<N>/`).

use arm_dynamics::planar::{PlanarArm, UNIFORM_LINKS};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::{SMatrix, SVector};
use ode::Integrator;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RigidArm<const N: usize> {
    pub arm: PlanarArm<N>,
    pub uniform_links: bool,
    pub q0: SVector<f64, N>,
    pub v0: SVector<f64, N>,
    pub rtol: f64,
    pub tau: SVector<f64, N>,
    pub brake: SVector<bool, N>,
    /// The brakes the state was last made consistent with.
    held: SVector<bool, N>,
    /// The arm in use: `arm`, made uniform if asked, fixed at initialization.
    model: PlanarArm<N>,
    /// Columns θ and θ̇.
    state: SMatrix<f64, N, 2>,
    solver: Integrator,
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
            brake: SVector::from_element(false),
            held: SVector::from_element(false),
            model: PlanarArm::default(),
            state: SMatrix::zeros(),
            solver: Integrator::default(),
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
        vars.extend(V::parameters_of(arm_dynamics::initial_state(N, |m: &mut Self, i| &mut m.q0[i], |m, i| &mut m.v0[i]), "", |m| m));
        vars.push(V::integrator_tolerance(1e-10, Integrator::RTOL_RANGE, |m| &mut m.rtol));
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
        // Added after the first release: last, so that every earlier value reference stays.
        for i in 0..N {
            let n = i + 1;
            vars.push(V::boolean_input(format!("brake_{n}"), false, format!("The brake of joint {n} holds it"), move |m| &mut m.brake[i]));
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.model = self.arm.in_use(self.uniform_links);
        self.model.check()?;
        self.state.set_column(0, &self.q0);
        self.state.set_column(1, &self.v0);
        self.held = SVector::from_element(false);
        self.solver = Integrator::with_rtol(self.rtol)?;
        Ok(())
    }

    fn update_outputs(&mut self) {
        let (q, v) = (self.state.column(0).into_owned(), self.state.column(1).into_owned());
        let tip = self.model.tip(&q);
        (self.q, self.v, self.tip) = (q, v, [tip.x, tip.y]);
        self.energy = self.model.energy(&q, &v);
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        if self.brake != self.held {
            let v = self.state.column(1).into_owned();
            self.state.set_column(1, &lock(&self.model, &self.state.column(0).into_owned(), &v, &self.brake, &self.held));
            self.held = self.brake;
            // The rates jumped: the integrator's memory of the old ones is void.
            self.solver = Integrator::with_rtol(self.rtol)?;
        }
        let (mut solver, model, tau, held, mut y) = (self.solver, self.model, self.tau, self.held, self.state);
        solver.integrate(
            |_, y| {
                let (q, v) = (y.column(0).into_owned(), y.column(1).into_owned());
                SMatrix::from_columns(&[v, held_acceleration(&model, &q, &v, &tau, &held)])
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

/// M x = rhs with x_i = 0 on the held joints: their rows and columns become the identity's (x_i
/// is known, so the free rows lose nothing and the matrix stays symmetric positive definite).
fn hold_rows<const N: usize>(a: &mut SMatrix<f64, N, N>, rhs: &mut SVector<f64, N>, held: &SVector<bool, N>) {
    for i in (0..N).filter(|&i| held[i]) {
        a.row_mut(i).fill(0.0);
        a.column_mut(i).fill(0.0);
        (a[(i, i)], rhs[i]) = (1.0, 0.0);
    }
}

/// The rates after the brakes `brake` engage (those not in `held` before): zero on the braked
/// joints, the free joints' generalised momentum kept.
fn lock<const N: usize>(
    arm: &PlanarArm<N>,
    q: &SVector<f64, N>,
    v: &SVector<f64, N>,
    brake: &SVector<bool, N>,
    held: &SVector<bool, N>,
) -> SVector<f64, N> {
    if !brake.iter().zip(held.iter()).any(|(b, h)| *b && !*h) {
        return *v;
    }
    let mass = arm.mass(q);
    let momentum = mass * v;
    let (mut a, mut rhs) = (mass, momentum);
    hold_rows(&mut a, &mut rhs, brake);
    a.cholesky().map(|c| c.solve(&rhs)).unwrap_or(*v)
}

/// θ̈ with the joints in `held` braked: zero there, the free joints' from the partitioned
/// equations of motion.
fn held_acceleration<const N: usize>(
    arm: &PlanarArm<N>,
    q: &SVector<f64, N>,
    v: &SVector<f64, N>,
    tau: &SVector<f64, N>,
    held: &SVector<bool, N>,
) -> SVector<f64, N> {
    if !held.iter().any(|h| *h) {
        return arm.acceleration(q, v, tau);
    }
    let (mass, bias) = arm.mass_and_bias(q, v);
    let (mut a, mut rhs) = (mass, tau - bias);
    hold_rows(&mut a, &mut rhs, held);
    a.cholesky().map(|c| c.solve(&rhs)).unwrap_or_else(|| SVector::from_element(f64::NAN))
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

    #[test]
    fn a_brake_holds_its_joint_keeps_the_free_momentum_and_loses_energy() {
        let mut m = RigidArm::<3> { q0: SVector::from([0.3, -0.5, 0.8]), v0: SVector::from([1.0, -2.0, 0.5]), ..RigidArm::new() };
        m.arm.g = 9.81;
        m.initialize().unwrap();
        m.do_step(0.0, 0.1).unwrap();
        m.update_outputs();
        let (before, e0) = (m.model.mass(&m.q) * m.v, m.energy);
        m.brake[1] = true;
        m.do_step(0.1, 1e-9).unwrap();
        m.update_outputs();
        let after = m.model.mass(&m.q) * m.v;
        assert!(m.v[1].abs() < 1e-6, "joint 2 held: {}", m.v[1]);
        assert!((after[0] - before[0]).abs() < 1e-6 && (after[2] - before[2]).abs() < 1e-6, "{before} -> {after}");
        assert!(m.energy < e0, "the impact dissipates: {e0} -> {}", m.energy);
        // Held from then on; the free joints' motion conserves energy (no friction).
        let (held, e1) = (m.q[1], m.energy);
        for k in 0..2000 {
            m.do_step(0.1 + k as f64 * 1e-3, 1e-3).unwrap();
        }
        m.update_outputs();
        assert_eq!(m.q[1], held);
        assert!((m.energy - e1).abs() < 1e-8 * e1.abs(), "{e1} -> {}", m.energy);
    }
}
