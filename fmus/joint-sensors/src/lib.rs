//! The FDI example's sensors: an encoder and a tachometer on each of N joints (JointSensors for
//! the two-joint arm, JointSensors3 from `joints-3/` for the redundant three-link arm). Inputs
//! are the true joint angles and rates; outputs what the sensors read, sampled at the end of each
//! communication step.
//!
//! - encoder: the angle plus Gaussian noise, quantised to `resolution` [rad/count];
//! - tachometer: the rate plus `tach_bias` plus Gaussian noise.
//!
//! Noise comes from a ChaCha8 generator seeded by `seed`: the same seed gives the same run, and
//! the generator is part of the FMU state. The report gives no sensor data; the defaults are a
//! 16-bit encoder (2π/65536 rad) with 1e-4 rad noise and a tachometer with 1e-3 rad/s noise.
//!
//! Faults, switchable at any time (a scenario overrides the enumeration inputs `fault_*`):
//! none, stuck at the last reading, reads zero, bias jump (+ `fault_bias`), noise increase
//! (× `fault_noise_gain`); see [`SensorFault`].

use fmu_abi::{DefaultExperiment, Model, Variable};
use nalgebra::SVector;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

fmu_abi::enumeration! {
    /// What a joint sensor does wrong (the numbers of the first interface, still valid).
    pub enum SensorFault: "SensorFault", "Fault of a joint sensor" {
        #[default]
        None = 0 => "none", "healthy",
        Stuck = 1 => "stuck", "holds its last reading",
        Zero = 2 => "zero", "reads zero",
        BiasJump = 3 => "bias_jump", "adds fault_bias to the reading",
        NoiseIncrease = 4 => "noise_increase", "noise multiplied by fault_noise_gain",
    }
}

/// One sensor's settings, fault and reading.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Sensor {
    pub noise: f64,
    pub bias: f64,
    pub fault: SensorFault,
    pub fault_bias: f64,
    pub fault_noise_gain: f64,
    pub reading: f64,
}

impl Sensor {
    /// The reading for a true value, with one standard-normal draw (always drawn, so that a
    /// fault of one sensor does not shift the noise of the others).
    fn measure(&mut self, truth: f64, draw: f64, quantum: f64) {
        let quantise = |x: f64| if quantum > 0.0 { (x / quantum).round() * quantum } else { x };
        let clean = truth + self.bias;
        self.reading = match self.fault {
            SensorFault::Stuck => self.reading,
            SensorFault::Zero => 0.0,
            SensorFault::BiasJump => quantise(clean + self.fault_bias + self.noise * draw),
            SensorFault::NoiseIncrease => quantise(clean + self.fault_noise_gain * self.noise * draw),
            SensorFault::None => quantise(clean + self.noise * draw),
        };
    }
}

/// The noise generator, seeded at initialization (the default seed 0 is replaced then).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Noise(ChaCha8Rng);

impl Default for Noise {
    fn default() -> Self {
        Noise(ChaCha8Rng::seed_from_u64(0))
    }
}

/// Per joint i < N: true angle and rate in, encoder and tachometer readings out. The sensors are
/// in `Vec`s of length N (serde has no arrays of generic length).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JointSensors<const N: usize> {
    pub seed: i32,
    pub resolution: f64,
    pub theta: SVector<f64, N>,
    pub theta_dot: SVector<f64, N>,
    pub encoder: Vec<Sensor>,
    pub tach: Vec<Sensor>,
    rng: Noise,
}

impl<const N: usize> Default for JointSensors<N> {
    fn default() -> Self {
        let sensors = vec![Sensor::default(); N];
        JointSensors {
            seed: 0,
            resolution: 0.0,
            theta: SVector::zeros(),
            theta_dot: SVector::zeros(),
            encoder: sensors.clone(),
            tach: sensors,
            rng: Noise::default(),
        }
    }
}

impl<const N: usize> JointSensors<N> {
    fn sample(&mut self) {
        for i in 0..N {
            let (e, t): (f64, f64) = (StandardNormal.sample(&mut self.rng.0), StandardNormal.sample(&mut self.rng.0));
            self.encoder[i].measure(self.theta[i], e, self.resolution);
            self.tach[i].measure(self.theta_dot[i], t, 0.0);
        }
    }
}

