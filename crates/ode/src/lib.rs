//! Adaptive Dormand–Prince 5(4) integration (Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! Table 5.2) over fixed-size nalgebra vectors and matrices: no allocation per step, so an FMU can integrate
//! inside `do_step` at any communication step and land exactly on its end.
//!
//! The accepted step size is kept between calls (and in FMU state, through serde), so short
//! communication steps do not restart the step-size search every time.

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

/// Integrator settings and the last accepted step size.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dopri5 {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: f64,
    /// Largest internal step [s]; 0 means no limit.
    pub max_step: f64,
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

// Butcher tableau of Dormand–Prince 5(4).
const C: [f64; 6] = [0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A2: [f64; 1] = [0.2];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
const A6: [f64; 5] = [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0];
/// Fifth-order weights (also the last stage: first same as last).
const B: [f64; 6] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0];
/// Fifth minus fourth order weights, for the error estimate.
const E: [f64; 7] = [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

impl Default for Dopri5 {
    /// The FMUs' default tolerance (`rtol` = 1e-10); `initialize` sets the one in use.
    fn default() -> Self {
        Dopri5::new(1e-10, 1e-12)
    }
}

impl Dopri5 {
    pub fn new(rtol: f64, atol: f64) -> Self {
        Dopri5 { rtol, atol, max_step: 0.0, h: 0.0, log_error: first_log_error() }
    }

    /// The settings the FMUs expose as one parameter `rtol`: absolute tolerance `rtol / 100`.
    /// A tolerance outside (0, 0.01) is an error naming it.
    pub fn with_rtol(rtol: f64) -> Result<Self, String> {
        if rtol > 0.0 && rtol < 1e-2 {
            Ok(Dopri5::new(rtol, rtol * 1e-2))
        } else {
            Err(format!("rtol = {rtol} must be in (0, 0.01)"))
        }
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
        let mut k1 = f(t, y);
        while t < t1 {
            if stats.accepted + stats.rejected >= MAX_STEPS {
                return Err(format!("more than {MAX_STEPS} steps between t = {t0} and {t1}"));
            }
            let last = t + h >= t1;
            let h_try = if last { t1 - t } else { h };
            let k2 = f(t + C[0] * h_try, &(*y + k1 * (h_try * A2[0])));
            let k3 = f(t + C[1] * h_try, &(*y + (k1 * A3[0] + k2 * A3[1]) * h_try));
            let k4 = f(t + C[2] * h_try, &(*y + (k1 * A4[0] + k2 * A4[1] + k3 * A4[2]) * h_try));
            let k5 = f(t + C[3] * h_try, &(*y + (k1 * A5[0] + k2 * A5[1] + k3 * A5[2] + k4 * A5[3]) * h_try));
            let k6 = f(t + C[4] * h_try, &(*y + (k1 * A6[0] + k2 * A6[1] + k3 * A6[2] + k4 * A6[3] + k5 * A6[4]) * h_try));
            let y_new = *y + (k1 * B[0] + k3 * B[2] + k4 * B[3] + k5 * B[4] + k6 * B[5]) * h_try;
            let k7 = f(t + h_try, &y_new);
            let err = (k1 * E[0] + k3 * E[2] + k4 * E[3] + k5 * E[4] + k6 * E[5] + k7 * E[6]) * h_try;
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
                k1 = k7;
                let log_norm = norm.max(1e-300).ln();
                // The shortened last step says nothing about the step the dynamics allow (and
                // its `exp` is not taken).
                if !last || h_try >= h {
                    // 0.9 · norm^(−0.2 + 0.75 β) · previous^β.
                    let grow = if norm == 0.0 {
                        5.0
                    } else {
                        (0.9 * ((-0.2 + 0.75 * BETA) * log_norm + BETA * self.log_error).exp()).clamp(0.2, 5.0)
                    };
                    h = (h_try * grow).min(h_max);
                }
                self.log_error = log_norm.max(first_log_error());
            } else {
                stats.rejected += 1;
                let shrink = if norm.is_finite() { (0.9 * norm.powf(-0.2 + 0.75 * BETA)).clamp(0.2, 1.0) } else { 0.2 };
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

    fn oscillator(omega: f64) -> impl FnMut(f64, &Vector2<f64>) -> Vector2<f64> {
        move |_, y| Vector2::new(y[1], -omega * omega * y[0])
    }

    #[test]
    fn harmonic_oscillator_matches_the_closed_form() {
        let omega = 2.0 * std::f64::consts::PI * 5.0;
        let mut y = Vector2::new(1.0, 0.0);
        let mut solver = Dopri5::new(1e-10, 1e-12);
        solver.integrate(oscillator(omega), 0.0, 2.05, &mut y).unwrap();
        let exact = Vector2::new((omega * 2.05).cos(), -omega * (omega * 2.05).sin());
        assert!((y[0] - exact[0]).abs() < 1e-8, "{} vs {}", y[0], exact[0]);
        assert!((y[1] - exact[1]).abs() < 1e-8 * omega);
    }

    #[test]
    fn many_short_intervals_agree_with_one_long_one() {
        let omega = 7.0;
        let mut once = Vector2::new(0.3, -1.0);
        Dopri5::new(1e-11, 1e-13).integrate(oscillator(omega), 0.0, 1.0, &mut once).unwrap();
        let mut pieces = Vector2::new(0.3, -1.0);
        let mut solver = Dopri5::new(1e-11, 1e-13);
        for k in 0..1000 {
            solver.integrate(oscillator(omega), k as f64 * 1e-3, (k + 1) as f64 * 1e-3, &mut pieces).unwrap();
        }
        assert!((once - pieces).norm() < 1e-9, "{once} vs {pieces}");
    }

    #[test]
    fn lands_exactly_on_the_end_and_refuses_backwards() {
        let mut y = Vector2::new(1.0, 0.0);
        let mut solver = Dopri5::new(1e-8, 1e-10);
        let stats = solver.integrate(|_, y| -y, 0.0, 0.1, &mut y).unwrap();
        assert!(stats.accepted >= 1);
        assert!((y[0] - (-0.1f64).exp()).abs() < 1e-9);
        assert!(solver.integrate(|_, y| -y, 1.0, 0.5, &mut y).is_err());
    }

    #[test]
    fn a_short_interval_does_not_become_the_next_calls_step() {
        // Two stops a rounding error apart (a monitor sample and a communication point).
        let steps = |pieces: &[f64]| {
            let mut y = Vector2::new(1.0, 0.0);
            let mut solver = Dopri5::new(1e-8, 1e-10);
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
            let mut solver = Dopri5::new(1e-8, 1e-10);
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
        let (mut whole, mut one) = (nalgebra::Vector4::new(0.7, -2.0, 0.7, -2.0), Vector2::new(0.7, -2.0));
        let (mut solver_whole, mut solver_one) = (Dopri5::new(1e-9, 1e-11), Dopri5::new(1e-9, 1e-11));
        let typical = Vector2::new(1.0, 6.0);
        let typical_whole = nalgebra::Vector4::new(1.0, 6.0, 1.0, 6.0);
        for k in 0..50 {
            let (t0, t1) = (k as f64 * 0.02, (k + 1) as f64 * 0.02);
            let a = solver_whole.integrate_scaled(both, t0, t1, &mut whole, &typical_whole).unwrap();
            let b = solver_one.integrate_repeated(|_, y| rate(y), t0, t1, &mut one, &typical, 2).unwrap();
            assert_eq!(a, b, "interval {k}");
            assert_eq!((whole[0], whole[1], whole[2], whole[3]), (one[0], one[1], one[0], one[1]), "interval {k}");
        }
        assert_eq!(solver_whole, solver_one);
        // With one copy counted, the norm is over a half, and the steps are not the same.
        let mut single = Vector2::new(0.7, -2.0);
        let mut solver_single = Dopri5::new(1e-9, 1e-11);
        solver_single.integrate_repeated(|_, y| rate(y), 0.0, 1.0, &mut single, &typical, 1).unwrap();
        assert_ne!(solver_single, solver_one);
    }

    #[test]
    fn a_blow_up_is_an_error_not_a_hang() {
        let mut y = Vector2::new(1.0, 0.0);
        let result = Dopri5::new(1e-8, 1e-10).integrate(|_, y| Vector2::new(y[0] * y[0], 0.0), 0.0, 2.0, &mut y);
        assert!(result.is_err());
    }
}
