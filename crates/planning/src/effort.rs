//! Minimum time + effort (Dohrmann & Robinett's dynamic-programming setting): on the same grid
//! and constraints as the time-optimal plan, minimise
//!
//!   J = Σ_i Δt_i E_i,   Δt_i = 2Δ_i / (√x_i + √x_{i+1}),   E_i = 1 + Σ_j w_j (τ_ij / τ_max,j)²
//!
//! with τ_ij = a u_i + b x_i + c at stage i and u_i = (x_{i+1} − x_i) / 2Δ_i, over the speeds
//! x_1 … x_{N−1} (x_0 given, x_N = 0). Each term couples two neighbours, so the Hessian is
//! tridiagonal: a Newton step is an O(N) LDLᵀ solve. The stage constraints enter by a
//! log barrier whose weight μ falls tenfold each round until m μ ≤ 1e-10 J (m barrier terms,
//! the duality-gap bound of a convex problem); steps are damped (λ I) where the Hessian is not
//! positive definite and kept strictly feasible by backtracking.

use crate::eliminate::Slab;
use crate::stage::Stages;
use crate::Error;
use nalgebra::SVector;

/// The problem: the planner's stages and w_j / τ_max,j² (0 for an unlimited joint).
struct Problem<'a, const N: usize> {
    stages: &'a Stages<'a, N>,
    scale: SVector<f64, N>,
}

/// Newton's buffers: gradient, tridiagonal Hessian (diagonal, off-diagonal), step, trial point.
#[derive(Clone, Debug, Default)]
pub struct Work {
    gradient: Vec<f64>,
    diagonal: Vec<f64>,
    off: Vec<f64>,
    step: Vec<f64>,
    pivot: Vec<f64>,
    trial: Vec<f64>,
}

