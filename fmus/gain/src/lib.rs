//! A minimal test FMU: `y = k·u` with direct feedthrough. It is not part of the arm; it exists
//! to test importers (ours and other tools') and to benchmark masters on a µs-scale FMU.
//!
//! Three test hooks make a faulty FMU on purpose: a step that starts at or after `fail_at_time`
//! returns an error, one at or after `panic_at_time` panics inside the model (which the ABI
//! must turn into an error status), one at or after `exit_at_time` ends the host process with
//! `exit(0)` (which a master must report). Negative values, the default, switch them off.

use fmu_abi::{DefaultExperiment, Model, Variable};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Gain {
    pub k: f64,
    pub fail_at_time: f64,
    pub panic_at_time: f64,
    pub exit_at_time: f64,
    pub u: f64,
    pub y: f64,
}

fn reached(time: f64, hook: f64) -> bool {
    hook >= 0.0 && time >= hook - 1e-12
}

impl Model for Gain {
    const NAME: &'static str = "Gain";
    const DESCRIPTION: &'static str = "Test FMU: y = k u with direct feedthrough, and hooks that fail or panic a step";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<Gain>;
        vec![
            V::parameter("k", 1.0, "", "Gain", |m| &mut m.k).within((-1e12, 1e12)).tunable(),
            V::parameter("fail_at_time", -1.0, "s", "A step starting at or after this time returns an error; negative: never", |m| {
                &mut m.fail_at_time
            })
            .within((-1e9, 1e9)),
            V::parameter("panic_at_time", -1.0, "s", "A step starting at or after this time panics in the model; negative: never", |m| {
                &mut m.panic_at_time
            })
            .within((-1e9, 1e9)),
            V::input("u", 0.0, "", "Input", |m| &mut m.u),
            V::output("y", "", "Output k u", |m| &mut m.y).depends_on(&["u"]),
            V::parameter(
                "exit_at_time",
                -1.0,
                "s",
                "A step starting at or after this time calls exit(0), ending the host; negative: never",
                |m| &mut m.exit_at_time,
            )
            .within((-1e9, 1e9)),
        ]
    }

    fn update_outputs(&mut self) {
        self.y = self.k * self.u;
    }

    fn do_step(&mut self, time: f64, _step: f64) -> Result<(), String> {
        if reached(time, self.panic_at_time) {
            panic!("test hook: panic_at_time = {} s reached", self.panic_at_time);
        }
        if reached(time, self.exit_at_time) {
            std::process::exit(0);
        }
        if reached(time, self.fail_at_time) {
            return Err(format!("test hook: fail_at_time = {} s reached", self.fail_at_time));
        }
        Ok(())
    }
}

fmu_abi::export_fmu!(Gain);
