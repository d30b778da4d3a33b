//! The design problem of the report's first technique (EQ 2, ERRATA.md): link lengths l and
//! nominal joint angles θ of a planar n-link arm with the end effector at a given point and a
//! given total length, that
//!
//!   minimise  J = −Σ_c w_c σ_c / sqrt(Σ l_i²) + w_d Σ_c d_c
//!
//! over the lock sets c (every single joint, or every set of k joints locked together): σ_c the
//! minimum singular value of the sub-Jacobian without c's columns, d_c the hole measure
//! ([`crate::arm`]). The printed "+" on the first term would drive the arm into folded, singular
//! poses (ERRATA): a larger σ is better, so its sum is maximised.
//!
//! The equality constraints hold exactly by construction: the search moves l_1..l_{n−1} and
//! θ_1..θ_{n−2} freely; l_n = Σl − Σ_{i<n} l_i, and the last two links reach the target by
//! the two-link inverse kinematics (elbow branch ±). Bounds: l_i ≥ `min_length`, |θ_i| ≤
//! `max_angle`; a point outside them (or out of the last two links' reach) costs a penalty
//! that grows with the violation.

use crate::arm;
use nalgebra::Vector2;
use serde::Serialize;
use std::f64::consts::PI;

/// A design: nominal joint angles [rad] and link lengths.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Design {
    pub theta: Vec<f64>,
    pub lengths: Vec<f64>,
}

/// What a design is worth and how far it is from the constraints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// Per lock set (in [`Problem::lock_sets`] order): σ_c and d_c.
    pub sigma: Vec<f64>,
    pub holes: Vec<f64>,
    /// S = Σ w σ / sqrt(Σ l²), D = Σ d, and the cost −S + w_d D.
    pub s: f64,
    pub d: f64,
    pub cost: f64,
    /// |x(θ, l) − target| and Σ l − total length.
    pub position_residual: f64,
    pub length_residual: f64,
    /// The smallest link less the minimum, the largest |θ_i| less the bound (≤ 0 inside).
    pub length_bound: f64,
    pub angle_bound: f64,
}

impl Evaluation {
    /// Every constraint met to `tolerance`.
    pub fn feasible(&self, tolerance: f64) -> bool {
        self.position_residual <= tolerance
            && self.length_residual.abs() <= tolerance
            && self.length_bound >= -tolerance
            && self.angle_bound <= tolerance
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub links: usize,
    pub total_length: f64,
    pub target: Vector2<f64>,
    pub min_length: f64,
    pub max_angle: f64,
    /// k joints locked together (1: the report's single failures).
    pub locked: usize,
    /// w_c per lock set (1 each by default).
    pub weights: Vec<f64>,
    pub hole_weight: f64,
}

/// The angle in (−π, π].
pub fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

fn combinations(n: usize, k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![vec![]];
    }
    if k > n {
        return vec![];
    }
    let mut out = Vec::new();
    for first in 0..n {
        for mut rest in combinations(n - first - 1, k - 1) {
            rest.iter_mut().for_each(|r| *r += first + 1);
            rest.insert(0, first);
            out.push(rest);
        }
    }
    out
}

/// The most links a design may have: each evaluation works out σ for every lock set.
pub const MAX_LINKS: usize = 50;
/// The most lock sets (C(links, locked)) a design may weigh: enumerated at every evaluation.
pub const MAX_LOCK_SETS: usize = 1000;

impl Problem {
    /// The report's problem with `links` links: total length, target at radius `r` and angle
    /// `angle` [rad], hole weight `w_d`; lengths at least 1 % of the total, angles within ±π.
    pub fn new(links: usize, total_length: f64, r: f64, angle: f64, hole_weight: f64) -> Result<Problem, String> {
        let p = Problem::unchecked(links, total_length, r, angle, hole_weight);
        p.check()?;
        Ok(p)
    }

    /// [`Problem::new`]'s problem before it is checked, for a caller that changes its settings
    /// first (then [`Problem::check`]); the weights are 1 each where the lock sets are few
    /// enough to count, else none (and `check` says why).
    pub fn unchecked(links: usize, total_length: f64, r: f64, angle: f64, hole_weight: f64) -> Problem {
        let mut p = Problem {
            links,
            total_length,
            target: Vector2::new(r * angle.cos(), r * angle.sin()),
            min_length: 0.01 * total_length,
            max_angle: PI,
            locked: 1,
            weights: vec![],
            hole_weight,
        };
        p.weights = vec![1.0; p.lock_set_count().unwrap_or(0)];
        p
    }

    /// How many lock sets there are, C(links, locked), if at most [`MAX_LOCK_SETS`]: counted,
    /// not enumerated, so that a wrong setting is an error rather than a huge allocation.
    pub fn lock_set_count(&self) -> Result<usize, String> {
        let (n, k) = (self.links, self.locked.min(self.links));
        // C(n, i) from C(n, i − 1), exact in integers at each step, stopped past the bound.
        let mut count = 1usize;
        for i in 0..k {
            count = count
                .checked_mul(n - i)
                .map(|c| c / (i + 1))
                .filter(|c| *c <= MAX_LOCK_SETS)
                .ok_or_else(|| format!("{} locked joints of {n}: more than {MAX_LOCK_SETS} lock sets to weigh", self.locked))?;
        }
        Ok(count)
    }

