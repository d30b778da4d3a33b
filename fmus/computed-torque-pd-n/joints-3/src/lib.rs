//! The ComputedTorquePd3 FMU: [`computed_torque_pd_n::ComputedTorquePdN`] for 3 joints.

fmu_abi::export_fmu!(computed_torque_pd_n::ComputedTorquePdN<3>);
