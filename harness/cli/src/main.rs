//! `harness`: the command line of the master algorithm. It parses arguments and prints; the
//! work is in the `harness` library (and the report's measures in `experiments`).

mod campaign;
mod crosscheck;
mod design;
mod plan;
mod supervise;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use harness::execution::{Method, Settings, Simulation};
use harness::loading::{self, ModelInfo, VarType};
use harness::manipulator::Scenario;
use harness::observer::{CsvObserver, MemoryObserver, Observer, Observers, Unprefixed, Writing};
use harness::studies::crosscheck::{InputTable, RefOpt};
use harness::system::{ParameterValue, System};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

/// A count of at least one (threads, starts, repeats): zero would do nothing, or say something
/// wrong about why.
fn count() -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(1..)
}

#[derive(Parser)]
#[command(name = "harness", version, about = "Couple FMI 2.0 / 3.0 co-simulation FMUs: run SSP systems on integer ticks, inject faults")]
struct Cli {
    /// Log filter for stderr, as RUST_LOG: a level (error, warn, info, debug) or target=level
    /// pairs; an FMU's messages have the target fmu::<instance>, e.g. --log warn,fmu::joint1=info
    #[arg(long, global = true)]
    log: Option<String>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Algorithm {
    /// Every component reads the outputs of the previous communication point (libcosim, fmpy).
    Jacobi,
    /// Components step in connection order, reading the fresh outputs of those before them.
    GaussSeidel,
}

/// How `--isolate` gives FMUs worker processes.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Isolate {
    /// A worker for each FMU.
    Each,
    /// The FMUs dealt in turn to one fewer workers than the machine has cores (at least one):
    /// each worker steps its FMUs in one round trip.
    Group,
}

impl Isolate {
    /// The workers isolated components share (`None`: one each).
    fn shared_workers(self) -> Option<usize> {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        (self == Isolate::Group).then_some(cores.saturating_sub(1).max(1))
    }
}

/// Where the CSV's rows are formatted (`harness::observer::Writing`).
#[derive(Clone, Copy, ValueEnum)]
enum Writer {
    /// On a thread of its own if the process may use more than one core, else as stepping goes.
    Auto,
    /// On a thread of its own: stepping only copies each row's numbers.
    Thread,
    /// In the stepping thread, as each row comes (e.g. many runs side by side on every core).
    Inline,
}

impl From<Writer> for Writing {
    fn from(w: Writer) -> Writing {
        match w {
            Writer::Auto => Writing::Auto,
            Writer::Thread => Writing::Thread,
            Writer::Inline => Writing::Inline,
        }
    }
}

impl From<Algorithm> for Method {
    fn from(a: Algorithm) -> Method {
        match a {
            Algorithm::Jacobi => Method::Jacobi,
            Algorithm::GaussSeidel => Method::GaussSeidel,
        }
    }
}

/// How far the harness trusts what it is given.
#[derive(clap::Args, Clone)]
struct Trust {
    /// Let a system's component and parameter-file sources point outside its folder or archive
    #[arg(long)]
    allow_outside_sources: bool,
    /// Cap on what one FMU or SSP archive may unpack to [bytes]
    #[arg(long, default_value_t = harness::loading::archive::DEFAULT_MAX_UNPACKED)]
    max_unpacked_size: u64,
}

impl Trust {
    fn read_options(&self) -> harness::system::ReadOptions {
        harness::system::ReadOptions { allow_outside_sources: self.allow_outside_sources, max_unpacked: self.max_unpacked_size }
    }
}

