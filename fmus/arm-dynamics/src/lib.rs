//! Equations of motion of the report's arms, as plain libraries: a plant FMU integrates them,
//! a controller FMU uses them as its design model (OFSMC's N̂ and B̂, computed torque).

pub mod flexible_two_link;
pub mod rigid_two_link;
