//! The continuous-discrete (extended) Kalman filter of the report's equations, for the joint
//! state x = [θ_1..θ_N, θ̇_1..θ̇_N] (S = 2N entries) measured directly by the S sensors, an
//! encoder and a tachometer per joint:
//!
//!   x_p(t_k) = x_u(t_k−1) + ∫ f(x, u) dτ
//!   P_p(t_k) = P_u(t_k−1) + ∫ [F P + P Fᵀ + Q] dτ,   F = ∂f/∂x along the trajectory
//!   K = P_p Hᵀ (H P_p Hᵀ + R)⁻¹,  x_u = x_p + K (z − h(x_p)),  P_u = (I − K H) P_p
//!
//! Both integrals are taken together by one RK4 step over the sample period (the covariance
//! integral itself, not a transition-matrix approximation of it). F comes from the caller:
//! analytic where f is linear or the arm model has its derivatives, otherwise by finite
//! differences ([`jacobian`], [`Differences`]):
//! forward ones reuse the stage's f(x) and need S more evaluations, central ones 2S. It is
//! taken at the first and last stages and taken linear in between ([`CovarianceStages`], the
//! default: second order in the period, 3e-7 of range on the FDI outputs), or at every stage.
//! Holding one F over the period would need fewer still, but it is first order: it moves the
//! replaced sensor's estimate by 1 % of its range (README, accuracy study): rejected.
//!
//! F P + P Fᵀ multiplies only θ̈'s rows of F (θ's are [0 I]) and works out its upper triangle
//! only (P is made symmetric before the propagation, not after it), and the update takes the
//! sensors one at a time (R is diagonal): both are the formulas above, tested against them.
//! P's part does not read x or z, so a filter whose F is the same at every stage (the nominal
//! one) reaches a fixed point of P bit for bit and then takes P_p and the gains from the last
//! sample ([`Steady`]).

use crate::sensor::Sensor;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

fmu_abi::enumeration! {
    /// How the filters take the Jacobian F = ∂f/∂x.
    pub enum Differences: "JacobianDifferences", "How the filters take their Jacobian: in closed form or by finite differences" {
        /// (f(x + δ e_j) − f(x)) / δ, reusing the RK4 stage's f(x): S evaluations.
        Forward = 1 => "forward", "forward differences: S evaluations of f per Jacobian (the stage's f(x) reused)",
        /// (f(x + δ e_j) − f(x − δ e_j)) / 2δ: 2S evaluations, second-order accurate in δ.
        Central = 2 => "central", "central differences: 2S evaluations of f per Jacobian",
        /// The arm model's own derivatives (the two-link and the planar arm have them; a model
        /// without them takes forward differences): no evaluation of f.
        #[default]
        Analytic = 3 => "analytic", "in closed form from the filter model's inverse-dynamics derivatives: no evaluation of f",
    }
}

fmu_abi::enumeration! {
    /// Where the covariance integral takes F.
    pub enum CovarianceStages: "CovarianceStages", "Where the filters' covariance integral takes the Jacobian" {
        /// At each of RK4's four stages: 4 Jacobians per sample.
        Every = 1 => "every_stage", "F at each of the four RK4 stages: 4 Jacobians per sample",
        /// At the first and the last stage, linear in between: 2 Jacobians per sample, and a
        /// second-order error in F over the 2 ms sample (3e-7 of range on fdi_ekf's FDI outputs).
        #[default]
        Ends = 2 => "ends", "F at the first and last RK4 stages, linear in between (an O(h^2) error in F): 2 Jacobians per sample",
    }
}

/// One filter's estimate and covariance, and what it did at the last sample.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Filter<const S: usize> {
    pub x: SVector<f64, S>,
    pub p: SMatrix<f64, S, S>,
    /// The sensor this filter does without (its update ignores it), if any.
    pub without: Option<usize>,
    /// z − h(x_p) of every sensor at the last sample (the excluded one's too).
    pub residual: SVector<f64, S>,
    /// Normalised innovation squared over the sensors the filter uses, at the last sample.
    pub nis: f64,
    /// The covariance's fixed point, once reached ([`Steady`]); not part of the FMU state (a
    /// restored filter finds it again). Inline, not boxed: reaching it allocates nothing.
    #[serde(skip)]
    steady: Option<Steady<S>>,
}

