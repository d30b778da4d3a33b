//! Outputs that only the observer reads are read at its rows, not at every step
//! (`Network::plan_reads`): TwoMass (FMI 3.0) in a loop with Gain (FMI 2.0), every output
//! observed, rows every 7 ticks. Each row equals the same tick's row of a run that reads every
//! output at every step, bit for bit: plainly, with a scenario whose condition watches an output
//! nobody else reads (so steps must read it), with a pause on such a condition, and with each
//! FMU in a worker process.

use harness::execution::{Pause, Settings, Simulation};
use harness::manipulator::{Action, Event, Scenario};
use harness::observer::MemoryObserver;

mod common;

const EVERY: u64 = 7;

/// A kick of ctrl.y at 0.1 s that sets the masses moving (a bias of 1), and another when `when`
/// first holds from 0.3 s on (the bias becomes 3).
fn kicks(when: Option<&str>) -> Scenario {
    let kick = |time: Option<f64>, when: Option<&str>, bias: f64| Event {
        time,
        when: when.map(str::to_string),
        model: "ctrl".into(),
        variable: "y".into(),
        action: Action::Bias(bias),
        index: 1,
    };
    let mut events = vec![kick(Some(0.1), None, 1.0)];
    events.extend(when.map(|w| kick(Some(0.3), Some(w), 3.0)));
    Scenario { file: "test".into(), events, end: None }
}

fn simulation(every: u64, when: Option<&str>, isolate: bool) -> Simulation {
    let mut settings = Settings::new(0.0, 1.0, 1e-3);
    (settings.output_every, settings.isolate) = (every, isolate);
    Simulation::new(&common::two_mass_loop(), &settings, None, Some(&kicks(when))).unwrap()
}

fn run(every: u64, when: Option<&str>, isolate: bool) -> (MemoryObserver, Vec<Option<usize>>) {
    let mut simulation = simulation(every, when, isolate);
    let mut record = MemoryObserver::default();
    simulation.run(&mut record, |_, _| {}).unwrap();
    (record, simulation.step_reads())
}

/// `sparse`'s rows are `dense`'s at their times, bit for bit.
fn assert_rows_of(sparse: &MemoryObserver, dense: &MemoryObserver) {
    assert_eq!(sparse.columns, dense.columns);
    assert_eq!(sparse.time.len(), 1000 / EVERY as usize + 2, "rows every {EVERY} ticks and the last");
    for (k, t) in sparse.time.iter().enumerate() {
        let tick = if k + 1 == sparse.time.len() { 1000 } else { k * EVERY as usize };
        assert_eq!(t.to_bits(), dense.time[tick].to_bits());
        for (c, (a, b)) in sparse.row(k).iter().zip(dense.row(tick)).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{} at t = {t}: {a} against {b}", sparse.columns[c]);
        }
    }
}

/// TwoMass publishes x1 (ctrl.u's source) and six outputs only the observer reads; ctrl's y
/// is TwoMass.F's source.
const PLAN: [Option<usize>; 2] = [Some(1), None];

fn rows_equal_reads_at_every_step(isolate: bool) {
    let (dense, reads) = run(1, None, isolate);
    assert_eq!(reads, [None, None], "rows at every tick: every output at every step");
    let moving = dense.series("TwoMass.x2").unwrap();
    assert!(moving.iter().any(|x| x.abs() > 1e-3), "the masses move");
    let (sparse, reads) = run(EVERY, None, isolate);
    assert_eq!(reads, PLAN);
    assert_rows_of(&sparse, &dense);

    // A condition on x2, which only the observer reads: steps must read it to see when it
    // first holds (a tick that is not a row's).
    let threshold = (moving[300] + moving[301]) / 2.0;
    let when = format!("TwoMass.x2 {} {threshold}", if moving[301] > moving[300] { ">" } else { "<" });
    let (dense, _) = run(1, Some(&when), isolate);
    let (sparse, reads) = run(EVERY, Some(&when), isolate);
    assert_eq!(reads, [Some(2), None], "x1 and x2");
    assert_rows_of(&sparse, &dense);
    let kicked = dense.series("ctrl.y").unwrap();
    let jumps: Vec<usize> = (1..=1000).filter(|&k| (kicked[k] - kicked[k - 1]).abs() > 0.5).collect();
    assert_eq!(jumps, [100, 301], "the kicks: at 0.1 s, and where x2 crosses the threshold (not a row's tick)");
}

#[test]
fn rows_equal_reads_at_every_step_in_this_process() {
    rows_equal_reads_at_every_step(false);
}

#[test]
fn rows_equal_reads_at_every_step_in_workers() {
    rows_equal_reads_at_every_step(true);
}

#[test]
fn a_pause_on_an_output_only_the_observer_reads_comes_at_its_tick() {
    let (whole, _) = run(1, None, false);
    let z2 = whole.series("TwoMass.z2").unwrap();
    let threshold = (z2[400] + z2[401]) / 2.0;
    let pause_at = |every: u64| {
        let mut simulation = simulation(every, None, false);
        let when = format!("TwoMass.z2 {} {threshold}", if z2[401] > z2[400] { ">" } else { "<" });
        let condition = simulation.condition(&when).unwrap();
        let mut prefix = MemoryObserver::default();
        let ended = simulation.run_until(&mut prefix, &Pause::When { from: 400, condition: &condition }).unwrap();
        (ended.tick, simulation.step_reads())
    };
    assert_eq!(pause_at(1), (401, vec![None, None]));
    assert_eq!(pause_at(EVERY), (401, vec![Some(2), None]), "at a tick that is not a row's; steps read x1 and z2");
}
