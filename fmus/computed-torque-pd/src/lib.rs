//! Computed-torque control of the rigid two-link arm plus PD on the remaining linear dynamics,
//! as in SAND97-0522's FDI example:
//!
//!   τ = M̂(q) [q̈_r + Kd (q̇_r − q̇) + Kp (q_r − q)] + ĉ(q, q̇) + Ĝ(q)
//!
//! With a perfect model the error obeys ë + Kd ė + Kp e = 0 per joint. The controller carries
//! its own copy of the arm parameters (a model that may differ from the plant), the same
//! equations as the RigidTwoLink FMU (`arm_dynamics::rigid_two_link`). Defaults: Kp = 100 1/s²,
//! Kd = 20 1/s (critically damped, ωn = 10 rad/s).

use arm_dynamics::rigid_two_link::{self, Arm};
use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ComputedTorquePd {
    pub arm: Arm,
    pub kp: [f64; 2],
    pub kd: [f64; 2],
    pub y: [f64; 2],
    pub y_dot: [f64; 2],
    pub y_r: [f64; 2],
    pub y_r_dot: [f64; 2],
    pub y_r_ddot: [f64; 2],
    pub tau: [f64; 2],
}

impl ComputedTorquePd {
    pub fn torque(&self) -> Vector2<f64> {
        let (q, v) = (Vector2::from(self.y), Vector2::from(self.y_dot));
        let a = Vector2::from_fn(|i, _| {
            self.y_r_ddot[i] + self.kd[i] * (self.y_r_dot[i] - self.y_dot[i]) + self.kp[i] * (self.y_r[i] - self.y[i])
        });
        let (mass, bias) = self.arm.mass_and_bias(&q, &v);
        mass * a + bias
    }
}

const INPUTS: [&str; 10] = ["y_1", "y_1_dot", "y_2", "y_2_dot", "y_r_1", "y_r_1_dot", "y_r_1_ddot", "y_r_2", "y_r_2_dot", "y_r_2_ddot"];

impl Model for ComputedTorquePd {
    const NAME: &'static str = "ComputedTorquePd";
    const DESCRIPTION: &'static str = "Computed-torque cancellation of the rigid two-link dynamics plus PD (SAND97-0522 FDI example)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<ComputedTorquePd>;
        let mut vars = V::parameters_of(rigid_two_link::parameters(), "Controller model", |m: &mut ComputedTorquePd| &mut m.arm);
        // Tunable: a scenario may retune them during the run.
        vars.extend(
            V::parameters_of(arm_dynamics::pd_gains(2, |m: &mut ComputedTorquePd, i| &mut m.kp[i], |m, i| &mut m.kd[i]), "", |m| m)
                .into_iter()
                .map(V::tunable),
        );
        for i in 0..2 {
            let n = i + 1;
            vars.extend([
                V::input(INPUTS[2 * i], 0.0, "rad", format!("Measured angle of joint {n}"), move |m| &mut m.y[i]),
                V::input(INPUTS[2 * i + 1], 0.0, "rad/s", format!("Measured rate of joint {n}"), move |m| &mut m.y_dot[i]),
            ]);
        }
        for i in 0..2 {
            let n = i + 1;
            vars.extend([
                V::input(INPUTS[4 + 3 * i], 0.0, "rad", format!("Reference angle of joint {n}"), move |m| &mut m.y_r[i]),
                V::input(INPUTS[5 + 3 * i], 0.0, "rad/s", format!("Reference rate of joint {n}"), move |m| &mut m.y_r_dot[i]),
                V::input(INPUTS[6 + 3 * i], 0.0, "rad/s2", format!("Reference acceleration of joint {n}"), move |m| &mut m.y_r_ddot[i]),
            ]);
        }
        for i in 0..2 {
            let n = i + 1;
            vars.push(
                V::output(format!("tau_{n}"), "N.m", format!("Torque command of joint {n}"), move |m| &mut m.tau[i]).depends_on(&INPUTS),
            );
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.arm.check()
    }

    fn update_outputs(&mut self) {
        let tau = self.torque();
        self.tau = [tau[0], tau[1]];
    }
}

fmu_abi::export_fmu!(ComputedTorquePd);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_the_true_model_the_error_dynamics_are_the_pd() {
        // τ from the law, then the plant's own q̈: q̈ must equal q̈_r + Kd ė + Kp e.
        let mut c = ComputedTorquePd::new();
        (c.y, c.y_dot, c.y_r, c.y_r_dot, c.y_r_ddot) = ([0.1, 0.4], [0.3, -0.2], [0.2, 0.5], [0.0, 0.1], [1.0, -2.0]);
        let tau = c.torque();
        let qdd = c.arm.acceleration(&Vector2::from(c.y), &Vector2::from(c.y_dot), &tau);
        for i in 0..2 {
            let expected = c.y_r_ddot[i] + c.kd[i] * (c.y_r_dot[i] - c.y_dot[i]) + c.kp[i] * (c.y_r[i] - c.y[i]);
            assert!((qdd[i] - expected).abs() < 1e-9, "joint {i}: {} vs {expected}", qdd[i]);
        }
    }
}
