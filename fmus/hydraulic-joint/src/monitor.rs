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
    /// Take one sample `dt` after the previous one.
    pub fn sample(&mut self, nominal: &Nominal, settings: &Settings, m: &Measurement, dt: f64) {
        // The nominal valve, driven by the same command over the sample (exact enough at 1 kHz
        // against a 50 Hz valve: a sub-stepped explicit update).
        let (w, z) = (nominal.valve_frequency, nominal.valve_damping);
        let substeps = ((dt * w * 20.0).ceil() as usize).max(1);
        let h = dt / substeps as f64;
        for _ in 0..substeps {
            let [x, v] = self.spool_model;
            let acc = w * w * (m.command - x) - 2.0 * z * w * v;
            let v_next = if (x >= 1.0 && acc > 0.0) || (x <= -1.0 && acc < 0.0) { 0.0 } else { v + h * acc };
            self.spool_model = [(x + h * v_next).clamp(-1.0, 1.0), v_next];
        }
        let alpha = if settings.filter > 0.0 { 1.0 - (-dt / settings.filter).exp() } else { 1.0 };
        let terms = nominal.flow(m.spool, m.supply, m.load) - nominal.displacement * m.theta_dot - nominal.leakage * m.load;
        let compressibility = nominal.volume / (4.0 * nominal.bulk_modulus);
        // The filters start from the joint's initial rest at zero pressure (Default), so that
        // the filtered flow terms and the derivative of the filtered pressure stay consistent.
        let previous_load = self.load_filtered;
        self.flow_terms += alpha * (terms - self.flow_terms);
        self.load_filtered += alpha * (m.load - self.load_filtered);
        self.spool_residual += alpha * (m.spool - self.spool_model[0] - self.spool_residual);
        let unbalance = self.flow_terms - compressibility * (self.load_filtered - previous_load) / dt;
        self.flow_residual = unbalance * m.load.signum() / nominal.rated_flow();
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
