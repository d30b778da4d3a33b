//! Fault detection, isolation and replacement of a failed joint sensor (SAND97-0522, FDI
//! section, Figures 14-16): a bank of extended Kalman filters on the arm model, one per failure
//! mode, each using the sensors its mode leaves valid, plus one with all sensors (detection).
//!
//! Sensors, in this order: encoder 1, tachometer 1, encoder 2, tachometer 2. For failure mode i
//! (sensor i failed) the filter without sensor i predicts what sensor i should read; the
//! discrepancy d_i = z_i − ẑ_i is low-pass filtered (Butterworth, `bw_order`, 60 Hz at 500 Hz),
//! rectified, averaged over a window of 21 samples by Simpson's rule and divided by the window
//! length (the report's metric). A metric above its threshold raises flag i (1.0, as in Figure
//! 16) once the filters have converged (`arming_time`; the report's start-up false flags). At
//! the first flag the failed sensor is the one whose filter (the one without it) still agrees
//! with the sensors it uses: the smallest windowed normalised innovation. The isolation is
//! latched (once the arm stops, a dead tachometer agrees with the truth again: ERRATA.md). The
//! isolated sensor's signal is replaced downstream by the matching filter's estimate.
//!
//! The filters' model is the rigid two-link arm (`arm_dynamics::rigid_two_link`, its own copy of
//! the parameters) driven by the applied joint torques: the reference is not needed. The FMU
//! samples on its own 500 Hz clock (`sample_period`), whatever the communication step; its
//! outputs hold between samples. The report gives no noise or threshold data; the defaults
//! match the JointSensors defaults and are stated in the README.

pub mod filters;

use arm_dynamics::rigid_two_link::{self, Arm};
use filters::{butterworth, Iir, SimpsonWindow};
use fmu_abi::{DefaultExperiment, EnumType, Model, Variable};
use nalgebra::{Matrix4, Vector2, Vector4};
use serde::{Deserialize, Serialize};

/// The most filter samples one doStep takes (200 s at 500 Hz): bounded work per call.
pub const MAX_SAMPLES_PER_STEP: u64 = 100_000;

/// Sensor names, in measurement order, and the state index each measures (x = [θ1, θ2, θ̇1, θ̇2]).
pub const SENSORS: [&str; 4] = ["encoder_1", "tach_1", "encoder_2", "tach_2"];
const MEASURES: [usize; 4] = [0, 2, 1, 3];
const STATES: [&str; 4] = ["theta_1", "theta_2", "theta_1_dot", "theta_2_dot"];
/// Filter names: all sensors, then without each sensor.
const FILTERS: [&str; 5] = ["all", "no_encoder_1", "no_tach_1", "no_encoder_2", "no_tach_2"];

/// One extended Kalman filter of the bank.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Ekf {
    /// The sensor this filter does without, if any.
    without: Option<usize>,
    x: Vector4<f64>,
    p: Matrix4<f64>,
    /// The excluded sensor's predicted reading at the last sample.
    predicted: f64,
    /// Normalised innovation squared over the sensors the filter uses, at the last sample.
    nis: f64,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct EkfFdi {
    pub arm: Arm,
    pub sample_period: f64,
    pub bw_order: i32,
    pub bw_cutoff: f64,
    pub window: i32,
    pub threshold: [f64; 2],
    pub arming_time: f64,
    pub sigma: [f64; 2],
    pub process_noise: f64,
    pub replace: bool,
    // Inputs.
    pub z: [f64; 4],
    pub tau: [f64; 2],
    // Internal.
    time: f64,
    start: f64,
    samples: u64,
    bank: Vec<Ekf>,
    lowpass: Vec<Iir>,
    windows: Vec<SimpsonWindow>,
    consistency_windows: Vec<SimpsonWindow>,
    started: bool,
    // Outputs.
    pub metric: [f64; 4],
    pub consistency: [f64; 4],
    pub flag: [bool; 4],
    pub detected: bool,
    /// The isolated sensor: 0 none, s + 1 for sensor s of [`SENSORS`].
    pub isolated: i64,
    pub isolation_time: f64,
    pub signal: [f64; 4],
    pub estimates: [[f64; 4]; 5],
}

impl EkfFdi {
    fn f(&self, x: &Vector4<f64>, tau: &Vector2<f64>) -> Vector4<f64> {
        let a = self.arm.acceleration(&Vector2::new(x[0], x[1]), &Vector2::new(x[2], x[3]), tau);
        Vector4::new(x[2], x[3], a[0], a[1])
    }

