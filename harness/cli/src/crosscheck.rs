//! `harness crosscheck SYSTEM|FMU --tools harness,libcosim,ecos,fmpy`: the same system in every
//! master at hand, compared signal by signal with the harness's Jacobi run (the peers' coupling).
//!
//! The peers run from their Python packages (`crosscheck_peers.py`, embedded here and written
//! into the report folder) on the SSP the harness exports. What differs by design (a delay,
//! labels one step apart, an extra set/get pass) is inferred from the data as a shift of whole
//! rows within `--max-shift`, and reported. The report: `report.md`, `report.html` (a plot per
//! failing signal), `report.json`. The exit code is non-zero when a tool disagrees or cannot run.

use crate::{apply_sets, load_system, parse_assignment, qualified, Trust};
use anyhow::{bail, Context, Result};
use harness::execution::{Method, Settings, Simulation};
use harness::loading::{Causality, VarType};
use harness::observer::MemoryObserver;
use harness::output::{Output, Rules};
use harness::studies::crosscheck::{compare, html_escape, read_trace, Agreement, Band};
use harness::system::{Descriptions, ParameterValue, System};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::Command;

const PEERS: &str = include_str!("crosscheck_peers.py");

#[derive(clap::Args)]
pub struct CrosscheckArgs {
    /// An SSP archive (.ssp), an SSD file (.ssd) with its folder, or a single FMU (.fmu)
    system: PathBuf,
    #[command(flatten)]
    trust: Trust,
    /// The tools to run: harness and any of libcosim, ecos, fmpy (ecos runs systems, not a
    /// single FMU)
    #[arg(long, value_delimiter = ',', default_value = "harness,libcosim,ecos,fmpy")]
    tools: Vec<String>,
    /// Signals to compare, as instance.variable (default: every Real output, at most 40)
    #[arg(long, value_delimiter = ',')]
    observe: Option<Vec<String>>,
    /// Stop time [s] (default: the system's)
    #[arg(long, allow_hyphen_values = true)]
    stop_time: Option<f64>,
    /// Communication step [s] (default: the system's)
    #[arg(long, allow_hyphen_values = true)]
    step_size: Option<f64>,
    /// Relative band: a signal agrees within atol + rtol x its range in the harness's run
    #[arg(long, default_value_t = 1e-6, allow_hyphen_values = true)]
    rtol: f64,
    /// Absolute band
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    atol: f64,
    /// The largest shift of whole rows the alignment may infer
    #[arg(long, default_value_t = 3)]
    max_shift: u32,
    /// Run the harness's FMUs each in a worker process of its own (a crash or a hang becomes
    /// an error message)
    #[arg(long)]
    isolate: bool,
    /// Kill an FMU of the harness's run whose call does not return within this many seconds
    /// (implies --isolate)
    #[arg(long)]
    call_timeout: Option<f64>,
    /// Kill a peer's run that takes longer than this many seconds (its report says so)
    #[arg(long, default_value_t = 600.0)]
    peer_timeout: f64,
    /// Set a value in every tool's run (instance.variable=value)
    #[arg(long = "set", value_parser = parse_assignment)]
    set: Vec<(String, String, String)>,
    /// Change one value in one tool's run only, to see what a wrong binding there does:
    /// tool:instance.variable=value (a Real)
    #[arg(long = "set-for")]
    set_for: Vec<String>,
    /// The Python that has the peers' packages (default: $HARNESS_PYTHON, ./.venv/bin/python,
    /// python3)
    #[arg(long)]
    python: Option<PathBuf>,
    /// Where the report goes (default: crosscheck-<system name>)
    #[arg(long)]
    report: Option<PathBuf>,
}

#[derive(Serialize)]
struct ToolReport {
    tool: String,
    /// agrees, disagrees, failed, unavailable
    status: String,
    /// The shift most of its signals have (their row i is our row i + shift).
    shift: Option<i64>,
    /// Its first time label minus ours at that shift, in steps (fmpy labels a step's outputs
    /// with its start).
    label_offset: Option<i64>,
    causes: Vec<String>,
    signals: Vec<Agreement>,
    log: String,
}

