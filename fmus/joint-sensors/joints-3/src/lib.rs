//! The JointSensors3 FMU: [`joint_sensors::JointSensors`] on 3 joints.

fmu_abi::export_fmu!(joint_sensors::JointSensors<3>);
