//! Fault detection, isolation and replacement of a failed joint sensor (SAND97-0522, FDI
//! section, Figures 14-16), for an arm of N joints (EkfFdi: the FDI example's two, on
//! `rigid_two_link`; EkfFdi3: the three-link planar arm, `PlanarArm<3>` parameters as RigidArm3).
//! Sensors, in this order: encoder 1, tachometer 1, encoder 2, tachometer 2, ... (S = 2N); state
//! x = [θ_1..θ_N, θ̇_1..θ̇_N]. Two schemes ([`Scheme`]), both with the report's
//! signal chain: each residual z − h(x_p) low-pass filtered (Butterworth, `bw_order`, 60 Hz at
//! 500 Hz), rectified, integrated over a window of 21 samples by Simpson's rule and divided by
//! the window's length; a flag (Boolean) when that metric exceeds its threshold.
//!
//! - `report` (the default), as the report describes it: one extended Kalman filter per
//!   failure mode (sensor s failed), each on the *closed-loop* model of the FDI example (the rigid
//!   arm under the computed-torque PD law, the reference as input), in which the controller sees
//!   the truth on the healthy sensors and, on sensor s, what it was actually given (the reading,
//!   or the estimate once replaced); it updates with the other sensors. The nominal joint
//!   states are estimated by a linear Kalman filter on the healthy closed loop (ë + Kd ė + Kp e = 0
//!   per joint) with all sensors: its residuals raise the flags (detection). At the first flag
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

pub mod arms;
pub mod ekf;
pub mod filters;
pub mod sensor;

use arm_dynamics::range::{DERIVATIVE_GAIN, PROPORTIONAL_GAIN};
use arm_dynamics::rigid_two_link;
pub use arms::{FilterArm, PlanarModel};
use ekf::{CovarianceStages, Differences, Filter};
use filters::{butterworth, Iir, SimpsonWindow};
use fmu_abi::{DefaultExperiment, EnumType, Model, Variable};
use nalgebra::{SMatrix, SVector};
use sensor::{Sensor, SensorKind};
use serde::{Deserialize, Serialize};

/// The most filter samples one doStep takes (200 s at 500 Hz): bounded work per call.
pub const MAX_SAMPLES_PER_STEP: u64 = 100_000;
/// The longest Simpson window [samples]: the three-joint bank keeps 48 of them.
pub const MAX_WINDOW: i32 = 10_001;
/// The highest Butterworth order: a direct-form transfer function's coefficients are still
/// those of scipy.signal.butter to 1e-12 there (tested).
pub const MAX_BW_ORDER: i32 = 8;

/// The two-joint FMU (the FDI example's arm and parameter names).
pub type EkfFdi = EkfFdiN<rigid_two_link::Arm, 2, 4>;
/// The three-joint FMU (the three-link planar arm, RigidArm3's parameter names).
pub type EkfFdi3 = EkfFdiN<PlanarModel<3>, 3, 6>;

/// Sensor names, in measurement order: encoder_1, tach_1, encoder_2, ...
pub fn sensors(joints: usize) -> Vec<String> {
    (0..2 * joints).map(|s| Sensor(s).name()).collect()
}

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

/// The filter model at one θ: its frames, M and M⁻¹, taken once for every evaluation at angles
/// of the same key ([`FilterArm::key`]). M⁻¹ rather than a factor: for N ≤ 3 nalgebra inverts
/// in closed form, and a solve is then a product, without the divisions of substitution.
#[derive(Clone, Copy, Debug)]
struct AtAngles<F, const N: usize> {
    key: SVector<f64, N>,
    frames: F,
    mass: SMatrix<f64, N, N>,
    /// NaN where M is singular, and so are the accelerations (not an Option: at 128 bytes the
    /// two-link arm's copies stay inline moves, not `memcpy` calls).
    inverse: SMatrix<f64, N, N>,
}

impl<F, const N: usize> AtAngles<F, N> {
    fn solve(&self, rhs: SVector<f64, N>) -> SVector<f64, N> {
        self.inverse * rhs
    }
}

/// θ and θ̇ of a filter's state x = [θ, θ̇].
fn angles_and_rates<const N: usize, const S: usize>(x: &SVector<f64, S>) -> (SVector<f64, N>, SVector<f64, N>) {
    (SVector::from_fn(|i, _| x[i]), SVector::from_fn(|i, _| x[N + i]))
}

/// ẋ = [θ̇, θ̈].
fn state_rate<const N: usize, const S: usize>(v: &SVector<f64, N>, a: &SVector<f64, N>) -> SVector<f64, S> {
    SVector::from_fn(|i, _| if i < N { v[i] } else { a[i - N] })
}

/// What a filter's dynamics are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Dynamics {
    /// The healthy closed loop, linear: θ̈ = θ̈_r + Kd (θ̇_r − θ̇) + Kp (θ_r − θ).
    Nominal,
    /// The closed loop in which the controller gets `signal[s]` for sensor s.
    Failed(Sensor),
    /// The arm driven by the torque inputs.
    OpenLoop,
}

