//! The stage problem of reachability analysis: the range of x = ṡ² for which some u = s̈ meets
//! slabs lo ≤ n_u u + n_x x ≤ hi and lands in the next stage's set, K_lo ≤ x + 2Δu ≤ K_hi.
//!
//! By Fourier-Motzkin elimination of u: each constraint is a lower row m u ≥ c − n x or an upper
//! row m u ≤ c − n x (m > 0), and some u exists iff every lower row stays below every upper row,
//! (m_A n_B − m_B n_A) x ≤ m_A c_B − m_B c_A: a bound on x per pair, no division by m (a slab
//! with n_u → 0 costs no precision), exact up to one rounding per bound.

/// lo ≤ nu·u + nx·x ≤ hi (an infinite bound is no constraint).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slab {
    pub nu: f64,
    pub nx: f64,
    pub lo: f64,
    pub hi: f64,
}

/// m u ≥ c − n x (a lower row) or m u ≤ c − n x (an upper row), m > 0.
#[derive(Clone, Copy, Debug)]
struct Row {
    m: f64,
    n: f64,
    c: f64,
}

/// The rows of one stage and the x bounds so far; the buffers are kept between stages.
#[derive(Clone, Debug, Default)]
pub struct Eliminate {
    lower: Vec<Row>,
    upper: Vec<Row>,
    x_lo: f64,
    x_hi: f64,
    empty: bool,
}

impl Eliminate {
    /// Start a stage: x in [0, x_max] and K_lo ≤ x + 2Δu ≤ K_hi.
    pub fn start(&mut self, two_delta: f64, k_lo: f64, k_hi: f64, x_max: f64) {
        self.lower.clear();
        self.upper.clear();
        (self.x_lo, self.x_hi, self.empty) = (0.0, x_max, false);
        self.lower.push(Row { m: two_delta, n: 1.0, c: k_lo });
        self.upper.push(Row { m: two_delta, n: 1.0, c: k_hi });
    }

    /// Add a slab; false once the stage is certainly infeasible.
    pub fn add(&mut self, slab: &Slab) -> bool {
        let Slab { nu, nx, lo, hi } = *slab;
        if nu == 0.0 {
            // A bound on x alone.
            let (a, b) = if nx > 0.0 {
                (lo / nx, hi / nx)
            } else if nx < 0.0 {
                (hi / nx, lo / nx)
            } else {
                (f64::NEG_INFINITY, f64::INFINITY)
            };
            if nx == 0.0 && !(lo <= 0.0 && hi >= 0.0) {
                self.empty = true;
            }
            (self.x_lo, self.x_hi) = (self.x_lo.max(a), self.x_hi.min(b));
        } else {
            // nu u ≥ lo − nx x and nu u ≤ hi − nx x, flipped for nu < 0.
            let (m, n, below, above) = if nu > 0.0 { (nu, nx, lo, hi) } else { (-nu, -nx, -hi, -lo) };
            if below.is_finite() {
                self.lower.push(Row { m, n, c: below });
            }
            if above.is_finite() {
                self.upper.push(Row { m, n, c: above });
            }
        }
        !self.empty && !(self.x_lo > self.x_hi)
    }

    /// The range of x (None when empty).
    pub fn x_range(&self) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (self.x_lo, self.x_hi);
        if self.empty {
            return None;
        }
        for a in &self.lower {
            for b in &self.upper {
                let coefficient = a.m * b.n - b.m * a.n;
                let rhs = a.m * b.c - b.m * a.c;
                if coefficient > 0.0 {
                    hi = hi.min(rhs / coefficient);
                } else if coefficient < 0.0 {
                    lo = lo.max(rhs / coefficient);
                } else if rhs < -1e-12 * (a.m * b.c).abs().max((b.m * a.c).abs()) {
                    return None; // parallel rows that leave no u between them
                }
            }
        }
        // One rounding per bound: a set of one point may come out reversed by an ulp.
        if lo > hi + 1e-12 * hi.abs().max(f64::MIN_POSITIVE) {
            return None;
        }
        Some((lo.min(hi), hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_x_range_of_a_stage_is_exact() {
        // 0 ≤ x + 0.1 u ≤ 1 (K = [0, 1], Δ = 0.05) and −1 ≤ u + 0.5 x ≤ 3: the largest x brakes
        // hardest, u = −1 − 0.5 x, and ends on x + 0.1 u = 1: x = 1.1 / 0.95.
        let mut e = Eliminate::default();
        e.start(0.1, 0.0, 1.0, 1e12);
        assert!(e.add(&Slab { nu: 1.0, nx: 0.5, lo: -1.0, hi: 3.0 }));
        let (lo, hi) = e.x_range().unwrap();
        assert_eq!(lo, 0.0);
        assert!((hi - 1.1 / 0.95).abs() < 1e-14, "{hi}");
    }

    #[test]
    fn a_stage_into_rest_and_an_empty_stage() {
        let mut e = Eliminate::default();
        e.start(0.02, 0.0, 0.0, 1e12); // K_N = {0}: x = −0.02 u
        assert!(e.add(&Slab { nu: 1.0, nx: 0.0, lo: -5.0, hi: 5.0 }));
        let (lo, hi) = e.x_range().unwrap();
        assert!(lo == 0.0 && (hi - 0.1).abs() < 1e-15, "{lo} {hi}"); // u ≥ −5
        e.add(&Slab { nu: 0.0, nx: 1.0, lo: 1.0, hi: f64::INFINITY });
        assert_eq!(e.x_range(), None, "x ≥ 1 is beyond the 0.1 from which the arm stops");

        // Negative n_u flips rows: −2 u ≤ 4 is u ≥ −2, so x ≤ 0.04.
        e.start(0.02, 0.0, 0.0, 1e12);
        assert!(e.add(&Slab { nu: -2.0, nx: 0.0, lo: f64::NEG_INFINITY, hi: 4.0 }));
        assert!((e.x_range().unwrap().1 - 0.04).abs() < 1e-16);
    }
}