impl<const S: usize> Default for Filter<S> {
    fn default() -> Self {
        Filter::new(SVector::zeros(), SMatrix::zeros(), None)
    }
}

/// A sample that left P as it found it, bit for bit, with the same F at every stage. P's
/// propagation and update do not read x or z, so a sample from the same P, F, h, q, R and
/// sensors does the same again: the nominal filter (F constant) reaches its fixed point (after
/// 535 samples at the defaults) and keeps it, and then takes P_p and the gains from here.
#[derive(Clone, Debug)]
struct Steady<const S: usize> {
    p: SMatrix<f64, S, S>,
    f: SMatrix<f64, S, S>,
    h: f64,
    q: f64,
    r: SVector<f64, S>,
    without: Option<usize>,
    p_p: SMatrix<f64, S, S>,
    gains: [Option<SVector<f64, S>>; S],
}

/// Bit for bit (NaN and −0.0 included), as the same arithmetic needs its inputs. The bits'
/// differences are or-ed without a branch per entry, so the loop is vectorised: a resting
/// arm's filters sit at their fixed points and compare whole 6 × 6 matrices at every sample,
/// which entry by entry was 5 % of the three-joint bank.
fn same<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> bool {
    a.as_slice().iter().zip(b.as_slice()).fold(0, |differ, (a, b)| differ | (a.to_bits() ^ b.to_bits())) == 0
}

impl<const S: usize> Steady<S> {
    fn holds(
        &self,
        p: &SMatrix<f64, S, S>,
        f: [&SMatrix<f64, S, S>; 4],
        h: f64,
        q: f64,
        r: &SVector<f64, S>,
        without: Option<usize>,
    ) -> bool {
        (self.h.to_bits(), self.q.to_bits(), self.without) == (h.to_bits(), q.to_bits(), without)
            && same(&self.r, r)
            && f.iter().all(|f| same(&self.f, f))
            && same(&self.p, p)
    }
}

/// F at `x` by finite differences of `f`, where f(x) = `fx`.
pub fn jacobian<const S: usize>(
    f: &impl Fn(&SVector<f64, S>) -> SVector<f64, S>,
    x: &SVector<f64, S>,
    fx: &SVector<f64, S>,
    differences: Differences,
) -> SMatrix<f64, S, S> {
    let mut jac = SMatrix::<f64, S, S>::zeros();
    for j in 0..S {
        let dx = 1e-6 * x[j].abs().max(1.0);
        let mut up = *x;
        up[j] += dx;
        let column = match differences {
            Differences::Forward | Differences::Analytic => (f(&up) - fx) / dx,
            Differences::Central => {
                let mut down = *x;
                down[j] -= dx;
                (f(&up) - f(&down)) / (2.0 * dx)
            }
        };
        jac.set_column(j, &column);
    }
    jac
}

/// The dynamics f and, when asked, their Jacobian F by finite differences, for [`Filter::sample`].
pub fn differenced<const S: usize>(
    f: impl Fn(&SVector<f64, S>) -> SVector<f64, S>,
    differences: Differences,
) -> impl Fn(&SVector<f64, S>, bool) -> (SVector<f64, S>, SMatrix<f64, S, S>) {
    move |x, with_jacobian| {
        let fx = f(x);
        let jac = if with_jacobian { jacobian(&f, x, &fx, differences) } else { SMatrix::zeros() };
        (fx, jac)
    }
}

