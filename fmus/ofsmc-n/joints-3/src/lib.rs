//! The Ofsmc3 FMU: [`ofsmc_n::OfsmcN`] for 3 joints.

fmu_abi::export_fmu!(ofsmc_n::OfsmcN<3>);
