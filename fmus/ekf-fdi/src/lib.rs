//! Fault detection, isolation and replacement of a failed joint sensor (SAND97-0522, FDI
//! section, Figures 14-16). Sensors, in this order: encoder 1, tachometer 1, encoder 2,
//! tachometer 2; state x = [θ1, θ2, θ̇1, θ̇2]. Two schemes ([`Scheme`]), both with the report's
//! signal chain: each residual z − h(x_p) low-pass filtered (Butterworth, `bw_order`, 60 Hz at
//! 500 Hz), rectified, integrated over a window of 21 samples by Simpson's rule and divided by
//! the window's length; a flag (Boolean) when that metric exceeds its threshold.
//!
//! - `report` (the default), as the report describes it: one extended Kalman filter per
//!   failure mode (sensor s failed), each on the *closed-loop* model of the FDI example (the rigid
//!   arm under the computed-torque PD law, the reference as input), in which the controller sees
//!   the truth on the healthy sensors and, on sensor s, what it was actually given (the reading,
//!   or the estimate once replaced); it updates with the other three sensors. The nominal joint
//!   states are estimated by a linear Kalman filter on the healthy closed loop (ë + Kd ė + Kp e = 0
//!   per joint) with all four sensors: its residuals raise the flags (detection). At the first flag
//!   the failed sensor is the failure mode whose filter's residuals on the sensors it uses are the
//!   smallest ("the valid sensor data coalesce with the valid joint state").
//! - `reduced_filters` (the scheme before): filters on the open-loop arm driven by the torque
//!   inputs (the controller's commanded torque), one with all sensors and one without each;
//!   flag s from the discrepancy between sensor s and the filter without it; isolation by the
//!   smallest windowed normalised innovation.
//!
//! Both propagate state and covariance by the report's integrals ([`ekf`]). The filters start
//! from the first measurements plus `initial_error_*` with an assumed standard deviation `p0_*`,
//! so the start-up transient the report notes (false flags before the filters converge) is real;
//! `arming_time` suppresses flags before it. The isolation is latched (once the arm stops, a dead
//! tachometer agrees with the truth again: ERRATA.md) and the isolated sensor's signal is replaced
//! downstream by the matching filter's estimate. The FMU samples on its own 500 Hz clock
//! (`sample_period`), whatever the communication step; its outputs hold between samples. The report
//! gives no noise or threshold data; the defaults are stated in the README.

pub mod ekf;
pub mod filters;

use arm_dynamics::rigid_two_link::{self, Arm};
use ekf::{Filter, MEASURES};
use filters::{butterworth, Iir, SimpsonWindow};
use fmu_abi::{DefaultExperiment, EnumType, Model, Variable};
use nalgebra::{Matrix4, Vector2, Vector4};
use serde::{Deserialize, Serialize};

/// The most filter samples one doStep takes (200 s at 500 Hz): bounded work per call.
pub const MAX_SAMPLES_PER_STEP: u64 = 100_000;

/// Sensor names, in measurement order.
pub const SENSORS: [&str; 4] = ["encoder_1", "tach_1", "encoder_2", "tach_2"];
const STATES: [&str; 4] = ["theta_1", "theta_2", "theta_1_dot", "theta_2_dot"];
/// Filter names: all sensors (the nominal filter of the report's scheme), then without each.
const FILTERS: [&str; 5] = ["all", "no_encoder_1", "no_tach_1", "no_encoder_2", "no_tach_2"];

fmu_abi::enumeration! {
    /// How the failed sensor is found.
    pub enum Scheme: "FdiScheme", "The detection and isolation scheme" {
        /// The report's: closed-loop models per failure mode, a nominal linear filter for detection.
        #[default]
        Report = 1 => "report", "the report's: a closed-loop EKF per failure mode, a nominal linear Kalman filter for detection",
        /// One open-loop filter without each sensor predicts it; isolation by the smallest innovation.
        ReducedFilters = 2 => "reduced_filters", "open-loop filters on the commanded torque, one without each sensor predicting it",
    }
}

