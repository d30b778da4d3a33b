//! One degree of freedom of the report's hydraulic test-bed: two redundant rotary actuators on
//! one shaft, each 2100 N·m at full supply pressure. Standard servo-hydraulics (H. E. Merritt,
//! *Hydraulic Control Systems*, Wiley 1967, ch. 5-6; also Jelali & Kroll, *Hydraulic Servo-
//! systems*, Springer 2003), for each actuator a:
//!
//!   servo valve   ẍ_v = ω_v² (u − x_v) − 2 ζ_v ω_v ẋ_v,  |x_v| ≤ 1 (fraction of the stroke)
//!   orifice       Q = C_d w x_max x_v √((P_s − sgn(x_v) P_L) / ρ)
//!   pressure      (V_t / 4β_e) Ṗ_L = Q − D_m θ̇ − C_tp P_L
//!   torque        T_a = D_m P_L,   shaft torque T = T_A + T_B.
//!
//! An inner pressure loop turns the torque command into valve commands: each actuator is asked
//! for a load pressure P*_a (half the command each), e = (P*_a − P_L) / P_s,
//! u = k_p e + k_i ∫e + D_m θ̇ / Q_rated (load-flow feedforward: the flow the moving shaft
//! takes, so that the loop only makes up for leakage and compressibility; the integral is
//! clamped so that k_i ∫e stays within the valve's stroke).
//!
//! The joint's own monitor ([`monitor`]) samples what the hardware measures (supply and load
//! pressures, spool LVDT, each with seeded Gaussian noise, every `monitor_period`) and decides
//! per actuator: healthy, or which fault. Redundancy management (`redundancy` on) follows that
//! decision, never the injected fault: a failed actuator's bypass opens (its leakage becomes
//! `C_bypass`) and the healthy one takes the whole command less what the failed one still
//! pushes; off, the targets stay half the command each. `capacity` counts the actuators the
//! monitor calls healthy; both failed, the joint is `locked` (its brake is the arm's business:
//! the torque targets are zero and the output says so).
//!
//! An open bypass is wide (`C_bypass` = 1e-9: a few N·m of drag at the joint's rates), so its
//! chamber settles in V_t / (4 β_e C_bypass) = 36 µs, 1/28 of a monitor period. That is the
//! only fast mode, and an explicit integrator would have to follow it (9 Dormand-Prince steps a
//! millisecond, against 2.4 for a healthy joint). With `bypass_quasi_steady` (the default) that
//! chamber's pressure is taken where its flow balances, C_bypass P_L = Q − D_m θ̇ (Ṗ_L = 0, the
//! singular-perturbation limit: the 36 µs lag dropped); off, it is integrated.
//!
//! Faults per actuator (enumeration inputs `fault_A`, `fault_B`, switchable by scenario events):
//! loss of supply pressure, internal leakage × `leak_factor`, valve stuck where it is, valve
//! hard-over (x_v = +1); see [`ActuatorFault`].
//!
//! Sizing: P_s = 21 MPa and D_m = 1e-4 m³/rad give D_m P_s = 2100 N·m per actuator; with
//! V_t = 2e-4 m³, β_e = 1.4 GPa and a 38.5 kg·m² load (joint 1 of the RigidTwoLink defaults) one
//! actuator's hydraulic natural frequency √(4 β_e D_m² / (V_t J)) is 85 rad/s (13.6 Hz), both
//! together √2 × that.

pub mod monitor;

use fmu_abi::{DefaultExperiment, Model, Variable};
use monitor::{ActuatorMonitor, Health, Measurement, Nominal, Period, Settings};
use nalgebra::SVector;
use ode::{Integrator, Method};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

fmu_abi::enumeration! {
    /// What goes wrong with one actuator (the numbers of the first interface, still valid).
    pub enum ActuatorFault: "ActuatorFault", "Fault of a servo-hydraulic actuator" {
        #[default]
        None = 0 => "none", "healthy",
        SupplyLoss = 1 => "supply_loss", "supply pressure lost",
        Leakage = 2 => "leakage", "internal leakage multiplied by leak_factor",
        ValveStuck = 3 => "valve_stuck", "servo-valve spool stuck where it is",
        HardOver = 4 => "hard_over", "servo-valve spool driven fully open",
    }
}

fmu_abi::enumeration! {
    /// The embedded Runge–Kutta pair the joint integrates with ([`ode::Method`]).
    pub enum Integration: "Integration", "Embedded Runge-Kutta pair of the joint's integrator" {
        DormandPrince5 = 0 => "dormand_prince_5", "Dormand-Prince 5(4): about 2 steps of 6 evaluations a millisecond at rtol 1e-8",
        #[default]
        Verner7 = 1 => "verner_7", "Verner's 7(6): one step of 10 evaluations a millisecond at rtol 1e-8, and closer to a tight reference",
    }
}

type State = SVector<f64, 8>;
/// Per actuator: spool x_v, its rate, load pressure P_L, integral of the pressure error.
const PER: usize = 4;
type Actuator = SVector<f64, PER>;