/// F P + P Fᵀ for a state x = [θ, θ̇] and a P symmetric bit for bit: θ's rows of F are [0 I],
/// so F P's are P's θ̇ rows, and only θ̈'s rows G = F_θ̈ P are multiplied. P Fᵀ is (F P)ᵀ bit
/// for bit: entry (i, j)'s products are entry (j, i)'s with their factors swapped, summed in
/// the same order. Each of G's entries is summed over k in the order of nalgebra's products
/// and the [0 I] rows' products are exact, so these are the full products' numbers bit for
/// bit (tested). G is taken by columns, θ̈'s rows side by side (vectorised). Inlined: a 6 × 6
/// result returned from a call (the three-joint filters) was a `memcpy`.
#[inline(always)]
fn covariance_rate<const S: usize>(a: &SMatrix<f64, S, S>, p: &SMatrix<f64, S, S>) -> SMatrix<f64, S, S> {
    let n = S / 2;
    // g[j][i] = (F P)(i, j) for θ̈'s rows i ≥ n.
    let mut g = [[0.0; S]; S];
    for (j, column) in g.iter_mut().enumerate() {
        for i in n..S {
            column[i] = a[(i, 0)] * p[(0, j)];
        }
        for k in 1..S {
            for i in n..S {
                column[i] += a[(i, k)] * p[(k, j)];
            }
        }
    }
    let fp = |i: usize, j: usize| if i < n { p[(n + i, j)] } else { g[j][i] };
    let mut rate = SMatrix::zeros();
    for j in 0..S {
        for i in 0..=j {
            let sum = fp(i, j) + fp(j, i);
            (rate[(i, j)], rate[(j, i)]) = (sum, sum);
        }
    }
    rate
}

impl<const S: usize> Filter<S> {
    /// A filter at estimate `x` with covariance `p`, without sensor `without` if any.
    pub fn new(x: SVector<f64, S>, p: SMatrix<f64, S, S>, without: Option<usize>) -> Self {
        Filter { x, p, without, residual: SVector::zeros(), nis: 0.0, steady: None }
    }

    /// Propagate over `h` seconds with the dynamics `f_and_jacobian` (f(x), and F at x when
    /// asked; inputs held) and process noise `q` (a spectral density on the joint
    /// accelerations), F where `stages` says, then update with the measurements `z` of noise
    /// variances `r`. The state is x = [θ, θ̇], so f's first S/2 components are x's last S/2:
    /// F's first S/2 rows are [0 I], and are not read.
    pub fn sample(
        &mut self,
        f_and_jacobian: impl Fn(&SVector<f64, S>, bool) -> (SVector<f64, S>, SMatrix<f64, S, S>),
        stages: CovarianceStages,
        h: f64,
        q: f64,
        z: &SVector<f64, S>,
        r: &SVector<f64, S>,
    ) {
        let middle = stages == CovarianceStages::Every;
        let x = self.x;
        // The state's stages first (they need no F), then the covariance's on their F.
        let (k1x, a1) = f_and_jacobian(&x, true);
        let (k2x, a2) = f_and_jacobian(&(x + k1x * (h / 2.0)), middle);
        let (k3x, a3) = f_and_jacobian(&(x + k2x * (h / 2.0)), middle);
        let (k4x, a4) = f_and_jacobian(&(x + k3x * h), true);
        let (a2, a3) = if middle { (a2, a3) } else { ((a1 + a4) * 0.5, (a1 + a4) * 0.5) };
        let x_p = x + (k1x + 2.0 * k2x + 2.0 * k3x + k4x) * (h / 6.0);
        let f = [&a1, &a2, &a3, &a4];
        let (p_p, gains, p) = match self.steady.as_ref().filter(|s| s.holds(&self.p, f, h, q, r, self.without)) {
            Some(steady) => (steady.p_p, steady.gains, self.p),
            None => {
                let (p_p, gains, p) = self.covariance(f, h, q, r);
                if same(&p, &self.p) && f.iter().all(|a| same(a, &a1)) {
                    let (r, without) = (*r, self.without);
                    self.steady = Some(Steady { p, f: a1, h, q, r, without, p_p, gains });
                }
                (p_p, gains, p)
            }
        };
        self.residual = SVector::from_fn(|s, _| z[s] - x_p[Sensor(s).state::<S>()]);
        self.nis = (0..S).filter_map(|s| self.reads(s).map(|j| self.residual[s].powi(2) / (p_p[(j, j)] + r[s]))).sum();
        let mut x = x_p;
        for (s, gain) in gains.iter().enumerate() {
            if let Some(gain) = gain {
                x += gain * (z[s] - x[Sensor(s).state::<S>()]);
            }
        }
        (self.x, self.p) = (x, p);
    }

    /// The state sensor `s` reads (H selects), or none for the sensor the filter does without:
    /// it carries no information for this filter.
    fn reads(&self, s: usize) -> Option<usize> {
        (Some(s) != self.without).then(|| Sensor(s).state::<S>())
    }