/// The bank for N joints and S = 2N sensors (two parameters: a generic length cannot be
/// computed from another on stable Rust; [`EkfFdiN::SENSORS_OF_JOINTS`] checks S = 2N).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EkfFdiN<A, const N: usize, const S: usize> {
    pub arm: A,
    pub scheme: Scheme,
    pub differences: Differences,
    pub stages: CovarianceStages,
    pub kp: SVector<f64, N>,
    pub kd: SVector<f64, N>,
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
    pub sync_at_arming: bool,
    // Inputs.
    pub z: SVector<f64, S>,
    pub tau: SVector<f64, N>,
    pub y_r: SVector<f64, N>,
    pub y_r_dot: SVector<f64, N>,
    pub y_r_ddot: SVector<f64, N>,
    // Internal.
    time: f64,
    start: f64,
    samples: u64,
    bank: Vec<Filter<S>>,
    dynamics: Vec<Dynamics>,
    /// Residual chains: the flags' (per sensor) and the isolation's (per filter and sensor).
    lowpass: Vec<Iir>,
    windows: Vec<SimpsonWindow>,
    mode_lowpass: Vec<Iir>,
    mode_windows: Vec<SimpsonWindow>,
    consistency_windows: Vec<SimpsonWindow>,
    started: bool,
    synced: bool,
    since_detection: u64,
    // Outputs.
    pub metric: SVector<f64, S>,
    pub consistency: SVector<f64, S>,
    pub disagreement: SVector<f64, S>,
    pub flag: Vec<bool>,
    pub detected: bool,
    /// The `isolated` output: [`Sensor::item`] of `isolation`.
    pub isolated: i64,
    /// The sensor isolated, latched.
    isolation: Option<Sensor>,
    pub isolation_time: f64,
    pub detection_time: f64,
    pub signal: SVector<f64, S>,
    /// Per filter (all sensors, then without each), its state estimate.
    pub estimates: Vec<SVector<f64, S>>,
}

/// Zeros; the table's starts are applied by `Model::new`.
impl<A: Default, const N: usize, const S: usize> Default for EkfFdiN<A, N, S> {
    fn default() -> Self {
        EkfFdiN {
            arm: A::default(),
            scheme: Scheme::Report,
            differences: Differences::Analytic,
            stages: CovarianceStages::Ends,
            kp: SVector::zeros(),
            kd: SVector::zeros(),
            sample_period: 0.0,
            bw_order: 0,
            bw_cutoff: 0.0,
            window: 0,
            threshold: [0.0; 2],
            arming_time: 0.0,
            sigma: [0.0; 2],
            process_noise: 0.0,
            initial_error: [0.0; 2],
            p0: [0.0; 2],
            replace: false,
            confirm_samples: 0,
            unobservable_factor: 0.0,
            sync_at_arming: false,
            z: SVector::zeros(),
            tau: SVector::zeros(),
            y_r: SVector::zeros(),
            y_r_dot: SVector::zeros(),
            y_r_ddot: SVector::zeros(),
            time: 0.0,
            start: 0.0,
            samples: 0,
            bank: Vec::new(),
            dynamics: Vec::new(),
            lowpass: Vec::new(),
            windows: Vec::new(),
            mode_lowpass: Vec::new(),
            mode_windows: Vec::new(),
            consistency_windows: Vec::new(),
            started: false,
            synced: false,
            since_detection: 0,
            metric: SVector::zeros(),
            consistency: SVector::zeros(),
            disagreement: SVector::zeros(),
            flag: vec![false; S],
            detected: false,
            isolated: 0,
            isolation: None,
            isolation_time: 0.0,
            detection_time: 0.0,
            signal: SVector::zeros(),
            estimates: vec![SVector::zeros(); S + 1],
        }
    }
}

impl<A: FilterArm<N>, const N: usize, const S: usize> EkfFdiN<A, N, S> {
    /// Evaluated where the model is built: S sensors are an encoder and a tachometer per joint.
    const SENSORS_OF_JOINTS: () = assert!(S == 2 * N, "EkfFdiN: S must be 2 N");

