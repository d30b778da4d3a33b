//! The RigidArm2 FMU: [`rigid_arm::RigidArm`] with 2 links.

fmu_abi::export_fmu!(rigid_arm::RigidArm<2>);
