//! The joint monitor's table: four faults × three loads × `--seeds` seeds (default 20) on the
//! test rig of tests/common/rig.rs, and healthy runs at the largest torque and the fastest
//! motion. `make monitor-table` runs it.

#[path = "../tests/common/rig.rs"]
mod rig;

use rig::{cell, median_max, run, Case, FAULTS, LOADS};

fn main() {
    let seeds: i32 = std::env::args().skip_while(|a| a != "--seeds").nth(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    println!("joint monitor: fault on one actuator at 0.6-0.8 s, {seeds} seeds per row, 1 kHz samples");
    println!(
        "{:<14}{:<20}{:>10}{:>14}{:>12}{:>8}{:>14}{:>8}",
        "fault", "load [N.m]", "detected", "median [ms]", "max [ms]", "missed", "false alarms", "wrong"
    );
    for fault in FAULTS {
        for (name, load) in LOADS {
            let c = cell(load, fault, 1..seeds + 1);
            let (median, max) = median_max(&c.delays);
            println!(
                "{:<14}{:<20}{:>10}{:>14.1}{:>12.1}{:>8}{:>14}{:>8}",
                format!("{fault:?}"),
                format!("{name} {load}"),
                c.delays.len(),
                median * 1e3,
                max * 1e3,
                c.missed,
                c.false_alarms,
                c.wrong
            );
        }
    }
    for (name, load, amplitude, frequency) in [("largest torque", 4000.0, 0.05, 2.0), ("fastest motion", 1200.0, 0.5, 3.0)] {
        let mut flags = 0;
        let (mut torque, mut rate) = (0.0f64, 0.0f64);
        for seed in 1..seeds + 1 {
            let o = run(&Case { load, amplitude, frequency, fault: None, seed, stop: 2.0 });
            flags += o.first.is_some() as usize;
            (torque, rate) = (torque.max(o.peak_torque), rate.max(o.peak_rate));
        }
        println!("healthy, {name}: up to {torque:.0} N.m and {rate:.2} rad/s, {flags} of {seeds} runs flagged");
    }
}
