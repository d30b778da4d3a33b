//! `harness campaign SPEC.json`: a fault campaign over one system (the library's
//! `harness::studies::campaign`): its table as CSV, its provenance beside it, progress with an estimate
//! of the time left. With `--output`, every finished run is also appended to `OUTPUT.partial`
//! at once; a campaign killed midway resumes from there when run again with the same output.
//! `--shard I/N` runs one block of the runs (a job array's task), `campaign merge` joins the
//! shards' tables into the table of the whole campaign, byte for byte.

use crate::{load_system, Trust};
use anyhow::{bail, Context, Result};
use harness::execution::Settings;
use harness::output::{Output, Rules};
use harness::studies::campaign::{
    cannot_fork, columns, descriptions, every_fault, execute, header, provenance, row, runs, variable_of, Options, Shard, Spec,
};
use harness::studies::columnar::{is_parquet, write_parquet, Column, Layout, TraceWriter};
use harness::studies::journal::Journal;
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct CampaignArgs {
    #[command(subcommand)]
    merge: Option<MergeCommand>,
    /// The campaign (JSON): system, faults (default: every fault the FMUs declare), times,
    /// conditions, seeds and seed_variables, set, metrics, healthy, pairs
    #[arg(required = true)]
    spec: Option<PathBuf>,
    /// Write the table here (run, fault, time, seed, fault_time, the metrics, error): CSV, or
    /// Parquet when it ends in .parquet (units and provenance in its metadata); the provenance
    /// also to OUTPUT.provenance.json; resume from OUTPUT.partial if it is there
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Run shard I of N only (0 <= I < N: the I-th of N blocks of the runs), writing its rows
    /// as CSV; `campaign merge` joins the N tables. In a Slurm job array:
    /// --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT
    #[arg(long)]
    shard: Option<Shard>,
    /// Also write every run's recorded series (the metrics' variables at every step) to this
    /// Parquet file, one row group per run as it finishes
    #[arg(long)]
    traces: Option<PathBuf>,
    /// The traces' layout: long (run, time, variable, value) or wide (run, time, a column per
    /// variable)
    #[arg(long, default_value = "long")]
    trace_layout: Layout,
    /// Threads (one simulation each, FMUs loaded once per thread), at least 1
    #[arg(long, default_value_t = 1, value_parser = crate::count())]
    threads: usize,
    /// Run every run from the start instead of forking from the shared healthy prefix
    #[arg(long)]
    no_fork: bool,
    /// Add each run's wall time [s] to the table (then it differs from run to run)
    #[arg(long)]
    wall_time: bool,
    /// The most runs a campaign may ask for (its list is built in memory)
    #[arg(long, default_value_t = 1_000_000, value_parser = crate::count())]
    max_runs: usize,
    /// Print the runs (run, fault, time, seed) and stop
    #[arg(long)]
    list: bool,
    /// Run every FMU in a worker process of its own: a crash, an exit() or a hang fails that
    /// run only (its row says why), and the next run gets fresh workers
    #[arg(long)]
    isolate: bool,
    /// Kill an isolated FMU whose call does not return within this many seconds, failing that
    /// run (implies --isolate)
    #[arg(long)]
    call_timeout: Option<f64>,
    #[command(flatten)]
    trust: Trust,
}

#[derive(clap::Subcommand)]
enum MergeCommand {
    /// Join the tables of a campaign's shards (`--shard I/N` runs, each with its
    /// .provenance.json) into the table one run of the whole campaign writes, byte for byte
    Merge {
        /// The shards' tables (CSV), in any order
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The campaign's table: CSV, or Parquet when it ends in .parquet
        #[arg(long, short)]
        output: PathBuf,
    },
}

/// What of a run's provenance differs between runs of one campaign: how it ran, not what.
const HOW_IT_RAN: [&str; 4] = ["shard", "threads", "forked", "wallSeconds"];

/// A provenance without [`HOW_IT_RAN`]: what a table holds, the same for its shards.
fn what_it_ran(origin: &serde_json::Value) -> serde_json::Value {
    let mut what = origin.clone();
    if let Some(o) = what.as_object_mut() {
        HOW_IT_RAN.iter().for_each(|k| drop(o.remove(*k)));
    }
    what
}