    /// Every problem setting in range, or what is not.
    pub fn check(&self) -> Result<(), String> {
        let n = self.links;
        if !(3..=MAX_LINKS).contains(&n) {
            return Err(format!("{n} links: the design needs at least 3 (a redundant planar arm) and at most {MAX_LINKS}"));
        }
        if !(self.total_length > 0.0 && self.total_length.is_finite()) {
            return Err(format!("total length {} must be positive", self.total_length));
        }
        let r = self.target.norm();
        if !r.is_finite() || r > self.total_length {
            return Err(format!("the target at r = {r} is out of reach of links totalling {}", self.total_length));
        }
        if !(self.min_length > 0.0) || self.min_length * n as f64 > self.total_length {
            return Err(format!("minimum link length {} must be positive and at most total / links", self.min_length));
        }
        if !(self.max_angle > 0.0 && self.max_angle <= PI) {
            return Err(format!("angle bound {} must be in (0, pi]", self.max_angle));
        }
        if !(1..n - 1).contains(&self.locked) {
            return Err(format!("{} locked joints of {n}: between 1 and {} leave a planar task", self.locked, n - 2));
        }
        let sets = self.lock_set_count()?;
        if self.weights.len() != sets || self.weights.iter().any(|w| !w.is_finite()) || !self.hole_weight.is_finite() {
            return Err(format!("weights {:?} (w_d {}): one finite weight per lock set ({sets})", self.weights, self.hole_weight));
        }
        Ok(())
    }

    /// The lock sets: every set of `locked` joints (0-based).
    pub fn lock_sets(&self) -> Vec<Vec<usize>> {
        combinations(self.links, self.locked)
    }

    pub fn evaluate(&self, d: &Design) -> Evaluation {
        let sets = self.lock_sets();
        let sigma: Vec<f64> = sets.iter().map(|c| arm::sigma(&d.theta, &d.lengths, c)).collect();
        let holes: Vec<f64> = sets.iter().map(|c| arm::hole(&d.theta, &d.lengths, c)).collect();
        let norm = d.lengths.iter().map(|l| l * l).sum::<f64>().sqrt();
        let s = sigma.iter().zip(&self.weights).map(|(s, w)| w * s).sum::<f64>() / norm;
        let dd: f64 = holes.iter().sum();
        Evaluation {
            cost: -s + self.hole_weight * dd,
            s,
            d: dd,
            sigma,
            holes,
            position_residual: (arm::end_effector(&d.theta, &d.lengths) - self.target).norm(),
            length_residual: d.lengths.iter().sum::<f64>() - self.total_length,
            length_bound: d.lengths.iter().fold(f64::INFINITY, |m, l| m.min(*l)) - self.min_length,
            angle_bound: d.theta.iter().fold(0.0f64, |m, t| m.max(wrap(*t).abs())) - self.max_angle,
        }
    }

    /// The design of free variables (l_1..l_{n−1}, θ_1..θ_{n−2}) on elbow branch `branch`
    /// (±1), or how far the free variables are from any design (> 0).
    pub fn design(&self, free: &[f64], branch: f64) -> Result<Design, f64> {
        let n = self.links;
        let (lengths_free, angles_free) = free.split_at(n - 1);
        let last = self.total_length - lengths_free.iter().sum::<f64>();
        let mut lengths = lengths_free.to_vec();
        lengths.push(last);
        let short: f64 = lengths.iter().map(|l| (self.min_length - l).max(0.0)).sum();
        if short > 0.0 {
            return Err(short);
        }
        let phi = arm::absolute(angles_free);
        let mut p = Vector2::zeros();
        for (a, l) in phi.iter().zip(&lengths) {
            p += Vector2::new(a.cos(), a.sin()) * *l;
        }
        // The last two links, from p to the target.
        let (a, b) = (lengths[n - 2], lengths[n - 1]);
        let to = self.target - p;
        let dist = to.norm();
        if dist > a + b || dist < (a - b).abs() {
            return Err((dist - (a + b)).max((a - b).abs() - dist));
        }
        let cos_beta = ((a * a + dist * dist - b * b) / (2.0 * a * dist)).clamp(-1.0, 1.0);
        let phi_a = to[1].atan2(to[0]) + branch.signum() * cos_beta.acos();
        let elbow = p + Vector2::new(phi_a.cos(), phi_a.sin()) * a;
        let tip = self.target - elbow;
        let phi_b = tip[1].atan2(tip[0]);
        let before = phi.last().copied().unwrap_or(0.0);
        let mut theta: Vec<f64> = angles_free.iter().map(|a| wrap(*a)).collect();
        theta.push(wrap(phi_a - before));
        theta.push(wrap(phi_b - phi_a));
        Ok(Design { theta, lengths })
    }

