//! A test rig for the joint's monitor: the joint drives a 38.5 kg·m² inertia (joint 1 of the
//! two-link arm) against a constant load torque (gravity-like, ramped in over 0.2 s), tracking
//! θ_r = A sin(ω t) by computed torque + PD (10 rad/s); one fault injected on one actuator at a
//! seeded time. The decision is read from the joint's outputs at each 1 ms step.

use fmu_abi::Model;
use hydraulic_joint::monitor::Health;
use hydraulic_joint::{ActuatorFault, HydraulicJoint};

pub const INERTIA: f64 = 38.5;
pub const STEP: f64 = 1e-3;

/// One run's conditions.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub load: f64,
    pub amplitude: f64,
    pub frequency: f64,
    /// (actuator, fault, time) or none.
    pub fault: Option<(usize, ActuatorFault, f64)>,
    pub seed: i32,
    pub stop: f64,
}

/// What the monitor did in a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// (time, actuator, decision) of the first decision.
    pub first: Option<(f64, usize, Health)>,
    /// Largest |torque command| [N·m] and |θ̇| [rad/s] of the run.
    pub peak_torque: f64,
    pub peak_rate: f64,
}

/// A seeded fault time in [0.6, 0.8) s (the golden-ratio sequence: no two seeds alike).
pub fn fault_time(seed: i32) -> f64 {
    0.6 + 0.2 * (seed as f64 * 0.618_033_988_749_895).fract()
}

pub fn run(case: &Case) -> Outcome {
    let mut joint = HydraulicJoint::new();
    joint.seed = case.seed;

    joint.initialize().expect("joint parameters");
    let (kp, kd) = (100.0, 20.0);
    let (mut theta, mut rate) = (0.0, case.amplitude * case.frequency);
    let mut out = Outcome { first: None, peak_torque: 0.0, peak_rate: 0.0 };
    let steps = (case.stop / STEP).round() as usize;
    for k in 0..steps {
        let t = k as f64 * STEP;
        if let Some((a, fault, at)) = case.fault {
            if t >= at {
                joint.fault[a] = fault;
            }
        }
        let (w, amp) = (case.frequency, case.amplitude);
        let (r, r_dot, r_ddot) = (amp * (w * t).sin(), amp * w * (w * t).cos(), -amp * w * w * (w * t).sin());
        let load = case.load * (t / 0.2).min(1.0);
        joint.torque_command = load + INERTIA * (r_ddot + kp * (r - theta) + kd * (r_dot - rate));
        joint.theta_dot = rate;
        joint.do_step(t, STEP).expect("step");
        joint.update_outputs();
        rate += STEP * (joint.torque - load) / INERTIA;
        theta += STEP * rate;
        out.peak_torque = out.peak_torque.max(joint.torque_command.abs());
        out.peak_rate = out.peak_rate.max(rate.abs());
        if out.first.is_none() {
            if let Some(a) = (0..2).find(|&a| joint.diagnosis[a] != Health::Healthy) {
                out.first = Some((t + STEP, a, joint.diagnosis[a]));
            }
        }
    }
    out
}

/// The decision the monitor should reach for an injected fault.
pub fn expected(fault: ActuatorFault) -> Health {
    match fault {
        ActuatorFault::None => Health::Healthy,
        ActuatorFault::SupplyLoss => Health::SupplyLost,
        ActuatorFault::Leakage => Health::Leakage,
        ActuatorFault::ValveStuck => Health::ValveStuck,
        ActuatorFault::HardOver => Health::HardOver,
    }
}

/// One table cell over seeds: delays [s] of correct detections, missed, false alarms (a
/// decision before the fault or on the other actuator), wrong diagnoses.
#[derive(Clone, Debug, Default)]
pub struct Cell {
    pub delays: Vec<f64>,
    pub missed: usize,
    pub false_alarms: usize,
    pub wrong: usize,
}

pub fn cell(load: f64, fault: ActuatorFault, seeds: std::ops::Range<i32>) -> Cell {
    let mut c = Cell::default();
    for seed in seeds {
        let (a, at) = ((seed % 2) as usize, fault_time(seed));
        let o = run(&Case { load, amplitude: 0.2, frequency: 2.0, fault: Some((a, fault, at)), seed, stop: at + 0.8 });
        match o.first {
            None => c.missed += 1,
            Some((t, _, _)) if t < at => c.false_alarms += 1,
            Some((_, b, _)) if b != a => c.false_alarms += 1,
            Some((t, _, h)) if h == expected(fault) => c.delays.push(t - at),
            Some(_) => c.wrong += 1,
        }
    }
    c
}

/// Median and largest of the delays [s] (NaN when none).
pub fn median_max(delays: &[f64]) -> (f64, f64) {
    if delays.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mut d = delays.to_vec();
    d.sort_by(f64::total_cmp);
    let mid = d.len() / 2;
    let median = if d.len() % 2 == 1 { d[mid] } else { 0.5 * (d[mid - 1] + d[mid]) };
    (median, d[d.len() - 1])
}

pub const LOADS: [(&str, f64); 3] = [("light", 300.0), ("nominal", 1200.0), ("near capacity", 1900.0)];
pub const FAULTS: [ActuatorFault; 4] =
    [ActuatorFault::SupplyLoss, ActuatorFault::Leakage, ActuatorFault::ValveStuck, ActuatorFault::HardOver];