/// Write a whole table (`text`: the header and every row) into `output`, as Parquet or CSV by
/// its target's extension; its provenance `origin` (what it ran: the same for shards and a single
/// run) goes into a Parquet file's metadata. The table gets its name once it is complete.
fn write_table(mut output: Output, text: &str, origin: &serde_json::Value) -> Result<()> {
    if is_parquet(output.target()) {
        let columns: Vec<Column> = serde_json::from_value(origin["columns"].clone()).context("the provenance's columns")?;
        let what = what_it_ran(origin);
        write_parquet(output, text, &columns, &[("harness.provenance".into(), what.to_string())])?;
    } else {
        let path = output.in_progress().to_path_buf();
        output.file()?.write_all(text.as_bytes()).with_context(|| format!("writing {}", path.display()))?;
        output.commit()?;
    }
    Ok(())
}

/// `table`'s provenance, beside it as TABLE.provenance.json (what `campaign merge` reads).
fn write_provenance(table: &Path, origin: &serde_json::Value, rules: Rules<'_>) -> Result<()> {
    let mut output = Output::create(&beside(table, ".provenance.json"), rules)?;
    let path = output.in_progress().to_path_buf();
    output.file()?.write_all(serde_json::to_string_pretty(origin)?.as_bytes()).with_context(|| format!("writing {}", path.display()))?;
    Ok(output.commit()?)
}

/// The table, its provenance and the traces are none of these files (harness::output).
fn check_outputs(outputs: &[&Path], rules: Rules<'_>) -> Result<()> {
    for out in outputs {
        Output::check(out, rules)?;
        Output::check(&beside(out, ".provenance.json"), rules)?;
    }
    Ok(())
}

/// The traces' Parquet file: the metrics' variables once each, with their units.
fn traces_file(
    path: &Path,
    layout: Layout,
    spec: &Spec,
    system: &harness::system::System,
    infos: &[harness::loading::ModelInfo],
    origin: &serde_json::Value,
    rules: Rules<'_>,
) -> Result<TraceWriter> {
    let mut variables: Vec<String> = Vec::new();
    for m in &spec.metrics {
        if !variables.contains(&m.of) {
            variables.push(m.of.clone());
        }
    }
    let unit = |name: &str| variable_of(system, infos, name).and_then(|(_, v)| v.unit.clone()).unwrap_or_default();
    let named: Vec<(String, String)> = variables.iter().map(|v| (v.clone(), unit(v))).collect();
    let what = what_it_ran(origin);
    Ok(TraceWriter::create(Output::create(path, rules)?, layout, &named, &[("harness.provenance".into(), what.to_string())])?)
}