    /// P's part of a sample, F at the four stages `f`: the prediction P_p, the gain of each
    /// sensor's update (none where the filter does without it), and the updated P.
    fn covariance(
        &self,
        f: [&SMatrix<f64, S, S>; 4],
        h: f64,
        q: f64,
        r: &SVector<f64, S>,
    ) -> (SMatrix<f64, S, S>, [Option<SVector<f64, S>>; S], SMatrix<f64, S, S>) {
        let qm = SMatrix::from_diagonal(&SVector::from_fn(|i, _| if i < S / 2 { 0.0 } else { q }));
        // The update leaves P symmetric only to rounding; the rate wants it so bit for bit (and
        // then every stage, and the prediction, are).
        let p = (self.p + self.p.transpose()) * 0.5;
        let rate = |a: &SMatrix<f64, S, S>, p: &SMatrix<f64, S, S>| covariance_rate(a, p) + qm;
        let k1p = rate(f[0], &p);
        let k2p = rate(f[1], &(p + k1p * (h / 2.0)));
        let k3p = rate(f[2], &(p + k2p * (h / 2.0)));
        let k4p = rate(f[3], &(p + k3p * h));
        let p_p = p + (k1p + 2.0 * k2p + 2.0 * k3p + k4p) * (h / 6.0);
        // One sensor at a time: R is diagonal, so these scalar updates are the batch update
        // K = P Hᵀ (H P Hᵀ + R)⁻¹, x += K (z − H x), P = (I − K H) P (tested against it),
        // without the S × S inverse and its products. The gains do not depend on x.
        let mut gains = [None; S];
        let mut p = p_p;
        for (s, gain) in gains.iter_mut().enumerate() {
            let Some(j) = self.reads(s) else { continue };
            let variance = p[(j, j)] + r[s];
            if variance > 0.0 {
                let g = p.column(j) / variance;
                p -= g * p.row(j);
                *gain = Some(g);
            }
        }
        (p_p, gains, p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Vector4};

    #[test]
    fn the_covariance_integral_of_a_double_integrator_is_exact() {
        // ẍ = 0 with white acceleration noise of density q: over h, P_pp += q h³/3,
        // P_pv += q h²/2, P_vv += q h (RK4 integrates these polynomials exactly).
        let f = |x: &Vector4<f64>| Vector4::new(x[2], x[3], 0.0, 0.0);
        let (h, q) = (0.002, 3.0);
        // F is constant: F at the ends alone is as exact.
        let settings =
            [Differences::Forward, Differences::Central].map(|d| [CovarianceStages::Every, CovarianceStages::Ends].map(|s| (d, s)));
        for (differences, stages) in settings.into_iter().flatten() {
            let mut filter = Filter::<4> { p: Matrix4::zeros(), without: None, ..Default::default() };
            // No information from the measurements: infinite noise.
            filter.sample(differenced(f, differences), stages, h, q, &Vector4::zeros(), &Vector4::repeat(1e30));
            let p = filter.p;
            assert!((p[(0, 0)] - q * h.powi(3) / 3.0).abs() < 1e-18, "{differences:?}: {}", p[(0, 0)]);
            assert!((p[(0, 2)] - q * h * h / 2.0).abs() < 1e-15);
            assert!((p[(2, 2)] - q * h).abs() < 1e-12);
        }
    }

    #[test]
    fn a_covariance_at_its_fixed_point_is_taken_from_the_last_sample_bit_for_bit() {
        // The nominal filter's closed loop: F = [[0, I], [−Kp, −Kd]] at every stage, so P does
        // not depend on x or z and settles bit for bit. A filter that finds its fixed point
        // must give what one that works P out at every sample gives, also after R changes
        // (the fixed point left, and found again) and after a state restored without it.
        let (kp, kd) = (100.0, 20.0);
        let jac = Matrix4::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -kp, 0.0, -kd, 0.0, 0.0, -kp, 0.0, -kd);
        let rates = |x: &Vector4<f64>, _: bool| (jac * x, jac);
        // The FDI example's defaults: p0 (1e-4 rad, 1e-3 rad/s)², q 1e-2, σ (1e-4 rad, 1e-3 rad/s).
        let p0 = Matrix4::from_diagonal(&Vector4::new(1e-8, 1e-8, 1e-6, 1e-6));
        let start = Filter::<4>::new(Vector4::new(0.01, -0.02, 0.0, 0.0), p0, None);
        let (mut steady, mut plain) = (start.clone(), start);
        let mut reached = Vec::new();
        for k in 0..2400 {
            let t = k as f64 * 2e-3;
            let z = Vector4::new(0.1 * (3.0 * t).sin(), 0.3 * (3.0 * t).cos(), -0.05 * t, 0.2);
            let r = Vector4::new(1e-8, 1e-6, 1e-8, 1e-6) * if k < 1000 { 1.0 } else { 4.0 };
            if k == 2200 {
                // As restored from a serialized FMU state, which does not hold the fixed point.
                steady.steady = None;
            }
            // Whether the filter holds this R's fixed point.
            let holds = |f: &Filter<4>| f.steady.as_ref().is_some_and(|s| s.r == r);
            let found = holds(&steady);
            steady.sample(rates, CovarianceStages::Ends, 2e-3, 1e-2, &z, &r);
            plain.steady = None;
            plain.sample(rates, CovarianceStages::Ends, 2e-3, 1e-2, &z, &r);
            if !found && holds(&steady) {
                reached.push(k);
            }
            let bits = |f: &Filter<4>| (f.x.map(f64::to_bits), f.p.map(f64::to_bits), f.residual.map(f64::to_bits), f.nis.to_bits());
            assert_eq!(bits(&steady), bits(&plain), "sample {k}");
        }
        // Found in the first 1.1 s, again some 1.4 s after R changed, and at once after the
        // restore (P is still at it).
        assert!(reached.len() == 3 && reached[0] < 600 && (1000..2200).contains(&reached[1]) && reached[2] == 2200, "{reached:?}");
    }

