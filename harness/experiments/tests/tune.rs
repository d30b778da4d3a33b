//! `tune` on the report's examples: a run after a reset equals a fresh run to the bit; with wide
//! bounds the Example 2 optimum is inside them; equality constraints (Example 3's joint angles)
//! are met by the augmented Lagrangian.

use experiments::{Eq22, Eq24};
use harness::execution::{Method, Settings, Simulation};
use harness::observer::MemoryObserver;
use harness::studies::tune::{tune, Constraint, Cost, Parameter};
use harness::system::System;
use std::path::Path;

fn example2() -> System {
    System::read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../systems/example2_ofsmc.ssd")).unwrap()
}

fn settings() -> Settings {
    let mut s = Settings::new(0.0, 4.0, 1e-3);
    s.method = Method::GaussSeidel;
    s
}

fn eq22() -> Eq22 {
    Eq22 {
        reference: "reference.y_r_1".into(),
        angle: "plant.theta".into(),
        mode: "plant.q1".into(),
        alpha: 1.0,
        beta: 1.0,
        t0: 2.0,
        tf: 4.0,
    }
}

#[test]
fn a_reset_run_equals_a_fresh_one() {
    let system = example2();
    let columns = eq22().columns();
    let mut sim = Simulation::new(&system, &settings(), Some(&columns), None).unwrap();
    let mut first = MemoryObserver::default();
    sim.run(&mut first, |_, _| {}).unwrap();
    sim.reset(&system).unwrap();
    let mut second = MemoryObserver::default();
    sim.run(&mut second, |_, _| {}).unwrap();
    assert_eq!((first.time.len(), first.values()), (second.time.len(), second.values()));
    assert!((eq22().evaluate(&first) - 0.2976).abs() < 1e-3, "the report's J on [2, 4] s");
}

#[test]
fn with_wide_bounds_the_example_2_optimum_is_inside_them() {
    // The report's structure (W, A, the free C2*). With W and A bounded by 200 the search ends
    // on the bounds; by 2000 still on W's; by 20000 inside. The cost is not convex (a sign law
    // sampled at 1 ms): this is a local minimum, the one Nelder-Mead reaches from Table 5.
    let system = example2();
    let parameters = [
        Parameter::parse("ofsmc.W_11=100.07:1:20000").unwrap(),
        Parameter::parse("ofsmc.A_11=100.04:0:20000").unwrap(),
        Parameter::parse("ofsmc.C_star_21=-0.00651:-0.02:0.02").unwrap(),
    ];
    let tuned = tune(&system, &settings(), &parameters, &eq22(), &[], 250).unwrap();
    assert!((tuned.start_cost - 0.2976).abs() < 1e-3, "Table 5 on the cubic spline: {}", tuned.start_cost);
    assert!(tuned.cost < 1e-4, "{} -> {}", tuned.start_cost, tuned.cost);
    for (p, v) in parameters.iter().zip(&tuned.values) {
        let margin = 0.01 * (p.upper - p.lower);
        assert!(*v > p.lower + margin && *v < p.upper - margin, "{} = {v} is at a bound", p.variable);
    }
}

fn vibration() -> Eq24 {
    Eq24 { modes: vec!["plant.q1".into()], t0: 2.0, tf: 4.0 }
}

#[test]
fn an_equality_constraint_is_met_by_the_augmented_lagrangian() {
    // Minimising the vibration alone stops the slew short (the less the hub moves, the less the
    // beam rings); with theta(4) = 1 as a constraint the search must finish the slew.
    let system = example2();
    let parameters = [Parameter::parse("ofsmc.W_11=100.07:0:400").unwrap(), Parameter::parse("ofsmc.A_11=100.04:0:400").unwrap()];
    let reach = [Constraint::parse("plant.theta@4=1").unwrap()];
    let free = tune(&system, &settings(), &parameters, &vibration(), &[], 100).unwrap();
    let constrained = tune(&system, &settings(), &parameters, &vibration(), &reach, 150).unwrap();
    assert!(constrained.start_violations[0].abs() > 0.05, "Table 5 misses the goal at 4 s: {:?}", constrained.start_violations);
    assert!(constrained.feasible(&reach), "{:?}", constrained.violations);
    assert!(constrained.violations[0].abs() < 1e-3);
    // Without the constraint the search vibrates less (by not finishing the slew).
    assert!(free.cost < constrained.cost, "{} vs {}", free.cost, constrained.cost);
}

#[test]
#[ignore = "about 30 s: run with cargo test --release -p experiments -- --ignored; README quotes it"]
fn example_3_with_its_joint_angles_as_constraints() {
    // The report optimises EQ 24 with the joint angles as equality constraints (Example 3).
    let system = System::read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../systems/example3_ofsmc.ssd")).unwrap();
    let parameters: Vec<Parameter> = [
        "ofsmc.W_11=10:0.5:100",
        "ofsmc.W_22=10:0.5:100",
        "ofsmc.A_11=10:0:100",
        "ofsmc.A_22=10:0:100",
        "ofsmc.C_star_11=1.153:0:3",
        "ofsmc.C_star_32=1.105:0:3",
    ]
    .iter()
    .map(|p| Parameter::parse(p).unwrap())
    .collect();
    let goals = [Constraint::parse("plant.theta_1@4=1").unwrap(), Constraint::parse("plant.theta_2@4=1").unwrap()];
    let cost = Eq24 { modes: vec!["plant.q1".into(), "plant.q2".into()], t0: 2.0, tf: 4.0 };
    let tuned = tune(&system, &settings(), &parameters, &cost, &goals, 300).unwrap();
    // Table 7 misses both goals (theta_1 by +0.227, theta_2 by -0.672 rad) with J = 1.46e-8;
    // the constrained optimum meets them to 1e-4 rad, at J = 1.65e-7.
    assert!(tuned.start_violations.iter().all(|v| v.abs() > 0.2));
    assert!(tuned.feasible(&goals), "{:?}", tuned.violations);
    assert!(tuned.cost < 1e-6);
}
