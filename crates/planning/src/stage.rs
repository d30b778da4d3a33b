//! The constraints of each grid stage, made where they are used from the path terms at the
//! stage's sample points (nothing per slab is stored: a plan of N = 10⁴ stays in L2 cache).
//!
//! Stage i samples segment i at σ_k = k Δ_i / (M − 1), k < M (M = 1: σ = 0 only, collocation).
//! At a sample the motion of constant u from x_i has ṡ² = x_i + 2σu, so joint j's torque
//! a u + b (x_i + 2σu) + c is the slab (a + 2σb) u + b x_i ∈ [−τ_j + m_j − c, τ_j − m_j − c]
//! (m: the safe mode's margin), and the speed limits x_i + 2σu ≤ cap.

use crate::eliminate::Slab;
use crate::Error;
use arm_dynamics::planar::PlanarArm;
use nalgebra::SVector;

/// The path terms τ = a s̈ + b ṡ² + c at one sample, and the speed cap there: the largest ṡ²
/// with every |θ'_j ṡ| ≤ v_j (infinite when no speed is limited).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sample<const N: usize> {
    pub a: SVector<f64, N>,
    pub b: SVector<f64, N>,
    pub c: SVector<f64, N>,
    pub cap: f64,
}

impl<const N: usize> Sample<N> {
    pub fn at(arm: &PlanarArm<N>, path: &crate::JointPath<N>, velocity: Option<&SVector<f64, N>>, s: f64) -> Self {
        let [q, dq, ddq] = path.eval(s);
        let [a, b, c] = arm.path_terms(&q, &dq, &ddq);
        let cap = velocity.map_or(f64::INFINITY, |v| (0..N).map(|j| (v[j] / dq[j].abs()).powi(2)).fold(f64::INFINITY, f64::min));
        Sample { a, b, c, cap }
    }

    /// The `per` samples of the segment [s0, s1]: σ = k (s1 − s0) / (per − 1), or σ = 0 alone
    /// (the layout [`Stages::sigma`] reads back).
    pub fn push_segment(
        out: &mut Vec<Self>,
        arm: &PlanarArm<N>,
        path: &crate::JointPath<N>,
        velocity: Option<&SVector<f64, N>>,
        s0: f64,
        s1: f64,
        per: usize,
    ) {
        for k in 0..per {
            let sigma = if per == 1 { 0.0 } else { (s1 - s0) * k as f64 / (per - 1) as f64 };
            out.push(Self::at(arm, path, velocity, s0 + sigma));
        }
    }
}

/// A view of every stage's constraints: grid, samples (`per` per stage, then one at the last
/// point), margins (empty: none), torque limits.
#[derive(Clone, Copy)]
pub(crate) struct Stages<'a, const N: usize> {
    pub s: &'a [f64],
    pub samples: &'a [Sample<N>],
    pub margin: &'a [SVector<f64, N>],
    pub torque: &'a SVector<f64, N>,
    pub per: usize,
}

impl<const N: usize> Stages<'_, N> {
    pub fn segments(&self) -> usize {
        self.s.len() - 1
    }

    /// σ of sample k of stage i.
    pub fn sigma(&self, i: usize, k: usize) -> f64 {
        if self.per == 1 {
            0.0
        } else {
            (self.s[i + 1] - self.s[i]) * k as f64 / (self.per - 1) as f64
        }
    }

    /// (a, b, c) at grid point i.
    pub fn terms(&self, i: usize) -> [SVector<f64, N>; 3] {
        let sample = &self.samples[i * self.per];
        [sample.a, sample.b, sample.c]
    }

    /// Call `f` on each slab of stage i while it returns true; false if it stopped.
    pub fn each_slab(&self, i: usize, mut f: impl FnMut(&Slab) -> bool) -> bool {
        let zero = SVector::zeros();
        let margin = self.margin.get(i).unwrap_or(&zero);
        for k in 0..self.per {
            let (sample, two_sigma) = (&self.samples[i * self.per + k], 2.0 * self.sigma(i, k));
            for j in 0..N {
                let tau = self.torque[j] - margin[j];
                if tau.is_finite()
                    && !f(&Slab {
                        nu: sample.a[j] + two_sigma * sample.b[j],
                        nx: sample.b[j],
                        lo: -tau - sample.c[j],
                        hi: tau - sample.c[j],
                    })
                {
                    return false;
                }
            }
            if sample.cap.is_finite() && !f(&Slab { nu: two_sigma, nx: 1.0, lo: f64::NEG_INFINITY, hi: sample.cap }) {
                return false;
            }
        }
        true
    }

    /// Number of finite slab bounds over all stages.
    pub fn bounds(&self) -> usize {
        let mut count = 0;
        for i in 0..self.segments() {
            self.each_slab(i, |slab| {
                count += slab.lo.is_finite() as usize + slab.hi.is_finite() as usize;
                true
            });
        }
        count
    }

    /// Every sample's gravity torque |c_j| below τ_j: else the joint and path point.
    pub fn check_gravity(&self) -> Result<(), Error> {
        let n = self.segments();
        for (idx, sample) in self.samples.iter().enumerate() {
            let (point, k) = if idx >= n * self.per { (n, 0) } else { (idx / self.per, idx % self.per) };
            for j in 0..N {
                if sample.c[j].abs() >= self.torque[j] {
                    let s = self.s[point] + if point < n { self.sigma(point, k) } else { 0.0 };
                    return Err(Error::Gravity { joint: j + 1, point, s, torque: sample.c[j].abs(), limit: self.torque[j] });
                }
            }
        }
        Ok(())
    }
}
