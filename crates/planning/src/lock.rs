//! A new path when a joint locks (the report's failure of a whole joint on a redundant arm):
//! with the locked angle fixed, the two free joints of a three-link arm are a two-link arm whose
//! links are the rigid chains between them; its inverse kinematics has two branches (elbow up,
//! elbow down), and the one closest to the present configuration is taken. The path is the
//! straight joint-space line from the present configuration to that solution (the locked joint
//! does not move along it), timed from rest: the locked joint's brake has stopped the arm.

use crate::{Error, JointPath};
use arm_dynamics::planar::PlanarArm;
use nalgebra::{SVector, Vector2};

/// The outcome of [`around_locked_joint`].
#[derive(Clone, Debug, PartialEq)]
pub enum Locked<const N: usize> {
    /// The new path and its end configuration.
    Path { path: JointPath<N>, goal: SVector<f64, N> },
    /// The goal is `distance` m from the first free joint, outside the annulus [min, max] that
    /// the damaged arm reaches.
    Unreachable { distance: f64, min: f64, max: f64 },
}

fn unit(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

/// The angle nearest `near` that equals `angle` modulo 2π.
fn nearest(angle: f64, near: f64) -> f64 {
    use std::f64::consts::TAU;
    near + (angle - near + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI
}

/// The chain of links `from..to`, in the frame of link `from`, with the angles of `theta`
/// for the joints inside it: the vector from joint `from` to joint `to` (or the tip).
fn chain<const N: usize>(arm: &PlanarArm<N>, theta: &SVector<f64, N>, from: usize, to: usize) -> Vector2<f64> {
    let mut angle = 0.0;
    let mut v = Vector2::zeros();
    for i in from..to {
        if i > from {
            angle += theta[i];
        }
        v += unit(angle) * arm.l[i];
    }
    v
}

/// The joint-space path that takes the tip of `arm` from configuration `theta` [rad] to
/// `goal` [m] with joint `locked` (0-based) held at its present angle.
pub fn around_locked_joint<const N: usize>(
    arm: &PlanarArm<N>,
    theta: &SVector<f64, N>,
    locked: usize,
    goal: Vector2<f64>,
) -> Result<Locked<N>, Error> {
    Ok(match with_joint_held(arm, theta, locked, goal)? {
        Ok(q) => Locked::Path { path: JointPath::line(*theta, q)?, goal: q },
        Err((distance, min, max)) => Locked::Unreachable { distance, min, max },
    })
}

/// A goal's distance from the first free joint and the annulus [min, max] reached from it.
type OutOfReach = (f64, f64, f64);

/// The configuration nearest `theta` that puts the tip at `goal` with joint `locked` held, or
/// the goal's distance from the first free joint and the annulus [min, max] reached from it.
fn with_joint_held<const N: usize>(
    arm: &PlanarArm<N>,
    theta: &SVector<f64, N>,
    locked: usize,
    goal: Vector2<f64>,
) -> Result<Result<SVector<f64, N>, OutOfReach>, Error> {
    if N != 3 || locked >= N {
        return Err(Error::Input(format!(
            "a locked joint {} of {N}: the new path is built for one locked joint of three (two free joints)",
            locked + 1
        )));
    }
    if theta.iter().chain(goal.iter()).any(|v| !v.is_finite()) {
        return Err(Error::NonFinite(format!("locked-joint problem: theta = {:?}, goal = {:?}", theta.as_slice(), goal.as_slice())));
    }
    let free: Vec<usize> = (0..N).filter(|&j| j != locked).collect();
    let (f1, f2) = (free[0], free[1]);
    // Where joint f1 sits and the absolute angle of the link before it: fixed, since the
    // joints before f1 are locked (f1 is 0 or 1).
    let (mut base, mut phi_before) = (Vector2::zeros(), 0.0);
    for i in 0..f1 {
        phi_before += theta[i];
        base += unit(phi_before) * arm.l[i];
    }
    let (a, b) = (chain(arm, theta, f1, f2), chain(arm, theta, f2, N));
    let delta: f64 = (f1 + 1..f2).map(|k| theta[k]).sum();
    let (l1, l2) = (a.norm(), b.norm());
    let r = goal - base;
    let (min, max, distance) = ((l1 - l2).abs(), l1 + l2, r.norm());
    if !(distance >= min && distance <= max) {
        return Ok(Err((distance, min, max)));
    }
    let (alpha_a, alpha_b) = (a.y.atan2(a.x), b.y.atan2(b.x));
    let cos_beta = ((distance * distance - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let mut best: Option<SVector<f64, N>> = None;
    for beta in [cos_beta.acos(), -cos_beta.acos()] {
        // The two-link solution in the directions of the chain vectors, then the joint angles.
        let psi1 = r.y.atan2(r.x) - (l2 * beta.sin()).atan2(l1 + l2 * beta.cos());
        let mut q = *theta;
        q[f1] = nearest(psi1 - alpha_a - phi_before, theta[f1]);
        q[f2] = nearest(beta - alpha_b + alpha_a - delta, theta[f2]);
        if best.is_none_or(|b| (q - theta).norm() < (b - theta).norm()) {
            best = Some(q);
        }
    }
    Ok(Ok(best.unwrap_or(*theta)))
}

/// The configuration of the healthy three-link arm (N = 3, else an error) that puts its tip at `goal` [m] with the least
/// joint motion from `theta` (the redundancy resolved by the nearest point of the self-motion
/// manifold): each candidate last-joint angle within ±π of the present one, 1 mrad apart, gives a
/// two-link problem for the first two joints (the locked-joint solution above); the nearest
/// solution wins. None when no candidate reaches the goal.
pub fn nearest_configuration<const N: usize>(
    arm: &PlanarArm<N>,
    theta: &SVector<f64, N>,
    goal: Vector2<f64>,
) -> Result<Option<SVector<f64, N>>, Error> {
    const STEPS: i32 = 3142;
    let mut best: Option<SVector<f64, N>> = None;
    for k in -STEPS..=STEPS {
        let mut candidate = *theta;
        candidate[N - 1] += f64::from(k) * 1e-3;
        // The configuration only: no path is built for the 6285 candidates.
        if let Ok(q) = with_joint_held(arm, &candidate, N - 1, goal)? {
            if best.is_none_or(|b| (q - theta).norm() < (b - theta).norm()) {
                best = Some(q);
            }
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn the_nearest_configuration_reaches_the_goal_and_moves_least() {
        let arm = PlanarArm::<3>::default();
        let theta = Vector3::new(0.4, 0.9, -0.6);
        let goal = Vector2::new(1.2, 1.1);
        let q = nearest_configuration(&arm, &theta, goal).unwrap().unwrap();
        assert!((arm.tip(&q) - goal).norm() < 1e-12);
        // No other point of the self-motion manifold is nearer: sample it finely by the first
        // joint's angle instead (a different parametrisation), within the 1 mrad grid's error.
        let mut nearest = f64::INFINITY;
        for k in -31416..=31416 {
            let mut c = theta;
            c[0] += f64::from(k) * 1e-4;
            // With joint 1 fixed, joints 2 and 3 solve the two-link problem.
            if let Locked::Path { goal: p, .. } = around_locked_joint(&arm, &c, 0, goal).unwrap() {
                nearest = nearest.min((p - theta).norm());
            }
        }
        assert!((q - theta).norm() <= nearest + 1e-3, "{} vs {nearest}", (q - theta).norm());
        assert!(nearest_configuration(&arm, &theta, Vector2::new(3.0, 0.0)).unwrap().is_none(), "beyond reach");
    }

    #[test]
    fn each_locked_joint_reaches_the_goal_on_the_nearer_branch() {
        let arm = PlanarArm::<3>::default();
        let theta = Vector3::new(0.4, 0.9, -0.6);
        let goal = Vector2::new(1.2, 1.1);
        for locked in 0..3 {
            let Locked::Path { goal: q, .. } = around_locked_joint(&arm, &theta, locked, goal).unwrap() else {
                panic!("joint {locked}: unreachable")
            };
            assert!((arm.tip(&q) - goal).norm() < 1e-12, "joint {locked}: tip {:?}", arm.tip(&q));
            assert_eq!(q[locked], theta[locked]);
        }
        let far = around_locked_joint(&arm, &theta, 1, Vector2::new(3.0, 0.0)).unwrap();
        assert!(matches!(far, Locked::Unreachable { distance, max, .. } if distance > max));
    }
}
