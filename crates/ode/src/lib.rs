//! Adaptive embedded Runge–Kutta integration over fixed-size nalgebra vectors and matrices: no
//! allocation per step, so an FMU can integrate inside `do_step` at any communication step and
//! land exactly on its end. Two pairs share one step loop ([`Method`]):
//! - Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, Table 5.2), 6 evaluations
//!   a step (the last is the next step's first);
//! - Verner's "most efficient" 7(6) pair (J. H. Verner, RKV76.IIa, 10 evaluations a step), which
//!   at tight tolerances takes steps several times longer: where a model's inputs change every
//!   millisecond and its step is capped there, one step instead of two or three.
//!
//! The accepted step size is kept between calls (and in FMU state, through serde), so short
//! communication steps do not restart the step-size search every time.

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

/// The embedded pair an [`Integrator`] steps with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Method {
    #[default]
    DormandPrince5,
    Verner7,
}

/// Integrator settings and the last accepted step size.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Integrator {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: f64,
    /// Largest internal step [s]; 0 means no limit.
    pub max_step: f64,
    /// The pair it steps with.
    #[serde(default)]
    pub method: Method,
    /// Step size to try first; 0 before the first step.
    h: f64,
    /// The natural logarithm of the error norm of the last accepted step (the PI controller's
    /// memory; of 1e-4 at least): a logarithm, so that a step takes one `ln` and one `exp`
    /// where two `powf` would take twice that.
    #[serde(default = "first_log_error")]
    log_error: f64,
}

fn first_log_error() -> f64 {
    1e-4f64.ln()
}

/// The PI step-size controller's weight of the previous error (Hairer, Nørsett & Wanner,
/// *Solving ODEs I*, §II.4, and their DOPRI5 code: β = 0.04). Where stability rather than
/// accuracy limits the step (the hydraulic joints' open bypasses), it keeps the step near the
/// stability limit instead of rejecting every other step.
const BETA: f64 = 0.04;

/// What one call did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted: usize,
    pub rejected: usize,
}

const MAX_STEPS: usize = 1_000_000;

/// An explicit embedded pair of S stages: stage i is taken at t + c_i h and y + h Σ_j a_ij k_j;
/// the solution is y + h Σ b_j k_j, its error estimate h Σ e_j k_j (e = b − b̂) of order
/// 1 / `exponent` in h. Each pair's step writes its sums out over the nonzero weights
/// ([`dormand_prince_5`], [`verner_7`]); the tests hold the tableaux to the order conditions.
struct Pair<const S: usize> {
    c: [f64; S],
    a: [[f64; S]; S],
    b: [f64; S],
    e: [f64; S],
    /// The stage taken at the new solution (its row is b), which is the next step's first
    /// (first same as last), if the pair has one.
    next_first: Option<usize>,
    exponent: f64,
    /// The step-size controller's weight of the previous error.
    beta: f64,
}

/// Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, Table 5.2).
const DORMAND_PRINCE_5: Pair<7> = Pair {
    c: [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0],
    a: [
        [0.0; 7],
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0, 0.0],
        [0.0; 7],
    ],
    b: [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
    e: [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0],
    next_first: Some(6),
    exponent: 0.2,
    beta: BETA,
};