/// What a filter's dynamics are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Dynamics {
    /// The healthy closed loop, linear: θ̈ = θ̈_r + Kd (θ̇_r − θ̇) + Kp (θ_r − θ).
    Nominal,
    /// The closed loop in which the controller gets `signal[s]` for sensor s.
    Failed(usize),
    /// The arm driven by the torque inputs.
    OpenLoop,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct EkfFdi {
    pub arm: Arm,
    pub scheme: Scheme,
    pub kp: [f64; 2],
    pub kd: [f64; 2],
    pub sample_period: f64,
    pub bw_order: i32,
    pub bw_cutoff: f64,
    pub window: i32,
    pub threshold: [f64; 2],
    pub arming_time: f64,
    pub sigma: [f64; 2],
    pub process_noise: f64,
    pub initial_error: [f64; 2],
    pub p0: [f64; 2],
    pub replace: bool,
    pub confirm_samples: i32,
    pub unobservable_factor: f64,
    // Inputs.
    pub z: [f64; 4],
    pub tau: [f64; 2],
    pub y_r: [f64; 2],
    pub y_r_dot: [f64; 2],
    pub y_r_ddot: [f64; 2],
    // Internal.
    time: f64,
    start: f64,
    samples: u64,
    bank: Vec<Filter>,
    dynamics: Vec<Dynamics>,
    /// Residual chains: the flags' (per sensor) and the isolation's (per filter and sensor).
    lowpass: Vec<Iir>,
    windows: Vec<SimpsonWindow>,
    mode_lowpass: Vec<Iir>,
    mode_windows: Vec<SimpsonWindow>,
    consistency_windows: Vec<SimpsonWindow>,
    started: bool,
    since_detection: u64,
    // Outputs.
    pub metric: [f64; 4],
    pub consistency: [f64; 4],
    pub disagreement: [f64; 4],
    pub flag: [bool; 4],
    pub detected: bool,
    /// The isolated sensor: 0 none, s + 1 for sensor s of [`SENSORS`].
    pub isolated: i64,
    pub isolation_time: f64,
    pub detection_time: f64,
    pub signal: [f64; 4],
    pub estimates: [[f64; 4]; 5],
}

impl EkfFdi {
    /// The torque the computed-torque PD law gives for the controller's view `c` (in sensor
    /// order: θ1, θ̇1, θ2, θ̇2), with the filter's copy of the arm as the law's model.
    fn control(&self, c: &Vector4<f64>) -> Vector2<f64> {
        let (q, v) = (Vector2::new(c[0], c[2]), Vector2::new(c[1], c[3]));
        let a = Vector2::from_fn(|i, _| self.y_r_ddot[i] + self.kd[i] * (self.y_r_dot[i] - v[i]) + self.kp[i] * (self.y_r[i] - q[i]));
        self.arm.mass(&q) * a + self.arm.bias(&q, &v)
    }