#[derive(Serialize)]
struct Report {
    system: String,
    /// What the comparison does not show (the system's own algorithm, when it is not Jacobi).
    notes: Vec<String>,
    stop_time: f64,
    step_size: f64,
    band: Band,
    max_shift: i64,
    tools: Vec<ToolReport>,
}

/// A `--set` value as the peers' driver takes it (`name=text`).
fn cli_text(value: &ParameterValue) -> String {
    match value {
        ParameterValue::Real(x) => format!("{x:?}"),
        ParameterValue::Integer(i) => i.to_string(),
        ParameterValue::Boolean(b) => (*b as u8).to_string(),
        ParameterValue::String(s) | ParameterValue::Enumeration(s) | ParameterValue::Cli(s) => s.clone(),
    }
}

fn python(explicit: &Option<PathBuf>) -> PathBuf {
    explicit
        .clone()
        .or_else(|| std::env::var_os("HARNESS_PYTHON").map(PathBuf::from))
        .or_else(|| Some(PathBuf::from(".venv/bin/python")).filter(|p| p.exists()))
        .unwrap_or_else(|| "python3".into())
}

/// Every Real output of every component (non-array), in order, at most 40.
fn default_signals(system: &System, infos: &Descriptions) -> Vec<String> {
    let mut names = Vec::new();
    for c in &system.components {
        let info = infos.of(c);
        let prefix = if system.single_fmu().is_some() { String::new() } else { format!("{}.", c.name) };
        names.extend(
            info.variables
                .iter()
                .filter(|v| v.causality == Causality::Output && matches!(v.ty, VarType::Real | VarType::Float32) && !v.is_array())
                .map(|v| format!("{prefix}{}", v.name)),
        );
    }
    names.truncate(40);
    names
}

/// The harness's own run under Jacobi, recording `signals`.
fn harness_run(system: &System, settings: &Settings, signals: &[String]) -> Result<MemoryObserver> {
    let observe: Vec<String> = signals.iter().map(|n| qualified(system, n)).collect();
    let mut simulation = Simulation::new(system, settings, Some(&observe), None)?;
    let mut record = MemoryObserver::default();
    simulation.run(&mut record, |_, _| {})?;
    simulation.terminate()?;
    record.columns = signals.to_vec();
    Ok(record)
}

/// Why a tool may disagree, from what the harness knows of the system and the tool's log.
fn known_causes(tool: &str, dropped: &[(String, String, String)], log: &str, planted: &[String]) -> Vec<String> {
    let mut causes = Vec::new();
    if matches!(tool, "libcosim" | "ecos") {
        for (binding, item, start) in dropped {
            causes
                .push(format!("{binding} = {item} is an FMI 2 Enumeration, which {tool} leaves out: it runs with the start value {start}"));
        }
    }
    if let Some(line) = log.lines().find(|l| l.contains("[error]") || l.contains("status=error") || l.contains("Error (logStatusError)")) {
        causes.push(format!("{tool} logged an FMU error and went on: {}", line.trim()));
    }
    for p in planted {
        causes.push(format!("--set-for changed {p} in this tool's run only"));
    }
    causes
}

/// The report's folder, and what its files may not be (the system and its FMUs).
struct Folder<'a> {
    dir: &'a Path,
    rules: Rules<'a>,
    /// How long a peer's run may take [s].
    peer_timeout: f64,
}

impl Folder<'_> {
    /// The report's file `name`, written whole (harness::output).
    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> Result<()> {
        Ok(Output::write(&self.dir.join(name), self.rules, bytes)?)
    }

    /// A new file in the folder for a peer's output (removed when dropped).
    fn scratch(&self, tool: &str) -> Result<tempfile::NamedTempFile> {
        let dir = self.dir;
        tempfile::Builder::new()
            .prefix(&format!(".{tool}-output-"))
            .tempfile_in(dir)
            .with_context(|| format!("a file in {}", dir.display()))
    }
}