/// Verner's "most efficient" 7(6) pair, RKV76.IIa (J. H. Verner's page of Runge–Kutta pairs,
/// its floating-point coefficients); b̂ is the sixth-order weights. The order conditions and
/// the order are tested.
// The published digits (more than f64 holds), so that they can be checked against the page.
#[allow(clippy::excessive_precision)]
const VERNER_7: Pair<10> = Pair {
    c: [
        0.0,
        0.005,
        0.108_888_888_888_888_888_89,
        0.163_333_333_333_333_333_33,
        0.4555,
        0.609_509_448_997_838_131_7,
        0.884,
        0.925,
        1.0,
        1.0,
    ],
    a: [
        [0.0; 10],
        [0.005, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-1.076_790_123_456_790_123_5, 1.185_679_012_345_679_012_3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.040_833_333_333_333_333_33, 0.0, 0.1225, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.638_913_923_625_572_678_05, 0.0, -2.455_672_638_223_656_809_7, 2.272_258_714_598_084_131_6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            -2.661_577_375_018_757_131_1,
            0.0,
            10.804_513_886_456_137_696,
            -8.353_914_657_396_199_412,
            0.820_487_594_956_656_979_14,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            6.067_741_434_696_770_992_7,
            0.0,
            -24.711_273_635_911_085_797,
            20.427_517_930_788_893_94,
            -1.906_157_978_816_647_150_6,
            1.006_172_249_242_068_014_8,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            12.054_670_076_253_202_995,
            0.0,
            -49.754_784_950_468_989_328,
            41.142_888_638_604_676_633,
            -4.461_760_149_974_004_185_6,
            2.042_334_822_239_174_959_8,
            -0.098_348_436_654_061_073_795,
            0.0,
            0.0,
            0.0,
        ],
        [
            10.138_146_522_881_807_876,
            0.0,
            -42.641_136_031_717_502_146,
            35.763_840_039_922_570_071,
            -4.348_022_840_392_907_653_3,
            2.009_862_268_377_035_895_4,
            0.348_749_046_033_827_240_6,
            -0.271_439_005_104_831_284_24,
            0.0,
            0.0,
        ],
        [
            -45.030_072_034_298_677_124,
            0.0,
            187.327_243_765_458_884_08,
            -154.028_823_693_501_869_06,
            18.564_653_063_475_362_339,
            -7.141_809_679_295_078_854_9,
            1.308_808_578_161_378_625_1,
            0.0,
            0.0,
            0.0,
        ],
    ],
    b: [
        0.047_155_618_486_272_221_704,
        0.0,
        0.0,
        0.257_505_642_984_341_518_96,
        0.262_166_539_774_126_204_77,
        0.152_160_926_567_385_574_03,
        0.493_996_917_003_248_424_69,
        -0.294_303_117_140_325_044_16,
        0.081_317_472_324_951_099_997,
        0.0,
    ],
    e: [
        0.047_155_618_486_272_221_704 - 0.044_608_606_606_341_176_287,
        0.0,
        0.0,
        0.257_505_642_984_341_518_96 - 0.267_164_037_857_137_268_05,
        0.262_166_539_774_126_204_77 - 0.220_101_830_017_729_301_998,
        0.152_160_926_567_385_574_03 - 0.218_843_170_314_315_683_098,
        0.493_996_917_003_248_424_69 - 0.228_987_170_541_120_288_338,
        -0.294_303_117_140_325_044_16,
        0.081_317_472_324_951_099_997,
        -0.020_295_184_663_356_282_228,
    ],
    next_first: None,
    exponent: 1.0 / 7.0,
    // A plain controller, as Hairer's DOP853 has by default: on the self-repairing arm's joints
    // β = 0.04 takes 16 % more evaluations (many more rejected steps).
    beta: 0.0,
};

/// h Σ_j w_j k_j over the listed stages j (the nonzero weights), written out: one term as
/// k_j (h w_j), several as (Σ w_j k_j) h.
macro_rules! weighted {
    ($k:ident, $w:expr, $h:expr; $j:literal) => {
        $k[$j] * ($h * $w[$j])
    };
    ($k:ident, $w:expr, $h:expr; $j0:literal $(, $j:literal)+) => {
        ($k[$j0] * $w[$j0] $(+ $k[$j] * $w[$j])+) * $h
    };
}

type Matrix<const R: usize, const C: usize> = SMatrix<f64, R, C>;

/// The stages of the larger pair: the rates a step keeps.
const MOST_STAGES: usize = 10;

