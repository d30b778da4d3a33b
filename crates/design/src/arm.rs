//! A planar n-link arm with revolute joints: forward kinematics, the Jacobian of EQ 1, the
//! sub-Jacobian with some joints locked, its minimum singular value, and the workspace "hole"
//! left when joints lock (EQ 2, generalised).
//!
//! Joint i (0-based) turns link i relative to link i − 1 (joint 0 relative to the base); the
//! absolute angle of link i is φ_i = θ_0 + … + θ_i.
//!
//! The hole: with some joints locked, the links between free joints move as one rigid link, from
//! the free joint before them to the next free joint (or the end effector), of the length that
//! distance has in the locked configuration. If joint 0 is locked, the links up to the first free
//! joint are rigid to the base and that joint is the fixed point. A planar chain of rigid links L_j
//! about a fixed point reaches the annulus between ΣL_j and max(0, 2 max L_j − ΣL_j); the hole
//! measure is the inner radius squared. For three links and one locked joint this is EQ 2 with the
//! labels of ERRATA.md: d_1 = (l_2 − l_3)², the printed d_2 is the hole with joint 3 locked and the
//! printed d_3 the one with joint 2 locked.

use nalgebra::{DMatrix, Vector2};

/// Absolute link angles φ_i of joint angles θ.
pub fn absolute(theta: &[f64]) -> Vec<f64> {
    theta
        .iter()
        .scan(0.0, |sum, t| {
            *sum += t;
            Some(*sum)
        })
        .collect()
}

/// Joint positions: the base, then the end of each link (the last is the end effector).
pub fn joints(theta: &[f64], lengths: &[f64]) -> Vec<Vector2<f64>> {
    let mut p = Vector2::zeros();
    let mut out = vec![p];
    for (phi, l) in absolute(theta).iter().zip(lengths) {
        p += Vector2::new(phi.cos(), phi.sin()) * *l;
        out.push(p);
    }
    out
}

/// The end effector position.
pub fn end_effector(theta: &[f64], lengths: &[f64]) -> Vector2<f64> {
    *joints(theta, lengths).last().unwrap_or(&Vector2::zeros())
}

/// EQ 1's Jacobian ∂x/∂θ (2 × n): column j is Σ_{i ≥ j} l_i (−sin φ_i, cos φ_i).
pub fn jacobian(theta: &[f64], lengths: &[f64]) -> DMatrix<f64> {
    let n = theta.len();
    let phi = absolute(theta);
    DMatrix::from_fn(2, n, |r, j| (j..n).map(|i| lengths[i] * if r == 0 { -phi[i].sin() } else { phi[i].cos() }).sum())
}

/// The Jacobian with the columns of the `locked` joints removed.
pub fn sub_jacobian(theta: &[f64], lengths: &[f64], locked: &[usize]) -> DMatrix<f64> {
    let j = jacobian(theta, lengths);
    let keep: Vec<usize> = (0..theta.len()).filter(|c| !locked.contains(c)).collect();
    DMatrix::from_fn(2, keep.len(), |r, c| j[(r, keep[c])])
}

/// The minimum singular value of a 2 × m matrix (of min(2, m) values), in closed form from the
/// 2 × 2 matrix A Aᵀ.
pub fn min_singular_value(a: &DMatrix<f64>) -> f64 {
    if a.ncols() == 0 {
        return 0.0;
    }
    if a.ncols() == 1 {
        return a.norm();
    }
    let g = a * a.transpose();
    let (p, q, r) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
    let half_gap = (((p - r) * 0.5).powi(2) + q * q).sqrt();
    ((p + r) * 0.5 - half_gap).max(0.0).sqrt()
}

/// σ of the sub-Jacobian with `locked` joints locked.
pub fn sigma(theta: &[f64], lengths: &[f64], locked: &[usize]) -> f64 {
    min_singular_value(&sub_jacobian(theta, lengths, locked))
}

/// The workspace left with `locked` joints locked: its fixed point, inner and outer radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Annulus {
    pub centre: Vector2<f64>,
    pub inner: f64,
    pub outer: f64,
}

