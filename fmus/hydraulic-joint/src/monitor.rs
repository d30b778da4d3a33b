//! The joint's own health monitor: per actuator, from what the hardware measures at each sample
//! (supply and load pressure transducers, the spool's LVDT, the pressure loop's own valve
//! command, the joint rate) — never from the injected fault. Three residuals, each against the
//! nominal actuator model (Merritt's equations, the same as the physics):
//!
//! - **supply**: the supply pressure below `supply_fraction` of nominal → supply lost;
//! - **spool**: the LVDT against a nominal valve driven by the same command (second-order lag,
//!   clamped stroke), low-pass filtered; beyond `spool_threshold` → valve stuck, or hard-over if
//!   the spool sits at its positive stop;
//! - **flow**: the continuity equation's unbalance Q(x_v, P_s, P_L) − D_m θ̇ − C_tp P_L −
//!   (V_t / 4β_e) Ṗ_L (every term filtered by one low-pass, so the derivative is that of the
//!   filtered pressure), signed by P_L, beyond `flow_threshold` × rated flow → leakage.
//!
//! A residual must stay beyond its threshold for `confirm` samples in a row (`supply_confirm`
//! for the supply's); a decision is latched (a failed actuator is bypassed and stays so).

use serde::{Deserialize, Serialize};

fmu_abi::enumeration! {
    /// What the monitor has decided about one actuator.
    pub enum Health: "ActuatorHealth", "The joint monitor's decision about one actuator" {
        #[default]
        Healthy = 0 => "healthy", "no fault seen",
        SupplyLost = 1 => "supply_lost", "supply pressure below the threshold",
        Leakage = 2 => "leakage", "flow unbalance of internal leakage",
        ValveStuck = 3 => "valve_stuck", "spool does not follow its command",
        HardOver = 4 => "hard_over", "spool at its positive stop against its command",
    }
}

/// One actuator's measurements at a sample (noise already added), and its valve command.
#[derive(Clone, Copy, Debug, Default)]
pub struct Measurement {
    /// Supply pressure [Pa].
    pub supply: f64,
    /// Load pressure P_L [Pa].
    pub load: f64,
    /// Spool position (fraction of stroke).
    pub spool: f64,
    /// The pressure loop's valve command (fraction of stroke; the joint's own electronics).
    pub command: f64,
    /// Joint rate [rad/s].
    pub theta_dot: f64,
}

/// The nominal actuator the residuals compare with (the joint's parameters).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Nominal {
    pub supply: f64,
    pub displacement: f64,
    pub volume: f64,
    pub bulk_modulus: f64,
    pub leakage: f64,
    /// C_d w x_max [m²].
    pub orifice: f64,
    pub density: f64,
    pub valve_frequency: f64,
    pub valve_damping: f64,
}

impl Nominal {
    /// Flow through the valve at opening x against load pressure p with supply `supply` [m³/s].
    pub fn flow(&self, x: f64, supply: f64, p: f64) -> f64 {
        let opening = x.clamp(-1.0, 1.0);
        self.orifice * opening * self.root(supply, opening.signum() * p)
    }

    /// The orifice's √(Δp / ρ) for supply `supply` against the load pressure `p` the opening
    /// works against (signed), zero where that is not positive [m/s].
    #[inline(always)]
    pub fn root(&self, supply: f64, p: f64) -> f64 {
        // Times 1/ρ, which does not wait for p: a division by ρ after the subtraction was on
        // the critical path of HydraulicJoint's rate (about 5 % of fdi_ekf's supply-loss run).
        ((supply - p).max(0.0) * self.density.recip()).sqrt()
    }

    /// The flow of a fully open valve at nominal supply and no load [m³/s].
    pub fn rated_flow(&self) -> f64 {
        self.orifice * (self.supply / self.density).sqrt()
    }
}

/// Thresholds and filter of the monitor.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Settings {
    pub supply_fraction: f64,
    pub spool_threshold: f64,
    pub flow_threshold: f64,
    /// Time constant of the residual low-pass [s].
    pub filter: f64,
    pub confirm: i32,
    /// Samples in a row for the supply residual: 10 MPa from nominal against 0.05 MPa of noise
    /// needs fewer, and every millisecond of an undetected supply loss drains that chamber.
    pub supply_confirm: i32,
}

/// What a sample's arithmetic takes from the parameters and the sample period, worked out once
/// at initialization (an `exp`, a `sqrt` and divisions that would otherwise be on every
/// actuator's sample).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Period {
    dt: f64,
    /// The nominal valve's explicit substeps over the sample, and their length.
    substeps: usize,
    h: f64,
    /// The residuals' low-pass weight per sample.
    alpha: f64,
    /// V_t / 4β_e [m³/Pa].
    compressibility: f64,
    rated_flow: f64,
}

