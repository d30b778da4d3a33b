//! The EkfFdi FMU: [`ekf_fdi::EkfFdiN`] on the FDI example's two-link arm.

fmu_abi::export_fmu!(ekf_fdi::EkfFdi);