    /// One RK4 step of the model over the sample period.
    fn propagate(&self, x: &Vector4<f64>, tau: &Vector2<f64>) -> Vector4<f64> {
        let h = self.sample_period;
        let k1 = self.f(x, tau);
        let k2 = self.f(&(x + k1 * (h / 2.0)), tau);
        let k3 = self.f(&(x + k2 * (h / 2.0)), tau);
        let k4 = self.f(&(x + k3 * h), tau);
        x + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0)
    }

    /// Transition matrix of the linearised model (Jacobian by central differences).
    fn transition(&self, x: &Vector4<f64>, tau: &Vector2<f64>) -> Matrix4<f64> {
        let mut jac = Matrix4::zeros();
        for j in 0..4 {
            let dx = 1e-6 * x[j].abs().max(1.0);
            let (mut up, mut down) = (*x, *x);
            up[j] += dx;
            down[j] -= dx;
            jac.set_column(j, &((self.f(&up, tau) - self.f(&down, tau)) / (2.0 * dx)));
        }
        let ft = jac * self.sample_period;
        Matrix4::identity() + ft + ft * ft * 0.5
    }

    fn variance(&self, sensor: usize) -> f64 {
        self.sigma[sensor % 2].powi(2)
    }

    /// Propagate and update every filter with the current measurements.
    fn sample(&mut self) {
        let tau = Vector2::from(self.tau);
        let z = Vector4::from(self.z);
        let mut h = Matrix4::zeros();
        for (s, &i) in MEASURES.iter().enumerate() {
            h[(s, i)] = 1.0;
        }
        let q = Matrix4::from_diagonal(&Vector4::new(0.0, 0.0, self.process_noise, self.process_noise)) * self.sample_period;
        let mut bank = std::mem::take(&mut self.bank);
        for ekf in &mut bank {
            let x_p = self.propagate(&ekf.x, &tau);
            let phi = self.transition(&ekf.x, &tau);
            let p_p = phi * ekf.p * phi.transpose() + q;
            let mut r = Matrix4::from_diagonal(&Vector4::from_fn(|s, _| self.variance(s)));
            if let Some(s) = ekf.without {
                // The excluded sensor carries no information for this filter.
                r[(s, s)] = 1e12;
                ekf.predicted = x_p[MEASURES[s]];
            }
            let innovation = z - h * x_p;
            let s_mat = h * p_p * h.transpose() + r;
            ekf.nis = (0..4).filter(|s| Some(*s) != ekf.without).map(|s| innovation[s].powi(2) / s_mat[(s, s)]).sum();
            let gain = p_p * h.transpose() * s_mat.try_inverse().unwrap_or_else(Matrix4::zeros);
            ekf.x = x_p + gain * innovation;
            ekf.p = (Matrix4::identity() - gain * h) * p_p;
        }
        self.bank = bank;
        // Metrics, flags, latched isolation.
        let armed = self.time >= self.arming_time;
        for s in 0..4 {
            let d = self.z[s] - self.bank[s + 1].predicted;
            let smooth = self.lowpass[s].filter(d);
            self.metric[s] = self.windows[s].push(smooth.abs());
            self.consistency[s] = self.consistency_windows[s].push(self.bank[s + 1].nis);
            self.flag[s] = armed && self.metric[s] > self.threshold[s % 2];
        }
        self.detected = self.flag.iter().any(|f| *f);
        if self.isolated == 0 && self.detected {
            // Isolation: the failure mode whose filter still agrees with the sensors it uses
            // ("the valid sensor data coalesce with the valid joint state"): the smallest
            // windowed normalised innovation. A sensor's own large discrepancy is not enough:
            // a stuck encoder first shows as a rate discrepancy in the filter that trusts it.
            let best = (0..4).min_by(|a, b| self.consistency[*a].total_cmp(&self.consistency[*b])).unwrap_or(0);
            self.isolated = best as i64 + 1;
            self.isolation_time = self.time;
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
            V::boolean_parameter("replace", true, "Replace the isolated sensor's signal by its estimate", |m| &mut m.replace),
        ]);
        for (s, name) in SENSORS.iter().enumerate() {
            let unit = if s % 2 == 0 { "rad" } else { "rad/s" };
            vars.push(V::input(*name, 0.0, unit, format!("Measured {name}"), move |m| &mut m.z[s]));
        }
        for i in 0..2 {
            let n = i + 1;
            vars.push(V::input(format!("tau_{n}"), 0.0, "N.m", format!("Torque applied at joint {n}"), move |m| &mut m.tau[i]));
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
                format!("Windowed normalised innovation of the filter without {name}"),
                move |m| &mut m.consistency[s],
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
        let (b, a) = butterworth(self.bw_order as usize, self.bw_cutoff, 1.0 / self.sample_period);
        self.lowpass = vec![Iir::new(b, a); 4];
        self.windows = vec![SimpsonWindow::new(self.window as usize); 4];
        self.consistency_windows = vec![SimpsonWindow::new(self.window as usize); 4];
        self.started = false;
        self.isolated = 0;
        self.isolation_time = -1.0;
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
            // Before the first sample the filters start from the first measurements.
            let x0 = Vector4::new(self.z[0], self.z[2], self.z[1], self.z[3]);
            let p0 = Matrix4::from_diagonal(&Vector4::new(1e-6, 1e-6, 1e-4, 1e-4));
            self.bank = (0..5usize).map(|f| Ekf { without: f.checked_sub(1), x: x0, p: p0, predicted: 0.0, nis: 0.0 }).collect();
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
