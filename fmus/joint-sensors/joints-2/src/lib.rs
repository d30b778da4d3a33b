//! The JointSensors FMU: [`joint_sensors::JointSensors`] on 2 joints (the FDI example).

fmu_abi::export_fmu!(joint_sensors::JointSensors<2>);