    fn f(&self, dynamics: Dynamics, x: &Vector4<f64>) -> Vector4<f64> {
        let (q, v) = (Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]));
        let a = match dynamics {
            Dynamics::Nominal => {
                Vector2::from_fn(|i, _| self.y_r_ddot[i] + self.kd[i] * (self.y_r_dot[i] - v[i]) + self.kp[i] * (self.y_r[i] - q[i]))
            }
            Dynamics::Failed(s) => {
                let mut c = Vector4::from_fn(|k, _| x[MEASURES[k]]);
                c[s] = self.signal[s];
                self.arm.acceleration(&q, &v, &self.control(&c))
            }
            Dynamics::OpenLoop => self.arm.acceleration(&q, &v, &Vector2::from(self.tau)),
        };
        Vector4::new(v[0], v[1], a[0], a[1])
    }

    fn variance(&self, sensor: usize) -> f64 {
        self.sigma[sensor % 2].powi(2)
    }

    /// The filters of the scheme: (dynamics, the sensor left out).
    fn layout(&self) -> Vec<(Dynamics, Option<usize>)> {
        let first = match self.scheme {
            Scheme::Report => Dynamics::Nominal,
            Scheme::ReducedFilters => Dynamics::OpenLoop,
        };
        std::iter::once((first, None))
            .chain((0..4).map(|s| (if self.scheme == Scheme::Report { Dynamics::Failed(s) } else { Dynamics::OpenLoop }, Some(s))))
            .collect()
    }

    /// Propagate and update every filter with the current measurements.
    fn sample(&mut self) {
        let z = Vector4::from(self.z);
        let r = Vector4::from_fn(|s, _| self.variance(s));
        let mut bank = std::mem::take(&mut self.bank);
        for (filter, dynamics) in bank.iter_mut().zip(&self.dynamics) {
            filter.sample(|x| self.f(*dynamics, x), self.sample_period, self.process_noise, &z, &r);
        }
        self.bank = bank;
        let armed = self.time >= self.arming_time;
        for s in 0..4 {
            // The flag's residual: the nominal filter's (report), or sensor s against the filter
            // without it (reduced filters).
            let d = match self.scheme {
                Scheme::Report => self.bank[0].residual[s],
                Scheme::ReducedFilters => self.bank[s + 1].residual[s],
            };
            self.metric[s] = self.windows[s].push(self.lowpass[s].filter(d).abs());
            self.flag[s] = armed && self.metric[s] > self.threshold[s % 2];
            // The isolation's evidence for "sensor s failed": how well the filter without s
            // agrees with the sensors it uses, and how far sensor s is from that filter (each
            // windowed like the flags, in thresholds).
            let mut window = |k: usize| {
                let chain = 4 * s + k;
                let smooth = self.mode_lowpass[chain].filter(self.bank[s + 1].residual[k]).abs();
                self.mode_windows[chain].push(smooth) / self.threshold[k % 2]
            };
            let windows: Vec<f64> = (0..4).map(&mut window).collect();
            self.disagreement[s] = windows[s];
            self.consistency[s] = match self.scheme {
                Scheme::Report => (0..4).filter(|&k| k != s).map(|k| windows[k]).sum(),
                Scheme::ReducedFilters => self.consistency_windows[s].push(self.bank[s + 1].nis),
            };
        }
        self.detected = self.flag.iter().any(|f| *f);
        if self.detected && self.detection_time < 0.0 {
            self.detection_time = self.time;
            self.since_detection = 0;
        }
        // Isolation `confirm_samples` after the detection: by then the filters' residuals carry
        // the fault, not the windows' memory of before it.
        if self.isolated == 0 && self.detection_time >= 0.0 {
            if self.since_detection >= self.confirm_samples.max(0) as u64 {
                // Report: the failure mode whose filter agrees with its sensors while the sensor
                // it leaves out disagrees with it; reduced filters: the smallest innovation.
                // The report's rule: the failure mode whose filter agrees with the sensors it
                // uses. Without a joint's encoder that joint's angle is unobservable, so such a
                // filter agrees with a biased tachometer almost as well as the right one does: its
                // disagreement counts `unobservable_factor` times, so that a near tie goes to the
                // hypothesis that can see the contradiction.
                let score = |s: usize| match self.scheme {
                    Scheme::Report => -self.consistency[s] * if s.is_multiple_of(2) { self.unobservable_factor } else { 1.0 },
                    Scheme::ReducedFilters => -self.consistency[s],
                };
                let best = (0..4).max_by(|a, b| score(*a).total_cmp(&score(*b))).unwrap_or(0);
                self.isolated = best as i64 + 1;
                self.isolation_time = self.time;
            }
            self.since_detection += 1;
        }
    }
}

/// The `isolated` output's items: none, then one per sensor.
fn isolated_sensor() -> EnumType {
    let sensors = SENSORS.iter().enumerate().map(|(s, name)| (name.to_string(), s as i64 + 1, format!("{name} failed")));
    EnumType::new(
        "IsolatedSensor",
        "The sensor the FDI isolated",
        std::iter::once(("none".to_string(), 0, "no sensor isolated".to_string())).chain(sensors),
    )
}

