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

/// M⁻¹ rhs for a mass matrix M, by Cholesky; NaN where M is not positive definite (a bad
/// parameter set shows up in the results, not as a panic).
pub fn solve_spd<const N: usize>(m: nalgebra::SMatrix<f64, N, N>, rhs: nalgebra::SVector<f64, N>) -> nalgebra::SVector<f64, N> {
    m.cholesky().map(|c| c.solve(&rhs)).unwrap_or_else(|| nalgebra::SVector::from_element(f64::NAN))
}