fn run_peer(
    tool: &str,
    model: &Path,
    settings: &Settings,
    signals: &[String],
    planted: &[String],
    folder: &Folder<'_>,
    python: &Path,
) -> Result<(Option<MemoryObserver>, i32, String)> {
    let dir = folder.dir;
    let script = dir.join("crosscheck_peers.py");
    let names = dir.join(format!("{tool}.names"));
    folder.write(&format!("{tool}.names"), signals.join("\n"))?;
    let csv = dir.join(format!("{tool}.csv"));
    let _ = std::fs::remove_file(&csv);
    // The peer's output goes to a file (a pipe unread while it is waited for could fill), and a
    // run past --peer-timeout is killed.
    let captured = folder.scratch(tool)?;
    let mut child = Command::new(python)
        .arg(&script)
        .args([tool.as_ref(), model.as_os_str(), settings.stop_time.to_string().as_ref(), settings.step_size.to_string().as_ref()])
        .args([names.as_os_str(), csv.as_os_str()])
        .args(planted)
        .stdin(std::process::Stdio::null())
        .stdout(captured.reopen()?)
        .stderr(captured.reopen()?)
        .spawn()
        .with_context(|| format!("running {} for {tool}", python.display()))?;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs_f64(folder.peer_timeout);
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break Some(status);
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let mut log = String::from_utf8_lossy(&std::fs::read(captured.path())?).into_owned();
    let code = match status {
        Some(status) => status.code().unwrap_or(-1),
        None => {
            log.push_str(&format!("\nkilled by the harness: {tool} ran longer than --peer-timeout {} s\n", folder.peer_timeout));
            -1
        }
    };
    folder.write(&format!("{tool}.log"), &log)?;
    let trace = if csv.exists() && status.is_some() { Some(read_trace(&csv)?) } else { None };
    Ok((trace, code, log))
}

/// The shift most signals share, and the tool's first time label against ours at it.
fn alignment(signals: &[Agreement], ours: &MemoryObserver, theirs: &MemoryObserver, step: f64) -> (Option<i64>, Option<i64>) {
    // Only a signal that agrees at some shift says how the tool aligns: the most common one.
    let passing: Vec<i64> = signals.iter().filter(|a| a.pass).map(|a| a.shift).collect();
    let shift = passing.iter().copied().max_by_key(|s| passing.iter().filter(|t| *t == s).count());
    let offset = shift.and_then(|s| {
        let i = (-s).max(0) as usize;
        Some(((theirs.time.get(i)? - ours.time.get((i as i64 + s) as usize)?) / step).round() as i64)
    });
    (shift, offset)
}

