//! The joint's monitor on the test rig (tests/common/rig.rs): every fault of the table found on
//! the right actuator with the right name within its delay bound, no false alarm, and its code
//! never reading the injected fault.

mod common;

use common::rig::{cell, median_max, run, Case, FAULTS, LOADS};
use hydraulic_joint::ActuatorFault;

#[test]
fn every_fault_is_found_and_named_within_its_delay_at_every_load() {
    for fault in FAULTS {
        // Delay bounds [s] with margin over the 20-seed table (README): supply and hard-over are
        // seen at once (5 samples to confirm); leakage needs the flow filter to settle (slowest
        // at light load, where the leak flow is least); a stuck spool only when the command moves.
        let bound = match fault {
            ActuatorFault::SupplyLoss | ActuatorFault::HardOver => 0.010,
            ActuatorFault::Leakage => 0.035,
            _ => 0.100,
        };
        for (name, load) in LOADS {
            let c = cell(load, fault, 1..21);
            let (_, max) = median_max(&c.delays);
            assert_eq!((c.missed, c.false_alarms, c.wrong), (0, 0, 0), "{fault:?} at {name} load: {c:?}");
            assert!(max <= bound, "{fault:?} at {name} load: {max} s");
        }
    }
}

#[test]
fn healthy_runs_at_the_largest_torque_and_the_fastest_motion_raise_no_flag() {
    for (load, amplitude, frequency) in [(4000.0, 0.05, 2.0), (1200.0, 0.5, 3.0)] {
        for seed in 1..11 {
            let o = run(&Case { load, amplitude, frequency, fault: None, seed, stop: 2.0 });
            assert_eq!(o.first, None, "load {load}, {amplitude} rad at {frequency} rad/s, seed {seed}");
            // The runs do reach the corners: within 2 % of 4200 N.m, or beyond 1.7 rad/s.
            assert!(o.peak_torque > 4100.0 || o.peak_rate > 1.7, "{o:?}");
        }
    }
}

/// The lines of `source` outside comments.
fn code(source: &str) -> impl Iterator<Item = (usize, &str)> {
    source.lines().enumerate().filter(|(_, l)| !l.trim_start().starts_with("//"))
}

#[test]
fn the_monitor_never_reads_the_injected_fault() {
    let monitor = include_str!("../src/monitor.rs");
    for (n, line) in code(monitor) {
        for pattern in ["ActuatorFault", ".fault", "fault[", "fault:", "fault ="] {
            assert!(!line.contains(pattern), "monitor.rs:{}: {line}", n + 1);
        }
    }
    // In the joint (its tests aside), the fault is read only by the physics' four accessors,
    // and by the integrator's check that both actuators have the same physics (`twins`: it
    // only picks how the same numbers are computed).
    let joint = include_str!("../src/lib.rs");
    let joint = &joint[..joint.find("#[cfg(test)]").unwrap_or(joint.len())];
    let mut function = "";
    let mut reads = 0;
    for (n, line) in code(joint) {
        if let Some(rest) = line.trim_start().strip_prefix("fn ").or_else(|| line.trim_start().strip_prefix("pub fn ")) {
            function = rest.split(['(', '<']).next().unwrap_or("");
        }
        if line.contains(".fault") {
            reads += 1;
            assert!(
                ["supply_of", "leakage_of", "spool_of", "spool_moves", "twins", "variables"].contains(&function),
                "lib.rs:{}: the fault read in `{function}`: {line}",
                n + 1
            );
        }
    }
    assert!(reads >= 4, "the scan found the accessors ({reads} reads)");
}