/// A pair's step of `h` from (t, y), k[0] given, from its nonzero weights: each stage's (stage
/// i over stages j…), the solution's and the error's; the stage at the new solution is taken
/// where the pair has one (`Pair::next_first`). It returns the new solution and its error estimate.
macro_rules! step {
    ($(#[$doc:meta])* $name:ident, $pair:ident,
     stages { $($i:literal: [$($j:literal),+]),+ }, solution [$($b:literal),+], error [$($e:literal),+]) => {
        $(#[$doc])*
        #[inline(always)]
        fn $name<F: FnMut(f64, &Matrix<R, C>) -> Matrix<R, C>, const R: usize, const C: usize>(
            f: &mut F,
            t: f64,
            y: &Matrix<R, C>,
            h: f64,
            k: &mut [Matrix<R, C>; MOST_STAGES],
        ) -> (Matrix<R, C>, Matrix<R, C>) {
            let (a, c) = (&$pair.a, &$pair.c);
            $(k[$i] = f(t + c[$i] * h, &(*y + weighted!(k, a[$i], h; $($j),+)));)+
            let y_new = *y + weighted!(k, $pair.b, h; $($b),+);
            if let Some(last) = $pair.next_first {
                k[last] = f(t + h, &y_new);
            }
            (y_new, weighted!(k, $pair.e, h; $($e),+))
        }
    };
}

step!(
    /// Dormand–Prince: k[6], the rate at the new solution, is the next step's k[0].
    dormand_prince_5, DORMAND_PRINCE_5,
    stages { 1: [0], 2: [0, 1], 3: [0, 1, 2], 4: [0, 1, 2, 3], 5: [0, 1, 2, 3, 4] },
    solution [0, 2, 3, 4, 5], error [0, 2, 3, 4, 5, 6]
);

step!(
    /// Verner's pair: stage 10 is the sixth-order solution's only.
    verner_7, VERNER_7,
    stages {
        1: [0], 2: [0, 1], 3: [0, 2], 4: [0, 2, 3], 5: [0, 2, 3, 4], 6: [0, 2, 3, 4, 5],
        7: [0, 2, 3, 4, 5, 6], 8: [0, 2, 3, 4, 5, 6, 7], 9: [0, 2, 3, 4, 5, 6]
    },
    solution [0, 3, 4, 5, 6, 7, 8], error [0, 3, 4, 5, 6, 7, 8, 9]
);

impl Default for Integrator {
    /// The FMUs' default tolerance (`rtol` = 1e-10); `initialize` sets the one in use.
    fn default() -> Self {
        Integrator::new(1e-10, 1e-12)
    }
}

impl Integrator {
    /// Dormand–Prince at these tolerances.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Integrator { rtol, atol, max_step: 0.0, method: Method::DormandPrince5, h: 0.0, log_error: first_log_error() }
    }

    /// The settings the FMUs expose as one parameter `rtol`: absolute tolerance `rtol / 100`.
    /// A tolerance outside (0, 0.01) is an error naming it.
    /// The relative tolerances a model's `rtol` parameter declares (min, max): tighter than
    /// 1e-12 asks for digits a double does not hold over a step; looser than 5e-3 is below
    /// `with_rtol`'s open bound of 0.01 with room.
    pub const RTOL_RANGE: (f64, f64) = (1e-12, 5e-3);

    pub fn with_rtol(rtol: f64) -> Result<Self, String> {
        if rtol > 0.0 && rtol < 1e-2 {
            Ok(Integrator::new(rtol, rtol * 1e-2))
        } else {
            Err(format!("rtol = {rtol} must be in (0, 0.01)"))
        }
    }

    /// The same settings, stepping with `method`.
    pub fn with_method(self, method: Method) -> Self {
        Integrator { method, ..self }
    }

    /// Integrate `y' = f(t, y)` from `t0` to exactly `t1`, updating `y` in place. The state is
    /// any fixed-size matrix (a vector, or columns such as [θ, θ̇] of an N-joint arm).
    pub fn integrate<const ROWS: usize, const COLS: usize>(
        &mut self,
        f: impl FnMut(f64, &SMatrix<f64, ROWS, COLS>) -> SMatrix<f64, ROWS, COLS>,
        t0: f64,
        t1: f64,
        y: &mut SMatrix<f64, ROWS, COLS>,
    ) -> Result<Stats, String> {
        self.integrate_scaled(f, t0, t1, y, &SMatrix::repeat(1.0))
    }

    /// [`Self::integrate`] for a state whose components have different units: component i's
    /// absolute tolerance is `atol · typical[i]` (`typical`: a magnitude that component
    /// takes, such as a supply pressure in Pa), so that a component resting at zero is not
    /// held to `atol` in its own units.
    pub fn integrate_scaled<const ROWS: usize, const COLS: usize>(
        &mut self,
        f: impl FnMut(f64, &SMatrix<f64, ROWS, COLS>) -> SMatrix<f64, ROWS, COLS>,
        t0: f64,
        t1: f64,
        y: &mut SMatrix<f64, ROWS, COLS>,
        typical: &SMatrix<f64, ROWS, COLS>,
    ) -> Result<Stats, String> {
        self.integrate_repeated(f, t0, t1, y, typical, 1)
    }

    /// [`Self::integrate_scaled`] for a state made of `copies` equal parts laid one after
    /// another, of which `y` is one (two redundant actuators in the same condition): `f` is the
    /// rate of one part, and the
    /// steps are those of the whole state bit for bit, since its error norm is summed over
    /// every copy in the whole state's order.
    pub fn integrate_repeated<const ROWS: usize, const COLS: usize>(
        &mut self,
        mut f: impl FnMut(f64, &SMatrix<f64, ROWS, COLS>) -> SMatrix<f64, ROWS, COLS>,
        t0: f64,
        t1: f64,
        y: &mut SMatrix<f64, ROWS, COLS>,
        typical: &SMatrix<f64, ROWS, COLS>,
        copies: usize,
    ) -> Result<Stats, String> {
        // The pair's controller, and the stage that is the next step's first where it has one.
        let (exponent, beta, next_first) = match self.method {
            Method::DormandPrince5 => (DORMAND_PRINCE_5.exponent, DORMAND_PRINCE_5.beta, DORMAND_PRINCE_5.next_first),
            Method::Verner7 => (VERNER_7.exponent, VERNER_7.beta, VERNER_7.next_first),
        };
        let mut stats = Stats::default();
        if !(t1 > t0) {
            return if t1 == t0 { Ok(stats) } else { Err(format!("cannot integrate backwards from {t0} to {t1}")) };
        }
        let span = t1 - t0;
        // Not capped by the span: a short interval (two stops a rounding error apart) must not
        // become the step the next call starts from.
        let h_max = if self.max_step > 0.0 { self.max_step } else { f64::INFINITY };
        let mut h = if self.h > 0.0 { self.h.min(h_max) } else { (span * 1e-2).min(h_max) };
        let mut t = t0;
        let mut k = [f(t, y); MOST_STAGES];
        while t < t1 {
            if stats.accepted + stats.rejected >= MAX_STEPS {
                return Err(format!("more than {MAX_STEPS} steps between t = {t0} and {t1}"));
            }
            let last = t + h >= t1;
            let h_try = if last { t1 - t } else { h };
            let (y_new, err) = match self.method {
                Method::DormandPrince5 => dormand_prince_5(&mut f, t, y, h_try, &mut k),
                Method::Verner7 => verner_7(&mut f, t, y, h_try, &mut k),
            };
            // Each component's term once, summed once per copy in the whole state's order.
            let terms = SMatrix::<f64, ROWS, COLS>::from_fn(|i, j| {
                let scale = self.atol * typical[(i, j)] + self.rtol * y[(i, j)].abs().max(y_new[(i, j)].abs());
                (err[(i, j)] / scale).powi(2)
            });
            let mut sum = 0.0;
            for _ in 0..copies {
                for term in terms.iter() {
                    sum += term;
                }
            }
            let norm = (sum / (ROWS * COLS * copies).max(1) as f64).sqrt();
            if norm.is_finite() && norm <= 1.0 {
                stats.accepted += 1;
                t = if last { t1 } else { t + h_try };
                *y = y_new;
                match next_first {
                    Some(last) => k[0] = k[last],
                    None if t < t1 => k[0] = f(t, y),
                    None => {}
                }
                let log_norm = norm.max(1e-300).ln();
                // The shortened last step says nothing about the step the dynamics allow (and
                // its `exp` is not taken).
                if !last || h_try >= h {
                    // 0.9 · norm^(−1/q + 0.75 β) · previous^β.
                    let grow = if norm == 0.0 {
                        5.0
                    } else {
                        (0.9 * ((-exponent + 0.75 * beta) * log_norm + beta * self.log_error).exp()).clamp(0.2, 5.0)
                    };
                    h = (h_try * grow).min(h_max);
                }
                self.log_error = log_norm.max(first_log_error());
            } else {
                stats.rejected += 1;
                let shrink = if norm.is_finite() { (0.9 * norm.powf(-exponent + 0.75 * beta)).clamp(0.2, 1.0) } else { 0.2 };
                h = h_try * shrink;
                if h <= 1e-14 * t.abs().max(1.0) {
                    return Err(format!("step size underflow at t = {t} (the solution is not finite or too stiff)"));
                }
            }
        }
        self.h = h;
        Ok(stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    const METHODS: [Method; 2] = [Method::DormandPrince5, Method::Verner7];

    fn oscillator(omega: f64) -> impl FnMut(f64, &Vector2<f64>) -> Vector2<f64> {
        move |_, y| Vector2::new(y[1], -omega * omega * y[0])
    }

    #[test]
    fn harmonic_oscillator_matches_the_closed_form() {
        let omega = 2.0 * std::f64::consts::PI * 5.0;
        let mut y = Vector2::new(1.0, 0.0);
        let mut solver = Integrator::new(1e-10, 1e-12);
        solver.integrate(oscillator(omega), 0.0, 2.05, &mut y).unwrap();
        let exact = Vector2::new((omega * 2.05).cos(), -omega * (omega * 2.05).sin());
        assert!((y[0] - exact[0]).abs() < 1e-8, "{} vs {}", y[0], exact[0]);
        assert!((y[1] - exact[1]).abs() < 1e-8 * omega);
    }

    #[test]
    fn many_short_intervals_agree_with_one_long_one() {
        let omega = 7.0;
        let mut once = Vector2::new(0.3, -1.0);
        Integrator::new(1e-11, 1e-13).integrate(oscillator(omega), 0.0, 1.0, &mut once).unwrap();
        let mut pieces = Vector2::new(0.3, -1.0);
        let mut solver = Integrator::new(1e-11, 1e-13);
        for k in 0..1000 {
            solver.integrate(oscillator(omega), k as f64 * 1e-3, (k + 1) as f64 * 1e-3, &mut pieces).unwrap();
        }
        assert!((once - pieces).norm() < 1e-9, "{once} vs {pieces}");
    }

    #[test]
    fn lands_exactly_on_the_end_and_refuses_backwards() {
        for method in METHODS {
            let mut y = Vector2::new(1.0, 0.0);
            let mut solver = Integrator::new(1e-8, 1e-10).with_method(method);
            let stats = solver.integrate(|_, y| -y, 0.0, 0.1, &mut y).unwrap();
            assert!(stats.accepted >= 1);
            assert!((y[0] - (-0.1f64).exp()).abs() < 1e-9, "{method:?}");
            assert!(solver.integrate(|_, y| -y, 1.0, 0.5, &mut y).is_err());
        }
    }

    #[test]
    fn a_short_interval_does_not_become_the_next_calls_step() {
        // Two stops a rounding error apart (a monitor sample and a communication point).
        let steps = |pieces: &[f64]| {
            let mut y = Vector2::new(1.0, 0.0);
            let mut solver = Integrator::new(1e-8, 1e-10);
            solver.integrate(oscillator(3.0), 0.0, 1.0, &mut y).unwrap();
            let mut t = 1.0;
            let mut stats = Stats::default();
            for &end in pieces {
                let s = solver.integrate(oscillator(3.0), t, end, &mut y).unwrap();
                (stats.accepted, stats.rejected, t) = (stats.accepted + s.accepted, stats.rejected + s.rejected, end);
            }
            stats.accepted + stats.rejected
        };
        let (direct, split) = (steps(&[2.0]), steps(&[1.0 + 1e-15, 2.0]));
        // Starting again from a 1e-15 s step would take ~16 more steps to grow back (5x each).
        assert!(split <= direct + 2, "{split} steps vs {direct}");
    }

    #[test]
    fn a_component_resting_at_zero_is_held_to_its_typical_scale() {
        // An orifice draining a pressure: p' = −a √p (p ≥ 0), √p = √p0 − a t / 2 until it is
        // empty at t = 2 √p0 / a, then p = 0, where √p is not Lipschitz. Held to atol in Pa
        // the solver fights the root; scaled by the pressure's magnitude it does not, and the
        // draining phase is as accurate.
        let f = |_: f64, y: &nalgebra::Vector1<f64>| nalgebra::Vector1::new(-1e3 * y[0].max(0.0).sqrt());
        let run = |typical: f64| {
            let mut solver = Integrator::new(1e-8, 1e-10);
            let mut y = nalgebra::Vector1::new(1e6);
            let first = solver.integrate_scaled(f, 0.0, 1.0, &mut y, &nalgebra::Vector1::new(typical)).unwrap();
            let at_one = y[0];
            let rest = solver.integrate_scaled(f, 1.0, 3.0, &mut y, &nalgebra::Vector1::new(typical)).unwrap();
            (at_one, y[0], first.accepted + first.rejected + rest.accepted + rest.rejected)
        };
        let ((plain_one, plain_end, plain_steps), (scaled_one, scaled_end, scaled_steps)) = (run(1.0), run(1e6));
        for p in [plain_one, scaled_one] {
            assert!((p - 2.5e5).abs() < 1e-6 * 2.5e5, "{p}");
        }
        // Empty: within each run's absolute tolerance of zero (1e-10 Pa, 1e-10 of 1e6 Pa) a few fold.
        assert!(plain_end.abs() < 1e-8 && scaled_end.abs() < 1e-3, "{plain_end} {scaled_end}");
        // Here 90 steps against 179.
        assert!(scaled_steps * 3 < plain_steps * 2, "{scaled_steps} vs {plain_steps} steps");
    }

    #[test]
    fn one_of_equal_copies_takes_the_whole_states_steps_bit_for_bit() {
        // Two uncoupled damped oscillators started alike, against one of them standing for both.
        let rate = |y: &Vector2<f64>| Vector2::new(y[1], -40.0 * y[0] - 0.3 * y[1] * y[1].abs());
        let both = |_: f64, y: &nalgebra::Vector4<f64>| {
            let (a, b) = (rate(&Vector2::new(y[0], y[1])), rate(&Vector2::new(y[2], y[3])));
            nalgebra::Vector4::new(a[0], a[1], b[0], b[1])
        };
        for method in METHODS {
            let solver = Integrator::new(1e-9, 1e-11).with_method(method);
            let (mut whole, mut one) = (nalgebra::Vector4::new(0.7, -2.0, 0.7, -2.0), Vector2::new(0.7, -2.0));
            let (mut solver_whole, mut solver_one) = (solver, solver);
            let typical = Vector2::new(1.0, 6.0);
            let typical_whole = nalgebra::Vector4::new(1.0, 6.0, 1.0, 6.0);
            for k in 0..50 {
                let (t0, t1) = (k as f64 * 0.02, (k + 1) as f64 * 0.02);
                let a = solver_whole.integrate_scaled(both, t0, t1, &mut whole, &typical_whole).unwrap();
                let b = solver_one.integrate_repeated(|_, y| rate(y), t0, t1, &mut one, &typical, 2).unwrap();
                assert_eq!(a, b, "{method:?}, interval {k}");
                assert_eq!((whole[0], whole[1], whole[2], whole[3]), (one[0], one[1], one[0], one[1]), "{method:?}, interval {k}");
            }
            assert_eq!(solver_whole, solver_one);
            // With one copy counted, the norm is over a half, and the steps are not the same.
            let mut single = Vector2::new(0.7, -2.0);
            let mut solver_single = solver;
            solver_single.integrate_repeated(|_, y| rate(y), 0.0, 1.0, &mut single, &typical, 1).unwrap();
            assert_ne!(solver_single, solver_one, "{method:?}");
        }
    }

    /// Σ_j a_ij = c_i, and the order conditions of the bushy trees (Σ b c^k = 1/(k+1)) and of
    /// a few others, for the solution's weights up to `order` and the embedded ones up to
    /// `order − 1`: what a mistyped coefficient breaks.
    fn meets_order_conditions<const S: usize>(pair: &Pair<S>, order: i32) {
        // With first-same-as-last the last stage is taken at the solution: its row is b.
        let a: [[f64; S]; S] = std::array::from_fn(|i| if pair.next_first == Some(i) { pair.b } else { pair.a[i] });
        for (i, row) in a.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            assert!((sum - pair.c[i]).abs() < 1e-12, "row {i}: {sum} vs {}", pair.c[i]);
        }
        let embedded: [f64; S] = std::array::from_fn(|j| pair.b[j] - pair.e[j]);
        for (weights, p) in [(pair.b, order), (embedded, order - 1)] {
            for k in 0..p {
                let sum: f64 = (0..S).map(|j| weights[j] * pair.c[j].powi(k)).sum();
                // The weights are below 1: rounding is ~1e-16 a term.
                assert!((sum - 1.0 / (k + 1) as f64).abs() < 1e-14, "Σ b c^{k} = {sum} (order {p})");
            }
            // Σ b_i a_ij c_j = 1/6 and Σ b_i c_i a_ij c_j = 1/8, Σ b_i a_ij a_jk c_k = 1/24.
            let ac: [f64; S] = std::array::from_fn(|i| (0..S).map(|j| a[i][j] * pair.c[j]).sum());
            let aac: [f64; S] = std::array::from_fn(|i| (0..S).map(|j| a[i][j] * ac[j]).sum());
            let sums = [
                (0..S).map(|i| weights[i] * ac[i]).sum::<f64>() - 1.0 / 6.0,
                (0..S).map(|i| weights[i] * pair.c[i] * ac[i]).sum::<f64>() - 1.0 / 8.0,
                (0..S).map(|i| weights[i] * aac[i]).sum::<f64>() - 1.0 / 24.0,
            ];
            assert!(sums.iter().all(|d| d.abs() < 1e-12), "order {p}: {sums:?}");
        }
    }

    #[test]
    fn both_pairs_meet_their_order_conditions() {
        meets_order_conditions(&DORMAND_PRINCE_5, 5);
        meets_order_conditions(&VERNER_7, 7);
    }

    #[test]
    fn halving_the_step_divides_the_error_by_two_to_the_order() {
        // Steps held to max_step (no rejection at a loose tolerance) on the oscillator: the
        // global error falls as h^p, p = 5 and 7.
        let omega = 5.0;
        let error = |method: Method, h: f64| {
            let mut solver = Integrator::new(5e-3, 5e-5).with_method(method);
            solver.max_step = h;
            let mut y = Vector2::new(1.0, 0.0);
            let stats = solver.integrate(oscillator(omega), 0.0, 1.0, &mut y).unwrap();
            assert_eq!(stats.rejected, 0);
            (y[0] - omega.cos()).hypot((y[1] + omega * omega.sin()) / omega)
        };
        for (method, order) in METHODS.into_iter().zip([5, 7]) {
            let ratio = error(method, 1.0 / 16.0) / error(method, 1.0 / 32.0);
            let expected = 2f64.powi(order);
            assert!(ratio > 0.8 * expected && ratio < 1.25 * expected, "{method:?}: error ratio {ratio}, 2^{order} = {expected}");
        }
    }

    #[test]
    fn verner_takes_fewer_evaluations_for_the_same_accuracy() {
        // The joints' case: a tight tolerance over 1 ms intervals (the monitor's samples).
        let omega = 200.0;
        let run = |method: Method| {
            let mut solver = Integrator::new(1e-8, 1e-10).with_method(method);
            let (mut y, mut evaluations) = (Vector2::new(1.0, 0.0), 0);
            for k in 0..200 {
                let f = |_: f64, y: &Vector2<f64>| {
                    evaluations += 1;
                    Vector2::new(y[1], -omega * omega * y[0])
                };
                solver.integrate(f, k as f64 * 1e-3, (k + 1) as f64 * 1e-3, &mut y).unwrap();
            }
            let t = 0.2;
            ((y[0] - (omega * t).cos()).abs(), evaluations)
        };
        let ((dp_error, dp_evaluations), (v_error, v_evaluations)) = (run(Method::DormandPrince5), run(Method::Verner7));
        assert!(v_error < dp_error, "{v_error} vs {dp_error}");
        assert!(v_evaluations < dp_evaluations, "{v_evaluations} vs {dp_evaluations} evaluations");
    }

    #[test]
    fn a_blow_up_is_an_error_not_a_hang() {
        let mut y = Vector2::new(1.0, 0.0);
        let result = Integrator::new(1e-8, 1e-10).integrate(|_, y| Vector2::new(y[0] * y[0], 0.0), 0.0, 2.0, &mut y);
        assert!(result.is_err());
    }
}