pub fn run(args: CrosscheckArgs) -> Result<()> {
    let mut system = load_system(&args.system, &args.trust)?;
    apply_sets(&mut system, &args.set)?;
    let mut settings = Settings::for_system(&system)?;
    settings.stop_time = args.stop_time.unwrap_or(settings.stop_time);
    settings.step_size = args.step_size.unwrap_or(settings.step_size);
    settings.method = Method::Jacobi;
    (settings.isolate, settings.call_timeout) = (args.isolate, args.call_timeout);
    if !(args.peer_timeout > 0.0 && args.peer_timeout.is_finite()) {
        bail!("--peer-timeout {}: seconds, positive and finite", args.peer_timeout);
    }
    // Before the report's folder is made: a run that cannot start writes nothing.
    settings.check_times()?;
    if !(args.rtol >= 0.0 && args.atol >= 0.0 && args.rtol.is_finite() && args.atol.is_finite()) {
        bail!("--rtol {} and --atol {}: the agreement band must be finite and not negative", args.rtol, args.atol);
    }
    // The system's name is the file's word, not ours: only letters, digits, '.', '-' and '_' of
    // it go into the folder's name, so no name climbs out of the working folder ("/../..").
    let safe: String = system.name.chars().map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' }).collect();
    let dir = args.report.clone().unwrap_or_else(|| PathBuf::from(format!("crosscheck-{safe}")));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    // Every file of the report is written whole beside its name and renamed (harness::output),
    // and none is the system or one of its FMUs.
    let mut inputs: Vec<PathBuf> = vec![args.system.clone()];
    inputs.extend(system.components.iter().map(|c| c.path.clone()));
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    let folder = Folder { dir: &dir, rules: Rules { inputs: &inputs, follow_links: false }, peer_timeout: args.peer_timeout };
    folder.write("crosscheck_peers.py", PEERS)?;
    let infos = system.descriptions()?;
    let signals = match &args.observe {
        Some(names) => names.clone(),
        None => default_signals(&system, &infos),
    };
    if signals.is_empty() {
        bail!("{}: no Real output to compare (name some with --observe)", args.system.display());
    }
    for tool in &args.tools {
        if !matches!(tool.as_str(), "harness" | "libcosim" | "ecos" | "fmpy") {
            bail!("--tools: \"{tool}\" is not harness, libcosim, ecos or fmpy");
        }
    }
    let mut planted: Vec<(String, String)> = Vec::new();
    for p in &args.set_for {
        let (tool, assignment) = p.split_once(':').with_context(|| format!("--set-for {p}: expected tool:instance.variable=value"))?;
        planted.push((tool.to_string(), assignment.to_string()));
    }
    // Every tool runs with the --set values: a system's become bindings of the SSP the peers
    // read; a single FMU's go to each peer's run.
    let mut everyone: Vec<String> = Vec::new();
    let model = match system.single_fmu() {
        Some(c) => {
            everyone = c.overrides.iter().map(|(n, v)| format!("{n}={}", cli_text(v))).collect();
            c.path.clone()
        }
        None => {
            let mut exported = System::read_with(&args.system, &args.trust.read_options())?;
            for (c, with_sets) in exported.components.iter_mut().zip(&system.components) {
                for (name, value) in &with_sets.overrides {
                    c.parameters.retain(|(n, _)| n != name);
                    c.parameters.push((name.clone(), value.clone()));
                }
            }
            let ssp = dir.join("system.ssp");
            exported.write_ssp(&ssp, &infos)?;
            ssp
        }
    };
    // Every tool here couples by Jacobi, the harness too, so a system that asks for
    // Gauss-Seidel is compared at what Jacobi gives (and may not run at its own step).
    let mut notes = Vec::new();
    if system.algorithm.as_deref() == Some("gauss-seidel") {
        notes.push(format!(
            "{} asks for Gauss-Seidel; libcosim, ecos and fmpy couple by Jacobi, so every run here, the harness's too, is Jacobi at {} s (export-ssp finds the step Jacobi needs)",
            system.name, settings.step_size
        ));
    }
    // A shift is a count of rows: one of more rows than the run has compares nothing, and the
    // comparison's work grows with it (rows x shifts).
    let rows = ((settings.stop_time - settings.start_time) / settings.step_size).round() as u64 + 1;
    if u64::from(args.max_shift) >= rows {
        bail!(
            "--max-shift {} is not below the run's {rows} rows ({} s to {} s at {} s)",
            args.max_shift,
            settings.start_time,
            settings.stop_time,
            settings.step_size
        );
    }
    let ours = harness_run(&system, &settings, &signals).with_context(|| {
        format!(
            "the harness's Jacobi run at {} s (a system that needs Gauss-Seidel may need a smaller --step-size: see export-ssp)",
            settings.step_size
        )
    })?;
    let band = Band { rtol: args.rtol, atol: args.atol };
    let python = python(&args.python);
    let dropped = system.enumerations_peers_drop(&infos);
    let mut tools = Vec::new();
    for tool in &args.tools {
        if tool == "harness" {
            continue;
        }
        let mine: Vec<String> = planted.iter().filter(|(t, _)| t == tool).map(|(_, a)| a.clone()).collect();
        let given: Vec<String> = everyone.iter().chain(&mine).cloned().collect();
        let report = |status: &str, causes: Vec<String>, log: String| ToolReport {
            tool: tool.clone(),
            status: status.into(),
            shift: None,
            label_offset: None,
            causes,
            signals: vec![],
            log,
        };
        if tool == "ecos" && system.single_fmu().is_some() {
            tools.push(report("skipped", vec!["ecos runs SSP systems; put the FMU in a system to run it there".into()], String::new()));
            continue;
        }
        let (trace, code, log) = run_peer(tool, &model, &settings, &signals, &given, &folder, &python)?;
        let tail = log.lines().rev().take(20).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join("\n");
        let causes = known_causes(tool, &dropped, &log, &mine);
        let Some(theirs) = trace.filter(|_| code == 0 || code == 2) else {
            let status = if code == 3 { "unavailable" } else { "failed" };
            tools.push(report(status, causes, tail));
            continue;
        };
        let signals = compare(&ours, &theirs, band, i64::from(args.max_shift));
        let (shift, label_offset) = alignment(&signals, &ours, &theirs, settings.step_size);
        let agrees = code == 0 && signals.iter().all(|a| a.pass);
        tools.push(ToolReport {
            status: (if agrees { "agrees" } else { "disagrees" }).into(),
            shift,
            label_offset,
            signals,
            ..report("", causes, tail)
        });
    }
    let report = Report {
        system: args.system.display().to_string(),
        notes,
        stop_time: settings.stop_time,
        step_size: settings.step_size,
        band,
        max_shift: i64::from(args.max_shift),
        tools,
    };
    folder.write("report.json", serde_json::to_string_pretty(&report)?)?;
    let plots = plot_failures(&report, &ours, &dir)?;
    folder.write("report.md", markdown(&report))?;
    folder.write("report.html", html(&report, &plots))?;
    let failing: Vec<&str> =
        report.tools.iter().filter(|t| !matches!(t.status.as_str(), "agrees" | "skipped")).map(|t| t.tool.as_str()).collect();
    for t in &report.tools {
        eprintln!("{}: {}{}", t.tool, t.status, t.shift.map(|s| format!(" (shift {s} rows)")).unwrap_or_default());
    }
    eprintln!("report in {}", dir.display());
    if !failing.is_empty() {
        bail!("{} did not agree with the harness (see {})", failing.join(", "), dir.join("report.md").display());
    }
    Ok(())
}

