//! Joint-space paths θ(s): a straight line, or a C² cubic spline through waypoints (the clamped
//! or natural end conditions of scipy's `CubicSpline`, which toppra's `SplineInterpolator` uses).
//! Past its ends a path continues on its end pieces' polynomials (a line stays a line): the
//! braking profile of a replan may need to run beyond the goal.

use crate::Error;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// End conditions of a spline through waypoints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ends {
    /// θ'' = 0 at both ends (two waypoints: the straight line).
    #[default]
    Natural,
    /// θ' = 0 at both ends: the arm starts and stops along the path with zero path slope.
    Clamped,
}

/// θ(s) on [s_0, s_end]: piece k is θ_k + d1_k σ + d2_k σ² + d3_k σ³ with σ = s − s_k.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointPath<const N: usize> {
    knots: Vec<f64>,
    pieces: Vec<[SVector<f64, N>; 4]>,
}

impl<const N: usize> JointPath<N> {
    /// The straight joint-space line from `from` (s = 0) to `to` (s = 1).
    pub fn line(from: SVector<f64, N>, to: SVector<f64, N>) -> Result<Self, Error> {
        Self::spline(&[0.0, 1.0], &[from, to], Ends::Natural)
    }

    /// The C² cubic spline through `waypoints` at path positions `s` (increasing).
    pub fn spline(s: &[f64], waypoints: &[SVector<f64, N>], ends: Ends) -> Result<Self, Error> {
        let k = s.len();
        if k < 2 || waypoints.len() != k {
            return Err(Error::Input(format!("path: {} waypoints at {k} positions (need the same number, at least 2)", waypoints.len())));
        }
        for (i, (si, w)) in s.iter().zip(waypoints).enumerate() {
            if !si.is_finite() || w.iter().any(|v| !v.is_finite()) {
                return Err(Error::NonFinite(format!("path waypoint {} (s = {si}, theta = {:?})", i + 1, w.as_slice())));
            }
            if i > 0 && !(si > &s[i - 1]) {
                return Err(Error::Input(format!("path: waypoint positions must increase, s[{}] = {} after {}", i + 1, si, s[i - 1])));
            }
        }
        if waypoints.windows(2).all(|w| w[0] == w[1]) {
            return Err(Error::Singular("path: all waypoints are the same configuration (a path of zero length)".into()));
        }
        let h: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
        // Second derivatives m_k at the knots: the tridiagonal system of C² continuity.
        let m = second_derivatives(&h, waypoints, ends);
        let pieces = (0..k - 1)
            .map(|i| {
                let slope = (waypoints[i + 1] - waypoints[i]) / h[i];
                let d1 = slope - (m[i] * 2.0 + m[i + 1]) * (h[i] / 6.0);
                [waypoints[i], d1, m[i] * 0.5, (m[i + 1] - m[i]) / (6.0 * h[i])]
            })
            .collect();
        Ok(JointPath { knots: s.to_vec(), pieces })
    }

    pub fn start(&self) -> f64 {
        self.knots[0]
    }

    pub fn end(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// (θ, θ', θ'') at `s`, on the end pieces' polynomials outside [s_0, s_end].
    pub fn eval(&self, s: f64) -> [SVector<f64, N>; 3] {
        let k = self.knots.partition_point(|&knot| knot <= s).clamp(1, self.pieces.len()) - 1;
        let [p0, p1, p2, p3] = &self.pieces[k];
        let t = s - self.knots[k];
        [p0 + (p1 + (p2 + p3 * t) * t) * t, p1 + (p2 * 2.0 + p3 * (3.0 * t)) * t, p2 * 2.0 + p3 * (6.0 * t)]
    }
}

/// The spline's second derivatives at the knots (Thomas algorithm on the C² conditions).
fn second_derivatives<const N: usize>(h: &[f64], y: &[SVector<f64, N>], ends: Ends) -> Vec<SVector<f64, N>> {
    let k = y.len();
    let slope = |i: usize| (y[i + 1] - y[i]) / h[i];
    // Row i: lower m_{i-1} + diag m_i + upper m_{i+1} = rhs.
    let (mut lower, mut diag, mut upper, mut rhs) = (vec![0.0; k], vec![1.0; k], vec![0.0; k], vec![SVector::zeros(); k]);
    for i in 1..k - 1 {
        (lower[i], diag[i], upper[i]) = (h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i]);
        rhs[i] = (slope(i) - slope(i - 1)) * 6.0;
    }
    if ends == Ends::Clamped {
        // θ'(s_0) = 0 and θ'(s_end) = 0.
        (diag[0], upper[0], rhs[0]) = (2.0 * h[0], h[0], slope(0) * 6.0);
        (lower[k - 1], diag[k - 1], rhs[k - 1]) = (h[k - 2], 2.0 * h[k - 2], slope(k - 2) * -6.0);
    }
    for i in 1..k {
        let w = lower[i] / diag[i - 1];
        diag[i] -= w * upper[i - 1];
        rhs[i] = rhs[i] - rhs[i - 1] * w;
    }
    let mut m = rhs;
    m[k - 1] /= diag[k - 1];
    for i in (0..k - 1).rev() {
        m[i] = (m[i] - m[i + 1] * upper[i]) / diag[i];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn a_line_has_constant_slope_and_extends_past_its_end() {
        let p = JointPath::line(Vector2::new(0.0, 1.0), Vector2::new(0.4, 0.2)).unwrap();
        let [q, dq, ddq] = p.eval(1.5);
        assert!((q - Vector2::new(0.6, -0.2)).norm() < 1e-15 && (dq - Vector2::new(0.4, -0.8)).norm() < 1e-15 && ddq.norm() == 0.0);
    }

    #[test]
    fn a_spline_interpolates_and_is_c2() {
        let w = [Vector2::new(0.0, 0.0), Vector2::new(0.3, -0.2), Vector2::new(0.1, 0.5), Vector2::new(0.7, 0.4)];
        let s = [0.0, 0.3, 0.7, 1.0];
        for ends in [Ends::Natural, Ends::Clamped] {
            let p = JointPath::spline(&s, &w, ends).unwrap();
            for (si, wi) in s.iter().zip(&w) {
                assert!((p.eval(*si)[0] - wi).norm() < 1e-14);
            }
            for &knot in &s[1..3] {
                let (l, r) = (p.eval(knot - 1e-9), p.eval(knot + 1e-9));
                assert!((l[1] - r[1]).norm() < 1e-7 && (l[2] - r[2]).norm() < 1e-6, "C2 at {knot}");
            }
            let end = if ends == Ends::Natural { 2 } else { 1 };
            assert!(p.eval(0.0)[end].norm() < 1e-13 && p.eval(1.0)[end].norm() < 1e-12, "{ends:?} end conditions");
        }
    }
}
