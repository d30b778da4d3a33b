//! The Planner3 FMU: [`planner::PlannerN`] for the three-link arm.

fmu_abi::export_fmu!(planner::Planner3);