/// One segment's Δt·E and its derivatives in (p, q) = (x_i, x_{i+1}): value, [∂p, ∂q],
/// [∂pp, ∂pq, ∂qq]. A derivative in an end speed fixed at 0 is never asked for.
fn segment<const N: usize>(
    two_delta: f64,
    p: f64,
    q: f64,
    terms: &[SVector<f64, N>; 3],
    scale: &SVector<f64, N>,
) -> (f64, [f64; 2], [f64; 3]) {
    let [a, b, c] = terms;
    let (rp, rq) = (p.sqrt(), q.sqrt());
    let speeds = rp + rq;
    let dt = two_delta / speeds;
    // d(√p)/dp and d²(√p)/dp², 0 at p = 0 (a fixed end).
    let (sp, spp) = if p > 0.0 { (0.5 / rp, -0.25 / (p * rp)) } else { (0.0, 0.0) };
    let (sq, sqq) = if q > 0.0 { (0.5 / rq, -0.25 / (q * rq)) } else { (0.0, 0.0) };
    let (s2, s3) = (speeds * speeds, speeds * speeds * speeds);
    let (dt_p, dt_q) = (-two_delta * sp / s2, -two_delta * sq / s2);
    let dt_pp = two_delta * (2.0 * sp * sp / s3 - spp / s2);
    let dt_qq = two_delta * (2.0 * sq * sq / s3 - sqq / s2);
    let dt_pq = two_delta * 2.0 * sp * sq / s3;
    let (mut e, mut e_p, mut e_q, mut e_pp, mut e_pq, mut e_qq) = (1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for j in 0..N {
        let (alpha, beta) = (b[j] - a[j] / two_delta, a[j] / two_delta);
        let tau = alpha * p + beta * q + c[j];
        let w = scale[j];
        e += w * tau * tau;
        e_p += 2.0 * w * tau * alpha;
        e_q += 2.0 * w * tau * beta;
        e_pp += 2.0 * w * alpha * alpha;
        e_pq += 2.0 * w * alpha * beta;
        e_qq += 2.0 * w * beta * beta;
    }
    let value = dt * e;
    let gradient = [dt_p * e + dt * e_p, dt_q * e + dt * e_q];
    let hessian = [
        dt_pp * e + 2.0 * dt_p * e_p + dt * e_pp,
        dt_pq * e + dt_p * e_q + dt_q * e_p + dt * e_pq,
        dt_qq * e + 2.0 * dt_q * e_q + dt * e_qq,
    ];
    (value, gradient, hessian)
}

/// The (v, gp, gq) of a slab on segment i: its value v = gp p + gq q in (x_i, x_{i+1}).
fn slab_in_x(slab: &Slab, two_delta: f64, p: f64, q: f64) -> (f64, f64, f64) {
    let (gp, gq) = (slab.nx - slab.nu / two_delta, slab.nu / two_delta);
    (gp * p + gq * q, gp, gq)
}

impl<const N: usize> Problem<'_, N> {
    fn segments(&self) -> usize {
        self.stages.segments()
    }

    fn two_delta(&self, i: usize) -> f64 {
        2.0 * (self.stages.s[i + 1] - self.stages.s[i])
    }

    /// Number of barrier terms.
    fn barriers(&self) -> usize {
        self.stages.bounds() + self.segments() - 1
    }

    /// J + μ·barrier at x; None outside the strict interior.
    fn value(&self, x: &[f64], mu: f64) -> Option<f64> {
        let mut total = 0.0;
        for i in 0..self.segments() {
            let (p, q) = (x[i], x[i + 1]);
            if i > 0 {
                if !(p > 0.0) {
                    return None;
                }
                total -= mu * p.ln();
            }
            let two_delta = self.two_delta(i);
            let inside = self.stages.each_slab(i, |slab| {
                let (v, _, _) = slab_in_x(slab, two_delta, p, q);
                [slab.hi - v, v - slab.lo].into_iter().filter(|gap| gap.is_finite()).all(|gap| {
                    total -= mu * gap.ln();
                    gap > 0.0
                })
            });
            if !inside {
                return None;
            }
            total += segment(two_delta, p, q, &self.stages.terms(i), &self.scale).0;
        }
        Some(total)
    }

    /// J alone.
    fn cost(&self, x: &[f64]) -> f64 {
        (0..self.segments()).map(|i| segment(self.two_delta(i), x[i], x[i + 1], &self.stages.terms(i), &self.scale).0).sum()
    }

    /// Gradient and tridiagonal Hessian in the variables x_1 … x_{N−1} (index k ↔ x_{k+1}).
    fn derivatives(&self, x: &[f64], mu: f64, w: &mut Work) {
        let n = self.segments();
        let m = n - 1;
        for buffer in [&mut w.gradient, &mut w.diagonal, &mut w.off] {
            buffer.clear();
            buffer.resize(m, 0.0);
        }
        for i in 0..n {
            let (p, q) = (x[i], x[i + 1]);
            let two_delta = self.two_delta(i);
            let (_, [fp, fq], [fpp, fpq, fqq]) = segment(two_delta, p, q, &self.stages.terms(i), &self.scale);
            let (mut gp_sum, mut gq_sum, mut hpp, mut hpq, mut hqq) = (fp, fq, fpp, fpq, fqq);
            self.stages.each_slab(i, |slab| {
                let (v, gp, gq) = slab_in_x(slab, two_delta, p, q);
                // −μ log(hi − v) and −μ log(v − lo): gradient ±μ g / gap, Hessian μ g gᵀ / gap².
                for (gap, sign) in [(slab.hi - v, 1.0), (v - slab.lo, -1.0)] {
                    if gap.is_finite() {
                        let (d, h) = (sign * mu / gap, mu / (gap * gap));
                        gp_sum += d * gp;
                        gq_sum += d * gq;
                        hpp += h * gp * gp;
                        hpq += h * gp * gq;
                        hqq += h * gq * gq;
                    }
                }
                true
            });
            // x_i is variable i − 1 when 0 < i < N; x_{i+1} is variable i when i + 1 < N.
            if i > 0 {
                w.gradient[i - 1] += gp_sum - mu / p;
                w.diagonal[i - 1] += hpp + mu / (p * p);
            }
            if i + 1 < n {
                w.gradient[i] += gq_sum;
                w.diagonal[i] += hqq;
            }
            if i > 0 && i + 1 < n {
                w.off[i - 1] += hpq;
            }
        }
    }
}

