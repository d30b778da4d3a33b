//! The RigidArm3 FMU: [`rigid_arm::RigidArm`] with 3 links.

fmu_abi::export_fmu!(rigid_arm::RigidArm<3>);
