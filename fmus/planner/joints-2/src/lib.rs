//! The Planner FMU: [`planner::PlannerN`] for the two-link arm.

fmu_abi::export_fmu!(planner::Planner);