#[derive(clap::Args)]
struct RunArgs {
    /// An SSP archive (.ssp), an SSD file (.ssd) with its folder, or a single FMU (.fmu)
    system: PathBuf,
    #[command(flatten)]
    trust: Trust,
    /// Start time [s] (default: the system's, or 0)
    #[arg(long, allow_hyphen_values = true)]
    start_time: Option<f64>,
    /// Stop time [s] (default: the system's DefaultExperiment, the scenario's end, or 1)
    #[arg(long, allow_hyphen_values = true)]
    stop_time: Option<f64>,
    /// Communication step [s] (default: the system's, the smallest FMU default, or 0.001)
    #[arg(long, allow_hyphen_values = true)]
    step_size: Option<f64>,
    /// Coupling (default: what the system's harness annotation says, else jacobi)
    #[arg(long, value_enum)]
    algorithm: Option<Algorithm>,
    /// Refuse runs of more communication steps than this
    #[arg(long, default_value_t = harness::execution::DEFAULT_MAX_TICKS)]
    max_steps: u64,
    /// When stderr is not a terminal, a progress line every this many seconds of wall time
    #[arg(long, default_value_t = 10.0)]
    progress_every: f64,
    /// Fault-injection scenario (libcosim's JSON format)
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Input signals in the cross-check rules' CSV (`<Model>_in.csv`): time, then one column per
    /// input (bare names for a single FMU), Real inputs interpolated linearly, others held
    #[arg(long)]
    input: Option<PathBuf>,
    /// A cross-check options file (`<Model>_ref.opt`): its StartTime, StopTime, StepSize and
    /// RelTol, where the options above do not give them
    #[arg(long)]
    ref_opt: Option<PathBuf>,
    /// The relative tolerance given to the FMUs' integrators (FMI toleranceDefined; default:
    /// the --ref-opt RelTol, else none)
    #[arg(long)]
    rtol: Option<f64>,
    /// Write results here (CSV, fmi-cross-check layout). Written beside it as FILE.partial and
    /// renamed when the run ends; a character device (/dev/null) is written to directly; a
    /// folder, FIFO, socket, symbolic link or one of the run's inputs is refused
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Let --output be a symbolic link: the file it points to is replaced
    #[arg(long)]
    force: bool,
    /// Where --output's rows are formatted and written, with --no-supervisor
    #[arg(long, value_enum, default_value_t = Writer::Auto)]
    writer: Writer,
    /// Run in one process. By default, while any FMU runs in process, the rows go through
    /// shared memory to a supervising process that writes them, so that an FMU that crashes,
    /// calls exit() or hangs costs no row and is named with its call and time
    #[arg(long)]
    no_supervisor: bool,
    /// Variables to record, as instance.variable, or bare for a single FMU (default: every
    /// output)
    #[arg(long, value_delimiter = ',')]
    observe: Option<Vec<String>>,
    /// Print a timeline of every change of these discrete variables (enumerations, Booleans,
    /// integers; outputs or inputs), checked at every step, and a one-line summary (default: the
    /// system's harness annotation `events`)
    #[arg(long, value_delimiter = ',')]
    events: Option<Vec<String>>,
    /// Also draw the recorded variables (or those of --plot-vars) into this PNG
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Variables to plot (default: the recorded ones, at most 6)
    #[arg(long, value_delimiter = ',')]
    plot_vars: Option<Vec<String>>,
    /// Multi-rate: instance=N steps that instance every N communication steps
    #[arg(long, value_parser = parse_rate)]
    rate: Vec<(String, u32)>,
    /// Set a parameter or start value before initialization: instance.variable=value (a single
    /// FMU's variable=value too), read by the variable's type (a number, true/false, an
    /// enumeration item's name, a string, hex bytes for a Binary)
    #[arg(long = "set", value_parser = parse_assignment)]
    set: Vec<(String, String, String)>,
    /// Record every n-th communication point, and the last (an output only the observer reads
    /// is then read at those points only)
    #[arg(long, default_value_t = 1)]
    output_every: u64,
    /// Let NaN and infinite outputs through into the results (else the run stops, naming the
    /// instance, output and time)
    #[arg(long)]
    allow_non_finite: bool,
    /// Run the FMUs in worker processes: a crash, an exit() or a hang becomes an error message
    /// and the other FMUs go on. --isolate (=each) gives each FMU a worker; --isolate=group
    /// deals them to one fewer workers than cores, cheaper per step (the SSD annotation
    /// isolate="true" picks components)
    #[arg(long, value_enum, num_args = 0..=1, require_equals = true, default_missing_value = "each")]
    isolate: Option<Isolate>,
    /// With --isolate=group: this many workers (default: one fewer than the cores)
    #[arg(long, requires = "isolate")]
    workers: Option<usize>,
    /// Kill an isolated FMU whose call does not return within this many seconds, and end the
    /// run with an error (implies --isolate)
    #[arg(long)]
    call_timeout: Option<f64>,
    /// Do not print the FMUs' log messages below warnings
    #[arg(long)]
    quiet: bool,
    /// Print the wall time of the run (initialization and stepping) per FMU-step
    #[arg(long)]
    timing: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum CostKind {
    /// EQ 22: ∫(θ_ref − θ)² + ∫q1² over the window; --columns REFERENCE,ANGLE,MODE
    Eq22,
    /// EQ 24: Σ ∫q_i² over the window; --columns Q1,Q2,...
    Eq24,
}

#[derive(clap::Args)]
struct TuneArgs {
    /// An SSP archive (.ssp) or SSD file (.ssd)
    system: PathBuf,
    /// A tuned parameter: instance.variable=start:lower:upper (repeat)
    #[arg(long = "param", required = true, value_parser = harness::studies::tune::Parameter::parse)]
    params: Vec<harness::studies::tune::Parameter>,
    #[arg(long, value_enum)]
    cost: CostKind,
    /// The recorded variables the cost reads (see --cost)
    #[arg(long, value_delimiter = ',', required = true)]
    columns: Vec<String>,
    /// Cost window t0,tf [s]
    #[arg(long, value_delimiter = ',', num_args = 2, default_values_t = [2.0, 4.0], allow_hyphen_values = true)]
    window: Vec<f64>,
    #[arg(long, allow_hyphen_values = true)]
    stop_time: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    step_size: Option<f64>,
    /// Coupling (default: what the system's harness annotation says, else gauss-seidel)
    #[arg(long, value_enum)]
    algorithm: Option<Algorithm>,
    #[command(flatten)]
    trust: Trust,
    /// Set a parameter before every run: instance.variable=value
    #[arg(long = "set", value_parser = parse_assignment)]
    set: Vec<(String, String, String)>,
    /// Upper bound on the number of runs
    #[arg(long, default_value_t = 200, value_parser = count())]
    max_evaluations: usize,
    /// An equality constraint on each run: instance.variable@time=target[~tolerance] (repeat);
    /// met by an augmented Lagrangian (Example 3's joint angles: plant.theta_1@4=1)
    #[arg(long = "constraint", value_parser = harness::studies::tune::Constraint::parse)]
    constraints: Vec<harness::studies::tune::Constraint>,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a system (or one FMU) and record the results
    Run(RunArgs),
    /// Show an FMU's variables, enumerations and capabilities (reads only its description)
    Inspect { fmu: PathBuf },
    /// Choose parameters by minimising a cost over repeated runs (instances reset, not reloaded)
    Tune(TuneArgs),
    /// Optimal fault-tolerant design of a redundant planar arm (EQ 1-2, Table 1): link lengths
    /// and nominal angles for the largest workspace under locked joints
    Design(design::DesignArgs),
    /// Time a joint-space path under torque limits (Path Planning): time-optimal or time +
    /// effort, a replan after a limit drops, a new path around a locked joint (JSON in and out)
    Plan(plan::PlanArgs),
    /// Run a fault campaign: every fault the FMUs declare (or the listed ones) at each time and
    /// seed, one row of metrics per run, in parallel
    Campaign(campaign::CampaignArgs),
    /// Run a system (or one FMU) in every master at hand (the harness, libcosim, ecos, fmpy),
    /// infer how their results align, compare every signal, and write a report
    Crosscheck(crosscheck::CrosscheckArgs),
    /// Write a system (or one FMU) as an SSP 1.0 archive that other masters can run
    ExportSsp {
        system: PathBuf,
        out: PathBuf,
        #[command(flatten)]
        trust: Trust,
        /// Stop time to write into the DefaultExperiment
        #[arg(long, allow_hyphen_values = true)]
        stop_time: Option<f64>,
        /// Communication step to write into the harness annotation
        #[arg(long, allow_hyphen_values = true)]
        step_size: Option<f64>,
        /// For a system that needs Gauss-Seidel: find the largest stable Jacobi step over
        /// this many seconds of the run (0: do not look) and record it as `jacobiStepSize`
        #[arg(long, default_value_t = 2.0)]
        jacobi_horizon: f64,
    },
}

/// `--set instance.variable=value`: an override of that component's value for this run.
fn apply_sets(system: &mut System, sets: &[(String, String, String)]) -> Result<()> {
    for (instance, variable, value) in sets {
        let target = if instance.is_empty() { variable.clone() } else { format!("{instance}.{variable}") };
        let (instance, variable) = match system.single_fmu() {
            // A single FMU's names may be bare, and bare names may hold dots.
            Some(c) => (c.name.clone(), target.strip_prefix(&format!("{}.", c.name)).unwrap_or(&target).to_string()),
            None if instance.is_empty() => bail!("--set {target}: expected instance.variable=value"),
            None => (instance.clone(), variable.clone()),
        };
        let names: Vec<&str> = system.components.iter().map(|c| c.name.as_str()).collect();
        let known = names.join(", ");
        let c = system.components.iter_mut().find(|c| c.name == instance).with_context(|| {
            format!("--set {instance}.{variable}: no instance \"{instance}\" (instances: {known}); expected instance.variable=value")
        })?;
        c.overrides.push((variable, ParameterValue::parse_cli(value)));
    }
    Ok(())
}

fn parse_rate(s: &str) -> Result<(String, u32), String> {
    let (name, n) = s.split_once('=').ok_or("expected instance=N")?;
    let n: u32 = n.parse().map_err(|_| format!("{n} is not a positive integer"))?;
    if n == 0 {
        return Err("the rate must be at least 1".into());
    }
    Ok((name.to_string(), n))
}

/// `instance.variable=value`, or `variable=value` (a single FMU's bare name: instance "").
fn parse_assignment(s: &str) -> Result<(String, String, String), String> {
    let (target, value) = s.split_once('=').ok_or("expected instance.variable=value")?;
    let (instance, variable) = target.split_once('.').unwrap_or(("", target));
    Ok((instance.to_string(), variable.to_string(), value.to_string()))
}

/// A name as the harness resolves it (`instance.variable`): a single FMU's bare names get its
/// instance's prefix.
fn qualified(system: &System, name: &str) -> String {
    match system.single_fmu() {
        Some(c) if !name.starts_with(&format!("{}.", c.name)) => format!("{}.{name}", c.name),
        _ => name.to_string(),
    }
}

fn load_system(path: &Path, trust: &Trust) -> Result<System> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("fmu") => Ok(System::single(path)),
        Some("ssp") | Some("ssd") => Ok(System::read_with(path, &trust.read_options())?),
        _ => bail!("{}: expected an .ssp, .ssd or .fmu file", path.display()),
    }
}