/// `campaign merge`: every shard of one campaign present once, every run once.
fn merge(shards: &[PathBuf], output: &Path) -> Result<()> {
    // No shard, nor its provenance, is the merged table's file.
    let sidecars: Vec<PathBuf> = shards.iter().map(|p| beside(p, ".provenance.json")).collect();
    let inputs: Vec<&Path> = shards.iter().chain(&sidecars).map(PathBuf::as_path).collect();
    let rules = Rules { inputs: &inputs, follow_links: false };
    check_outputs(&[output], rules)?;
    let mut origin: Option<serde_json::Value> = None;
    let mut header: Option<String> = None;
    let mut seen: BTreeMap<usize, &Path> = BTreeMap::new();
    let mut count = None;
    let mut rows: BTreeMap<usize, String> = BTreeMap::new();
    let mut total = 0;
    for path in shards {
        let sidecar = beside(path, ".provenance.json");
        let text = std::fs::read_to_string(&sidecar).with_context(|| format!("reading {} (a shard's provenance)", sidecar.display()))?;
        let mine: serde_json::Value = serde_json::from_str(&text).with_context(|| format!("reading {}", sidecar.display()))?;
        let shard: Shard = mine["shard"]
            .as_str()
            .with_context(|| format!("{}: not a shard's table (its provenance names no shard: run with --shard I/N)", path.display()))?
            .parse()
            .map_err(|e: String| anyhow::anyhow!("{}: {e}", sidecar.display()))?;
        let mine = what_it_ran(&mine);
        match &origin {
            None => origin = Some(mine),
            Some(first) if *first != mine => bail!(
                "{} is from another campaign than {} (its spec, FMUs, harness or --wall-time differ)",
                path.display(),
                shards[0].display()
            ),
            Some(_) => {}
        }
        if *count.get_or_insert(shard.count) != shard.count {
            bail!("{} is shard {shard}, of another count than {}", path.display(), count.unwrap_or_default());
        }
        if let Some(other) = seen.insert(shard.index, path) {
            bail!("{} and {} are both shard {shard}", other.display(), path.display());
        }
        total = origin.as_ref().and_then(|o| o["runs"].as_u64()).context("the provenance names no number of runs")? as usize;
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let mut lines = text.split_inclusive('\n');
        let first = lines.next().unwrap_or_default();
        if *header.get_or_insert_with(|| first.to_string()) != first {
            bail!("{}: its columns differ from {}'s", path.display(), shards[0].display());
        }
        for line in lines {
            let index = line.split(',').next().and_then(|i| i.parse::<usize>().ok());
            let index = index.with_context(|| format!("{}: a row without a run number: {line:?}", path.display()))?;
            if !line.ends_with('\n') || !shard.runs(total).contains(&index) {
                bail!(
                    "{}: run {index} is not one of shard {shard}'s runs {:?}, or its row is cut short",
                    path.display(),
                    shard.runs(total)
                );
            }
            rows.insert(index, line.to_string());
        }
    }
    let (Some(origin), Some(header), Some(count)) = (origin, header, count) else { bail!("no shards given") };
    let missing: Vec<String> = (0..count).filter(|i| !seen.contains_key(i)).map(|i| format!("{i}/{count}")).collect();
    if !missing.is_empty() {
        bail!("shards {} are missing", missing.join(", "));
    }
    if rows.len() != total {
        let absent: Vec<String> = (0..total).filter(|i| !rows.contains_key(i)).take(10).map(|i| i.to_string()).collect();
        bail!("{} of {total} runs are missing (runs {}...): a shard that did not finish?", total - rows.len(), absent.join(", "));
    }
    let text: String = std::iter::once(header).chain(rows.into_values()).collect();
    write_table(Output::create(output, rules)?, &text, &origin)?;
    let mut sidecar = origin;
    sidecar["mergedFrom"] = shards.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().into();
    write_provenance(output, &sidecar, rules)?;
    eprintln!("{} shards, {total} runs merged into {}", count, output.display());
    Ok(())
}

/// `path` with `suffix` appended to its file name.
fn beside(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(suffix);
    path.with_file_name(name)
}

