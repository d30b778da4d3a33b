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