/// Actuator a's part of the state.
fn actuator(y: &State, a: usize) -> Actuator {
    y.fixed_rows::<PER>(PER * a).into_owned()
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct HydraulicJoint {
    pub supply_pressure: f64,
    pub displacement: f64,
    pub volume: f64,
    pub bulk_modulus: f64,
    pub leakage: f64,
    pub leak_factor: f64,
    pub bypass: f64,
    pub discharge: f64,
    pub area_gradient: f64,
    pub stroke: f64,
    pub density: f64,
    pub valve_frequency: f64,
    pub valve_damping: f64,
    pub loop_gain: f64,
    pub loop_integral: f64,
    pub feedforward: bool,
    pub load_inertia: f64,
    pub redundancy: bool,
    pub bypass_quasi_steady: bool,
    pub rtol: f64,
    pub integration: Integration,
    // The monitor: sensors, sample period, thresholds.
    pub monitor_period: f64,
    pub noise_pressure: f64,
    pub noise_spool: f64,
    pub seed: i32,
    pub settings: Settings,
    // Inputs.
    pub torque_command: f64,
    pub theta_dot: f64,
    pub fault: [ActuatorFault; 2],
    // State [x_v, ẋ_v, P_L] per actuator.
    state: State,
    solver: Integrator,
    monitors: [ActuatorMonitor; 2],
    rng: Noise,
    /// Monitor samples taken (sample k at k · monitor_period).
    samples: u64,
    /// The monitor's constants of a sample period.
    period: Period,
    /// Per actuator: the monitor had found it failed already at the sample before the last one
    /// (its bypass has been open for a sample period: [`Self::quasi_steady`]).
    bypass_settled: [bool; 2],
    /// Integrate both actuators even where they are twins (for the test that holds the two
    /// ways equal).
    #[serde(skip)]
    whole: bool,
    // Outputs.
    pub torque: f64,
    pub pressure: [f64; 2],
    pub spool: [f64; 2],
    pub health: [bool; 2],
    pub diagnosis: [Health; 2],
    pub flow_residual: [f64; 2],
    pub locked: bool,
    pub capacity: f64,
    pub natural_frequency: f64,
}

impl HydraulicJoint {
    /// Load pressure asked of each actuator, for load pressures `p`. Healthy pair: half the
    /// command each. One failed (and managed): the healthy one makes up the whole command
    /// minus what the bypassed one still pushes.
    #[inline(always)]
    fn targets(&self, p: [f64; 2]) -> [f64; 2] {
        let full = self.torque_command / self.displacement;
        let failed = |a: usize| self.diagnosis[a] != Health::Healthy;
        match (self.redundancy, failed(0), failed(1)) {
            (true, true, false) => [0.0, full - p[0]],
            (true, false, true) => [full - p[1], 0.0],
            (true, true, true) => [0.0, 0.0],
            _ => [0.5 * full, 0.5 * full],
        }
    }

    // The physics: the only place the injected fault is read (a test holds it to that).

    /// The supply pressure actuator a actually gets [Pa].
    #[inline(always)]
    fn supply_of(&self, a: usize) -> f64 {
        if self.fault[a] == ActuatorFault::SupplyLoss {
            0.0
        } else {
            self.supply_pressure
        }
    }

    /// Its leakage coefficient: the fault's, or the open bypass of a managed failure.
    #[inline(always)]
    fn leakage_of(&self, a: usize) -> f64 {
        if self.redundancy && self.diagnosis[a] != Health::Healthy {
            return self.bypass;
        }
        if self.fault[a] == ActuatorFault::Leakage {
            self.leakage * self.leak_factor
        } else {
            self.leakage
        }
    }

    /// Its spool position from the state's `x`: a hard-over valve is fully open.
    #[inline(always)]
    fn spool_of(&self, a: usize, x: f64) -> f64 {
        if self.fault[a] == ActuatorFault::HardOver {
            1.0
        } else {
            x.clamp(-1.0, 1.0)
        }
    }

    /// Whether actuator a's chamber pressure is at its flow balance rather than integrated: its
    /// managed failure's bypass has been open since the sample before (module doc; the
    /// millisecond after it opens is integrated, so that the drain of the chamber reaches the
    /// healthy actuator's target as it does).
    fn quasi_steady(&self, a: usize) -> bool {
        self.bypass_quasi_steady && self.redundancy && self.bypass_settled[a] && self.bypass > 0.0
    }

    /// The load pressure where actuator a's flow balances at spool state `x`: C P_L = Q(x_v,
    /// P_L) − D_m θ̇, C its leakage (the pressure equation at Ṗ_L = 0). Unique: the left side
    /// grows with P_L, Q does not. With σ the opening's sign and r = √(P_s − σ P_L), Q = σ k r
    /// (k = C_d w x_max |x_v| / √ρ) and C r² + k r − q = 0, q = C P_s + σ D_m θ̇; for q ≤ 0 the
    /// valve is shut against the chamber (Q = 0).
    fn balanced_pressure(&self, a: usize, x: f64, nominal: &Nominal) -> f64 {
        let (leakage, pumped, supply) = (self.leakage_of(a), self.displacement * self.theta_dot, self.supply_of(a));
        let opening = self.spool_of(a, x);
        let sigma = opening.signum();
        let q = leakage * supply + sigma * pumped;
        if q <= 0.0 {
            return -pumped / leakage;
        }
        let k = nominal.orifice * opening.abs() * self.density.recip().sqrt();
        // The root that is not the difference of near-equal numbers.
        let r = 2.0 * q / (k + (k * k + 4.0 * leakage * q).sqrt());
        sigma * (supply - r * r)
    }

    /// Actuator a's state `s` with its load pressure at the flow balance if it is `balanced`
    /// ([`Self::quasi_steady`], asked once per stretch of integration); else `s`.
    #[inline(always)]
    fn settled(&self, a: usize, s: &Actuator, nominal: &Nominal, balanced: bool) -> Actuator {
        let mut s = *s;
        if balanced {
            s[2] = self.balanced_pressure(a, s[0], nominal);
        }
        s
    }

    /// Whether its spool moves at all.
    #[inline(always)]
    fn spool_moves(&self, a: usize) -> bool {
        !matches!(self.fault[a], ActuatorFault::ValveStuck | ActuatorFault::HardOver)
    }

    /// The orifice's root for a fully open valve at nominal supply against load pressure `p`,
    /// in the direction the shaft moves (the feedforward's rated flow is `orifice` times it).
    #[inline(always)]
    fn rated_root(&self, nominal: &Nominal, p: f64) -> f64 {
        nominal.root(self.supply_pressure, self.theta_dot.signum() * p)
    }

    /// The pressure loop's valve command and the integrator's rate, for an actuator at state
    /// `s` whose valve fully open would pass `rated` (the joint's electronics: known to the
    /// monitor).
    #[inline(always)]
    fn command(&self, s: &Actuator, target: f64, rated: f64) -> (f64, f64) {
        let (p, z) = (s[2], s[3]);
        // Times 1/P_s, off the critical path as in `Nominal::root`.
        let error = (target - p) * self.supply_pressure.recip();
        // Load-flow feedforward: open the valve for the flow the moving shaft takes, so that
        // the loop only has to make up for leakage and compressibility.
        let feedforward = if self.feedforward && rated > 0.0 { self.displacement * self.theta_dot / rated } else { 0.0 };
        let command = (self.loop_gain * error + self.loop_integral * z + feedforward).clamp(-1.0, 1.0);
        // Anti-windup: stop integrating once the integral alone opens the valve fully.
        let dz =
            if (self.loop_integral * z >= 1.0 && error > 0.0) || (self.loop_integral * z <= -1.0 && error < 0.0) { 0.0 } else { error };
        (command, dz)
    }

    fn nominal(&self) -> Nominal {
        Nominal {
            supply: self.supply_pressure,
            displacement: self.displacement,
            volume: self.volume,
            bulk_modulus: self.bulk_modulus,
            leakage: self.leakage,
            orifice: self.discharge * self.area_gradient * self.stroke,
            density: self.density,
            valve_frequency: self.valve_frequency,
            valve_damping: self.valve_damping,
        }
    }

    /// The magnitudes the state's components take (the integrator's absolute tolerances are
    /// relative to them): the spool's full stroke, its rate at the valve's frequency, the
    /// supply pressure, and the pressure error's integral that opens the valve fully.
    fn typical(&self) -> Actuator {
        Actuator::new(1.0, self.valve_frequency, self.supply_pressure, 1.0 / self.loop_integral.abs().max(1e-3))
    }

    fn derivative(&self, y: &State, balanced: [bool; 2]) -> State {
        let nominal = self.nominal();
        // Not `[0, 1].map`: its drain is not always optimized away, and this is the hot path.
        let settled = |a: usize| self.settled(a, &actuator(y, a), &nominal, balanced[a]);
        let s = [settled(0), settled(1)];
        let targets = self.targets([s[0][2], s[1][2]]);
        let rate = |a: usize| self.actuator_rate(a, &s[a], targets[a], &nominal, balanced[a]);
        let (a, b) = (rate(0), rate(1));
        State::from_fn(|i, _| if i < PER { a[i] } else { b[i - PER] })
    }

    /// Whether the two actuators are one twice: the same fault and diagnosis, and the same
    /// state bit for bit. Their rates are then equal too (the targets depend on the pressures
    /// only when exactly one has failed), so one of them stands for both.
    fn twins(&self) -> bool {
        self.fault[0] == self.fault[1]
            && self.diagnosis[0] == self.diagnosis[1]
            && actuator(&self.state, 0).map(f64::to_bits) == actuator(&self.state, 1).map(f64::to_bits)
    }

    /// ṡ of actuator a at state `s` (settled) asked for load pressure `target`; a quasi-steady
    /// pressure does not move.
    #[inline(always)]
    fn actuator_rate(&self, a: usize, s: &Actuator, target: f64, nominal: &Nominal, balanced: bool) -> Actuator {
        let (x, v, p) = (s[0], s[1], s[2]);
        let rated_root = self.rated_root(nominal, p);
        let (command, dz) = self.command(s, target, nominal.orifice * rated_root);
        let (dx, dv) = if self.spool_moves(a) {
            let acc = self.valve_frequency.powi(2) * (command - x) - 2.0 * self.valve_damping * self.valve_frequency * v;
            // At a stop the spool cannot move further out.
            if (x >= 1.0 && v >= 0.0 && acc > 0.0) || (x <= -1.0 && v <= 0.0 && acc < 0.0) {
                (0.0, -v / 1e-3)
            } else {
                (v, acc)
            }
        } else {
            (0.0, 0.0)
        };
        // The valve's orifice: the rated one's root where it sees the same pressure drop
        // (full supply, opening in the direction the shaft moves), as it mostly does.
        let (opening, supply) = (self.spool_of(a, x), self.supply_of(a));
        let same = supply == self.supply_pressure && opening.signum() == self.theta_dot.signum();
        let flow = nominal.orifice * opening * if same { rated_root } else { nominal.root(supply, opening.signum() * p) };
        let dp = if balanced {
            0.0
        } else {
            4.0 * self.bulk_modulus / self.volume * (flow - self.displacement * self.theta_dot - self.leakage_of(a) * p)
        };
        Actuator::new(dx, dv, dp, dz)
    }

    /// The state's quasi-steady pressures at their balance.
    fn settle(&mut self) {
        let nominal = self.nominal();
        for a in 0..2 {
            let s = self.settled(a, &actuator(&self.state, a), &nominal, self.quasi_steady(a));
            self.state[PER * a + 2] = s[2];
        }
    }

    /// The monitor's sample: what the transducers read (with noise), then its decision.
    fn sample_monitor(&mut self) {
        let y = self.state;
        let targets = self.targets([y[2], y[PER + 2]]);
        let (nominal, period) = (self.nominal(), self.period);
        let commands = [0, 1].map(|a| {
            let rated = nominal.orifice * self.rated_root(&nominal, y[PER * a + 2]);
            self.command(&actuator(&y, a), targets[a], rated).0
        });
        // Twin actuators' nominal valves are one valve (bit for bit).
        let valve_a = self.monitors[0].valve_after(&nominal, &period, commands[0]);
        let valve_b = if self.monitors[1].same_valve(&self.monitors[0]) && commands[1].to_bits() == commands[0].to_bits() {
            valve_a
        } else {
            self.monitors[1].valve_after(&nominal, &period, commands[1])
        };
        for (a, valve) in [valve_a, valve_b].into_iter().enumerate() {
            self.bypass_settled[a] = self.diagnosis[a] != Health::Healthy;
            let noise: [f64; 3] = std::array::from_fn(|_| StandardNormal.sample(&mut self.rng.0));
            let m = Measurement {
                supply: self.supply_of(a) + self.noise_pressure * noise[0],
                load: y[PER * a + 2] + self.noise_pressure * noise[1],
                spool: self.spool_of(a, y[PER * a]) + self.noise_spool * noise[2],
                command: commands[a],
                theta_dot: self.theta_dot,
            };
            self.monitors[a].sample(&nominal, &self.settings, &period, &m, valve);
            self.diagnosis[a] = self.monitors[a].health;
            self.flow_residual[a] = self.monitors[a].flow_residual;
        }
    }
}

/// The transducers' noise generator, seeded at initialization.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Noise(ChaCha8Rng);

impl Default for Noise {
    fn default() -> Self {
        Noise(ChaCha8Rng::seed_from_u64(0))
    }
}

impl Model for HydraulicJoint {
    const NAME: &'static str = "HydraulicJoint";
    const DESCRIPTION: &'static str =
        "One joint, two redundant servo-hydraulic rotary actuators of 2100 N.m each, with faults and redundancy management";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<HydraulicJoint>;
        let mut vars = vec![
            V::parameter("P_s", 21e6, "Pa", "Supply pressure (21 MPa: 2100 N.m per actuator with D_m)", |m| &mut m.supply_pressure).within((1e5, 1e8)),
            V::parameter("D_m", 1e-4, "m3", "Volumetric displacement per radian of each actuator [m3/rad]", |m| &mut m.displacement).within((1e-9, 1e-2)),
            V::parameter("V_t", 2e-4, "m3", "Total trapped volume of each actuator", |m| &mut m.volume).within((1e-8, 0.1)),
            V::parameter("beta_e", 1.4e9, "Pa", "Effective bulk modulus of the oil", |m| &mut m.bulk_modulus).within((1e7, 1e10)),
            V::parameter("C_tp", 1e-12, "", "Total leakage coefficient [m3/(s.Pa)]", |m| &mut m.leakage).within((0.0, 1e-9)),
            V::parameter("leak_factor", 20.0, "", "Leakage multiplier of fault 2", |m| &mut m.leak_factor).within((0.0, 1e3)),
            V::parameter("C_bypass", 1e-9, "", "Leakage of a failed actuator's open bypass [m3/(s.Pa)]", |m| &mut m.bypass).within((0.0, 1e-6)),
            V::parameter("C_d", 0.61, "", "Orifice discharge coefficient", |m| &mut m.discharge).within((0.01, 1.0)),
            V::parameter("w", 2.09e-3, "m", "Orifice area gradient of the spool", |m| &mut m.area_gradient).within((1e-8, 0.1)),
            V::parameter("x_max", 1e-3, "m", "Spool stroke at full command", |m| &mut m.stroke).within((1e-5, 0.01)),
            V::parameter("rho", 850.0, "kg/m3", "Oil density", |m| &mut m.density).within((100.0, 2000.0)),
            V::parameter("omega_v", 2.0 * std::f64::consts::PI * 50.0, "1/s", "Servo-valve natural frequency [rad/s]", |m| {
                &mut m.valve_frequency
            }).within((1.0, 1e4)),
            V::parameter("zeta_v", 0.7, "", "Servo-valve damping ratio", |m| &mut m.valve_damping).within((0.0, 10.0)),
            V::parameter("k_p", 0.5, "", "Pressure-loop proportional gain (valve fraction per supply pressure of error)", |m| {
                &mut m.loop_gain
            }).within((0.0, 10.0))
            .tunable(),
            V::parameter("k_i", 100.0, "1/s", "Pressure-loop integral gain", |m| &mut m.loop_integral).within((0.0, 1e4)).tunable(),
            V::boolean_parameter("flow_feedforward", true, "Open the valve for the flow D_m theta_dot the moving shaft takes", |m| {
                &mut m.feedforward
            }),
            V::parameter("J_load", 38.5, "kg.m2", "Load inertia, for the natural-frequency output only", |m| &mut m.load_inertia).within((1e-3, 1e4)),
            V::boolean_parameter(
                "redundancy",
                true,
                "Redundancy management: bypass a failed actuator, give its share to the healthy one",
                |m| &mut m.redundancy,
            ),
            V::boolean_parameter(
                "bypass_quasi_steady",
                true,
                "An open bypass's chamber pressure at its flow balance (it settles in V_t/(4 beta_e C_bypass), 36 us at the defaults); false: integrated",
                |m| &mut m.bypass_quasi_steady,
            ),
            // With Verner's pair a healthy joint takes one step per monitor sample at 1e-8, and the
            // FDI campaign's 976 runs keep every isolation of the joints at 1e-10 (README, the
            // loop's levers).
            V::integrator_tolerance(1e-8, Integrator::RTOL_RANGE, |m| &mut m.rtol),
            V::parameter("monitor_period", 1e-3, "s", "Sample period of the joint monitor and its transducers", |m| &mut m.monitor_period).within((1e-4, 0.1)),
            V::parameter("noise_pressure", 0.05e6, "Pa", "Noise (standard deviation) of the supply and load pressure transducers", |m| {
                &mut m.noise_pressure
            }).within((0.0, 1e7)),
            V::parameter("noise_spool", 0.005, "", "Noise of the spool LVDT (fraction of stroke)", |m| &mut m.noise_spool).within((0.0, 1.0)),
            V::integer_parameter("seed", 1, "Seed of the transducers' noise (same seed, same run)", |m| &mut m.seed).within((0.0, i32::MAX as f64)),
            V::parameter("supply_fraction", 0.5, "", "Monitor: supply lost below this fraction of P_s", |m| {
                &mut m.settings.supply_fraction
            }).within((0.0, 1.0)),
            V::parameter("spool_threshold", 0.1, "", "Monitor: spool off its nominal response by more (fraction of stroke)", |m| {
                &mut m.settings.spool_threshold
            }).within((0.0, 10.0)),
            V::parameter("flow_threshold", 0.05, "", "Monitor: flow unbalance beyond this fraction of the rated flow is leakage", |m| {
                &mut m.settings.flow_threshold
            }).within((0.0, 10.0)),
            V::parameter("monitor_filter", 0.01, "s", "Monitor: time constant of the residuals' low-pass", |m| &mut m.settings.filter).within((0.0, 10.0)),
            V::integer_parameter("monitor_confirm", 5, "Monitor: samples in a row beyond a threshold before a decision", |m| {
                &mut m.settings.confirm
            }).within((0.0, 100_000.0)),
            V::integer_parameter("supply_confirm", 2, "Monitor: samples in a row below the supply threshold before a decision", |m| {
                &mut m.settings.supply_confirm
            }).within((0.0, 100_000.0)),
            V::input("torque_command", 0.0, "N.m", "Commanded shaft torque", |m| &mut m.torque_command),
            V::input("theta_dot", 0.0, "rad/s", "Joint rate (flow taken by the moving actuators)", |m| &mut m.theta_dot),
        ];
        for (a, name) in ["A", "B"].into_iter().enumerate() {
            vars.push(V::enumeration_input(format!("fault_{name}"), ActuatorFault::None, format!("Fault of actuator {name}"), move |m| {
                &mut m.fault[a]
            }));
        }
        vars.push(V::output("torque", "N.m", "Delivered shaft torque, sum of both actuators", |m| &mut m.torque));
        for (a, name) in ["A", "B"].into_iter().enumerate() {
            vars.push(V::output(format!("P_{name}"), "Pa", format!("Load pressure of actuator {name}"), move |m| &mut m.pressure[a]));
            vars.push(V::output(format!("x_v_{name}"), "", format!("Spool position of actuator {name} (fraction of stroke)"), move |m| {
                &mut m.spool[a]
            }));
            vars.push(
                V::boolean_output(format!("healthy_{name}"), format!("The monitor finds actuator {name} healthy"), move |m| {
                    &mut m.health[a]
                })
                .without_feedthrough(),
            );
            vars.push(
                V::enumeration_output(format!("diagnosis_{name}"), format!("The monitor's decision about actuator {name}"), move |m| {
                    &mut m.diagnosis[a]
                })
                .without_feedthrough(),
            );
            vars.push(
                V::output(
                    format!("flow_residual_{name}"),
                    "",
                    format!("Monitor: flow unbalance of actuator {name} (fraction of rated flow)"),
                    move |m| &mut m.flow_residual[a],
                )
                .without_feedthrough(),
            );
        }
        vars.push(
            V::output("capacity", "N.m", "Torque capacity left: D_m P_s per actuator the monitor finds healthy", |m| &mut m.capacity)
                .without_feedthrough(),
        );
        vars.push(
            V::boolean_output("locked", "Both actuators failed: the joint is locked by its brake", |m| &mut m.locked).without_feedthrough(),
        );
        vars.push(V::output("omega_h", "1/s", "Hydraulic natural frequency of one actuator with J_load [rad/s]", |m| {
            &mut m.natural_frequency
        }));
        // Last, so that the value references before it stay those of earlier releases.
        vars.push(V::enumeration_parameter("integration", Integration::Verner7, "The internal integrator's Runge-Kutta pair", |m| {
            &mut m.integration
        }));
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        // The physics' sizes divide or take roots: positive. Leakages, damping, noise and the
        // monitor's thresholds are a size or nothing: not negative. A zero orifice, say, would
        // make the monitor's flow residual (a fraction of the rated flow) infinite.
        let s = &self.settings;
        let positive = [
            ("P_s", self.supply_pressure),
            ("D_m", self.displacement),
            ("V_t", self.volume),
            ("beta_e", self.bulk_modulus),
            ("rho", self.density),
            ("C_d", self.discharge),
            ("w", self.area_gradient),
            ("x_max", self.stroke),
            ("omega_v", self.valve_frequency),
            ("J_load", self.load_inertia),
            ("monitor_period", self.monitor_period),
        ];
        let not_negative = [
            ("C_tp", self.leakage),
            ("leak_factor", self.leak_factor),
            ("C_bypass", self.bypass),
            ("zeta_v", self.valve_damping),
            ("noise_pressure", self.noise_pressure),
            ("noise_spool", self.noise_spool),
            ("supply_fraction", s.supply_fraction),
            ("spool_threshold", s.spool_threshold),
            ("flow_threshold", s.flow_threshold),
            ("monitor_filter", s.filter),
        ];
        let sizes =
            positive.map(|(name, value)| (name, value, false)).into_iter().chain(not_negative.map(|(name, value)| (name, value, true)));
        for (name, value, zero_allowed) in sizes {
            if !((value > 0.0 || (zero_allowed && value == 0.0)) && value.is_finite()) {
                let bound = if zero_allowed { "finite and not negative" } else { "positive and finite" };
                return Err(format!("{name} = {value} must be {bound}"));
            }
        }
        for (name, count) in [("monitor_confirm", self.settings.confirm), ("supply_confirm", self.settings.supply_confirm)] {
            if count < 0 {
                return Err(format!("{name} = {count} must not be negative (samples in a row)"));
            }
        }
        self.state = State::zeros();
        let method = match self.integration {
            Integration::DormandPrince5 => Method::DormandPrince5,
            Integration::Verner7 => Method::Verner7,
        };
        self.solver = Integrator::with_rtol(self.rtol)?.with_method(method);
        self.monitors = Default::default();
        self.diagnosis = [Health::Healthy; 2];
        self.rng = Noise(ChaCha8Rng::seed_from_u64(self.seed as u64));
        self.samples = 0;
        self.period = Period::new(&self.nominal(), &self.settings, self.monitor_period);
        self.bypass_settled = [false; 2];
        Ok(())
    }

    fn update_outputs(&mut self) {
        let y = self.state;
        for a in 0..2 {
            self.spool[a] = self.spool_of(a, y[PER * a]);
            self.pressure[a] = y[PER * a + 2];
            self.health[a] = self.diagnosis[a] == Health::Healthy;
        }
        self.torque = self.displacement * (self.pressure[0] + self.pressure[1]);
        self.capacity = self.health.iter().filter(|h| **h).count() as f64 * self.displacement * self.supply_pressure;
        self.locked = !self.health[0] && !self.health[1];
        self.natural_frequency = (4.0 * self.bulk_modulus * self.displacement.powi(2) / (self.volume * self.load_inertia)).sqrt();
    }

    fn check_step(&self, _time: f64, step: f64) -> Result<(), String> {
        // Each monitor sample is a stop of the integrator: bound the work of one step.
        let samples = step / self.monitor_period;
        if samples > 1e6 {
            return Err(format!("a step of {step} s is {samples:.0} monitor samples of {} s (at most 1e6 per step)", self.monitor_period));
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        // Integrate to each monitor sample inside (time, time + step], sample there, go on.
        let end = time + step;
        let mut t = time;
        loop {
            let mut next = (self.samples + 1) as f64 * self.monitor_period;
            if next < t - 1e-9 * self.monitor_period {
                // A run that starts late (or a restored state): the samples before it are past.
                self.samples = (t / self.monitor_period).floor() as u64;
                next = (self.samples + 1) as f64 * self.monitor_period;
            }

            let (to, sample) = if next <= end + 1e-9 * self.monitor_period { (next.max(t), true) } else { (end, false) };
            let (mut solver, mut y) = (self.solver, self.state);
            if to > t {
                let typical = self.typical();
                let balanced = [0, 1].map(|a| self.quasi_steady(a));
                if self.twins() && !self.whole {
                    // One actuator for both: half the work, the same numbers (tested).
                    let nominal = self.nominal();
                    let mut s = actuator(&y, 0);
                    let rate = |_: f64, s: &Actuator| {
                        let s = self.settled(0, s, &nominal, balanced[0]);
                        self.actuator_rate(0, &s, self.targets([s[2], s[2]])[0], &nominal, balanced[0])
                    };
                    solver.integrate_repeated(rate, t, to, &mut s, &typical, 2)?;
                    y = State::from_fn(|i, _| s[i % PER]);
                } else {
                    let typical = State::from_fn(|i, _| typical[i % PER]);
                    solver.integrate_scaled(|_, y| self.derivative(y, balanced), t, to, &mut y, &typical)?;
                }
            }
            for a in 0..2 {
                y[PER * a] = self.spool_of(a, y[PER * a]);
            }
            (self.solver, self.state, t) = (solver, y, to);
            self.settle();
            if !sample {
                return Ok(());
            }
            self.samples += 1;
            self.sample_monitor();
        }
    }
}

fmu_abi::export_fmu!(HydraulicJoint);

#[cfg(test)]
mod tests {
    use super::*;

    /// Initialize, then step for `seconds`; the delivered torque after each step.
    fn run(joint: &mut HydraulicJoint, seconds: f64, h: f64) -> Vec<f64> {
        joint.initialize().unwrap();
        run_on(joint, seconds, h)
    }

    #[test]
    fn one_actuator_is_2100_n_m_and_the_natural_frequency_is_85_rad_s() {
        let mut j = HydraulicJoint::new();
        j.update_outputs();
        assert!((j.displacement * j.supply_pressure - 2100.0).abs() < 1e-9);
        assert!((j.natural_frequency - 85.28).abs() < 0.05, "{}", j.natural_frequency);
        // Stalled (θ̇ = 0), actuator A failed and bypassed: B alone holds 2000 N.m.
        let mut j =
            HydraulicJoint { torque_command: 2000.0, fault: [ActuatorFault::SupplyLoss, ActuatorFault::None], ..HydraulicJoint::new() };
        let torque = run(&mut j, 0.5, 1e-3);
        assert!((torque.last().unwrap() - 2000.0).abs() < 20.0, "{}", torque.last().unwrap());
        assert_eq!((j.diagnosis[0], j.capacity), (Health::SupplyLost, 2100.0));
    }

    #[test]
    fn a_parameter_out_of_range_is_named_at_initialization() {
        let refused = |edit: fn(&mut HydraulicJoint)| {
            let mut j = HydraulicJoint::new();
            edit(&mut j);
            j.initialize().unwrap_err()
        };
        assert!(HydraulicJoint::new().initialize().is_ok(), "the defaults are in range");
        assert_eq!(refused(|j| j.supply_pressure = f64::INFINITY), "P_s = inf must be positive and finite");
        assert_eq!(refused(|j| j.volume = 0.0), "V_t = 0 must be positive and finite");
        assert_eq!(refused(|j| j.noise_spool = -0.1), "noise_spool = -0.1 must be finite and not negative");
        // The orifice: zero made the monitor's flow residual infinite.
        assert_eq!(refused(|j| j.area_gradient = 0.0), "w = 0 must be positive and finite");
        assert_eq!(refused(|j| j.load_inertia = -1.0), "J_load = -1 must be positive and finite");
        assert_eq!(refused(|j| j.settings.supply_confirm = -1), "supply_confirm = -1 must not be negative (samples in a row)");
    }

    #[test]
    fn results_do_not_depend_on_the_communication_step() {
        let command = |h: f64| {
            let mut j = HydraulicJoint { torque_command: 800.0, theta_dot: 0.3, ..HydraulicJoint::new() };
            run(&mut j, 0.6, h)
        };
        let (fine, coarse) = (command(1e-3), command(2e-3));
        for k in 0..coarse.len() {
            let a = fine[2 * k + 1];
            assert!((a - coarse[k]).abs() < 1e-5 * 800.0, "t = {}: {a} vs {}", (k + 1) as f64 * 2e-3, coarse[k]);
        }
        assert!((fine.last().unwrap() - 800.0).abs() < 8.0, "tracks the command: {}", fine.last().unwrap());
    }

    #[test]
    fn verner_and_dormand_prince_give_the_same_torque() {
        // Two integrators of different order at rtol 1e-8 on a moving shaft with the command
        // changing at every step, then a supply loss: they agree to the tolerance's order
        // (1e-8 of the 2100 N.m scale is 2e-5 N.m; allowed 100 times that, measured 4.5e-6).
        let torques = |integration: Integration| {
            let mut j = HydraulicJoint { integration, theta_dot: 0.3, ..HydraulicJoint::new() };
            j.initialize().unwrap();
            let mut torque = Vec::new();
            for k in 0..600 {
                j.torque_command = 800.0 + 400.0 * (k as f64 * 0.02).sin();
                j.fault[0] = if k >= 300 { ActuatorFault::SupplyLoss } else { ActuatorFault::None };
                torque.extend(run_on(&mut j, 1e-3, 1e-3));
            }
            torque
        };
        let (verner, dormand_prince) = (torques(Integration::Verner7), torques(Integration::DormandPrince5));
        let worst = verner.iter().zip(&dormand_prince).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 2e-3, "largest difference {worst} N.m");
        assert!(worst > 0.0, "two integrators, the same bits");
    }

    #[test]
    fn redundancy_management_keeps_the_torque_after_a_supply_loss() {
        let after_loss = |redundancy: bool| {
            let mut j = HydraulicJoint { torque_command: 1000.0, redundancy, ..HydraulicJoint::new() };
            run(&mut j, 0.2, 1e-3);
            j.fault[0] = ActuatorFault::SupplyLoss;
            *run_on(&mut j, 0.3, 1e-3).last().unwrap()
        };
        let (with, without) = (after_loss(true), after_loss(false));
        assert!((with - 1000.0).abs() < 15.0, "with management: {with}");
        assert!(without < 700.0, "without: {without}");
    }

    #[test]
    fn leakage_stuck_and_hard_over_faults_are_diagnosed_and_contained_by_the_healthy_actuator() {
        for (fault, diagnosis) in [
            (ActuatorFault::Leakage, Health::Leakage),
            (ActuatorFault::ValveStuck, Health::ValveStuck),
            (ActuatorFault::HardOver, Health::HardOver),
        ] {
            let mut j = HydraulicJoint { torque_command: 600.0, ..HydraulicJoint::new() };
            run(&mut j, 0.2, 1e-3);
            j.fault[1] = fault;
            run_on(&mut j, 0.1, 1e-3);
            // A valve stuck in steady state is invisible (and harmless) until the command moves.
            j.torque_command = 900.0;
            let torque = *run_on(&mut j, 0.4, 1e-3).last().unwrap();
            assert!((torque - 900.0).abs() < 10.0, "fault {fault:?}: {torque}");
            assert_eq!((j.diagnosis, j.capacity, j.locked), ([Health::Healthy, diagnosis], 2100.0, false), "{fault:?}");
        }
        // Unmanaged, a hard-over valve drives its actuator to the supply pressure.
        let mut j = HydraulicJoint { torque_command: 600.0, redundancy: false, ..HydraulicJoint::new() };
        run(&mut j, 0.2, 1e-3);
        j.fault[1] = ActuatorFault::HardOver;
        run_on(&mut j, 0.5, 1e-3);
        assert!(j.pressure[1] > 0.9 * j.supply_pressure, "{}", j.pressure[1]);
    }

    #[test]
    fn twin_actuators_integrated_as_one_give_the_numbers_of_both_bit_for_bit() {
        // Healthy, then the same fault on both (still twins), then a supply loss on A alone.
        let history = |whole: bool| {
            let mut j = HydraulicJoint { torque_command: 700.0, theta_dot: 0.4, whole, ..HydraulicJoint::new() };
            let mut torque = run(&mut j, 0.15, 1e-3);
            let twins_when_healthy = j.twins();
            j.fault = [ActuatorFault::Leakage; 2];
            j.torque_command = -500.0;
            torque.extend(run_on(&mut j, 0.15, 1e-3));
            j.fault[0] = ActuatorFault::SupplyLoss;
            torque.extend(run_on(&mut j, 0.1, 1e-3));
            (torque.iter().map(|t| t.to_bits()).collect::<Vec<_>>(), j.state.map(f64::to_bits), j.diagnosis, twins_when_healthy, j.twins())
        };
        let (twin, whole) = (history(false), history(true));
        assert!(twin.3 && !twin.4, "the twin path was taken, then left");
        assert_eq!(twin, whole);
    }

    #[test]
    fn the_balanced_pressure_balances_the_flow() {
        // Against the monitor's own orifice formula (`Nominal::flow`, written apart).
        let mut j = HydraulicJoint { redundancy: true, ..HydraulicJoint::new() };
        j.diagnosis = [Health::SupplyLost, Health::Leakage];
        let nominal = j.nominal();
        let mut worst = 0.0f64;
        for fault in [ActuatorFault::SupplyLoss, ActuatorFault::None, ActuatorFault::HardOver] {
            j.fault = [fault; 2];
            for theta_dot in [-2.0, -0.3, -1e-6, 0.0, 1e-6, 0.3, 2.0] {
                j.theta_dot = theta_dot;
                for x in [-1.5, -1.0, -0.4, -1e-9, -0.0, 0.0, 1e-9, 0.15, 1.0] {
                    for a in 0..2 {
                        let p = j.balanced_pressure(a, x, &nominal);
                        let unbalance = nominal.flow(j.spool_of(a, x), j.supply_of(a), p) - j.displacement * theta_dot - j.bypass * p;
                        // Relative to the largest term: the flow a whole stroke passes.
                        worst = worst.max(unbalance.abs() / nominal.rated_flow());
                    }
                }
            }
        }
        // A few roundings of terms of the size of the rated flow.
        assert!(worst < 1e-13, "{worst:e}");
    }

    #[test]
    fn an_open_bypass_at_its_balance_moves_the_joint_as_the_integrated_one() {
        // Supply lost on A, the joint moving and the command changing at every step.
        let history = |quasi_steady: bool| {
            let mut j = HydraulicJoint { bypass_quasi_steady: quasi_steady, ..HydraulicJoint::new() };
            j.initialize().unwrap();
            let mut out = Vec::new();
            for k in 0..600 {
                let t = k as f64 * 1e-3;
                j.theta_dot = 0.3 + 0.5 * (7.0 * t).sin();
                j.torque_command = 900.0 * (3.0 * t).cos();
                if k == 100 {
                    j.fault[0] = ActuatorFault::SupplyLoss;
                }
                j.do_step(t, 1e-3).unwrap();
                j.update_outputs();
                out.push((j.torque, j.pressure[0], j.diagnosis[0]));
            }
            out
        };
        let (balanced, integrated) = (history(true), history(false));
        let mut worst = [0.0f64; 2];
        for (k, (b, i)) in balanced.iter().zip(&integrated).enumerate() {
            assert_eq!(b.2, i.2, "the diagnosis at step {k}");
            if k <= 101 {
                // Up to the bypass's first millisecond (it opens at the sample ending step 100 or
                // 101), the same path bit for bit.
                assert_eq!((b.0.to_bits(), b.1.to_bits()), (i.0.to_bits(), i.1.to_bits()), "step {k}");
            }
            worst = [worst[0].max((b.0 - i.0).abs()), worst[1].max((b.1 - i.1).abs())];
        }
        assert_eq!(balanced[150].2, Health::SupplyLost, "the bypass is open");
        // What the balance drops is the chamber's lag: τ Ṗ_L, τ = V_t / (4 β_e C_bypass), and at
        // the balance Ṗ_L ≈ D_m θ̈ / C_bypass, |θ̈| ≤ 3.5 rad/s² here. The healthy actuator's
        // target follows A's pressure, so the torque may err by D_m times that twice.
        let j = HydraulicJoint::new();
        let lag = j.volume / (4.0 * j.bulk_modulus * j.bypass) * j.displacement * 3.5 / j.bypass;
        assert!(worst[1] < lag && worst[0] < 2.0 * j.displacement * lag, "{worst:?} against a lag of {lag} Pa");
        // And it is not nothing: the two are different models.
        assert!(worst[1] > 1e-3 * lag, "{worst:?}");
    }

    /// Step on from the current state and time (steps of whole monitor periods).
    fn run_on(joint: &mut HydraulicJoint, seconds: f64, h: f64) -> Vec<f64> {
        let n = (seconds / h).round() as usize;
        let start = joint.samples as f64 * joint.monitor_period;
        (0..n)
            .map(|k| {
                joint.do_step(start + k as f64 * h, h).unwrap();
                joint.update_outputs();
                joint.torque
            })
            .collect()
    }
}
