//! The output feedback sliding mode controller (SAND97-0522 EQ 4-14) on the rigid N-link arm,
//! where, as the report says, EQ 4-14 hold and the stability condition is directly assessable:
//! x = θ, y = C x with C = I (so C* = I, EQ 7), N = −M⁻¹(c + G + B θ̇), B = M⁻¹ (EQ 3). EQ 9
//! (as corrected in ERRATA: ÿ_r − W ė) is then one inverse dynamics of the controller's model:
//!
//!   s = W e + ė,  e = y − y_r                                                  (EQ 4)
//!   U = M̂ [ÿ_r − W ė − A sat(s/φ)] + ĉ + Ĝ + B̂ θ̇                                (EQ 9)
//!
//! With the true model ṡ = −A sat(s/φ): V = ½ sᵀs falls wherever |s_i| > φ as long as every
//! A_i > 0 (EQ 13-14; the text's A < 0 is ERRATA's sign error, which makes the loop diverge).
//! W and A are diagonal, one entry per joint. With `feedforward`, the planner's τ_ff replaces
//! the model's torque of the reference motion: U = τ_ff + M̂ [−W ė − A sat(s/φ)].

use fmu_abi::{DefaultExperiment, Model, Variable};
use joint_control::Signals;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OfsmcN<const N: usize> {
    pub signals: Signals<N>,
    pub w: SVector<f64, N>,
    pub a: SVector<f64, N>,
    pub phi: f64,
    pub tau: SVector<f64, N>,
    pub s: SVector<f64, N>,
}

impl<const N: usize> Default for OfsmcN<N> {
    fn default() -> Self {
        let zero = SVector::zeros();
        OfsmcN { signals: Signals::default(), w: zero, a: zero, phi: 0.0, tau: zero, s: zero }
    }
}

impl<const N: usize> OfsmcN<N> {
    /// (U, s) of EQ 9 and EQ 4.
    pub fn control(&self) -> (SVector<f64, N>, SVector<f64, N>) {
        let (e, e_dot) = self.signals.errors();
        let s = e.component_mul(&self.w) + e_dot;
        let sat = s.map(|x| if self.phi > 0.0 { (x / self.phi).clamp(-1.0, 1.0) } else { x.signum() });
        (self.signals.torque_for(&-(e_dot.component_mul(&self.w) + sat.component_mul(&self.a))), s)
    }
}

impl<const N: usize> Model for OfsmcN<N> {
    const NAME: &'static str = match N {
        3 => "Ofsmc3",
        _ => "OfsmcN",
    };
    const DESCRIPTION: &'static str =
        "Output feedback sliding mode control (SAND97-0522 EQ 4-14) of the planar rigid arm, planner feed-forward as an option";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V<const N: usize> = Variable<OfsmcN<N>>;
        let mut vars = Signals::variables(|m: &mut Self| &mut m.signals);
        for i in 0..N {
            let n = i + 1;
            vars.extend([
                V::parameter(format!("W_{n}"), 10.0, "1/s", format!("Sliding surface slope of joint {n} (EQ 4)"), move |m| &mut m.w[i])
                    .within((0.0, 1e3))
                    .tunable(),
                V::parameter(format!("A_{n}"), 20.0, "rad/s2", format!("Reaching gain of joint {n} (EQ 9; positive, ERRATA)"), move |m| {
                    &mut m.a[i]
                })
                // Negative too: the report's sign, which diverges (ERRATA; a test shows it).
                .within((-1e4, 1e4))
                .tunable(),
            ]);
        }
        vars.push(
            V::parameter("phi", 0.5, "rad/s", "Boundary layer of sat(s/phi) (0: the sign of the report)", |m| &mut m.phi)
                .within((0.0, 100.0))
                .tunable(),
        );
        let inputs = Signals::<N>::inputs();
        for i in 0..N {
            let n = i + 1;
            vars.push(
                V::output(format!("tau_{n}"), "N.m", format!("Torque command of joint {n}"), move |m| &mut m.tau[i]).depends_on(&inputs),
            );
            vars.push(
                V::output(format!("s_{n}"), "rad/s", format!("Sliding variable of joint {n} (EQ 4)"), move |m| &mut m.s[i])
                    .depends_on(&inputs),
            );
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        if !(self.phi >= 0.0) {
            return Err(format!("phi = {} must not be negative", self.phi));
        }
        self.signals.initialize()
    }

    fn update_outputs(&mut self) {
        (self.tau, self.s) = self.control();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_the_true_model_the_sliding_variable_obeys_the_reaching_law() {
        // U from EQ 9, then the model's own θ̈: ṡ = W ė + ë must be −A sat(s/φ).
        let mut c = OfsmcN::<3>::new();
        c.signals.arm.g = 9.81;
        c.initialize().unwrap();
        let g = &mut c.signals;
        (g.y, g.y_dot, g.y_r, g.y_r_dot, g.y_r_ddot) = (
            SVector::from([0.1, 0.4, -0.3]),
            SVector::from([0.3, -0.2, 0.6]),
            SVector::from([0.2, 0.5, 0.0]),
            SVector::from([0.0, 0.1, 0.2]),
            SVector::from([1.0, -2.0, 0.5]),
        );
        let (u, s) = c.control();
        let g = &c.signals;
        let acc = g.model.acceleration(&g.y, &g.y_dot, &u);
        let s_dot = (g.y_dot - g.y_r_dot).component_mul(&c.w) + (acc - g.y_r_ddot);
        for i in 0..3 {
            let expected = -c.a[i] * (s[i] / c.phi).clamp(-1.0, 1.0);
            assert!((s_dot[i] - expected).abs() < 1e-9, "joint {i}: {} vs {expected}", s_dot[i]);
        }
    }
}
