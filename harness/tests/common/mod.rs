//! What the integration tests share.

use harness::system::System;
use std::path::Path;

/// TwoMass (FMI 3.0) in a loop with Gain (FMI 2.0): ctrl.u = −5 x1, F = −5 ctrl.y. It rests
/// until a scenario kicks it.
pub fn two_mass_loop() -> System {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fmu = |version: &str, model: &str| root.join(format!("../dist/{version}/{model}.fmu")).display().to_string();
    System::new("loop", root)
        .component("TwoMass", &fmu("fmi3", "TwoMass"), &[])
        .component("ctrl", &fmu("fmi2", "Gain"), &[])
        .connect_linear("TwoMass.x1", "ctrl.u", -5.0, 0.0)
        .connect_linear("ctrl.y", "TwoMass.F", -5.0, 0.0)
}
