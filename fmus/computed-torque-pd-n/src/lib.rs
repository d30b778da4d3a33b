//! Computed-torque control of the planar N-link rigid arm plus PD on the remaining linear
//! dynamics (SAND97-0522's FDI example, for any joint count; ComputedTorquePd3 is the three-link
//! arm's):
//!
//!   τ = M̂(q) [q̈_r + Kd (q̇_r − q̇) + Kp (q_r − q)] + ĉ(q, q̇) + Ĝ(q) + B̂ q̇,
//!
//! one inverse dynamics of the controller's own model (`arm_dynamics::planar`, parameters by the
//! `RigidArm<n>` names, so one `.ssv` binds both). With `feedforward` on, the planner's torque of
//! the reference motion replaces the model's: τ = τ_ff + M̂(q) [Kd ė + Kp e].

use arm_dynamics::planar::{PlanarArm, UNIFORM_LINKS};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// What a joint-space controller of the rigid arm works with (this law and the OFSMC of
/// `ofsmc-n`): its own arm model, the measured and reference joint states, the planner's torque.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Signals<const N: usize> {
    pub arm: PlanarArm<N>,
    pub uniform_links: bool,
    pub feedforward: bool,
    pub y: SVector<f64, N>,
    pub y_dot: SVector<f64, N>,
    pub y_r: SVector<f64, N>,
    pub y_r_dot: SVector<f64, N>,
    pub y_r_ddot: SVector<f64, N>,
    pub tau_ff: SVector<f64, N>,
    /// The model in use: `arm`, made uniform if asked, fixed at initialization.
    pub model: PlanarArm<N>,
}

impl<const N: usize> Default for Signals<N> {
    fn default() -> Self {
        let zero = SVector::zeros();
        let arm = PlanarArm::default();
        Signals {
            arm,
            uniform_links: true,
            feedforward: false,
            y: zero,
            y_dot: zero,
            y_r: zero,
            y_r_dot: zero,
            y_r_ddot: zero,
            tau_ff: zero,
            model: arm,
        }
    }
}

impl<const N: usize> Signals<N> {
    /// The model's parameters, the flags and the inputs, for a model `M` holding these signals.
    pub fn variables<M: 'static>(signals: fn(&mut M) -> &mut Signals<N>) -> Vec<Variable<M>> {
        let mut vars = Variable::parameters_of(PlanarArm::<N>::parameters(), "Controller model", move |m: &mut M| &mut signals(m).arm);
        vars.push(Variable::boolean_parameter("uniform_links", true, UNIFORM_LINKS, move |m| &mut signals(m).uniform_links));
        vars.push(Variable::boolean_parameter(
            "feedforward",
            false,
            "Take the planner's torque tau_ff_i instead of the model's for the reference motion",
            move |m| &mut signals(m).feedforward,
        ));
        for i in 0..N {
            let n = i + 1;
            vars.extend([
                Variable::input(format!("y_{n}"), 0.0, "rad", format!("Measured angle of joint {n}"), move |m| &mut signals(m).y[i]),
                Variable::input(format!("y_{n}_dot"), 0.0, "rad/s", format!("Measured rate of joint {n}"), move |m| {
                    &mut signals(m).y_dot[i]
                }),
                Variable::input(format!("y_r_{n}"), 0.0, "rad", format!("Reference angle of joint {n}"), move |m| &mut signals(m).y_r[i]),
                Variable::input(format!("y_r_{n}_dot"), 0.0, "rad/s", format!("Reference rate of joint {n}"), move |m| {
                    &mut signals(m).y_r_dot[i]
                }),
                Variable::input(format!("y_r_{n}_ddot"), 0.0, "rad/s2", format!("Reference acceleration of joint {n}"), move |m| {
                    &mut signals(m).y_r_ddot[i]
                }),
                Variable::input(
                    format!("tau_ff_{n}"),
                    0.0,
                    "N.m",
                    format!("Planner's torque of the reference motion at joint {n}"),
                    move |m| &mut signals(m).tau_ff[i],
                ),
            ]);
        }
        vars
    }

    /// The inputs every output depends on, by name.
    pub fn inputs() -> Vec<String> {
        let mut names = Vec::new();
        for n in 1..=N {
            names.extend([
                format!("y_{n}"),
                format!("y_{n}_dot"),
                format!("y_r_{n}"),
                format!("y_r_{n}_dot"),
                format!("y_r_{n}_ddot"),
                format!("tau_ff_{n}"),
            ]);
        }
        names
    }

    pub fn initialize(&mut self) -> Result<(), String> {
        self.arm.check()?;
        self.model = self.arm.in_use(self.uniform_links);
        Ok(())
    }

    /// The torque that gives the commanded joint acceleration `v` beyond the reference's: the
    /// model's inverse dynamics of (y, ẏ, ÿ_r + v), or τ_ff + M̂(y) v with `feedforward`.
    pub fn torque_for(&self, v: &SVector<f64, N>) -> SVector<f64, N> {
        if self.feedforward {
            self.tau_ff + self.model.mass(&self.y) * v
        } else {
            self.model.torque(&self.y, &self.y_dot, &(self.y_r_ddot + v))
        }
    }

    /// e = y − y_r and ė.
    pub fn errors(&self) -> (SVector<f64, N>, SVector<f64, N>) {
        (self.y - self.y_r, self.y_dot - self.y_r_dot)
    }
}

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