fn plot_failures(report: &Report, ours: &MemoryObserver, dir: &Path) -> Result<Vec<(String, String, PathBuf)>> {
    let mut plots = Vec::new();
    for t in &report.tools {
        let Ok(theirs) = read_trace(&dir.join(format!("{}.csv", t.tool))) else { continue };
        for a in t.signals.iter().filter(|a| !a.pass) {
            let (Some(mine), Some(other)) = (ours.series(&a.signal), theirs.series(&a.signal)) else { continue };
            let path = dir.join(format!("{}-{}.png", t.tool, a.signal.replace(['.', '[', ']', '/'], "_")));
            let series = [("harness", ours.time.as_slice(), mine.as_slice()), (t.tool.as_str(), theirs.time.as_slice(), other.as_slice())];
            harness::studies::plot::write_comparison(&path, &format!("{} in {} and the harness", a.signal, t.tool), &series)?;
            plots.push((t.tool.clone(), a.signal.clone(), path));
        }
    }
    Ok(plots)
}

/// The pass/fail matrix: the tools, then per signal its cell in each tool's column.
fn matrix(report: &Report) -> (Vec<&str>, Vec<(&str, Vec<String>)>) {
    let mut signals: Vec<&str> = Vec::new();
    for a in report.tools.iter().flat_map(|t| &t.signals) {
        if !signals.contains(&a.signal.as_str()) {
            signals.push(&a.signal);
        }
    }
    let rows = signals
        .into_iter()
        .map(|s| {
            let cells = report
                .tools
                .iter()
                .map(|t| match t.signals.iter().find(|a| a.signal == s) {
                    Some(a) if a.pass => format!("pass ({:.1e})", a.error),
                    Some(a) => format!("FAIL ({:.1e})", a.error),
                    None => t.status.clone(),
                })
                .collect();
            (s, cells)
        })
        .collect();
    (report.tools.iter().map(|t| t.tool.as_str()).collect(), rows)
}