pub fn workspace(theta: &[f64], lengths: &[f64], locked: &[usize]) -> Annulus {
    let n = theta.len();
    let points = joints(theta, lengths);
    let free: Vec<usize> = (0..n).filter(|j| !locked.contains(j)).collect();
    let Some(&first) = free.first() else {
        // Everything locked: the end effector is all that is left.
        return Annulus { centre: points[n], inner: 0.0, outer: 0.0 };
    };
    // Rigid links: from each free joint to the next free joint (or the end effector).
    let ends: Vec<usize> = free.iter().skip(1).copied().chain(std::iter::once(n)).collect();
    let rigid: Vec<f64> = free.iter().zip(&ends).map(|(a, b)| (points[*b] - points[*a]).norm()).collect();
    let total: f64 = rigid.iter().sum();
    let longest = rigid.iter().fold(0.0f64, |m, l| m.max(*l));
    Annulus { centre: points[first], inner: (2.0 * longest - total).max(0.0), outer: total }
}

/// The hole measure d: the inner radius squared.
pub fn hole(theta: &[f64], lengths: &[f64], locked: &[usize]) -> f64 {
    workspace(theta, lengths, locked).inner.powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    const THETA: [f64; 3] = [0.6, 1.26, -1.47];
    const L: [f64; 3] = [0.89, 0.6, 0.91];

    #[test]
    fn the_jacobian_is_the_derivative_of_the_end_effector() {
        let h = 1e-7;
        let j = jacobian(&THETA, &L);
        for c in 0..3 {
            let (mut up, mut down) = (THETA, THETA);
            up[c] += h;
            down[c] -= h;
            let fd = (end_effector(&up, &L) - end_effector(&down, &L)) / (2.0 * h);
            assert!((fd[0] - j[(0, c)]).abs() < 1e-8 && (fd[1] - j[(1, c)]).abs() < 1e-8, "column {c}");
        }
    }

    #[test]
    fn the_closed_form_singular_value_is_the_svd_s() {
        for locked in [vec![], vec![0], vec![1], vec![2], vec![0, 2]] {
            let a = sub_jacobian(&THETA, &L, &locked);
            let svd = a.clone().svd(false, false);
            let smallest = svd.singular_values.iter().fold(f64::INFINITY, |m, s| m.min(*s));
            assert!((min_singular_value(&a) - smallest).abs() < 1e-12, "{locked:?}");
        }
    }

    #[test]
    fn three_links_and_one_lock_are_eq_2_with_the_errata_labels() {
        let (t, l) = (THETA, L);
        let phi = absolute(&t);
        let d1 = (l[1] - l[2]).powi(2);
        // Printed d_2: [l1 - |l2 e^{i(θ1+θ2)} + l3 e^{i(θ1+θ2+θ3)}|]², the hole with joint 3 locked.
        let outer = (l[1] * phi[1].cos() + l[2] * phi[2].cos()).hypot(l[1] * phi[1].sin() + l[2] * phi[2].sin());
        let printed_d2 = (l[0] - outer).powi(2);
        // Printed d_3: [l3 - |l1 e^{iθ1} + l2 e^{i(θ1+θ2)}|]², the hole with joint 2 locked.
        let inner = (l[0] * phi[0].cos() + l[1] * phi[1].cos()).hypot(l[0] * phi[0].sin() + l[1] * phi[1].sin());
        let printed_d3 = (l[2] - inner).powi(2);
        // EQ 2 squares the difference even when the longer link is the other one: the inner
        // radius is |a − b| for two rigid links, so both agree.
        assert!((hole(&t, &l, &[0]) - d1).abs() < 1e-15);
        assert!((hole(&t, &l, &[2]) - printed_d2).abs() < 1e-12);
        assert!((hole(&t, &l, &[1]) - printed_d3).abs() < 1e-12);
    }

    #[test]
    fn a_locked_base_joint_moves_the_fixed_point_to_the_first_free_joint() {
        let w = workspace(&THETA, &L, &[0]);
        assert!((w.centre - joints(&THETA, &L)[1]).norm() < 1e-15);
        assert!((w.outer - (L[1] + L[2])).abs() < 1e-15);
        let all = workspace(&THETA, &L, &[0, 1, 2]);
        assert_eq!((all.inner, all.outer), (0.0, 0.0));
        let none = workspace(&THETA, &L, &[]);
        assert!((none.outer - 2.4).abs() < 1e-12 && none.inner == 0.0);
    }
}
