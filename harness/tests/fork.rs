//! A run paused, saved and restored goes on exactly as the run from the start: TwoMass (FMI 3.0)
//! in a loop with Gain (FMI 2.0), kicked by a scenario bias at 0.2 s that a second event ends at
//! 0.5 s, the fork's tick. Every recorded number is compared bit for bit, in this process and
//! with each FMU in a worker process of its own (the states then live in the workers).

use harness::execution::{Fork, Pause, Settings, Simulation};
use harness::manipulator::{Action, Event, Scenario};
use harness::observer::MemoryObserver;
use harness::system::System;
use std::path::Path;

mod common;

fn event(time: f64, action: Action) -> Event {
    Event { time: Some(time), when: None, model: "ctrl".into(), variable: "y".into(), action, index: 1 }
}

fn scenario(events: Vec<Event>) -> Scenario {
    Scenario { file: "test".into(), events, end: None }
}

/// One branch from `fork` with `events`: the prefix recorded up to the fork, then the rest.
fn branch(simulation: &mut Simulation, fork: &Fork, prefix: &MemoryObserver, events: Vec<Event>) -> MemoryObserver {
    simulation.set_scenario(&scenario(events)).unwrap();
    simulation.restore(fork).unwrap();
    let mut record = prefix.clone();
    simulation.run(&mut record, |_, _| {}).unwrap();
    record
}

fn bits(record: &MemoryObserver) -> Vec<u64> {
    record.time.iter().chain(record.values()).map(|x| x.to_bits()).collect()
}

fn fork_equals_the_whole_run(isolate: bool) {
    let (kick, end) = (event(0.2, Action::Bias(1.0)), event(0.5, Action::Reset));
    let mut settings = Settings::new(0.0, 1.0, 1e-3);
    settings.isolate = isolate;
    let system = common::two_mass_loop();
    let mut simulation = Simulation::new(&system, &settings, None, Some(&scenario(vec![kick.clone(), end.clone()]))).unwrap();
    let mut whole = MemoryObserver::default();
    simulation.run(&mut whole, |_, _| {}).unwrap();
    assert!(whole.series("TwoMass.x1").unwrap().iter().any(|x| x.abs() > 1e-3), "the kick moves the masses");

    simulation.reset(&system).unwrap();
    simulation.set_scenario(&scenario(vec![kick.clone()])).unwrap();
    let mut prefix = MemoryObserver::default();
    let ended = simulation.run_until(&mut prefix, &Pause::At(500)).unwrap();
    assert_eq!((ended.tick, simulation.paused(), prefix.time.len()), (500, Some(500), 500), "paused before tick 500's events and row");
    let fork = simulation.fork().unwrap();
    // Twice from the same fork: both runs equal the whole run.
    for _ in 0..2 {
        let record = branch(&mut simulation, &fork, &prefix, vec![end.clone()]);
        assert_eq!(bits(&record), bits(&whole));
        assert_eq!(simulation.scenario_began(), Some(0.5));
    }
    // A scenario with an event before the fork cannot go on from it.
    simulation.set_scenario(&scenario(vec![kick, end])).unwrap();
    let err = simulation.restore(&fork).unwrap_err().to_string();
    assert!(err.contains("before the fork's tick 500"), "{err}");
    simulation.free(fork).unwrap();
}

#[test]
fn a_forked_run_equals_the_run_from_the_start() {
    fork_equals_the_whole_run(false);
}

#[test]
fn a_forked_run_of_isolated_fmus_equals_the_run_from_the_start() {
    fork_equals_the_whole_run(true);
}

#[test]
fn a_paused_run_goes_on_as_if_never_paused_and_only_a_paused_run_forks() {
    let system = common::two_mass_loop();
    let settings = Settings::new(0.0, 0.4, 1e-3);
    let kick = scenario(vec![event(0.1, Action::Bias(1.0))]);
    let mut simulation = Simulation::new(&system, &settings, None, Some(&kick)).unwrap();
    let err = simulation.fork().err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("not paused"), "{err}");
    let mut whole = MemoryObserver::default();
    simulation.run(&mut whole, |_, _| {}).unwrap();
    simulation.reset(&system).unwrap();
    let mut parts = MemoryObserver::default();
    let first = simulation.run_until(&mut parts, &Pause::At(100)).unwrap();
    let rest = simulation.run(&mut parts, |_, _| {}).unwrap();
    assert_eq!(bits(&parts), bits(&whole));
    // The part that initialized says how long that took (`--timing` leaves it out of the
    // stepping time); the part that went on from the pause initialized nothing.
    assert!(first.initialization > std::time::Duration::ZERO);
    assert_eq!(rest.initialization, std::time::Duration::ZERO);
}

#[test]
fn an_override_of_an_unconnected_input_is_given_again_after_a_restore() {
    // The harness gives an unconnected input (here an enumeration) to the FMU only when its
    // value changes. A restore puts the FMU's inputs back to the fork's, so the first branch's
    // last value, equal to the second branch's first (the fault comes at the fork's tick), must
    // be given again: else the second branch runs on with the fork's `none` and its tachometer
    // reads no bias.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sensors = root.join("../dist/fmi2/JointSensors.fmu").display().to_string();
    let system = System::new("sensors", root).component("sensors", &sensors, &[]);
    let fault = Event {
        time: Some(0.2),
        when: None,
        model: "sensors".into(),
        variable: "fault_tach_1".into(),
        action: Action::Override(harness::manipulator::EventValue::Item("bias_jump".into())),
        index: 1,
    };
    let settings = Settings::new(0.0, 0.5, 1e-3);
    let mut simulation = Simulation::new(&system, &settings, None, Some(&scenario(vec![fault.clone()]))).unwrap();
    let mut whole = MemoryObserver::default();
    simulation.run(&mut whole, |_, _| {}).unwrap();
    let tach = whole.series("sensors.tach_1").unwrap();
    assert!(tach[150].abs() < 0.05 && tach[400].abs() > 0.05, "the bias shows from 0.2 s: {} {}", tach[150], tach[400]);

    simulation.reset(&system).unwrap();
    simulation.set_scenario(&scenario(vec![])).unwrap();
    let mut prefix = MemoryObserver::default();
    simulation.run_until(&mut prefix, &Pause::At(200)).unwrap();
    let fork = simulation.fork().unwrap();
    for k in 0..2 {
        let record = branch(&mut simulation, &fork, &prefix, vec![fault.clone()]);
        assert_eq!(bits(&record), bits(&whole), "branch {k}");
    }
    simulation.free(fork).unwrap();
}