/// Each tool's alignment, failing signals, known causes and (when it did not run) log, as
/// Markdown lines.
fn details(t: &ToolReport, max_shift: i64) -> String {
    let mut md = String::new();
    match t.shift {
        Some(s) => {
            md += &format!(
                "Alignment: their row i is our row i + {s}; their time labels are {} steps from ours there.\n",
                t.label_offset.unwrap_or(0)
            );
            let other: Vec<String> =
                t.signals.iter().filter(|a| a.pass && a.shift != s).map(|a| format!("{} ({:+})", a.signal, a.shift)).collect();
            if !other.is_empty() {
                md += &format!("Signals at another shift: {}.\n", other.join(", "));
            }
        }
        None if !t.signals.is_empty() => md += &format!("No shift within {max_shift} rows makes a signal agree.\n"),
        None => {}
    }
    for a in t.signals.iter().filter(|a| !a.pass) {
        let at = a.first_miss.map(|t| format!("{t} s")).unwrap_or("-".into());
        md += &format!("- {} differs by {:.3e} (allowed {:.3e}), first at t = {at}\n", a.signal, a.error, a.allowed);
    }
    if !t.causes.is_empty() && t.status != "agrees" {
        md += "\nKnown causes:\n";
        for c in &t.causes {
            md += &format!("- {c}\n");
        }
    }
    if t.status == "failed" || t.status == "unavailable" {
        md += &format!("\n```\n{}\n```\n", t.log);
    }
    md
}

fn markdown(report: &Report) -> String {
    let mut md = format!(
        "# Cross-check of {}\n\n{} s at {} s under Jacobi; a signal agrees within {:e} + {:e} x its range; shifts of up to {} rows are inferred.\n\n",
        report.system, report.stop_time, report.step_size, report.band.atol, report.band.rtol, report.max_shift
    );
    for n in &report.notes {
        md += &format!("Note: {n}.\n\n");
    }
    let (tools, rows) = matrix(report);
    md += &format!("| signal | {} |\n|---|{}\n", tools.join(" | "), "---|".repeat(tools.len()));
    for (s, cells) in rows {
        md += &format!("| {s} | {} |\n", cells.join(" | "));
    }
    for t in &report.tools {
        md += &format!("\n## {}: {}\n\n{}", t.tool, t.status, details(t, report.max_shift));
    }
    md
}

fn html(report: &Report, plots: &[(String, String, PathBuf)]) -> String {
    let (tools, rows) = matrix(report);
    let mut page = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Cross-check of {0}</title></head><body>\n<h1>Cross-check of {0}</h1>\n<p>{1} s at {2} s under Jacobi; a signal agrees within {3:e} + {4:e} x its range.</p>\n",
        html_escape(&report.system), report.stop_time, report.step_size, report.band.atol, report.band.rtol
    );
    for n in &report.notes {
        page += &format!("<p>Note: {}.</p>\n", html_escape(n));
    }
    page += &format!(
        "<table border=\"1\">\n<tr><th>signal</th>{}</tr>\n",
        tools.iter().map(|t| format!("<th>{}</th>", html_escape(t))).collect::<String>()
    );
    for (s, cells) in rows {
        let cells: String = cells
            .iter()
            .map(|c| format!("<td>{}</td>", if c.starts_with("FAIL") { format!("<b>{}</b>", html_escape(c)) } else { html_escape(c) }))
            .collect();
        page += &format!("<tr><td>{}</td>{cells}</tr>\n", html_escape(s));
    }
    page += "</table>\n";
    for t in &report.tools {
        page += &format!(
            "<h2>{}: {}</h2>\n<pre>{}</pre>\n",
            html_escape(&t.tool),
            html_escape(&t.status),
            html_escape(&details(t, report.max_shift))
        );
        for (_, signal, path) in plots.iter().filter(|(tool, _, _)| *tool == t.tool) {
            let file = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            page += &format!("<h3>{}</h3>\n<img src=\"{}\" alt=\"{}\">\n", html_escape(signal), html_escape(&file), html_escape(signal));
        }
    }
    page + "</body></html>\n"
}