    #[test]
    fn the_covariance_rate_by_blocks_is_the_full_products_bit_for_bit() {
        // F = [[0, I], [A, B]] with dense A and B, and a symmetric P with a negative zero and
        // mixed magnitudes; two joints and three.
        fn check<const S: usize>() {
            let n = S / 2;
            let mut f = SMatrix::<f64, S, S>::from_fn(|i, j| ((i * 7 + j * 3) as f64 * 0.37).sin() * 10f64.powi(j as i32 - 2));
            for i in 0..n {
                for j in 0..S {
                    f[(i, j)] = if j == n + i { 1.0 } else { 0.0 };
                }
            }
            let mut p = SMatrix::<f64, S, S>::from_fn(|i, j| {
                1e-3 / (1.0 + (i as f64 - j as f64).abs()) + 1e-9 * (i * j) as f64 + 1e-11 * (i + j) as f64
            });
            (p[(2, 1)], p[(1, 2)]) = (-0.0, -0.0);
            assert_eq!(p, p.transpose());
            let full = f * p + p * f.transpose();
            assert_eq!(covariance_rate(&f, &p).map(f64::to_bits), full.map(f64::to_bits), "S = {S}");
        }
        check::<4>();
        check::<6>();
    }

    #[test]
    fn the_sensor_by_sensor_update_is_the_batch_update() {
        // A zero sample period, so the prediction is the prior; a correlated P.
        let prior = Matrix4::new(4.0, 1.0, 0.5, 0.2, 1.0, 3.0, 0.3, 0.1, 0.5, 0.3, 2.0, 0.4, 0.2, 0.1, 0.4, 1.0) * 1e-4;
        let (x0, z) = (Vector4::new(0.1, -0.2, 0.3, 0.05), Vector4::new(0.12, -0.25, 0.31, 0.0));
        let r = Vector4::new(1e-6, 4e-4, 2e-6, 1e-4);
        for without in [None, Some(0), Some(3)] {
            let mut filter = Filter::<4> { x: x0, p: prior, without, ..Default::default() };
            let f = |x: &Vector4<f64>| Vector4::new(x[2], x[3], 0.0, 0.0);
            filter.sample(differenced(f, Differences::Forward), CovarianceStages::Ends, 0.0, 0.0, &z, &r);
            // The batch formula with H's rows (sensor s reads state Sensor(s).state()), plainly.
            let used: Vec<usize> = (0..4).filter(|s| Some(*s) != without).collect();
            let h = nalgebra::DMatrix::from_fn(used.len(), 4, |row, col| if Sensor(used[row]).state::<4>() == col { 1.0 } else { 0.0 });
            let rm = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(used.len(), used.iter().map(|s| r[*s])));
            let pd = nalgebra::DMatrix::from_column_slice(4, 4, prior.as_slice());
            let gain = &pd * h.transpose() * (&h * &pd * h.transpose() + rm).try_inverse().unwrap();
            let zd = nalgebra::DVector::from_iterator(used.len(), used.iter().map(|s| z[*s]));
            let x = nalgebra::DVector::from_column_slice(x0.as_slice())
                + &gain * (zd - &h * nalgebra::DVector::from_column_slice(x0.as_slice()));
            let p = (nalgebra::DMatrix::identity(4, 4) - &gain * &h) * &pd;
            // Rounding of two orders of the same arithmetic: well within 1e-12 of the scales.
            for i in 0..4 {
                assert!((filter.x[i] - x[i]).abs() < 1e-12, "{without:?}: x {} vs {}", filter.x, x);
                for j in 0..4 {
                    assert!((filter.p[(i, j)] - p[(i, j)]).abs() < 1e-12 * prior.norm(), "{without:?}: P {} vs {}", filter.p, p);
                }
            }
            // The update did something: the encoders' variances fell by orders of magnitude.
            assert!(filter.p[(0, 0)] < 0.05 * prior[(0, 0)] || without == Some(0), "{}", filter.p);
        }
    }

    #[test]
    fn forward_and_central_jacobians_agree_on_a_nonlinear_arm() {
        // Two pendulums (θ̈ = −(g/l) sin θ − c θ̇²): the Jacobian's forward-difference error is
        // δ/2 · f'' ≈ 1e-6 relative, so the covariances after 50 samples agree to ~1e-6.
        let f = |x: &Vector4<f64>| Vector4::new(x[2], x[3], -9.81 * x[0].sin() - 0.3 * x[2] * x[2], -4.0 * x[1].sin());
        let start = Filter::<4> { x: Vector4::new(0.8, -0.4, 0.5, 1.0), p: Matrix4::identity() * 1e-4, ..Default::default() };
        let (mut forward, mut central) = (start.clone(), start);
        let r = Vector4::new(1e-8, 1e-6, 1e-8, 1e-6);
        for k in 0..50 {
            let z = Vector4::new(0.8 - 0.001 * k as f64, -0.4, 0.5, 1.0);
            forward.sample(differenced(f, Differences::Forward), CovarianceStages::Every, 0.002, 0.01, &z, &r);
            central.sample(differenced(f, Differences::Central), CovarianceStages::Every, 0.002, 0.01, &z, &r);
        }
        let relative = (forward.p - central.p).norm() / central.p.norm();
        assert!(relative < 1e-5 && relative > 0.0, "{relative}");
        assert!((forward.x - central.x).norm() < 1e-9 * central.x.norm(), "{} vs {}", forward.x, central.x);
    }

    #[test]
    fn an_excluded_sensor_changes_nothing() {
        let f = |x: &Vector4<f64>| Vector4::new(x[2], x[3], -x[0], -x[1]);
        let start = Filter::<4> { p: Matrix4::identity() * 1e-4, without: Some(3), ..Default::default() };
        let (mut a, mut b) = (start.clone(), start);
        let r = Vector4::new(1e-8, 1e-6, 1e-8, 1e-6);
        a.sample(differenced(f, Differences::Forward), CovarianceStages::Every, 0.002, 0.01, &Vector4::new(0.01, 0.1, 0.02, 0.0), &r);
        b.sample(differenced(f, Differences::Forward), CovarianceStages::Every, 0.002, 0.01, &Vector4::new(0.01, 0.1, 0.02, 99.0), &r);
        assert_eq!(a.x, b.x);
        assert!((a.residual[3] - 0.0).abs() < 1e-15 && (b.residual[3] - 99.0).abs() < 1e-12, "its residual is still reported");
    }
}
