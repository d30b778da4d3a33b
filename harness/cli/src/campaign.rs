//! `harness campaign SPEC.json`: a fault campaign over one system (the library's
//! `harness::campaign`): its table as CSV, its provenance beside it, progress with an estimate
//! of the time left. With `--output`, every finished run is also appended to `OUTPUT.partial`
//! at once; a campaign killed midway resumes from there when run again with the same output.

use crate::{load_system, Trust};
use anyhow::{bail, Context, Result};
use harness::campaign::{cannot_fork, descriptions, every_fault, execute, header, provenance, row, runs, Options, Spec};
use harness::execution::Settings;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

#[derive(clap::Args)]
pub struct CampaignArgs {
    /// The campaign (JSON): system, faults (default: every fault the FMUs declare), times,
    /// conditions, seeds and seed_variables, set, metrics, healthy, pairs
    spec: PathBuf,
    /// Write the table here (CSV: run, fault, time, seed, fault_time, the metrics, error),
    /// its provenance to OUTPUT.provenance.json; resume from OUTPUT.partial if it is there
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Threads (one simulation each, FMUs loaded once per thread)
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Run every run from the start instead of forking from the shared healthy prefix
    #[arg(long)]
    no_fork: bool,
    /// Add each run's wall time [s] to the table (then it differs from run to run)
    #[arg(long)]
    wall_time: bool,
    /// Print the runs (run, fault, time, seed) and stop
    #[arg(long)]
    list: bool,
    #[command(flatten)]
    trust: Trust,
}

/// `path` with `suffix` appended to its file name.
fn beside(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(suffix);
    path.with_file_name(name)
}

/// The rows a killed campaign of the same provenance left in `journal` (a torn last line
/// dropped); the journal rewritten to hold just those, ready for appending. A journal of
/// another campaign is an error, unless it holds no row.
fn resume(journal: &Path, fingerprint: &str, total: usize) -> Result<Vec<Option<String>>> {
    let mut rows = vec![None; total];
    if journal.exists() {
        let text = std::fs::read_to_string(journal).with_context(|| format!("reading {}", journal.display()))?;
        let mut lines = text.split_inclusive('\n');
        let same = lines.next().map(str::trim_end) == Some(fingerprint);
        if !same && text.lines().nth(1).is_some() {
            bail!(
                "{} is from another campaign (its spec, FMUs, harness or --wall-time differ): delete it, or write to another --output",
                journal.display()
            );
        }
        for line in lines.filter(|l| same && l.ends_with('\n')) {
            let index = line.split(',').next().and_then(|i| i.parse::<usize>().ok()).filter(|i| *i < total);
            let index = index.with_context(|| format!("{}: a row without a run number: {line:?}", journal.display()))?;
            rows[index] = Some(line.to_string());
        }
    }
    let mut text = format!("{fingerprint}\n");
    rows.iter().flatten().for_each(|r| text.push_str(r));
    std::fs::write(journal, text).with_context(|| format!("writing {}", journal.display()))?;
    Ok(rows)
}

