//! `tune` on the report's Example 2 (systems/example2_ofsmc.ssd): a run after a reset equals a
//! fresh run to the bit, and Nelder-Mead finds a lower EQ 22 cost than Table 5's parameters.

use experiments::Eq22;
use harness::execution::{Method, Settings, Simulation};
use harness::observer::MemoryObserver;
use harness::system::System;
use harness::tune::{tune, Cost, Parameter};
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
    assert_eq!(first.rows, second.rows);
    assert!((eq22().evaluate(&first) - 0.3176).abs() < 1e-3, "the report's J on [2, 4] s");
}

#[test]
fn nelder_mead_beats_the_reports_parameters_on_example_2() {
    let system = example2();
    let parameters = [
        Parameter::parse("ofsmc.W_11=100.07:1:200").unwrap(),
        Parameter::parse("ofsmc.A_11=100.04:0:200").unwrap(),
        Parameter::parse("ofsmc.C_star_21=-0.00651:-0.02:0.02").unwrap(),
    ];
    let tuned = tune(&system, &settings(), &parameters, &eq22(), 80).unwrap();
    assert!((tuned.start_cost - 0.3176).abs() < 1e-3);
    assert!(tuned.cost < tuned.start_cost / 2.0, "{} -> {}", tuned.start_cost, tuned.cost);
    assert!(tuned.evaluations <= 100, "{} runs", tuned.evaluations);
    for (p, v) in parameters.iter().zip(&tuned.values) {
        assert!((p.lower..=p.upper).contains(v), "{} = {v} out of bounds", p.variable);
    }
}
