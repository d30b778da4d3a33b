//! The EkfFdi3 FMU: [`ekf_fdi::EkfFdiN`] on the three-link planar arm.

fmu_abi::export_fmu!(ekf_fdi::EkfFdi3);