/// Where `run`'s rows go: written here, or sent to the supervisor.
// One of them a run, held on the stack: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
enum Rows {
    Here(CsvObserver),
    Shared(harness::supervised::RowSender),
}

/// A library message with the settings it names as this command line's flags.
pub(crate) fn in_flags(message: &str) -> String {
    harness::error::in_terms(message, &harness::error::SETTINGS_AND_FLAGS)
}

/// An exit status a command ends with, its messages already printed.
#[derive(Debug)]
struct ExitStatus(u8);

impl std::fmt::Display for ExitStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "exit status {}", self.0)
    }
}

impl std::error::Error for ExitStatus {}

/// What the atexit handler needs to report an FMU that ends the process with exit().
struct ExitWatch {
    control: harness::execution::Control,
    start: f64,
    step: f64,
    partial: Option<PathBuf>,
}

static EXIT_WATCH: std::sync::Mutex<Option<ExitWatch>> = std::sync::Mutex::new(None);

extern "C" fn on_exit() {
    // Only while a run is going on (the watch is taken away when it ends).
    let Ok(guard) = EXIT_WATCH.try_lock() else { return };
    if let Some(w) = guard.as_ref() {
        let t = w.start + w.step * w.control.tick.load(std::sync::atomic::Ordering::Relaxed) as f64;
        let kept = w.partial.as_ref().map(|p| format!("; results up to then are in {}", p.display())).unwrap_or_default();
        eprintln!("error: an FMU ended the process with exit() during the step from t = {t} s{kept}");
        // SAFETY: _exit ends the process at once, which is what an exit already under way does.
        unsafe { libc::_exit(70) };
    }
}

