//! Equations of motion of the report's arms, as plain libraries: a plant FMU integrates them,
//! a controller or filter FMU uses them as its design model (OFSMC's N̂ and B̂, computed torque,
//! the EKF bank). No FMI here: parameters are described as [`ParameterRow`]s that an FMU turns
//! into variables.

pub mod flexible_two_link;
pub mod planar;
pub mod rigid_two_link;

/// One physical parameter of a struct `T`: (name, default, unit, description, (min, max),
/// field). The FMU side makes it a variable (`fmu_abi::Variable::parameters_of`) that declares
/// the range and refuses a value outside it.
pub type ParameterRow<T> = (String, f64, &'static str, String, (f64, f64), Box<dyn Fn(&mut T) -> &mut f64 + Send + Sync>);

/// The ranges of an arm's parameters, within which the arm's equations give finite results
/// (checked by stepping every FMU that holds an arm at each end, `tests/c-abi`): from a
/// gram to ten tonnes, a millimetre to 100 m, friction up to 200 N·m·s/rad (the EKF bank's RK4 at 2 ms
/// follows that on the default links; at 1000 the three-link bank's diverges) and gravity up
/// to ten times the Earth's either way. Masses and lengths are positive (M(q) is then
/// positive definite); a centre of mass may be zero (at the joint), an inertia not quite (with both zero the
/// last link would have no inertia at all).
pub mod range {
    pub const MASS: (f64, f64) = (1e-3, 1e4);
    pub const LENGTH: (f64, f64) = (1e-3, 100.0);
    pub const CENTRE_OF_MASS: (f64, f64) = (0.0, 100.0);
    pub const INERTIA: (f64, f64) = (1e-6, 1e4);
    pub const FRICTION: (f64, f64) = (0.0, 200.0);
    pub const GRAVITY: (f64, f64) = (-100.0, 100.0);
    /// The joint-space PD gains of computed torque (the controller's and the EKF bank's
    /// closed-loop model): ωn up to 100 rad/s and critical damping at that ωn (Kd = 2 ωn),
    /// which the bank's RK4 at its 2 ms follows (at Kd = 1000 the filters without a
    /// tachometer diverge within a second).
    pub const PROPORTIONAL_GAIN: (f64, f64) = (0.0, 1e4);
    pub const DERIVATIVE_GAIN: (f64, f64) = (0.0, 200.0);
}

/// A plant's initial joint state as rows: `theta_<n>_0` [rad] and `theta_<n>_dot_0` [rad/s] of
/// each of `joints` joints, within ±100 (rad, rad/s).
pub fn initial_state<T: 'static>(
    joints: usize,
    angle: fn(&mut T, usize) -> &mut f64,
    rate: fn(&mut T, usize) -> &mut f64,
) -> Vec<ParameterRow<T>> {
    let mut rows = Vec::new();
    for i in 0..joints {
        let n = i + 1;
        rows.push(row(format!("theta_{n}_0"), 0.0, "rad", format!("Initial angle of joint {n}"), (-100.0, 100.0), move |m| angle(m, i)));
        rows.push(row(format!("theta_{n}_dot_0"), 0.0, "rad/s", format!("Initial rate of joint {n}"), (-100.0, 100.0), move |m| {
            rate(m, i)
        }));
    }
    rows
}

/// Computed torque's joint-space PD gains as rows: `Kp_<n>` (100 1/s²) and `Kd_<n>` (20 1/s,
/// critically damped at ωn = 10 rad/s) of each joint, within [`range::PROPORTIONAL_GAIN`] and
/// [`range::DERIVATIVE_GAIN`].
pub fn pd_gains<T: 'static>(joints: usize, kp: fn(&mut T, usize) -> &mut f64, kd: fn(&mut T, usize) -> &mut f64) -> Vec<ParameterRow<T>> {
    let mut rows = Vec::new();
    for i in 0..joints {
        let n = i + 1;
        rows.push(row(format!("Kp_{n}"), 100.0, "1/s2", format!("Proportional gain of joint {n}"), range::PROPORTIONAL_GAIN, move |m| {
            kp(m, i)
        }));
        rows.push(row(format!("Kd_{n}"), 20.0, "1/s", format!("Derivative gain of joint {n}"), range::DERIVATIVE_GAIN, move |m| kd(m, i)));
    }
    rows
}

pub(crate) fn row<T>(
    name: String,
    default: f64,
    unit: &'static str,
    description: String,
    range: (f64, f64),
    field: impl Fn(&mut T) -> &mut f64 + Send + Sync + 'static,
) -> ParameterRow<T> {
    (name, default, unit, description, range, Box::new(field))
}

/// M⁻¹ rhs for a (symmetric) mass matrix M; NaN where M is not positive definite (a bad
/// parameter set shows up in the results, not as a panic). By Cholesky, but for two joints by
/// Cramer's rule: one reciprocal where the factor takes two square roots and four divisions
/// (about 2 % of the FDI campaign's time), and as accurate for a mass matrix's small
/// condition number (tested against Cholesky).
pub fn solve_spd<const N: usize>(m: nalgebra::SMatrix<f64, N, N>, rhs: nalgebra::SVector<f64, N>) -> nalgebra::SVector<f64, N> {
    if N == 2 {
        let (a, b, d) = (m[(0, 0)], m[(0, 1)], m[(1, 1)]);
        let det = a * d - b * b;
        if !(a > 0.0 && det > 0.0) {
            return nalgebra::SVector::from_element(f64::NAN);
        }
        let inverse = det.recip();
        let x = [(d * rhs[0] - b * rhs[1]) * inverse, (a * rhs[1] - b * rhs[0]) * inverse];
        return nalgebra::SVector::from_fn(|i, _| x[i]);
    }
    m.cholesky().map(|c| c.solve(&rhs)).unwrap_or_else(|| nalgebra::SVector::from_element(f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn two_joints_solve_as_cholesky_does_and_refuse_what_is_not_positive_definite() {
        // The two-link arm's M over its angles and link masses (condition numbers up to ~50),
        // against nalgebra's Cholesky: both backward stable, so within a few ulps of cond(M).
        for k in 0..200 {
            let arm = rigid_two_link::Arm { m: [5.0 + k as f64 * 0.3, 0.5 + (k % 7) as f64 * 4.0], ..Default::default() };
            let q = Vector2::new(0.1 * k as f64, -3.0 + 0.031 * k as f64);
            let m = arm.mass(&q);
            let rhs = Vector2::new((k as f64).sin() * 300.0, (k as f64 * 0.7).cos() * 40.0);
            let (ours, cholesky) = (solve_spd(m, rhs), m.cholesky().unwrap().solve(&rhs));
            let cond = m.norm() * m.try_inverse().unwrap().norm();
            assert!((ours - cholesky).norm() <= 8.0 * f64::EPSILON * cond * cholesky.norm(), "{k}: {ours} vs {cholesky}");
        }
        for m in [Matrix2::new(1.0, 2.0, 2.0, 1.0), Matrix2::new(-1.0, 0.0, 0.0, 1.0), Matrix2::new(f64::NAN, 0.0, 0.0, 1.0)] {
            assert!(solve_spd(m, Vector2::new(1.0, 1.0)).iter().all(|x| x.is_nan()), "{m}");
        }
    }
}
