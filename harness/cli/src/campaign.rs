//! `harness campaign SPEC.json`: a fault campaign over one system (the library's
//! `harness::campaign`), its table as CSV, progress with an estimate of the time left.

use crate::{load_system, Trust};
use anyhow::{Context, Result};
use harness::campaign::{every_fault, execute, runs, table, Spec};
use harness::execution::Settings;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct CampaignArgs {
    /// The campaign (JSON): system, faults (default: every fault the FMUs declare), times,
    /// seeds and seed_variables, set, metrics, healthy, pairs
    spec: PathBuf,
    /// Write the table here (CSV: run, fault, time, seed, the metrics, error)
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Threads (one simulation each, FMUs loaded once per thread)
    #[arg(long, default_value_t = 1)]
    threads: usize,
    #[command(flatten)]
    trust: Trust,
}

pub fn run(args: CampaignArgs) -> Result<()> {
    let spec = Spec::read(&args.spec)?;
    let system = load_system(&spec.system, &args.trust).with_context(|| format!("the campaign's system {}", spec.system.display()))?;
    let settings = Settings::for_system(&system)?;
    let faults = match &spec.faults {
        Some(list) => list.clone(),
        None => every_fault(&system)?,
    };
    let list = runs(&spec, &faults);
    eprintln!(
        "{} runs: {} faults x {} times x {} seeds{}",
        list.len(),
        faults.len(),
        spec.times.len(),
        spec.seeds.len().max(1),
        match (spec.healthy, spec.pairs) {
            (true, true) => ", their pairs, and a healthy run per seed",
            (true, false) => ", and a healthy run per seed",
            (false, true) => ", and their pairs",
            (false, false) => "",
        }
    );
    let clock = std::time::Instant::now();
    let outcomes = execute(&system, &settings, &spec, &list, args.threads, |done, total| {
        let elapsed = clock.elapsed().as_secs_f64();
        let left = elapsed / done as f64 * (total - done) as f64;
        if done == total || done.is_power_of_two() || done % 50 == 0 {
            eprintln!("{done}/{total} runs, {elapsed:.1} s, about {left:.0} s left");
        }
    })?;
    let elapsed = clock.elapsed().as_secs_f64();
    let failed = outcomes.iter().filter(|o| o.is_err()).count();
    let text = table(&spec, &list, &outcomes);
    match &args.output {
        Some(path) => std::fs::write(path, &text).with_context(|| format!("writing {}", path.display()))?,
        None => print!("{text}"),
    }
    eprintln!(
        "{} runs in {elapsed:.2} s on {} threads ({:.2} runs/s); {failed} ended in an error (in the table)",
        list.len(),
        args.threads,
        list.len() as f64 / elapsed.max(1e-9)
    );
    Ok(())
}
