//! What a joint-space controller of the planar rigid arm works with, shared by the
//! ComputedTorquePd3 and Ofsmc3 FMUs (`fmus/computed-torque-pd-n`, `fmus/ofsmc-n`): the
//! controller's own arm model (`arm_dynamics::planar`, parameters by the `RigidArm<n>` names),
//! the measured and reference joint states, the planner's feed-forward torque, and their FMI
//! variables. A crate of its own so that no FMU crate depends on another.

use arm_dynamics::planar::{PlanarArm, UNIFORM_LINKS};
use fmu_abi::Variable;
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