pub fn run(args: CampaignArgs) -> Result<()> {
    let spec = Spec::read(&args.spec)?;
    let system = load_system(&spec.system, &args.trust).with_context(|| format!("the campaign's system {}", spec.system.display()))?;
    let settings = Settings::for_system(&system)?;
    let infos = descriptions(&system)?;
    let faults = match &spec.faults {
        Some(list) => list.clone(),
        None => every_fault(&system, &infos),
    };
    let list = runs(&spec, &faults);
    if args.list {
        println!("run,fault,time,seed");
        for (i, run) in list.iter().enumerate() {
            println!("{i},{}", run.label());
        }
        return Ok(());
    }
    let mut origin = provenance(&spec, &system, &infos, list.len());
    origin["wallTime"] = args.wall_time.into();
    let fingerprint = format!("# {origin}");
    let journal = args.output.as_deref().map(|o| beside(o, ".partial"));
    let mut rows = match &journal {
        Some(path) => resume(path, &fingerprint, list.len())?,
        None => vec![None; list.len()],
    };
    let before = rows.iter().flatten().count();
    eprintln!(
        "{} runs: {} faults x {} triggers x {} seeds{}{}",
        list.len(),
        faults.len(),
        spec.times.len() + spec.conditions.len(),
        spec.seeds.len().max(1),
        match (spec.healthy, spec.pairs) {
            (true, true) => ", their pairs, and a healthy run per seed",
            (true, false) => ", and a healthy run per seed",
            (false, true) => ", and their pairs",
            (false, false) => "",
        },
        match &journal {
            Some(path) if before > 0 => format!("; resuming: {before} done in {}", path.display()),
            _ => String::new(),
        }
    );
    let mut fork = !args.no_fork;
    if let Some(why) = cannot_fork(&system, &infos).filter(|_| fork) {
        eprintln!("notice: every run from the start (no forking): {why}");
        fork = false;
    }
    let appending = match &journal {
        Some(path) => {
            Some(Mutex::new(std::fs::OpenOptions::new().append(true).open(path).with_context(|| format!("opening {}", path.display()))?))
        }
        None => None,
    };
    let skip: Vec<bool> = rows.iter().map(Option::is_some).collect();
    let todo = list.len() - before;
    let bar = indicatif::ProgressBar::new(todo as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, about {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let lines = !std::io::stderr().is_terminal();
    let clock = std::time::Instant::now();
    let written: Mutex<Option<std::io::Error>> = Mutex::new(None);
    // Each finished run's line, made once: appended to the journal now, in the table at the end.
    let fresh: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    let outcomes = execute(&system, &settings, &spec, &list, &skip, Options { threads: args.threads, fork }, |i, outcome| {
        let line = row(&spec, i, &list[i], outcome, args.wall_time);
        if let Some(file) = &appending {
            let mut file = file.lock().unwrap_or_else(|p| p.into_inner());
            if let Err(e) = file.write_all(line.as_bytes()).and_then(|()| file.flush()) {
                written.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
            }
        }
        fresh.lock().unwrap_or_else(|p| p.into_inner()).push((i, line));
        bar.inc(1);
        let done = bar.position() as usize;
        if lines && (done == todo || done.is_power_of_two() || done.is_multiple_of(50)) {
            let elapsed = clock.elapsed().as_secs_f64();
            eprintln!("{done}/{todo} runs, {elapsed:.1} s, about {:.0} s left", elapsed / done as f64 * (todo - done) as f64);
        }
    })?;
    bar.finish_and_clear();
    if let Some(e) = written.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e).context("appending to the campaign's journal");
    }
    let elapsed = clock.elapsed().as_secs_f64();
    for (i, line) in fresh.into_inner().unwrap_or_else(|p| p.into_inner()) {
        rows[i] = Some(line);
    }
    let failed = outcomes.iter().flatten().filter(|o| o.metrics.is_err()).count();
    let mut text = header(&spec, args.wall_time);
    rows.iter().flatten().for_each(|r| text.push_str(r));
    match &args.output {
        Some(path) => {
            std::fs::write(path, &text).with_context(|| format!("writing {}", path.display()))?;
            origin["threads"] = args.threads.into();
            origin["forked"] = fork.into();
            origin["wallSeconds"] = elapsed.into();
            let sidecar = beside(path, ".provenance.json");
            std::fs::write(&sidecar, serde_json::to_string_pretty(&origin)?).with_context(|| format!("writing {}", sidecar.display()))?;
            if let Some(journal) = &journal {
                std::fs::remove_file(journal).with_context(|| format!("removing {}", journal.display()))?;
            }
        }
        None => print!("{text}"),
    }
    eprintln!(
        "{todo} runs in {elapsed:.2} s on {} threads{} ({:.2} runs/s); {failed} ended in an error (in the table)",
        args.threads,
        if fork { ", forked from shared prefixes" } else { "" },
        todo as f64 / elapsed.max(1e-9)
    );
    Ok(())
}