impl Model for EkfFdi {
    const NAME: &'static str = "EkfFdi";
    const DESCRIPTION: &'static str =
        "Bank of extended Kalman filters that detects, isolates (latched) and replaces a failed joint sensor; samples at 500 Hz on its own clock (SAND97-0522 FDI)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 2e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<EkfFdi>;
        let mut vars = V::parameters_of(rigid_two_link::parameters(), "Filter model", |m: &mut EkfFdi| &mut m.arm);
        vars.push(V::enumeration_parameter("scheme", Scheme::Report, "The detection and isolation scheme", |m| &mut m.scheme));
        for i in 0..2 {
            let n = i + 1;
            vars.extend([
                V::parameter(
                    format!("Kp_{n}"),
                    100.0,
                    "1/s2",
                    format!("The closed-loop model's proportional gain of joint {n} (the CT-PD's)"),
                    move |m| &mut m.kp[i],
                ),
                V::parameter(
                    format!("Kd_{n}"),
                    20.0,
                    "1/s",
                    format!("The closed-loop model's derivative gain of joint {n} (the CT-PD's)"),
                    move |m| &mut m.kd[i],
                ),
            ]);
        }
        vars.extend([
            V::parameter("sample_period", 0.002, "s", "The filters' own sample clock (500 Hz)", |m| &mut m.sample_period),
            V::integer_parameter("bw_order", 2, "Order of the Butterworth low-pass on the residuals", |m| &mut m.bw_order),
            V::parameter("bw_cutoff", 60.0, "", "Cut-off of the Butterworth low-pass [Hz]", |m| &mut m.bw_cutoff),
            V::integer_parameter("window", 21, "Samples in the Simpson window (odd; the report: 21)", |m| &mut m.window),
            V::parameter("threshold_encoder", 2e-3, "rad", "Flag threshold of an encoder's window metric", |m| &mut m.threshold[0]),
            V::parameter("threshold_tach", 2e-2, "rad/s", "Flag threshold of a tachometer's window metric", |m| &mut m.threshold[1]),
            V::parameter("arming_time", 0.3, "s", "No flag before this time (the filters converge)", |m| &mut m.arming_time),
            V::parameter("sigma_encoder", 1e-4, "rad", "Encoder noise the filters assume", |m| &mut m.sigma[0]),
            V::parameter("sigma_tach", 1e-3, "rad/s", "Tachometer noise the filters assume", |m| &mut m.sigma[1]),
            V::parameter("q_accel", 1e-2, "", "Process noise spectral density on the joint accelerations [rad2/s3]", |m| {
                &mut m.process_noise
            }),
            V::parameter(
                "initial_error_angle",
                0.02,
                "rad",
                "Error of the filters' initial angle estimates (added to the first reading)",
                |m| &mut m.initial_error[0],
            ),
            V::parameter(
                "initial_error_rate",
                0.2,
                "rad/s",
                "Error of the filters' initial rate estimates (added to the first reading)",
                |m| &mut m.initial_error[1],
            ),
            V::parameter("p0_angle", 1e-4, "rad", "Standard deviation the filters assume for their initial angles", |m| &mut m.p0[0]),
            V::parameter("p0_rate", 1e-3, "rad/s", "Standard deviation the filters assume for their initial rates", |m| &mut m.p0[1]),
            V::boolean_parameter("replace", true, "Replace the isolated sensor's signal by its estimate", |m| &mut m.replace),
            V::integer_parameter(
                "confirm_samples",
                0,
                "Samples from the first flag to the isolation decision (0: at once, as the report)",
                |m| &mut m.confirm_samples,
            ),
            V::parameter(
                "unobservable_factor",
                1.4,
                "",
                "Report scheme: weight of the disagreement of a failure mode that leaves a joint angle unobservable (an encoder's)",
                |m| &mut m.unobservable_factor,
            ),
        ]);
        for (s, name) in SENSORS.iter().enumerate() {
            let unit = if s % 2 == 0 { "rad" } else { "rad/s" };
            vars.push(V::input(*name, 0.0, unit, format!("Measured {name}"), move |m| &mut m.z[s]));
        }
        for i in 0..2 {
            let n = i + 1;
            vars.push(V::input(format!("tau_{n}"), 0.0, "N.m", format!("Torque commanded at joint {n} (reduced_filters)"), move |m| {
                &mut m.tau[i]
            }));
        }
        for i in 0..2 {
            let n = i + 1;
            vars.extend([
                V::input(format!("y_r_{n}"), 0.0, "rad", format!("Reference of joint {n} (the closed-loop models)"), move |m| {
                    &mut m.y_r[i]
                }),
                V::input(format!("y_r_{n}_dot"), 0.0, "rad/s", format!("Rate of the reference of joint {n}"), move |m| &mut m.y_r_dot[i]),
                V::input(format!("y_r_{n}_ddot"), 0.0, "rad/s2", format!("Acceleration of the reference of joint {n}"), move |m| {
                    &mut m.y_r_ddot[i]
                }),
            ]);
        }
        for (s, name) in SENSORS.iter().enumerate() {
            let unit = if s % 2 == 0 { "rad" } else { "rad/s" };
            vars.push(V::output(format!("metric_{name}"), unit, format!("Window metric of the {name} residual"), move |m| {
                &mut m.metric[s]
            }));
            vars.push(V::boolean_output(format!("flag_{name}"), format!("The {name} metric is above its threshold"), move |m| {
                &mut m.flag[s]
            }));
            vars.push(V::output(
                format!("consistency_no_{name}"),
                "",
                format!("How far the filter without {name} is from the sensors it uses (the isolation picks the smallest)"),
                move |m| &mut m.consistency[s],
            ));
            vars.push(V::output(
                format!("disagreement_{name}"),
                "",
                format!("How far {name} is from the filter without it, in thresholds (report scheme's isolation)"),
                move |m| &mut m.disagreement[s],
            ));
            vars.push(V::output(
                format!("use_{name}"),
                unit,
                format!("The {name} signal to use: measured, or estimated once isolated"),
                move |m| &mut m.signal[s],
            ));
        }
        vars.push(V::boolean_output("detected", "Any flag is raised", |m| &mut m.detected));
        vars.push(V::enumeration_output_of("isolated", isolated_sensor(), "The isolated sensor, latched", |m| &mut m.isolated));
        vars.push(V::output("isolation_time", "s", "When the sensor was isolated (-1: not yet)", |m| &mut m.isolation_time));
        vars.push(V::output("detection_time", "s", "When the first flag was raised (-1: not yet)", |m| &mut m.detection_time));
        for (f, filter) in FILTERS.iter().enumerate() {
            for (i, state) in STATES.iter().enumerate() {
                let unit = if i < 2 { "rad" } else { "rad/s" };
                vars.push(V::output(
                    format!("est_{filter}_{state}"),
                    unit,
                    format!("Estimate of {state} by the filter with {filter} sensors"),
                    move |m| &mut m.estimates[f][i],
                ));
            }
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.arm.check()?;
        if !(self.sample_period > 0.0)
            || self.window < 3
            || self.bw_order < 1
            || !(self.bw_cutoff > 0.0 && self.bw_cutoff < 0.5 / self.sample_period)
        {
            return Err(format!(
                "sample_period = {} s, window = {}, bw_order = {}, bw_cutoff = {} Hz (below Nyquist) are out of range",
                self.sample_period, self.window, self.bw_order, self.bw_cutoff
            ));
        }
        if self.initial_error.iter().chain(&self.p0).any(|x| !x.is_finite()) || self.p0.iter().any(|x| !(*x > 0.0)) {
            return Err(format!("initial errors {:?} must be finite and p0 {:?} positive", self.initial_error, self.p0));
        }
        let (b, a) = butterworth(self.bw_order as usize, self.bw_cutoff, 1.0 / self.sample_period);
        let n = self.window as usize;
        self.lowpass = vec![Iir::new(b.clone(), a.clone()); 4];
        self.windows = vec![SimpsonWindow::new(n); 4];
        self.mode_lowpass = vec![Iir::new(b, a); 16];
        self.mode_windows = vec![SimpsonWindow::new(n); 16];
        self.consistency_windows = vec![SimpsonWindow::new(n); 4];
        self.dynamics = self.layout().into_iter().map(|(d, _)| d).collect();
        self.started = false;
        self.isolated = 0;
        self.isolation_time = -1.0;
        self.detection_time = -1.0;
        self.metric = [0.0; 4];
        self.flag = [false; 4];
        Ok(())
    }