impl Period {
    pub fn new(nominal: &Nominal, settings: &Settings, dt: f64) -> Self {
        // The nominal valve, sub-stepped (exact enough at 1 kHz against a 50 Hz valve).
        let substeps = ((dt * nominal.valve_frequency * 20.0).ceil() as usize).max(1);
        Period {
            dt,
            substeps,
            h: dt / substeps as f64,
            alpha: if settings.filter > 0.0 { 1.0 - (-dt / settings.filter).exp() } else { 1.0 },
            compressibility: nominal.volume / (4.0 * nominal.bulk_modulus),
            rated_flow: nominal.rated_flow(),
        }
    }
}

/// One actuator's monitor state.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct ActuatorMonitor {
    /// The nominal valve's spool and rate.
    spool_model: [f64; 2],
    spool_residual: f64,
    /// Filtered flow terms and filtered load pressure (its difference is the derivative).
    flow_terms: f64,
    load_filtered: f64,

    /// Samples in a row beyond each threshold: supply, spool, flow.
    counts: [i32; 3],
    pub health: Health,
    /// The flow residual [fraction of rated flow] and the spool residual, for the outputs.
    pub flow_residual: f64,
    pub spool_error: f64,
}

impl ActuatorMonitor {
    /// The nominal valve's spool and rate at the end of a sample in which it was driven by
    /// `command` (a sub-stepped explicit update of its second-order lag, clamped stroke).
    pub fn valve_after(&self, nominal: &Nominal, period: &Period, command: f64) -> [f64; 2] {
        let (w, z, h) = (nominal.valve_frequency, nominal.valve_damping, period.h);
        let mut spool = self.spool_model;
        for _ in 0..period.substeps {
            let [x, v] = spool;
            let acc = w * w * (command - x) - 2.0 * z * w * v;
            let v_next = if (x >= 1.0 && acc > 0.0) || (x <= -1.0 && acc < 0.0) { 0.0 } else { v + h * acc };
            spool = [(x + h * v_next).clamp(-1.0, 1.0), v_next];
        }
        spool
    }

    /// Whether [`Self::valve_after`] gives `other`'s numbers for the same command: the same
    /// nominal valve state bit for bit (twin actuators).
    pub fn same_valve(&self, other: &ActuatorMonitor) -> bool {
        self.spool_model.map(f64::to_bits) == other.spool_model.map(f64::to_bits)
    }

    /// Take one sample a period after the previous one, the nominal valve having come to
    /// `valve` ([`Self::valve_after`] for `m.command`).
    pub fn sample(&mut self, nominal: &Nominal, settings: &Settings, period: &Period, m: &Measurement, valve: [f64; 2]) {
        self.spool_model = valve;
        let (alpha, compressibility, dt) = (period.alpha, period.compressibility, period.dt);
        let terms = nominal.flow(m.spool, m.supply, m.load) - nominal.displacement * m.theta_dot - nominal.leakage * m.load;
        // The filters start from the joint's initial rest at zero pressure (Default), so that
        // the filtered flow terms and the derivative of the filtered pressure stay consistent.
        let previous_load = self.load_filtered;
        self.flow_terms += alpha * (terms - self.flow_terms);
        self.load_filtered += alpha * (m.load - self.load_filtered);
        self.spool_residual += alpha * (m.spool - self.spool_model[0] - self.spool_residual);
        let unbalance = self.flow_terms - compressibility * (self.load_filtered - previous_load) / dt;
        self.flow_residual = unbalance * m.load.signum() / period.rated_flow;
        self.spool_error = self.spool_residual;
        if self.health != Health::Healthy {
            return;
        }
        let beyond = [
            m.supply < settings.supply_fraction * nominal.supply,
            self.spool_residual.abs() > settings.spool_threshold,
            self.flow_residual > settings.flow_threshold,
        ];
        for (count, out) in self.counts.iter_mut().zip(beyond) {
            *count = if out { *count + 1 } else { 0 };
        }
        let confirmed = |k: usize| self.counts[k] >= if k == 0 { settings.supply_confirm } else { settings.confirm }.max(1);
        // A lost supply also unbalances the flow and may move the spool: it is asked first.
        self.health = if confirmed(0) {
            Health::SupplyLost
        } else if confirmed(1) {
            if m.spool > 0.98 && m.command < 0.9 {
                Health::HardOver
            } else {
                Health::ValveStuck
            }
        } else if confirmed(2) {
            Health::Leakage
        } else {
            Health::Healthy
        };
    }
}