    /// The computed-torque PD law's acceleration command for the view (q, v).
    fn commanded(&self, q: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.y_r_ddot[i] + self.kd[i] * (self.y_r_dot[i] - v[i]) + self.kp[i] * (self.y_r[i] - q[i]))
    }

    /// The filter model at `q`, anew.
    #[inline(always)]
    fn model(&self, key: SVector<f64, N>, q: &SVector<f64, N>) -> AtAngles<A::Frames, N> {
        let frames = self.arm.frames(q);
        let mass = self.arm.mass(&frames);
        AtAngles { key, frames, mass, inverse: mass.try_inverse().unwrap_or(SMatrix::from_element(f64::NAN)) }
    }

    /// The filter model at `q`: one of the `known` ones if taken at the same key, borrowed, else
    /// taken anew into `fresh` (not copied: the three-joint model is 216 bytes, a `memcpy`).
    #[inline(always)]
    fn at<'a>(
        &self,
        q: &SVector<f64, N>,
        mut known: impl Iterator<Item = &'a AtAngles<A::Frames, N>>,
        fresh: &'a mut Option<AtAngles<A::Frames, N>>,
    ) -> &'a AtAngles<A::Frames, N> {
        let key = self.arm.key(q);
        match known.find(|k| k.key == key) {
            Some(known) => known,
            None => fresh.insert(self.model(key, q)),
        }
    }

    /// The controller's view (θ_c, θ̇_c) of state x when sensor s has failed: the state, but
    /// sensor s's signal (sensors in the order θ1, θ̇1, θ2, ...).
    fn view(&self, s: Sensor, x: &SVector<f64, S>) -> (SVector<f64, N>, SVector<f64, N>) {
        let (mut q, mut v) = angles_and_rates(x);
        match s.kind() {
            SensorKind::Encoder => q[s.joint()] = self.signal[s.0],
            SensorKind::Tachometer => v[s.joint()] = self.signal[s.0],
        }
        (q, v)
    }

    /// ẋ = f(x) of a filter on the arm (open loop, or failure mode `failed` of the closed loop),
    /// the arm at x's θ and at the controller's from `known` where they are the same, handed
    /// to `then` with both models. By reference and inlined: the three-joint arm's models
    /// (216 bytes) were a `memcpy` per copy, and the pair returned from a call another.
    #[inline(always)]
    fn arm_rate<R>(
        &self,
        failed: Option<Sensor>,
        x: &SVector<f64, S>,
        known: &[&AtAngles<A::Frames, N>],
        then: impl FnOnce(SVector<f64, S>, &AtAngles<A::Frames, N>, &AtAngles<A::Frames, N>) -> R,
    ) -> R {
        let (q, v) = angles_and_rates(x);
        let (mut fresh_x, mut fresh_c) = (None, None);
        let at_x = self.at(&q, known.iter().copied(), &mut fresh_x);
        let (tau, at_c) = match failed {
            // The computed-torque PD law on the controller's view, the filter's copy of the arm
            // as its model.
            Some(s) => {
                let (cq, cv) = self.view(s, x);
                let at_c = self.at(&cq, std::iter::once(at_x).chain(known.iter().copied()), &mut fresh_c);
                (at_c.mass * self.commanded(&cq, &cv) + self.arm.bias(&at_c.frames, &cv), at_c)
            }
            None => (self.tau, at_x),
        };
        let a = at_x.solve(tau - self.arm.bias(&at_x.frames, &v));
        then(state_rate(&v, &a), at_x, at_c)
    }

    /// f(x) and, if `with_jacobian`, F = ∂f/∂x of a filter (else zeros), the arm at the angles
    /// of `known` where they are the same ([`Self::encoder_view`]).
    fn rates(
        &self,
        dynamics: Dynamics,
        x: &SVector<f64, S>,
        with_jacobian: bool,
        known: &[&AtAngles<A::Frames, N>],
    ) -> (SVector<f64, S>, SMatrix<f64, S, S>) {
        let failed = match dynamics {
            Dynamics::Nominal => {
                // Linear: F = [[0, I], [−Kp, −Kd]].
                let (q, v) = angles_and_rates(x);
                let mut jac = SMatrix::zeros();
                for i in 0..N {
                    (jac[(i, N + i)], jac[(N + i, i)], jac[(N + i, N + i)]) = (1.0, -self.kp[i], -self.kd[i]);
                }
                return (state_rate(&v, &self.commanded(&q, &v)), jac);
            }
            Dynamics::Failed(s) => Some(s),
            Dynamics::OpenLoop => None,
        };
        self.arm_rate(failed, x, known, |fx, at_x, at_c| {
            if !with_jacobian {
                return (fx, SMatrix::zeros());
            }
            if self.differences == Differences::Analytic {
                if let Some(jac) = self.analytic_jacobian(failed, x, &fx, at_x, at_c) {
                    return (fx, jac);
                }
            }
            // The rate columns and a failed encoder's own column keep θ or the view's: taken once.
            let column = |up: &SVector<f64, S>| self.arm_rate(failed, up, &[at_x, at_c], |f, _, _| f);
            (fx, ekf::jacobian(&column, x, &fx, self.differences))
        })
    }

    /// F in closed form, where the arm model has its inverse dynamics' derivatives: from
    /// M(θ) θ̈ + bias(θ, θ̇) = τ(x), ∂θ̈/∂x = M⁻¹ (∂τ/∂x − ∂(M w + bias)/∂x at w = θ̈); in closed
    /// loop τ = M(θ_c) u + bias(θ_c, θ̇_c) on the controller's view, u = θ̈_r + Kd (θ̇_r − θ̇_c) +
    /// Kp (θ_r − θ_c), which does not depend on the state the failed sensor's signal replaces.
    fn analytic_jacobian(
        &self,
        failed: Option<Sensor>,
        x: &SVector<f64, S>,
        fx: &SVector<f64, S>,
        at_x: &AtAngles<A::Frames, N>,
        at_c: &AtAngles<A::Frames, N>,
    ) -> Option<SMatrix<f64, S, S>> {
        let (_, v) = angles_and_rates::<N, S>(x);
        let (_, acceleration) = angles_and_rates::<N, S>(fx);
        let (by_q, by_v) = self.arm.torque_jacobians(&at_x.frames, &v, &acceleration)?;
        // ∂τ/∂x, as columns over x = [θ, θ̇].
        let mut d_tau = SMatrix::<f64, N, S>::zeros();
        if let Some(s) = failed {
            let (cq, cv) = self.view(s, x);
            let (c_q, c_v) = self.arm.torque_jacobians(&at_c.frames, &cv, &self.commanded(&cq, &cv))?;
            for j in 0..N {
                d_tau.set_column(j, &(c_q.column(j) - at_c.mass.column(j) * self.kp[j]));
                d_tau.set_column(N + j, &(c_v.column(j) - at_c.mass.column(j) * self.kd[j]));
            }
            d_tau.column_mut(s.state::<S>()).fill(0.0);
        }
        for j in 0..N {
            let mut column = d_tau.column_mut(j);
            column -= by_q.column(j);
            let mut column = d_tau.column_mut(N + j);
            column -= by_v.column(j);
        }
        let d_acceleration = at_x.inverse * d_tau;
        let mut jac = SMatrix::<f64, S, S>::zeros();
        for i in 0..N {
            jac[(i, N + i)] = 1.0;
            jac.set_row(N + i, &d_acceleration.row(i));
        }
        Some(jac)
    }

    /// The arm at the controller's view of a failed encoder's filter at the sample's start
    /// `x`, where its key is not x's own. The view keeps that encoder's signal over the sample,
    /// so where the key is that angle alone (the two-link arm's encoder 2 in a horizontal
    /// plane) it is the same at every RK4 stage and is taken once, bit for bit (the same key,
    /// the same frames); elsewhere it serves the first stage, which would take it anyway.
    fn encoder_view(&self, dynamics: Dynamics, x: &SVector<f64, S>) -> Option<AtAngles<A::Frames, N>> {
        let Dynamics::Failed(s) = dynamics else { return None };
        if s.kind() != SensorKind::Encoder {
            return None;
        }
        let ((q, _), (view, _)) = (angles_and_rates(x), self.view(s, x));
        let key = self.arm.key(&view);
        (key != self.arm.key(&q)).then(|| self.model(key, &view))
    }

    fn variance(&self, sensor: Sensor) -> f64 {
        sensor.pick(self.sigma).powi(2)
    }

    /// The filters of the scheme: (dynamics, the sensor left out).
    fn layout(&self) -> Vec<(Dynamics, Option<usize>)> {
        let first = match self.scheme {
            Scheme::Report => Dynamics::Nominal,
            Scheme::ReducedFilters => Dynamics::OpenLoop,
        };
        std::iter::once((first, None))
            .chain((0..S).map(|s| (if self.scheme == Scheme::Report { Dynamics::Failed(Sensor(s)) } else { Dynamics::OpenLoop }, Some(s))))
            .collect()
    }

    /// Propagate and update every filter with the current measurements.
    fn sample(&mut self) {
        let z = self.z;
        let r = SVector::from_fn(|s, _| self.variance(Sensor(s)));
        let mut bank = std::mem::take(&mut self.bank);
        for (filter, dynamics) in bank.iter_mut().zip(&self.dynamics) {
            let view = self.encoder_view(*dynamics, &filter.x);
            filter.sample(
                |x, with_jacobian| self.rates(*dynamics, x, with_jacobian, view.as_ref().as_slice()),
                self.stages,
                self.sample_period,
                self.process_noise,
                &z,
                &r,
            );
        }
        self.bank = bank;
        let armed = self.time >= self.arming_time;
        if armed && self.sync_at_arming && !self.synced {
            // The filters without a joint's encoder cannot see that joint's angle: they would
            // keep their start-up error for good (and hand it to the controller once they
            // replace the encoder). At arming the filter with every sensor has converged; the
            // others start again from its estimate.
            let (x, p) = (self.bank[0].x, self.bank[0].p);
            for filter in &mut self.bank[1..] {
                (filter.x, filter.p) = (x, p);
            }
            self.synced = true;
        }
        for s in 0..S {
            // The flag's residual: the nominal filter's (report), or sensor s against the filter
            // without it (reduced filters).
            let d = match self.scheme {
                Scheme::Report => self.bank[0].residual[s],
                Scheme::ReducedFilters => self.bank[s + 1].residual[s],
            };
            self.metric[s] = self.windows[s].push(self.lowpass[s].filter(d).abs());
            self.flag[s] = armed && self.metric[s] > Sensor(s).pick(self.threshold);
            // The isolation's evidence for "sensor s failed": how well the filter without s
            // agrees with the sensors it uses, and how far sensor s is from that filter (each
            // windowed like the flags, in thresholds).
            let mut window = |k: usize| {
                let chain = S * s + k;
                let smooth = self.mode_lowpass[chain].filter(self.bank[s + 1].residual[k]).abs();
                self.mode_windows[chain].push(smooth) / Sensor(k).pick(self.threshold)
            };
            let windows = SVector::<f64, S>::from_fn(|k, _| window(k));
            self.disagreement[s] = windows[s];
            self.consistency[s] = match self.scheme {
                Scheme::Report => (0..S).filter(|&k| k != s).map(|k| windows[k]).sum(),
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
        if self.isolation.is_none() && self.detection_time >= 0.0 {
            if self.since_detection >= self.confirm_samples.max(0) as u64 {
                // Report: the failure mode whose filter agrees with its sensors while the sensor
                // it leaves out disagrees with it; reduced filters: the smallest innovation.
                // The report's rule: the failure mode whose filter agrees with the sensors it
                // uses. Without a joint's encoder that joint's angle is unobservable, so such a
                // filter agrees with a biased tachometer almost as well as the right one does: its
                // disagreement counts `unobservable_factor` times, so that a near tie goes to the
                // hypothesis that can see the contradiction.
                let score = |s: usize| match self.scheme {
                    Scheme::Report => {
                        -self.consistency[s] * if Sensor(s).kind() == SensorKind::Encoder { self.unobservable_factor } else { 1.0 }
                    }
                    Scheme::ReducedFilters => -self.consistency[s],
                };
                let best = (0..S).max_by(|a, b| score(*a).total_cmp(&score(*b))).unwrap_or(0);
                self.isolation = Some(Sensor(best));
                self.isolated = Sensor::item(self.isolation);
                self.isolation_time = self.time;
            }
            self.since_detection += 1;
        }
    }
}

/// The `isolated` output's items: none, then one per sensor.
fn isolated_sensor(joints: usize) -> EnumType {
    let sensors = (0..2 * joints).map(|s| (Sensor(s).name(), Sensor::item(Some(Sensor(s))), format!("{} failed", Sensor(s).name())));
    EnumType::new(
        "IsolatedSensor",
        "The sensor the FDI isolated",
        std::iter::once(("none".to_string(), 0, "no sensor isolated".to_string())).chain(sensors),
    )
}

impl<A: FilterArm<N>, const N: usize, const S: usize> Model for EkfFdiN<A, N, S> {
    const NAME: &'static str = match N {
        2 => "EkfFdi",
        3 => "EkfFdi3",
        _ => "EkfFdiN",
    };
    const DESCRIPTION: &'static str =
        "Bank of extended Kalman filters that detects, isolates (latched) and replaces a failed joint sensor; samples at 500 Hz on its own clock (SAND97-0522 FDI)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 2e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V<A, const N: usize, const S: usize> = Variable<EkfFdiN<A, N, S>>;
        let () = Self::SENSORS_OF_JOINTS;
        let mut vars = A::variables(|m: &mut Self| &mut m.arm);
        vars.push(V::enumeration_parameter("scheme", Scheme::Report, "The detection and isolation scheme", |m| &mut m.scheme));
        vars.push(V::enumeration_parameter(
            "jacobian",
            Differences::Analytic,
            "The filters' Jacobian: in closed form from the arm model's derivatives, or by forward or central differences",
            |m| &mut m.differences,
        ));
        for i in 0..N {
            let n = i + 1;
            vars.extend([
                V::parameter(
                    format!("Kp_{n}"),
                    100.0,
                    "1/s2",
                    format!("The closed-loop model's proportional gain of joint {n} (the CT-PD's)"),
                    move |m| &mut m.kp[i],
                )
                .within(PROPORTIONAL_GAIN),
                V::parameter(
                    format!("Kd_{n}"),
                    20.0,
                    "1/s",
                    format!("The closed-loop model's derivative gain of joint {n} (the CT-PD's)"),
                    move |m| &mut m.kd[i],
                )
                .within(DERIVATIVE_GAIN),
            ]);
        }
        vars.extend([
            V::parameter("sample_period", 0.002, "s", "The filters' own sample clock (500 Hz)", |m| &mut m.sample_period)
                .within((1e-4, 5e-3)),
            V::integer_parameter("bw_order", 2, "Order of the Butterworth low-pass on the residuals", |m| &mut m.bw_order)
                .within((1.0, MAX_BW_ORDER as f64)),
            V::parameter("bw_cutoff", 60.0, "", "Cut-off of the Butterworth low-pass [Hz]", |m| &mut m.bw_cutoff).within((0.1, 240.0)),
            V::integer_parameter("window", 21, "Samples in the Simpson window (odd; the report: 21)", |m| &mut m.window)
                .within((3.0, MAX_WINDOW as f64)),
            V::parameter("threshold_encoder", 2e-3, "rad", "Flag threshold of an encoder's window metric", |m| {
                &mut m.threshold[SensorKind::Encoder as usize]
            })
            .within((1e-9, 10.0)),
            V::parameter("threshold_tach", 2e-2, "rad/s", "Flag threshold of a tachometer's window metric", |m| {
                &mut m.threshold[SensorKind::Tachometer as usize]
            })
            .within((1e-9, 100.0)),
            V::parameter("arming_time", 0.3, "s", "No flag before this time (the filters converge)", |m| &mut m.arming_time)
                .within((0.0, 1e6)),
            V::parameter("sigma_encoder", 1e-4, "rad", "Encoder noise the filters assume", |m| &mut m.sigma[SensorKind::Encoder as usize])
                .within((1e-9, 1.0)),
            V::parameter("sigma_tach", 1e-3, "rad/s", "Tachometer noise the filters assume", |m| {
                &mut m.sigma[SensorKind::Tachometer as usize]
            })
            .within((1e-9, 100.0)),
            V::parameter("q_accel", 1e-2, "", "Process noise spectral density on the joint accelerations [rad2/s3]", |m| {
                &mut m.process_noise
            })
            .within((0.0, 1e6)),
            V::parameter(
                "initial_error_angle",
                0.02,
                "rad",
                "Error of the filters' initial angle estimates (added to the first reading)",
                |m| &mut m.initial_error[SensorKind::Encoder as usize],
            )
            .within((-std::f64::consts::PI, std::f64::consts::PI)),
            V::parameter(
                "initial_error_rate",
                0.2,
                "rad/s",
                "Error of the filters' initial rate estimates (added to the first reading)",
                |m| &mut m.initial_error[SensorKind::Tachometer as usize],
            )
            .within((-100.0, 100.0)),
            V::parameter("p0_angle", 1e-4, "rad", "Standard deviation the filters assume for their initial angles", |m| &mut m.p0[0])
                .within((1e-9, 10.0)),
            V::parameter("p0_rate", 1e-3, "rad/s", "Standard deviation the filters assume for their initial rates", |m| &mut m.p0[1])
                .within((1e-9, 100.0)),
            V::boolean_parameter("replace", true, "Replace the isolated sensor's signal by its estimate", |m| &mut m.replace),
            V::integer_parameter(
                "confirm_samples",
                0,
                "Samples from the first flag to the isolation decision (0: at once, as the report)",
                |m| &mut m.confirm_samples,
            )
            .within((0.0, 100_000.0)),
            V::parameter(
                "unobservable_factor",
                1.4,
                "",
                "Report scheme: weight of the disagreement of a failure mode that leaves a joint angle unobservable (an encoder's)",
                |m| &mut m.unobservable_factor,
            )
            .within((0.0, 100.0)),
        ]);
        let names = sensors(N);
        for (s, name) in names.iter().enumerate() {
            let unit = Sensor(s).kind().unit();
            vars.push(V::input(name, 0.0, unit, format!("Measured {name}"), move |m| &mut m.z[s]));
        }
        for i in 0..N {
            let n = i + 1;
            vars.push(V::input(format!("tau_{n}"), 0.0, "N.m", format!("Torque commanded at joint {n} (reduced_filters)"), move |m| {
                &mut m.tau[i]
            }));
        }
        for i in 0..N {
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
        for (s, name) in names.iter().enumerate() {
            let unit = Sensor(s).kind().unit();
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
        vars.push(V::enumeration_output_of("isolated", isolated_sensor(N), "The isolated sensor, latched", |m| &mut m.isolated));
        vars.push(V::output("isolation_time", "s", "When the sensor was isolated (-1: not yet)", |m| &mut m.isolation_time));
        vars.push(V::output("detection_time", "s", "When the first flag was raised (-1: not yet)", |m| &mut m.detection_time));
        // Filters: all sensors (the nominal filter of the report's scheme), then without each.
        let filters = std::iter::once("all".to_string()).chain(names.iter().map(|name| format!("no_{name}")));
        let states: Vec<String> = (1..=N).map(|n| format!("theta_{n}")).chain((1..=N).map(|n| format!("theta_{n}_dot"))).collect();
        for (f, filter) in filters.enumerate() {
            for (i, state) in states.iter().enumerate() {
                let unit = if i < N { "rad" } else { "rad/s" };
                vars.push(V::output(
                    format!("est_{filter}_{state}"),
                    unit,
                    format!("Estimate of {state} by the filter with {filter} sensors"),
                    move |m| &mut m.estimates[f][i],
                ));
            }
        }
        // Added after the first release: last, so that every earlier value reference stays.
        vars.push(V::boolean_parameter(
            "sync_at_arming",
            true,
            "At arming_time every filter restarts from the estimate of the filter with all sensors (those without an encoder cannot correct a start-up error in that angle)",
            |m| &mut m.sync_at_arming,
        ));
        vars.push(V::enumeration_parameter(
            "covariance_jacobians",
            CovarianceStages::Ends,
            "Where the filters' covariance integral takes the Jacobian: every RK4 stage, or the first and last (linear in between)",
            |m| &mut m.stages,
        ));
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        self.arm.initialize()?;
        // Each parameter out of range is named, with what it must be.
        let nyquist = 0.5 / self.sample_period;
        let wrong: Vec<String> = [
            (!(self.sample_period > 0.0 && self.sample_period.is_finite()))
                .then(|| format!("sample_period = {} s must be positive and finite", self.sample_period)),
            // Simpson's rule takes an even number of intervals: an odd count of samples.
            // Bounded: the bank keeps S² + 2S windows of this many samples.
            (!(3..=MAX_WINDOW).contains(&self.window) || self.window % 2 == 0)
                .then(|| format!("window = {} must be odd, from 3 to {MAX_WINDOW}", self.window)),
            // The transfer function's coefficients lose their digits beyond a few orders.
            (!(1..=MAX_BW_ORDER).contains(&self.bw_order))
                .then(|| format!("bw_order = {} must be from 1 to {MAX_BW_ORDER}", self.bw_order)),
            (self.confirm_samples < 0).then(|| format!("confirm_samples = {} must not be negative", self.confirm_samples)),
            // The metrics are divided by the thresholds (the consistency).
            (!self.threshold.iter().all(|t| *t > 0.0 && t.is_finite()))
                .then(|| format!("threshold_encoder, threshold_tach = {:?} must be positive and finite", self.threshold)),
            // Variances and a spectral density: a negative one makes a covariance indefinite.
            (!self.sigma.iter().chain([&self.process_noise]).all(|x| *x >= 0.0 && x.is_finite())).then(|| {
                format!("sigma_encoder, sigma_tach = {:?} and q_accel = {} must be finite and not negative", self.sigma, self.process_noise)
            }),
            (!(self.bw_cutoff > 0.0 && self.bw_cutoff < nyquist))
                .then(|| format!("bw_cutoff = {} Hz must be positive and below Nyquist ({nyquist} Hz)", self.bw_cutoff)),
        ]
        .into_iter()
        .flatten()
        .collect();
        if !wrong.is_empty() {
            return Err(wrong.join("; "));
        }
        if self.initial_error.iter().chain(&self.p0).any(|x| !x.is_finite()) || self.p0.iter().any(|x| !(*x > 0.0)) {
            return Err(format!("initial errors {:?} must be finite and p0 {:?} positive", self.initial_error, self.p0));
        }
        let (b, a) = butterworth(self.bw_order as usize, self.bw_cutoff, 1.0 / self.sample_period);
        let n = self.window as usize;
        self.lowpass = vec![Iir::new(b.clone(), a.clone()); S];
        self.windows = vec![SimpsonWindow::new(n); S];
        self.mode_lowpass = vec![Iir::new(b, a); S * S];
        self.mode_windows = vec![SimpsonWindow::new(n); S * S];
        self.consistency_windows = vec![SimpsonWindow::new(n); S];
        self.dynamics = self.layout().into_iter().map(|(d, _)| d).collect();
        self.started = false;
        self.synced = false;
        self.isolation = None;
        self.isolated = Sensor::item(None);
        self.isolation_time = -1.0;
        self.detection_time = -1.0;
        self.metric = SVector::zeros();
        self.flag = vec![false; S];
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
            let mut x0 = SVector::<f64, S>::zeros();
            for s in 0..S {
                x0[Sensor(s).state::<S>()] = self.z[s] + Sensor(s).pick(self.initial_error);
            }
            let p0 = SMatrix::from_diagonal(&SVector::from_fn(|i, _| self.p0[usize::from(i >= N)].powi(2)));
            self.bank = self.layout().into_iter().map(|(_, without)| Filter::new(x0, p0, without)).collect();
            self.signal = self.z;
        }
        for (f, ekf) in self.bank.iter().enumerate() {
            self.estimates[f] = ekf.x;
        }
        for s in 0..S {
            let replaced = self.replace && self.isolation == Some(Sensor(s));
            self.signal[s] = if replaced { self.bank[s + 1].x[Sensor(s).state::<S>()] } else { self.z[s] };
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// Both joints along θ_r = (0.3 sin 2t, −0.2 sin 3t), measured exactly (the arm tracks its
    /// reference), with tachometer 2 reading zero from 0.6 s: the bank's run over 1 s.
    fn run<A: FilterArm<2>>(mut bank: EkfFdiN<A, 2, 4>) -> EkfFdiN<A, 2, 4> {
        bank.initialize().unwrap();
        bank.set_start_time(0.0);
        let h = 2e-3;
        for k in 0..500 {
            let t = k as f64 * h;
            let (a, w) = ([0.3, -0.2], [2.0, 3.0]);
            for i in 0..2 {
                let (s, c) = (w[i] * t).sin_cos();
                (bank.y_r[i], bank.y_r_dot[i], bank.y_r_ddot[i]) = (a[i] * s, a[i] * w[i] * c, -a[i] * w[i] * w[i] * s);
                (bank.z[2 * i], bank.z[2 * i + 1]) = (bank.y_r[i], bank.y_r_dot[i]);
            }
            if t >= 0.6 {
                bank.z[3] = 0.0;
            }
            bank.update_outputs();
            bank.do_step(t, h).unwrap();
        }
        bank.update_outputs();
        bank
    }

    #[test]
    fn the_bank_on_the_planar_model_equals_the_fdi_examples_bank() {
        // The same bank on two independent codings of the same arm: the FDI example's closed
        // form (rigid_two_link) and Newton-Euler (planar). They differ by round-off only, which
        // the filters carry through 500 samples without amplifying it much.
        let (two, planar) = (run(EkfFdi::new()), run(EkfFdiN::<PlanarModel<2>, 2, 4>::new()));
        assert_eq!((two.isolated, planar.isolated), (4, 4), "tachometer 2 isolated by both");
        assert_eq!(two.isolation_time, planar.isolation_time);
        assert!(two.isolation_time > 0.6 && two.isolation_time < 0.7, "{}", two.isolation_time);
        for (a, b) in two.estimates.iter().zip(&planar.estimates) {
            assert!((a - b).amax() < 1e-9, "{a} vs {b}");
        }
        // Replaced by the estimate of the filter without it: the true rate, not zero.
        assert!((planar.signal[3] - planar.y_r_dot[1]).abs() < 1e-2, "{} vs {}", planar.signal[3], planar.y_r_dot[1]);
    }

    #[test]
    fn a_failed_encoders_view_taken_once_per_sample_gives_the_same_rates_bit_for_bit() {
        // Encoder 2's view keeps its signal's θ2 at every RK4 stage, and in a horizontal plane
        // θ2 is the whole key: the view taken at the sample's start serves every stage. Encoder
        // 1's view has x's own key there (taken from x's frames anyway); under gravity the key
        // is all of θ and each encoder's view is its own.
        for (g, taken) in [(0.0, [false, false, true, false]), (9.81, [true, false, true, false])] {
            let mut bank = EkfFdi::new();
            bank.arm.g = g;
            bank.initialize().unwrap();
            (bank.y_r, bank.y_r_dot, bank.y_r_ddot) = (SVector::from([0.3, -0.2]), SVector::from([0.5, 0.1]), SVector::from([-1.0, 2.0]));
            bank.signal = SVector::from([0.31, 0.45, -0.18, 0.0]);
            bank.tau = SVector::from([120.0, -40.0]);
            let start = SVector::<f64, 4>::from([0.3, -0.21, 0.52, 0.08]);
            // A later stage's state: every angle and rate moved.
            let stage = start + SVector::from([1e-3, -2e-3, 0.5, -0.7]) * 1e-3;
            assert!(bank.encoder_view(Dynamics::Nominal, &start).is_none());
            for s in 0..4 {
                let view = bank.encoder_view(Dynamics::Failed(Sensor(s)), &start);
                assert_eq!(view.is_some(), taken[s], "g = {g}, sensor {s}");
                let Some(view) = view else { continue };
                let hit = bank.arm.key(&bank.view(Sensor(s), &stage).0) == view.key;
                assert_eq!(hit, g == 0.0, "g = {g}, sensor {s}: the view serves the later stage only in a horizontal plane");
                for with_jacobian in [false, true] {
                    let (fx, jac) = bank.rates(Dynamics::Failed(Sensor(s)), &stage, with_jacobian, &[&view]);
                    let (fx_alone, jac_alone) = bank.rates(Dynamics::Failed(Sensor(s)), &stage, with_jacobian, &[]);
                    assert_eq!((fx.map(f64::to_bits), jac.map(f64::to_bits)), (fx_alone.map(f64::to_bits), jac_alone.map(f64::to_bits)));
                }
            }
        }
    }

    #[test]
    fn the_shared_frames_give_the_rates_of_the_plain_closed_loop() {
        // The bank's f and F (the frames, M and M⁻¹ taken once per θ, F of the nominal filter
        // analytic) against the closed loop written plainly on rigid_two_link's acceleration
        // (a Cholesky solve), differenced column by column. The solves differ in round-off
        // (1e-16 relative), which a difference of step 1e-6 makes 1e-10 in F; a frame or a
        // mass matrix shared where it must not be would be off by the step itself.
        // In a horizontal plane (θ1 does not count) and under gravity with friction.
        for (g, friction) in [(0.0, [0.0; 2]), (9.81, [3.0, 1.5])] {
            let mut bank = EkfFdi::new();
            (bank.arm.g, bank.arm.friction) = (g, friction);
            bank.initialize().unwrap();
            (bank.y_r, bank.y_r_dot, bank.y_r_ddot) = (SVector::from([0.3, -0.2]), SVector::from([0.5, 0.1]), SVector::from([-1.0, 2.0]));
            bank.signal = SVector::from([0.31, 0.45, -0.18, 0.0]);
            bank.tau = SVector::from([120.0, -40.0]);
            let x = SVector::<f64, 4>::from([0.3, -0.21, 0.52, 0.08]);
            let arm = bank.arm;
            let plain = |dynamics: Dynamics, x: &SVector<f64, 4>| {
                let (q, v) = (Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]));
                let a = match dynamics {
                    Dynamics::Nominal => bank.commanded(&q, &v),
                    Dynamics::OpenLoop => arm.acceleration(&q, &v, &bank.tau),
                    Dynamics::Failed(s) => {
                        let mut c = SVector::<f64, 4>::from([x[0], x[2], x[1], x[3]]);
                        c[s.0] = bank.signal[s.0];
                        let (cq, cv) = (Vector2::new(c[0], c[2]), Vector2::new(c[1], c[3]));
                        let (mass, bias) = arm.mass_and_bias(&cq, &cv);
                        arm.acceleration(&q, &v, &(mass * bank.commanded(&cq, &cv) + bias))
                    }
                };
                SVector::<f64, 4>::from([v[0], v[1], a[0], a[1]])
            };
            let mut banks = [bank.clone(), bank.clone(), bank.clone()];
            (banks[0].differences, banks[1].differences) = (Differences::Forward, Differences::Central);
            for (bank, differences) in banks.iter().zip([Differences::Forward, Differences::Central, Differences::Analytic]) {
                for dynamics in [
                    Dynamics::Nominal,
                    Dynamics::OpenLoop,
                    Dynamics::Failed(Sensor(0)),
                    Dynamics::Failed(Sensor(1)),
                    Dynamics::Failed(Sensor(2)),
                    Dynamics::Failed(Sensor(3)),
                ] {
                    let (fx, jac) = bank.rates(dynamics, &x, true, &[]);
                    // The closed form against the plain loop's central differences (δ = 1e-6:
                    // truncation δ² |f‴| and round-off 1e-16 |f| / δ, both below 1e-9 of F here);
                    // a term missing from it would be off by the order of F's entries.
                    let scheme = if differences == Differences::Analytic { Differences::Central } else { differences };
                    let (fx_plain, jac_plain) = ekf::differenced(|x| plain(dynamics, x), scheme)(&x, true);
                    assert!((fx - fx_plain).amax() < 1e-14 * fx.amax(), "{dynamics:?}: {fx} vs {fx_plain}");
                    assert!((jac - jac_plain).amax() < 1e-8 * jac.amax(), "{dynamics:?} {differences:?}: {jac} vs {jac_plain}");
                }
            }
        }
    }

    #[test]
    fn the_planar_banks_closed_form_f_is_its_rates_differenced() {
        // EkfFdi3's F in closed form (the planar arm's Newton–Euler tangents) against central
        // differences of its own f, under gravity and in a horizontal plane (where θ1's frames
        // are shared): δ = 1e-6 gives truncation δ² |f‴| and round-off 1e-16 |f| / δ, both
        // below 1e-9 of F here, while a wrong term would be of the order of F's entries.
        for g in [9.81, 0.0] {
            let mut bank = EkfFdi3::new();
            bank.arm.arm.g = g;
            bank.initialize().unwrap();
            (bank.y_r, bank.y_r_dot, bank.y_r_ddot) =
                (SVector::from([0.3, -0.2, 0.5]), SVector::from([0.5, 0.1, -0.4]), SVector::from([-1.0, 2.0, 0.5]));
            bank.signal = SVector::from([0.31, 0.45, -0.18, 0.0, 0.52, -0.35]);
            bank.tau = SVector::from([120.0, -40.0, 15.0]);
            let x = SVector::<f64, 6>::from([0.3, -0.21, 0.47, 0.52, 0.08, -0.33]);
            let mut central = bank.clone();
            central.differences = Differences::Central;
            for dynamics in std::iter::once(Dynamics::OpenLoop).chain((0..6).map(|s| Dynamics::Failed(Sensor(s)))) {
                let ((fx, jac), (fx_central, jac_central)) = (bank.rates(dynamics, &x, true, &[]), central.rates(dynamics, &x, true, &[]));
                assert_eq!(fx, fx_central);
                assert!((jac - jac_central).amax() < 1e-8 * jac.amax(), "g = {g}, {dynamics:?}: {jac} vs {jac_central}");
            }
        }
    }

    #[test]
    fn the_sensors_and_states_are_named_per_joint() {
        let names: Vec<String> = EkfFdi3::variables().into_iter().map(|v| v.name).collect();
        for expected in
            ["m_3", "uniform_links", "Kp_3", "encoder_3", "tach_3", "tau_3", "y_r_3_ddot", "use_tach_3", "est_no_tach_3_theta_3_dot"]
        {
            assert!(names.iter().any(|n| n == expected), "{expected}");
        }
        assert_eq!(sensors(3), ["encoder_1", "tach_1", "encoder_2", "tach_2", "encoder_3", "tach_3"]);
    }

    #[test]
    fn each_signal_processing_parameter_out_of_range_is_named() {
        let refused = |edit: fn(&mut EkfFdi)| {
            let mut bank = EkfFdi::new();
            edit(&mut bank);
            bank.initialize().unwrap_err()
        };
        assert!(EkfFdi::new().initialize().is_ok(), "the defaults are in range");
        assert_eq!(refused(|b| b.window = 20), "window = 20 must be odd, from 3 to 10001");
        assert_eq!(refused(|b| b.window = i32::MAX), format!("window = {} must be odd, from 3 to 10001", i32::MAX));
        assert_eq!(refused(|b| b.bw_order = 9), "bw_order = 9 must be from 1 to 8");
        assert_eq!(refused(|b| b.confirm_samples = -1), "confirm_samples = -1 must not be negative");
        // A zero threshold made the consistency metric NaN.
        assert_eq!(refused(|b| b.threshold[1] = 0.0), "threshold_encoder, threshold_tach = [0.002, 0.0] must be positive and finite");
        assert!(refused(|b| b.process_noise = -1e-2).contains("q_accel = -0.01 must be finite and not negative"));
        // 0.002 s: Nyquist is 250 Hz.
        assert_eq!(refused(|b| b.bw_cutoff = 250.0), "bw_cutoff = 250 Hz must be positive and below Nyquist (250 Hz)");
        // Every one that is wrong, not the first only.
        let both = refused(|b| (b.sample_period, b.bw_order) = (f64::NAN, 0));
        assert!(both.starts_with("sample_period = NaN s must be positive and finite; bw_order = 0"), "{both}");
        // The largest of each is taken.
        let mut bank = EkfFdi::new();
        (bank.window, bank.bw_order) = (MAX_WINDOW, MAX_BW_ORDER);
        assert!(bank.initialize().is_ok());
    }
}