    fn set_start_time(&mut self, time: f64) {
        self.time = time;
        self.start = time;
        self.samples = 0;
    }

    fn update_outputs(&mut self) {
        if !self.started {
            // Before the first sample the filters start from the first measurements, off by
            // the initial error, with the confidence p0.
            let (ea, er) = (self.initial_error[0], self.initial_error[1]);
            let x0 = Vector4::new(self.z[0] + ea, self.z[2] + ea, self.z[1] + er, self.z[3] + er);
            let (pa, pr) = (self.p0[0].powi(2), self.p0[1].powi(2));
            let p0 = Matrix4::from_diagonal(&Vector4::new(pa, pa, pr, pr));
            self.bank = self.layout().into_iter().map(|(_, without)| Filter { x: x0, p: p0, without, ..Default::default() }).collect();
            self.signal = self.z;
        }
        for (f, ekf) in self.bank.iter().enumerate() {
            self.estimates[f] = [ekf.x[0], ekf.x[1], ekf.x[2], ekf.x[3]];
        }
        for s in 0..4 {
            self.signal[s] = if self.replace && self.isolated == s as i64 + 1 { self.bank[s + 1].x[MEASURES[s]] } else { self.z[s] };
        }
    }

    /// Bounded work per call: a step longer than MAX_SAMPLES_PER_STEP samples is refused before
    /// any sample is taken.
    fn check_step(&self, time: f64, step: f64) -> Result<(), String> {
        let needed = ((time + step - self.start) / self.sample_period).ceil() - self.samples as f64;
        if needed > MAX_SAMPLES_PER_STEP as f64 {
            return Err(format!(
                "a step of {step} s needs {needed:.0} filter samples at {} s; one doStep takes at most {MAX_SAMPLES_PER_STEP}",
                self.sample_period
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        if !self.started {
            self.update_outputs();
            self.started = true;
        }
        // Samples at start + n·T (a count, not a running sum) that fall in [time, time + step).
        let end = time + step;
        loop {
            let at = self.start + self.samples as f64 * self.sample_period;
            if at >= end - 1e-9 * self.sample_period {
                break;
            }
            self.time = at;
            self.sample();
            self.samples += 1;
        }
        self.time = end;
        Ok(())
    }
}

fmu_abi::export_fmu!(EkfFdi);