/// Solve (H + λI) d = −g for the tridiagonal H in `w`; false if a pivot is not positive.
fn newton_step(w: &mut Work, lambda: f64) -> bool {
    let m = w.gradient.len();
    w.pivot.clear();
    w.step.clear();
    for k in 0..m {
        let (prev_pivot, prev_rhs) = if k > 0 { (w.pivot[k - 1], w.step[k - 1]) } else { (1.0, 0.0) };
        let coupling = if k > 0 { w.off[k - 1] } else { 0.0 };
        let pivot = w.diagonal[k] + lambda - coupling * coupling / prev_pivot;
        if !(pivot > 0.0) {
            return false;
        }
        w.pivot.push(pivot);
        w.step.push(-w.gradient[k] - coupling / prev_pivot * prev_rhs);
    }
    for k in (0..m).rev() {
        let upper = if k + 1 < m { w.off[k] * w.step[k + 1] } else { 0.0 };
        w.step[k] = (w.step[k] - upper) / w.pivot[k];
    }
    true
}

/// Minimise J from the strictly feasible `x` (x_0 and x_N held); returns J and the Newton
/// iterations.
pub(crate) fn minimise<const N: usize>(
    w: &mut Work,
    stages: &Stages<N>,
    scale: SVector<f64, N>,
    x: &mut [f64],
) -> Result<(f64, usize), Error> {
    let problem = Problem { stages, scale };
    let n = problem.segments();
    if n < 2 {
        return Ok((problem.cost(x), 0));
    }
    // Start halfway to rest from the time-optimal speeds: strictly inside every slab, since
    // rest (u = x = 0) is strictly inside (gravity is below every limit) and the slabs are convex.
    for xi in &mut x[1..n] {
        *xi *= 0.5;
    }
    let m = problem.barriers() as f64;
    let mut mu = 0.1 * problem.cost(x) / m;
    let mut iterations = 0;
    loop {
        let mut f = problem.value(x, mu).ok_or_else(|| Error::Infeasible {
            point: 0,
            s: stages.s[0],
            why: "time + effort: no strictly feasible start".into(),
        })?;
        for _ in 0..200 {
            problem.derivatives(x, mu, w);
            let scale = w.diagonal.iter().fold(0.0f64, |a, d| a.max(d.abs()));
            let mut lambda = 0.0;
            while !newton_step(w, lambda) {
                lambda = (2.0 * lambda).max(1e-12 * scale);
            }
            iterations += 1;
            let slope: f64 = w.gradient.iter().zip(&w.step).map(|(g, d)| g * d).sum();
            // The decrement −slope / 2 bounds J − J* near the minimum; below 1e-11 J the
            // rounding of a sum of N terms stalls the line search.
            if -slope <= 1e-11 * f.abs() {
                break;
            }
            // Backtracking: strictly feasible and Armijo.
            let mut t = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                w.trial.clear();
                w.trial.extend_from_slice(x);
                for k in 0..n - 1 {
                    w.trial[k + 1] += t * w.step[k];
                }
                if let Some(ft) = problem.value(&w.trial, mu) {
                    if ft <= f + 0.25 * t * slope {
                        x.copy_from_slice(&w.trial);
                        f = ft;
                        accepted = true;
                        break;
                    }
                }
                t *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        let cost = problem.cost(x);
        if m * mu <= 1e-10 * cost {
            return Ok((cost, iterations));
        }
        mu *= 0.1;
    }
}
