//! Equations of motion of the report's arms, as plain libraries: a plant FMU integrates them,
//! a controller or filter FMU uses them as its design model (OFSMC's N̂ and B̂, computed torque,
//! the EKF bank). No FMI here: parameters are described as [`ParameterRow`]s that an FMU turns
//! into variables.

pub mod flexible_two_link;
pub mod planar;
pub mod rigid_two_link;

/// One physical parameter of a struct `T`: (name, default, unit, description, field). The FMU
/// side makes it a variable (`fmu_abi::Variable::parameters_of`).
pub type ParameterRow<T> = (String, f64, &'static str, String, Box<dyn Fn(&mut T) -> &mut f64 + Send + Sync>);

pub(crate) fn row<T>(
    name: String,
    default: f64,
    unit: &'static str,
    description: String,
    field: impl Fn(&mut T) -> &mut f64 + Send + Sync + 'static,
) -> ParameterRow<T> {
    (name, default, unit, description, Box::new(field))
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