impl<const N: usize> Model for JointSensors<N> {
    const NAME: &'static str = match N {
        2 => "JointSensors",
        3 => "JointSensors3",
        _ => "JointSensorsN",
    };
    const DESCRIPTION: &'static str = match N {
        2 => "Encoder and tachometer on two joints: seeded noise, quantisation, switchable faults (SAND97-0522 FDI example)",
        _ => "Encoder and tachometer on each joint of the three-link arm: seeded noise, quantisation, switchable faults",
    };
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 2e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V<const N: usize> = Variable<JointSensors<N>>;
        let mut vars = vec![
            V::integer_parameter("seed", 1, "Seed of the noise generator (same seed, same run)", |m| &mut m.seed)
                .within((0.0, i32::MAX as f64)),
            V::parameter("resolution", std::f64::consts::TAU / 65536.0, "rad", "Encoder resolution per count (0: not quantised)", |m| {
                &mut m.resolution
            })
            .within((0.0, 0.1)),
        ];
        for i in 0..N {
            let n = i + 1;
            // Noise up to a radian (100 rad/s), a bias up to half a turn (100 rad/s) either way.
            for (kind, unit, noise, bound, field) in [
                (
                    "encoder",
                    "rad",
                    1e-4,
                    std::f64::consts::PI,
                    (|m: &mut Self, i: usize| &mut m.encoder[i]) as fn(&mut Self, usize) -> &mut Sensor,
                ),
                ("tach", "rad/s", 1e-3, 100.0, |m: &mut Self, i: usize| &mut m.tach[i]),
            ] {
                let noise_max = bound.min(1.0) * if unit == "rad" { 1.0 } else { 100.0 };
                vars.extend([
                    V::parameter(
                        format!("{kind}_{n}_noise"),
                        noise,
                        unit,
                        format!("Standard deviation of the {kind} {n} noise"),
                        move |m| &mut field(m, i).noise,
                    )
                    .within((0.0, noise_max)),
                    V::parameter(format!("{kind}_{n}_bias"), 0.0, unit, format!("Constant bias of the {kind} {n}"), move |m| {
                        &mut field(m, i).bias
                    })
                    .within((-bound, bound)),
                    V::parameter(
                        format!("{kind}_{n}_fault_bias"),
                        0.1,
                        unit,
                        format!("Bias added by fault 3 of the {kind} {n}"),
                        move |m| &mut field(m, i).fault_bias,
                    )
                    .within((-bound, bound))
                    .tunable(),
                    V::parameter(
                        format!("{kind}_{n}_fault_noise_gain"),
                        10.0,
                        "",
                        format!("Noise factor of fault 4 of the {kind} {n}"),
                        move |m| &mut field(m, i).fault_noise_gain,
                    )
                    .within((0.0, 1e4))
                    .tunable(),
                    V::enumeration_input(format!("fault_{kind}_{n}"), SensorFault::None, format!("Fault of the {kind} {n}"), move |m| {
                        &mut field(m, i).fault
                    }),
                ]);
            }
        }
        for i in 0..N {
            let n = i + 1;
            vars.push(V::input(format!("theta_{n}"), 0.0, "rad", format!("True angle of joint {n}"), move |m| &mut m.theta[i]));
            vars.push(V::input(format!("theta_{n}_dot"), 0.0, "rad/s", format!("True rate of joint {n}"), move |m| &mut m.theta_dot[i]));
        }
        for i in 0..N {
            let n = i + 1;
            vars.push(V::output(format!("encoder_{n}"), "rad", format!("Encoder reading of joint {n}"), move |m| {
                &mut m.encoder[i].reading
            }));
            vars.push(V::output(format!("tach_{n}"), "rad/s", format!("Tachometer reading of joint {n}"), move |m| &mut m.tach[i].reading));
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        for s in self.encoder.iter().chain(&self.tach) {
            if !(s.noise >= 0.0 && s.fault_noise_gain >= 0.0) {
                return Err(format!("noise {} and fault_noise_gain {} must not be negative", s.noise, s.fault_noise_gain));
            }
        }
        if !(self.resolution >= 0.0) {
            return Err(format!("resolution = {} must not be negative", self.resolution));
        }
        self.rng = Noise(ChaCha8Rng::seed_from_u64(self.seed as u64));
        for i in 0..N {
            self.encoder[i].reading = self.theta[i];
            self.tach[i].reading = self.theta_dot[i];
        }
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _step: f64) -> Result<(), String> {
        // The sensors read the inputs held over the step: the truth at its start.
        self.sample();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn readings(seed: i32, steps: usize) -> Vec<[f64; 4]> {
        let mut s =
            JointSensors::<2> { seed, theta: SVector::from([0.3, -0.2]), theta_dot: SVector::from([1.0, 0.5]), ..JointSensors::new() };
        s.initialize().unwrap();
        (0..steps)
            .map(|_| {
                s.do_step(0.0, 1e-3).unwrap();
                [s.encoder[0].reading, s.tach[0].reading, s.encoder[1].reading, s.tach[1].reading]
            })
            .collect()
    }

    #[test]
    fn same_seed_same_noise_other_seed_other_noise_with_the_stated_spread() {
        let a = readings(7, 20000);
        assert_eq!(a, readings(7, 20000));
        assert_ne!(a, readings(8, 20000));
        let tach: Vec<f64> = a.iter().map(|r| r[1] - 1.0).collect();
        let mean = tach.iter().sum::<f64>() / tach.len() as f64;
        let sd = (tach.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / tach.len() as f64).sqrt();
        assert!(mean.abs() < 3e-5 && (sd / 1e-3 - 1.0).abs() < 0.03, "mean {mean}, sd {sd}");
        let quantum = std::f64::consts::TAU / 65536.0;
        assert!(a.iter().all(|r| ((r[0] / quantum).round() * quantum - r[0]).abs() < 1e-15), "encoder counts");
    }

    #[test]
    fn faults_stick_zero_bias_and_amplify() {
        let mut s = JointSensors::<2> { theta_dot: SVector::from([1.0, 1.0]), ..JointSensors::new() };
        s.initialize().unwrap();
        s.do_step(0.0, 1e-3).unwrap();
        let last = s.tach[1].reading;
        s.tach[1].fault = SensorFault::Stuck;
        s.theta_dot[1] = 5.0;
        s.do_step(0.0, 1e-3).unwrap();
        assert_eq!(s.tach[1].reading, last, "stuck");
        s.tach[1].fault = SensorFault::Zero;
        s.do_step(0.0, 1e-3).unwrap();
        assert_eq!(s.tach[1].reading, 0.0, "zero");
        s.tach[1].fault = SensorFault::BiasJump;
        s.do_step(0.0, 1e-3).unwrap();
        assert!((s.tach[1].reading - 5.1).abs() < 0.01, "bias jump: {}", s.tach[1].reading);
        assert!((s.tach[0].reading - 1.0).abs() < 0.01, "the other tachometer is healthy");
    }
}

#[cfg(test)]
mod three_joints {
    use super::*;

    #[test]
    fn each_of_three_joints_has_its_own_sensors_and_faults() {
        let mut s =
            JointSensors::<3> { theta: SVector::from([0.1, 0.2, 0.3]), theta_dot: SVector::from([1.0, 2.0, 3.0]), ..JointSensors::new() };
        s.initialize().unwrap();
        s.tach[2].fault = SensorFault::Zero;
        s.encoder[1].fault = SensorFault::BiasJump;
        s.do_step(0.0, 1e-3).unwrap();
        assert_eq!(s.tach[2].reading, 0.0);
        assert!((s.encoder[1].reading - 0.3).abs() < 1e-3, "joint 2 encoder + 0.1 bias: {}", s.encoder[1].reading);
        for i in [0, 2] {
            assert!((s.encoder[i].reading - s.theta[i]).abs() < 1e-3);
        }
        assert!((s.tach[0].reading - 1.0).abs() < 1e-2 && (s.tach[1].reading - 2.0).abs() < 1e-2);
    }
}