/// The first SIGINT, SIGTERM or SIGHUP stops the run at the next step boundary, its results
/// kept; an FMU call that never returns (a hung in-process FMU) never reaches one, so a second
/// signal ends the process at once: a message, then exit status 128 + signal. The rows flushed
/// so far stay in the `.partial` file (`--isolate` or `--call-timeout` end such a run with
/// every row kept).
fn second_signal_ends_at_once(signal: i32, partial: Option<&Path>) -> Result<()> {
    use std::sync::atomic::{AtomicBool, Ordering};
    let kept = partial.map(|p| format!("; the rows written so far are in {}", p.display())).unwrap_or_default();
    // Made now: the handler only writes these bytes (write(2) and _exit are async-signal-safe).
    let message: &'static [u8] =
        format!("error: a second signal while an FMU call has not returned: the run ends at once{kept} (--isolate or --call-timeout keep every row)\n")
            .into_bytes()
            .leak();
    let armed = std::sync::Arc::new(AtomicBool::new(false));
    let action = move || {
        if armed.swap(true, Ordering::SeqCst) {
            // SAFETY: write(2) on stderr from bytes that live for ever, then _exit: both
            // async-signal-safe, neither touches the interrupted thread's state.
            unsafe {
                libc::write(2, message.as_ptr().cast(), message.len());
                libc::_exit(128 + signal);
            }
        }
    };
    // SAFETY: the action above is async-signal-safe (an atomic swap, write, _exit).
    unsafe { signal_hook::low_level::register(signal, action) }?;
    Ok(())
}

