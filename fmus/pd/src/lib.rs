//! The PD baseline of SAND97-0522 (EQ 20), per channel i:
//!
//!   u_i = Kp_i (y_r_i − y_i) + Kd_i (ẏ_r_i − ẏ_i)
//!
//! Two channels (one per joint of the two-link examples); a single-loop example leaves channel
//! 2 unconnected. The defaults are Table 3's gains for the two-mass system. Direct feedthrough:
//! u follows its inputs within the step.

use fmu_abi::{DefaultExperiment, Model, Variable};
use sand97::table3;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Channel {
    pub kp: f64,
    pub kd: f64,
    pub y: f64,
    pub y_dot: f64,
    pub y_r: f64,
    pub y_r_dot: f64,
    pub u: f64,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Pd {
    pub channels: [Channel; 2],
}

impl Model for Pd {
    const NAME: &'static str = "Pd";
    const DESCRIPTION: &'static str = "Proportional-derivative controller, two channels (SAND97-0522 EQ 20)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<Pd>;
        let mut vars = Vec::new();
        for i in 0..2 {
            let n = i + 1;
            let inputs = [format!("y_{n}"), format!("y_{n}_dot"), format!("y_r_{n}"), format!("y_r_{n}_dot")];
            vars.extend([
                V::parameter(
                    format!("Kp_{n}"),
                    table3::KP,
                    "",
                    format!("Proportional gain of channel {n} (EQ 20; Table 3: 5 kg/s2)"),
                    move |m| &mut m.channels[i].kp,
                )
                .within((0.0, 1e4))
                .tunable(),
                V::parameter(
                    format!("Kd_{n}"),
                    table3::KD,
                    "",
                    format!("Derivative gain of channel {n} (EQ 20; Table 3: 7 kg/s)"),
                    move |m| &mut m.channels[i].kd,
                )
                .within((0.0, 1e4))
                .tunable(),
                V::input(inputs[0].clone(), 0.0, "", format!("Measured output y of channel {n}"), move |m| &mut m.channels[i].y),
                V::input(inputs[1].clone(), 0.0, "", format!("Rate of y of channel {n}"), move |m| &mut m.channels[i].y_dot),
                V::input(inputs[2].clone(), 0.0, "", format!("Reference y_r of channel {n}"), move |m| &mut m.channels[i].y_r),
                V::input(inputs[3].clone(), 0.0, "", format!("Rate of the reference of channel {n}"), move |m| &mut m.channels[i].y_r_dot),
            ]);
        }
        for i in 0..2 {
            let n = i + 1;
            let deps = [format!("y_{n}"), format!("y_{n}_dot"), format!("y_r_{n}"), format!("y_r_{n}_dot")];
            vars.push(
                V::output(format!("u_{n}"), "", format!("Actuator command of channel {n}"), move |m| &mut m.channels[i].u)
                    .depends_on(&deps),
            );
        }
        vars
    }

    fn update_outputs(&mut self) {
        for c in &mut self.channels {
            c.u = c.kp * (c.y_r - c.y) + c.kd * (c.y_r_dot - c.y_dot);
        }
    }
}

fmu_abi::export_fmu!(Pd);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_20() {
        let mut pd = Pd::new();
        pd.channels[0] = Channel { kp: 5.0, kd: 7.0, y: 0.2, y_dot: -0.1, y_r: 1.0, y_r_dot: 0.5, u: 0.0 };
        pd.update_outputs();
        assert!((pd.channels[0].u - (5.0 * 0.8 + 7.0 * 0.6)).abs() < 1e-15);
        assert_eq!(pd.channels[1].u, 0.0);
    }
}