    /// The free variables and branch of a feasible design (the inverse of [`Problem::design`]).
    pub fn free(&self, d: &Design) -> (Vec<f64>, f64) {
        let n = self.links;
        let mut free = d.lengths[..n - 1].to_vec();
        free.extend(&d.theta[..n - 2]);
        // The branch: which side of the line from joint n−2 to the target the elbow is on.
        let points = arm::joints(&d.theta, &d.lengths);
        let (p, elbow) = (points[n - 2], points[n - 1]);
        let (to, e) = (self.target - p, elbow - p);
        let branch = if to[0] * e[1] - to[1] * e[0] >= 0.0 { 1.0 } else { -1.0 };
        (free, branch)
    }

    /// The objective the search minimises: the cost where the free variables give a design
    /// inside the bounds, a penalty growing with the violation elsewhere.
    pub fn objective(&self, free: &[f64], branch: f64) -> f64 {
        const PENALTY: f64 = 1e3;
        match self.design(free, branch) {
            Ok(d) => {
                let e = self.evaluate(&d);
                let outside = e.angle_bound.max(0.0) + (-e.length_bound).max(0.0);
                if outside > 0.0 {
                    PENALTY * (1.0 + outside)
                } else {
                    e.cost
                }
            }
            Err(violation) => PENALTY * (1.0 + violation),
        }
    }

    /// The mirror image of a design in the line through the base and the target: the same
    /// cost, the same lengths.
    pub fn mirror(&self, d: &Design) -> Design {
        let axis = self.target[1].atan2(self.target[0]);
        let mut theta: Vec<f64> = d.theta.iter().map(|t| -t).collect();
        theta[0] = wrap(2.0 * axis - d.theta[0]);
        Design { theta, lengths: d.lengths.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(w_d: f64) -> Problem {
        Problem::new(3, 2.4, 2.0, 45f64.to_radians(), w_d).unwrap()
    }

    #[test]
    fn designs_meet_the_equalities_exactly_and_invert() {
        let p = report(1.0);
        for (free, branch) in [(vec![0.8, 0.7, 0.4], 1.0), (vec![0.6, 0.9, -0.2], -1.0)] {
            let d = p.design(&free, branch).unwrap();
            let e = p.evaluate(&d);
            assert!(e.position_residual < 1e-14 && e.length_residual.abs() < 1e-14, "{e:?}");
            let (back, b) = p.free(&d);
            assert_eq!(b, branch);
            assert!(back.iter().zip(&free).all(|(x, y)| (x - y).abs() < 1e-12));
        }
        assert!(p.design(&[0.1, 0.1, 0.0], 1.0).is_err(), "out of reach of the last two links");
    }

    #[test]
    fn a_mirror_image_costs_the_same() {
        let p = report(1.0);
        let d = p.design(&[0.8, 0.7, 0.4], 1.0).unwrap();
        let m = p.mirror(&d);
        let (a, b) = (p.evaluate(&d), p.evaluate(&m));
        assert!(b.position_residual < 1e-12 && (a.cost - b.cost).abs() < 1e-12);
    }

    #[test]
    fn lock_sets_are_the_combinations() {
        let mut p = Problem::new(4, 2.4, 2.0, 0.7, 0.0).unwrap();
        assert_eq!(p.lock_sets(), vec![vec![0], vec![1], vec![2], vec![3]]);
        p.locked = 2;
        assert_eq!(p.lock_sets().len(), 6);
        assert_eq!(p.lock_sets()[5], vec![2, 3]);
    }

    #[test]
    fn the_lock_sets_are_counted_without_enumerating_them() {
        let mut p = Problem::new(12, 2.4, 2.0, 0.7, 0.0).unwrap();
        for locked in 1..=10 {
            p.locked = locked;
            let count = p.lock_set_count().unwrap();
            assert_eq!(count, p.lock_sets().len(), "C(12, {locked})");
        }
        // C(50, 2) = 1225 is past the bound and C(30, 15) ≈ 1.6e8 would be gigabytes of sets.
        for (links, locked) in [(50, 2), (30, 15)] {
            let mut p = Problem::unchecked(links, 2.4, 2.0, 0.7, 0.0);
            p.locked = locked;
            let err = p.check().unwrap_err();
            assert!(err.contains(&format!("{locked} locked joints of {links}: more than {MAX_LOCK_SETS} lock sets")), "{err}");
        }
        assert!(Problem::new(MAX_LINKS + 1, 2.4, 2.0, 0.7, 0.0).unwrap_err().contains("at most 50"));
        assert_eq!(Problem::new(MAX_LINKS, 2.4, 2.0, 0.7, 0.0).unwrap().weights.len(), MAX_LINKS);
    }

    #[test]
    fn bad_problems_are_refused_with_a_reason() {
        for (result, message) in [
            (Problem::new(3, 2.4, 2.5, 0.0, 1.0), "out of reach"),
            (Problem::new(2, 2.4, 1.0, 0.0, 1.0), "at least 3"),
            (Problem::new(3, 0.0, 0.0, 0.0, 1.0), "must be positive"),
            (Problem::new(3, 2.4, 1.0, 0.0, f64::NAN), "weights"),
        ] {
            assert!(result.clone().unwrap_err().contains(message), "{result:?}");
        }
    }
}
