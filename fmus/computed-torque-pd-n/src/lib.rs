//! Computed-torque control of the planar N-link rigid arm plus PD on the remaining linear
//! dynamics (SAND97-0522's FDI example, for any joint count; ComputedTorquePd3 is the three-link
//! arm's):
//!
//!   τ = M̂(q) [q̈_r + Kd (q̇_r − q̇) + Kp (q_r − q)] + ĉ(q, q̇) + Ĝ(q) + B̂ q̇,
//!
//! one inverse dynamics of the controller's own model (`arm_dynamics::planar`, parameters by the
//! `RigidArm<n>` names, so one `.ssv` binds both). With `feedforward` on, the planner's torque of
//! the reference motion replaces the model's: τ = τ_ff + M̂(q) [Kd ė + Kp e].

use fmu_abi::{DefaultExperiment, Model, Variable};
pub use joint_control::Signals;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ComputedTorquePdN<const N: usize> {
    pub signals: Signals<N>,
    pub kp: SVector<f64, N>,
    pub kd: SVector<f64, N>,
    pub tau: SVector<f64, N>,
}

impl<const N: usize> Default for ComputedTorquePdN<N> {
    fn default() -> Self {
        ComputedTorquePdN { signals: Signals::default(), kp: SVector::zeros(), kd: SVector::zeros(), tau: SVector::zeros() }
    }
}

impl<const N: usize> ComputedTorquePdN<N> {
    pub fn torque(&self) -> SVector<f64, N> {
        let (e, e_dot) = self.signals.errors();
        self.signals.torque_for(&-(e_dot.component_mul(&self.kd) + e.component_mul(&self.kp)))
    }
}

impl<const N: usize> Model for ComputedTorquePdN<N> {
    const NAME: &'static str = match N {
        3 => "ComputedTorquePd3",
        _ => "ComputedTorquePdN",
    };
    const DESCRIPTION: &'static str =
        "Computed-torque cancellation of the planar rigid arm's dynamics plus PD, planner feed-forward as an option";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V<const N: usize> = Variable<ComputedTorquePdN<N>>;
        let mut vars = Signals::variables(|m: &mut Self| &mut m.signals);
        // Tunable: a scenario may retune them during the run.
        vars.extend(
            V::parameters_of(arm_dynamics::pd_gains(N, |m: &mut Self, i| &mut m.kp[i], |m, i| &mut m.kd[i]), "", |m| m)
                .into_iter()
                .map(V::tunable),
        );
        let inputs = Signals::<N>::inputs();
        for i in 0..N {
            let n = i + 1;
            vars.push(
                V::output(format!("tau_{n}"), "N.m", format!("Torque command of joint {n}"), move |m| &mut m.tau[i]).depends_on(&inputs),
            );
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.signals.initialize()
    }

    fn update_outputs(&mut self) {
        self.tau = self.torque();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use computed_torque_pd::ComputedTorquePd;

    #[test]
    fn two_joints_give_the_two_joint_fmus_law() {
        // The same inputs into today's ComputedTorquePd (rigid_two_link, its own equations) and
        // this law at N = 2 with gravity and friction: the same torque to round-off.
        let mut old = ComputedTorquePd::new();
        old.arm.g = 9.81;
        old.arm.friction = [0.3, 0.1];
        (old.y, old.y_dot, old.y_r, old.y_r_dot, old.y_r_ddot) = ([0.1, 0.4], [0.3, -0.2], [0.2, 0.5], [0.0, 0.1], [1.0, -2.0]);
        let mut new = ComputedTorquePdN::<2>::new();
        new.signals.arm.g = 9.81;
        new.signals.arm.friction = SVector::from([0.3, 0.1]);
        new.initialize().unwrap();
        let s = &mut new.signals;
        (s.y, s.y_dot, s.y_r, s.y_r_dot, s.y_r_ddot) =
            (old.y.into(), old.y_dot.into(), old.y_r.into(), old.y_r_dot.into(), old.y_r_ddot.into());
        let (a, b) = (old.torque(), new.torque());
        assert!((a - b).norm() < 1e-12 * a.norm(), "{a} vs {b}");
    }

    #[test]
    fn with_feedforward_the_planners_torque_replaces_the_model_on_the_reference() {
        let mut c = ComputedTorquePdN::<3>::new();
        c.signals.arm.g = 9.81;
        c.initialize().unwrap();
        let s = &mut c.signals;
        (s.y, s.y_dot) = (SVector::from([0.2, -0.4, 0.9]), SVector::from([0.5, 0.1, -0.3]));
        (s.y_r, s.y_r_dot, s.y_r_ddot) = (s.y, s.y_dot, SVector::from([1.0, -2.0, 0.5]));
        // On the reference, the model's law is the inverse dynamics of the reference motion;
        // with feed-forward it is τ_ff itself.
        let model = c.torque();
        let s = &c.signals;
        assert!((model - s.model.torque(&s.y, &s.y_dot, &s.y_r_ddot)).norm() < 1e-12 * model.norm());
        (c.signals.feedforward, c.signals.tau_ff) = (true, SVector::from([10.0, 20.0, 30.0]));
        assert_eq!(c.torque(), c.signals.tau_ff);
    }
}