fn run(args: RunArgs) -> Result<()> {
    let setup_clock = std::time::Instant::now();
    let mut system = load_system(&args.system, &args.trust)?;
    apply_sets(&mut system, &args.set)?;
    let mut scenario = args.scenario.as_deref().map(Scenario::read).transpose()?;
    let mut settings = Settings::for_system(&system)?;
    let ref_opt = args.ref_opt.as_deref().map(RefOpt::read).transpose()?;
    let scenario_end = scenario.as_ref().and_then(|s| s.end).filter(|_| system.stop_time.is_none());
    // The command line first, then the options file, then the system and its FMUs.
    settings.stop_time = args.stop_time.or(ref_opt.as_ref().map(|o| o.stop_time)).or(scenario_end).unwrap_or(settings.stop_time);
    settings.start_time = args.start_time.or(ref_opt.as_ref().map(|o| o.start_time)).unwrap_or(settings.start_time);
    // StepSize 0 is a variable-step solver's: a co-simulation keeps its own step.
    let ref_step = ref_opt.as_ref().map(|o| o.step_size).filter(|h| *h > 0.0);
    settings.step_size = args.step_size.or(ref_step).unwrap_or(settings.step_size);
    settings.tolerance = args.rtol.or(ref_opt.as_ref().map(|o| o.rel_tol));
    if let Some(t) = settings.tolerance.filter(|t| !(*t > 0.0 && t.is_finite())) {
        bail!("--rtol {t}: a relative tolerance must be positive");
    }
    if let Some(path) = &args.input {
        let ticks = ((settings.stop_time - settings.start_time) / settings.step_size).round().max(0.0) as u64;
        let inputs = InputTable::read(path)?.apply(&mut system, settings.start_time, settings.step_size, ticks)?;
        scenario = Some(match scenario {
            Some(s) => s.merged(inputs),
            None => inputs,
        });
    }
    if let Some(a) = args.algorithm {
        settings.method = a.into();
    }
    settings.rates = args.rate.clone();
    settings.output_every = args.output_every;
    settings.allow_non_finite = args.allow_non_finite;
    settings.isolate = args.isolate.is_some();
    settings.shared_workers = args.isolate.and_then(Isolate::shared_workers).map(|n| args.workers.unwrap_or(n).max(1));
    if args.workers.is_some() && settings.shared_workers.is_none() {
        bail!("--workers N shares N workers among the FMUs: it goes with --isolate=group");
    }
    settings.call_timeout = args.call_timeout;
    settings.max_ticks = args.max_steps;
    settings.max_unpacked_size = args.trust.max_unpacked_size;
    // Every file the run reads: no output may be one of them (harness::output).
    let mut inputs: Vec<&Path> = vec![&args.system];
    inputs.extend(args.scenario.as_deref());
    inputs.extend(args.input.as_deref());
    inputs.extend(args.ref_opt.as_deref());
    inputs.extend(system.components.iter().map(|c| c.path.as_path()));
    let rules = harness::output::Rules { inputs: &inputs, follow_links: args.force };
    for out in args.output.iter().chain(&args.plot) {
        harness::output::Output::check(out, rules)?;
    }
    if args.output.is_none() && args.plot.is_none() {
        log::warn!(target: "harness", "no --output: the results are not written anywhere (add --output FILE.csv)");
    }
    // Forked before any FMU is loaded (supervise.rs): the rows are written by the supervisor.
    let supervised = !args.no_supervisor && system.components.iter().any(|c| settings.in_process(c));
    let mut rows: Option<Rows> = None;
    if supervised {
        let output = args.output.as_deref().map(|path| harness::output::Output::create(path, rules)).transpose()?;
        match supervise::fork(output)? {
            supervise::Role::Done(0) => return Ok(()),
            supervise::Role::Done(code) => return Err(ExitStatus(code).into()),
            supervise::Role::Run(sender) => rows = sender.map(Rows::Shared),
        }
    }
    let observe: Option<Vec<String>> = args.observe.as_ref().map(|names| names.iter().map(|n| qualified(&system, n)).collect());
    let mut simulation = Simulation::new(&system, &settings, observe.as_deref(), scenario.as_ref())?;
    let events: Vec<String> = args.events.as_deref().unwrap_or(&system.events).iter().map(|n| qualified(&system, n)).collect();
    simulation.watch_events(&events)?;

    if !supervised {
        if let Some(path) = args.output.as_deref() {
            rows = Some(Rows::Here(CsvObserver::create(harness::output::Output::create(path, rules)?, args.writer.into())?));
        }
    }
    let control = simulation.control();
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM, signal_hook::consts::SIGHUP] {
        if let Some(Rows::Here(csv)) = &rows {
            // The supervisor ends a hung run on its second signal; alone, the process does.
            second_signal_ends_at_once(signal, Some(csv.partial_path()))?;
        } else if !supervised {
            second_signal_ends_at_once(signal, None)?;
        }
        signal_hook::flag::register_usize(signal, control.stop.clone(), signal as usize)?;
    }
    if !supervised {
        *EXIT_WATCH.lock().unwrap_or_else(|e| e.into_inner()) = Some(ExitWatch {
            control: control.clone(),
            start: settings.start_time,
            step: settings.step_size,
            partial: match &rows {
                Some(Rows::Here(csv)) => Some(csv.partial_path().to_path_buf()),
                _ => None,
            },
        });
        // SAFETY: registering a handler with no arguments; it only reads a mutex-guarded value.
        unsafe { libc::atexit(on_exit) };
    }

    let mut memory = MemoryObserver::default();
    let mut observers: Vec<&mut dyn Observer> = Vec::new();
    match rows.as_mut() {
        Some(Rows::Here(csv)) => observers.push(csv),
        Some(Rows::Shared(sender)) => observers.push(sender),
        None => {}
    }
    if args.plot.is_some() {
        observers.push(&mut memory);
    }
    // A single FMU's columns are bare, as the cross-check rules and fmpy write them.
    let prefix = system.single_fmu().map(|c| format!("{}.", c.name)).unwrap_or_default();
    let mut all = Unprefixed { prefix: prefix.clone(), inner: Observers(observers) };
    let ticks = simulation.ticks();
    let bar = (std::io::stderr().is_terminal() && ticks >= 10_000).then(|| {
        let bar = indicatif::ProgressBar::new(ticks);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {msg}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let clock = std::time::Instant::now();
    let loading = setup_clock.elapsed();
    let mut last_line = clock;
    let (start, step) = (settings.start_time, settings.step_size);
    let result = simulation.run(&mut all, |done, total| {
        let t = start + done as f64 * step;
        let wall = clock.elapsed().as_secs_f64();
        let rate = (t - start) / wall.max(1e-9);
        match &bar {
            Some(bar) => {
                bar.set_position(done);
                bar.set_message(format!("t = {t:.3} s, {rate:.0}x real time"));
            }
            None if last_line.elapsed().as_secs_f64() >= args.progress_every => {
                last_line = std::time::Instant::now();
                log::info!(target: "harness", "t = {t:.3} s of {:.3} s ({:.0} %), {rate:.0}x real time", start + total as f64 * step, 100.0 * done as f64 / total as f64);
            }
            None => {}
        }
    });
    let elapsed = clock.elapsed();
    EXIT_WATCH.lock().unwrap_or_else(|e| e.into_inner()).take();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    drop(all);
    if let Some(log) = simulation.events() {
        print_timeline(log);
    }
    // A supervisor gives the file its name once this process has ended.
    let committed = match rows.as_mut() {
        Some(Rows::Here(csv)) => csv.commit(),
        _ => Ok(()),
    };
    let ended = match result {
        Ok(ended) => ended,
        Err(e) => {
            match (&args.output, committed) {
                (Some(path), Ok(())) => eprintln!("results up to the failure are in {}", path.display()),
                (_, Err(c)) => eprintln!("error: {}", in_flags(&c.to_string())),
                _ => {}
            }
            return Err(e.into());
        }
    };
    committed?;
    if let Some((instance, t)) = &ended.requested_by {
        eprintln!("note: instance \"{instance}\" asked to end the simulation at t = {t} s; the run ends there");
    }
    simulation.terminate()?;
    if args.timing {
        // Initialization is set-up, not stepping (issue #23 goal 3): the run reports it apart.
        let stepping = elapsed.saturating_sub(ended.initialization).as_secs_f64();
        let setup = (loading + ended.initialization).as_secs_f64();
        let fmu_steps = ended.tick as f64 * system.components.len() as f64;
        eprintln!(
            "timing: {} steps x {} instances in {stepping:.6} s = {:.4} us per FMU-step",
            ended.tick,
            system.components.len(),
            stepping * 1e6 / fmu_steps.max(1.0)
        );
        eprintln!("timing: reading, loading, instantiating and initializing took {setup:.6} s before the first step");
    }
    if let Some(path) = &args.plot {
        let wanted: Vec<String> = match &args.plot_vars {
            Some(names) => names.iter().map(|n| n.strip_prefix(&prefix).unwrap_or(n).to_string()).collect(),
            None => memory.columns.iter().take(6).cloned().collect(),
        };
        harness::studies::plot::write_png(path, &memory.select(&wanted)?, &system.name)?;
    }
    if let Some(path) = &args.output {
        eprintln!("{} rows to t = {} s written to {}", ended.rows, simulation.time_at(ended.tick), path.display());
        // A supervisor renames the file once this process ended: until then it is the partial.
        let written = if supervised { harness::output::Output::in_progress_of(path) } else { path.clone() };
        let size = std::fs::metadata(written).map(|m| m.len()).unwrap_or(0);
        if ref_opt.is_some() && size > harness::studies::crosscheck::MAX_CSV_BYTES {
            let every = (size as f64 / harness::studies::crosscheck::MAX_CSV_BYTES as f64 * args.output_every as f64).ceil();
            log::warn!(target: "harness", "{}: {size} bytes, over the cross-check rules' 1 MB: record fewer variables (--observe) or thin the rows (--output-every {every})", path.display());
        }
    }
    Ok(())
}

/// The event log as a timeline on stdout, then a summary line: how many events, and where each
/// variable that changed ended.
fn print_timeline(log: &harness::observer::EventLog) {
    let width = log.events.iter().map(|e| e.variable.len()).max().unwrap_or(0);
    for e in &log.events {
        println!("{:9.3} s  {:width$}  {} -> {}", e.time, e.variable, e.from, e.to);
    }
    let changed = |name: &str| log.events.iter().any(|e| e.variable == name);
    let last: Vec<String> =
        log.values().into_iter().filter(|(name, _)| changed(name)).map(|(name, value)| format!("{name} = {value}")).collect();
    println!(
        "summary: {} events; at the end {}",
        log.events.len(),
        if last.is_empty() { "nothing changed".into() } else { last.join(", ") }
    );
}

fn tune(args: TuneArgs) -> Result<()> {
    let mut system = load_system(&args.system, &args.trust)?;
    apply_sets(&mut system, &args.set)?;
    let mut settings = Settings::for_system(&system)?;
    settings.stop_time = args.stop_time.unwrap_or(settings.stop_time);
    settings.step_size = args.step_size.unwrap_or(settings.step_size);
    settings.method =
        args.algorithm.map(Method::from).unwrap_or(if system.algorithm.is_some() { settings.method } else { Method::GaussSeidel });
    let (t0, tf) = (args.window[0], args.window[1]);
    settings.check_times()?;
    // A window outside the run would integrate less than it says (or nothing: a cost of 0).
    if !(t0.is_finite() && tf.is_finite() && t0 < tf && t0 >= settings.start_time && tf <= settings.stop_time) {
        bail!("--window {t0} {tf}: the cost window must be t0 < tf within the run, {} to {} s", settings.start_time, settings.stop_time);
    }
    let cost: Box<dyn harness::studies::tune::Cost> = match args.cost {
        CostKind::Eq22 => {
            let [reference, angle, mode] = &args.columns[..] else { bail!("--cost eq22 needs --columns REFERENCE,ANGLE,MODE") };
            Box::new(experiments::Eq22 {
                reference: reference.clone(),
                angle: angle.clone(),
                mode: mode.clone(),
                alpha: 1.0,
                beta: 1.0,
                t0,
                tf,
            })
        }
        CostKind::Eq24 => Box::new(experiments::Eq24 { modes: args.columns.clone(), t0, tf }),
    };
    let tuned = harness::studies::tune::tune(&system, &settings, &args.params, cost.as_ref(), &args.constraints, args.max_evaluations)?;
    println!("{:<24} {:>14} {:>14}", "parameter", "start", "tuned");
    for (p, v) in args.params.iter().zip(&tuned.values) {
        let at_bound = if (*v - p.lower).abs() <= 1e-6 * (p.upper - p.lower) || (*v - p.upper).abs() <= 1e-6 * (p.upper - p.lower) {
            "  (at its bound)"
        } else {
            ""
        };
        println!("{:<24} {:>14.6} {:>14.6}{at_bound}", format!("{}.{}", p.instance, p.variable), p.start, v);
    }
    for ((c, before), after) in args.constraints.iter().zip(&tuned.start_violations).zip(&tuned.violations) {
        let met = if after.abs() <= c.tolerance { "met" } else { "NOT met" };
        println!(
            "{:<24} {:>14.3e} {:>14.3e}  {met} (tolerance {:e})",
            format!("{}@{}-{}", c.column, c.at, c.target),
            before,
            after,
            c.tolerance
        );
    }
    println!("cost: {:.6e} -> {:.6e} after {} runs", tuned.start_cost, tuned.cost, tuned.evaluations);
    let sets: Vec<String> =
        args.params.iter().zip(&tuned.values).map(|(p, v)| format!("--set {}.{}={v}", p.instance, p.variable)).collect();
    println!("rerun with: {}", sets.join(" "));
    Ok(())
}

fn inspect(path: &Path) -> Result<()> {
    let i: ModelInfo = loading::read_description(path)?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{} (FMI {}.0 co-simulation, model identifier {})", i.model_name, i.fmi_major, i.model_identifier)?;
    writeln!(out, "token: {}", i.token)?;
    writeln!(
        out,
        "capabilities: canHandleVariableCommunicationStepSize={} canGetAndSetFMUstate={} canSerializeFMUstate={}",
        i.can_handle_variable_step, i.can_get_and_set_state, i.can_serialize_state
    )?;
    if let Some(e) = &i.default_experiment {
        writeln!(out, "default experiment: start {:?} stop {:?} step {:?}", e.start_time, e.stop_time, e.step_size)?;
    }
    for e in &i.enumerations {
        writeln!(out, "enumeration {}: {}", e.name, e.listing())?;
    }
    writeln!(
        out,
        "{:<24} {:>5} {:<26} {:<20} {:<11} {:<14} {:<10} description",
        "name", "vr", "type", "causality", "variability", "start", "unit"
    )?;
    for v in &i.variables {
        let enumeration = i.enumeration(v);
        let ty = match (v.ty, enumeration) {
            (VarType::Enumeration, Some(e)) => format!("Enumeration({})", e.name),
            _ => v.type_name.clone(),
        };
        // An enumeration's start shows as its item's name.
        let start = match (enumeration, v.start.as_deref().and_then(|s| s.parse::<i64>().ok())) {
            (Some(e), Some(value)) => e.name_of(value).map(str::to_string).unwrap_or_else(|| value.to_string()),
            _ => v.start.clone().unwrap_or_default(),
        };
        writeln!(
            out,
            "{:<24} {:>5} {:<26} {:<20} {:<11} {:<14} {:<10} {}",
            v.name,
            v.vr,
            ty,
            v.causality.as_str(),
            v.variability.as_str(),
            start,
            v.unit.as_deref().unwrap_or(""),
            v.description.as_deref().unwrap_or("")
        )?;
    }
    Ok(())
}

fn export_ssp(path: &Path, out: &Path, trust: &Trust, stop: Option<f64>, step: Option<f64>, jacobi_horizon: f64) -> Result<()> {
    let mut system = load_system(path, trust)?;
    let mut inputs: Vec<&Path> = vec![path];
    inputs.extend(system.components.iter().map(|c| c.path.as_path()));
    harness::output::Output::check(out, harness::output::Rules { inputs: &inputs, follow_links: false })?;
    let defaults = Settings::for_system(&system)?;
    system.stop_time = Some(stop.or(system.stop_time).unwrap_or(defaults.stop_time));
    system.step_size = Some(step.or(system.step_size).unwrap_or(defaults.step_size));
    // The archive's DefaultExperiment must be one a master can run.
    Settings::for_system(&system)?.check_times().with_context(|| format!("exporting {}", path.display()))?;
    if system.algorithm.as_deref() == Some("gauss-seidel") && jacobi_horizon > 0.0 {
        // Jacobi masters (libcosim, ecos, fmpy) cannot follow the annotation's algorithm: say
        // what step they need.
        let settings = Settings::for_system(&system)?;
        eprintln!(
            "{} needs Gauss-Seidel: halving its step {} s for Jacobi over {jacobi_horizon} s (an unstable trial's FMU errors show)",
            path.display(),
            settings.step_size
        );
        let found = harness::execution::jacobi_step(&system, &settings, jacobi_horizon, 8)
            .with_context(|| format!("looking for a Jacobi step for {}", path.display()))?;
        match &found.unstable {
            Some((above, why)) => eprintln!(
                "warning: {} needs Gauss-Seidel at {} s; under Jacobi (libcosim, ecos, fmpy) it is stable over {jacobi_horizon} s at {} s, not at {above} s ({why}); recorded as jacobiStepSize",
                path.display(),
                settings.step_size,
                found.step
            ),
            None => eprintln!("{}: Jacobi is stable at its step {} s too", path.display(), found.step),
        }
        system.jacobi_step_size = Some(found.step);
    }
    let infos = system.descriptions()?;
    system.write_ssp(out, &infos)?;
    for (binding, item, start) in system.enumerations_peers_drop(&infos) {
        eprintln!(
            "warning: {binding} = {item} is an FMI 2 Enumeration, which libcosim and ecos leave out: they run with its start value {start}"
        );
    }
    eprintln!("{} written ({} components, {} connections)", out.display(), system.components.len(), system.connections.len());
    Ok(())
}

/// stderr logging: FMU messages at info unless `quiet`, the harness's at info; `--log` or
/// RUST_LOG override.
fn init_logging(filter: Option<&str>, quiet: bool) {
    // Quiet: the FMUs' own messages from warnings up; the harness's progress stays.
    let default = if quiet { "info,fmu=warn" } else { "info" };

    let filter = filter.map(str::to_string).or_else(|| std::env::var("RUST_LOG").ok()).unwrap_or_else(|| default.into());
    let _ = env_logger::Builder::new()
        .parse_filters(&filter)
        .format(|buf, record| {
            if record.target().starts_with("fmu::") {
                writeln!(buf, "{}", record.args())
            } else {
                writeln!(buf, "{}: {}", record.level().as_str().to_lowercase(), record.args())
            }
        })
        .try_init();
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let quiet = matches!(&cli.command, Command::Run(args) if args.quiet) || matches!(cli.command, Command::Tune(_));
    init_logging(cli.log.as_deref(), quiet);
    let result = match cli.command {
        Command::Run(args) => run(args),
        Command::Inspect { fmu } => inspect(&fmu),
        Command::Tune(args) => tune(args),
        Command::Design(args) => design::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Campaign(args) => campaign::run(args),
        Command::Crosscheck(args) => crosscheck::run(args),
        Command::ExportSsp { system, out, trust, stop_time, step_size, jacobi_horizon } => {
            export_ssp(&system, &out, &trust, stop_time, step_size, jacobi_horizon)
        }
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // Stopped by a signal: the shell's convention, 128 + the signal's number.
            if let Some(harness::Error::Interrupted { signal, .. }) = e.downcast_ref::<harness::Error>() {
                eprintln!("error: {}", in_flags(&format!("{e:#}")));
                return std::process::ExitCode::from((128 + signal) as u8);
            }
            if let Some(ExitStatus(code)) = e.downcast_ref::<ExitStatus>() {
                return std::process::ExitCode::from(*code);
            }
            // A closed pipe (inspect | head) is not an error worth a message.
            if e.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) {
                return std::process::ExitCode::SUCCESS;
            }
            eprintln!("error: {}", in_flags(&format!("{e:#}")));
            std::process::ExitCode::FAILURE
        }
    }
}