pub fn run(args: CampaignArgs) -> Result<()> {
    if let Some(MergeCommand::Merge { shards, output }) = &args.merge {
        return merge(shards, output);
    }
    let Some(spec_path) = &args.spec else { bail!("give a campaign spec (JSON), or `campaign merge`") };
    let spec = Spec::read(spec_path)?;
    let system = load_system(&spec.system, &args.trust).with_context(|| format!("the campaign's system {}", spec.system.display()))?;
    let mut settings = Settings::for_system(&system)?;
    (settings.isolate, settings.call_timeout) = (args.isolate, args.call_timeout);
    settings.check_times()?;
    // Before anything is listed or written: a spec every run would trip on is one error.
    harness::studies::campaign::check(&spec, &system, &settings)?;
    let infos = descriptions(&system)?;
    let faults = match &spec.faults {
        Some(list) => list.clone(),
        None => every_fault(&system, &infos),
    };
    let asked = harness::studies::campaign::count(&spec, &faults);
    if asked > args.max_runs as u128 {
        bail!("{}: the campaign asks for {asked} runs, more than --max-runs {} (raise it to run them)", spec_path.display(), args.max_runs);
    }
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
    origin["columns"] = serde_json::to_value(columns(&spec, &system, &infos, args.wall_time))?;
    if let Some(shard) = args.shard {
        origin["shard"] = shard.to_string().into();
        if args.output.as_deref().is_some_and(is_parquet) {
            bail!("--shard writes its rows as CSV (exact text for `campaign merge`); merge them into a .parquet table");
        }
    }
    // The files the campaign reads: no output may be one of them. The table's output is held
    // (locked) from now on, so a second campaign writing it, or its journal, is refused.
    let mut inputs: Vec<&Path> = vec![spec_path.as_path(), spec.system.as_path()];
    inputs.extend(system.components.iter().map(|c| c.path.as_path()));
    let rules = Rules { inputs: &inputs, follow_links: false };
    check_outputs(&args.output.iter().chain(&args.traces).map(PathBuf::as_path).collect::<Vec<_>>(), rules)?;
    let table_output = args.output.as_deref().map(|o| Output::create_as(o, rules, ".writing")).transpose()?;
    let fingerprint = format!("# {origin}");
    let (journal, mut rows) = match args.output.as_deref() {
        Some(table) => {
            let (journal, rows) = Journal::resume(&beside(table, ".partial"), &fingerprint, list.len())?;
            (Some(journal), rows)
        }
        None => (None, vec![None; list.len()]),
    };
    let mine = args.shard.map_or(0..list.len(), |s| s.runs(list.len()));
    let before = rows.iter().flatten().count();
    eprintln!(
        "{}{} runs: {} faults x {} triggers x {} seeds{}{}",
        args.shard.map_or(String::new(), |s| format!("shard {s}: runs {} to {} of ", mine.start, mine.end.max(1) - 1)),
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
            Some(journal) if before > 0 => format!("; resuming: {before} done in {}", journal.path().display()),
            _ => String::new(),
        }
    );
    let mut fork = !args.no_fork;
    if let Some(why) = cannot_fork(&system, &infos).filter(|_| fork) {
        eprintln!("notice: every run from the start (no forking): {why}");
        fork = false;
    }
    let skip: Vec<bool> = rows.iter().enumerate().map(|(i, r)| r.is_some() || !mine.contains(&i)).collect();
    let todo = skip.iter().filter(|s| !**s).count();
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
    let traces = match &args.traces {
        Some(path) => {
            if before > 0 {
                eprintln!("warning: {} will hold only the runs made now, not the {before} resumed from the journal", path.display());
            }
            Some(Mutex::new(traces_file(path, args.trace_layout, &spec, &system, &infos, &origin, rules)?))
        }
        None => None,
    };
    let options = Options { threads: args.threads, fork, traces: traces.is_some() };
    let outcomes = execute(&system, &settings, &spec, &list, &skip, options, |i, outcome| {
        if let (Some(file), Some(record)) = (&traces, &outcome.trace) {
            if let Err(e) = file.lock().unwrap_or_else(|p| p.into_inner()).append_record(i, record) {
                written.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(std::io::Error::other(e.to_string()));
            }
        }
        let line = row(&spec, i, &list[i], outcome, args.wall_time);
        if let Some(Err(e)) = journal.as_ref().map(|j| j.append(&line)) {
            written.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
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
        return Err(e).context("appending to the campaign's journal or traces");
    }
    if let Some(file) = traces {
        file.into_inner().unwrap_or_else(|p| p.into_inner()).finish()?;
    }
    let elapsed = clock.elapsed().as_secs_f64();
    for (i, line) in fresh.into_inner().unwrap_or_else(|p| p.into_inner()) {
        rows[i] = Some(line);
    }
    let failed = outcomes.iter().flatten().filter(|o| o.metrics.is_err()).count();
    let mut text = header(&spec, args.wall_time);
    rows.iter().flatten().for_each(|r| text.push_str(r));
    match (&args.output, table_output) {
        (Some(path), Some(table)) => {
            write_table(table, &text, &origin)?;
            origin["threads"] = args.threads.into();
            origin["forked"] = fork.into();
            origin["wallSeconds"] = elapsed.into();
            write_provenance(path, &origin, rules)?;
            if let Some(journal) = journal {
                journal.remove()?;
            }
        }
        _ => print!("{text}"),
    }
    eprintln!(
        "{todo} runs in {elapsed:.2} s on {} threads{} ({:.2} runs/s); {failed} ended in an error (in the table)",
        args.threads,
        if fork { ", forked from shared prefixes" } else { "" },
        todo as f64 / elapsed.max(1e-9)
    );
    Ok(())
}
