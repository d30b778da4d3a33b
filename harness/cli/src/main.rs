//! `harness`: the command line of the master algorithm. It parses arguments and prints; the
//! work is in the `harness` library (and the report's measures in `experiments`).

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use harness::execution::{Method, Settings, Simulation};
use harness::loading::{self, ModelInfo, VarType};
use harness::manipulator::Scenario;
use harness::observer::{CsvObserver, MemoryObserver, Observer, Observers};
use harness::system::{ParameterValue, System};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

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

impl From<Algorithm> for Method {
    fn from(a: Algorithm) -> Method {
        match a {
            Algorithm::Jacobi => Method::Jacobi,
            Algorithm::GaussSeidel => Method::GaussSeidel,
        }
    }
}

#[derive(clap::Args)]
struct RunArgs {
    /// An SSP archive (.ssp), an SSD file (.ssd) with its folder, or a single FMU (.fmu)
    system: PathBuf,
    /// Start time [s] (default: the system's, or 0)
    #[arg(long)]
    start_time: Option<f64>,
    /// Stop time [s] (default: the system's DefaultExperiment, the scenario's end, or 1)
    #[arg(long)]
    stop_time: Option<f64>,
    /// Communication step [s] (default: the system's, the smallest FMU default, or 0.001)
    #[arg(long)]
    step_size: Option<f64>,
    #[arg(long, value_enum, default_value = "jacobi")]
    algorithm: Algorithm,
    /// Fault-injection scenario (libcosim's JSON format)
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Write results here (CSV, fmi-cross-check layout)
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Variables to record, as instance.variable (default: every output)
    #[arg(long, value_delimiter = ',')]
    observe: Option<Vec<String>>,
    /// Also draw the recorded variables (or those of --plot-vars) into this PNG
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Variables to plot (default: the recorded ones, at most 6)
    #[arg(long, value_delimiter = ',')]
    plot_vars: Option<Vec<String>>,
    /// Multi-rate: instance=N steps that instance every N communication steps
    #[arg(long, value_parser = parse_rate)]
    rate: Vec<(String, u32)>,
    /// Set a parameter or start value before initialization: instance.variable=value (a
    /// number, true/false, or an enumeration item's name)
    #[arg(long = "set", value_parser = parse_assignment)]
    set: Vec<(String, String, String)>,
    /// Record every n-th communication point
    #[arg(long, default_value_t = 1)]
    output_every: u64,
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
    #[arg(long = "param", required = true, value_parser = harness::tune::Parameter::parse)]
    params: Vec<harness::tune::Parameter>,
    #[arg(long, value_enum)]
    cost: CostKind,
    /// The recorded variables the cost reads (see --cost)
    #[arg(long, value_delimiter = ',', required = true)]
    columns: Vec<String>,
    /// Cost window t0,tf [s]
    #[arg(long, value_delimiter = ',', num_args = 2, default_values_t = [2.0, 4.0])]
    window: Vec<f64>,
    #[arg(long)]
    stop_time: Option<f64>,
    #[arg(long)]
    step_size: Option<f64>,
    #[arg(long, value_enum, default_value = "gauss-seidel")]
    algorithm: Algorithm,
    /// Set a parameter before every run: instance.variable=value
    #[arg(long = "set", value_parser = parse_assignment)]
    set: Vec<(String, String, String)>,
    /// Upper bound on the number of runs
    #[arg(long, default_value_t = 200)]
    max_evaluations: usize,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a system (or one FMU) and record the results
    Run(RunArgs),
    /// Show an FMU's variables, enumerations and capabilities (reads only its description)
    Inspect { fmu: PathBuf },
    /// Choose parameters by minimising a cost over repeated runs (instances reset, not reloaded)
    Tune(TuneArgs),
    /// Write a system (or one FMU) as an SSP 1.0 archive that other masters can run
    ExportSsp {
        system: PathBuf,
        out: PathBuf,
        /// Stop time to write into the DefaultExperiment
        #[arg(long)]
        stop_time: Option<f64>,
        /// Communication step to write into the harness annotation
        #[arg(long)]
        step_size: Option<f64>,
    },
}

/// `--set instance.variable=value`: an extra parameter binding of that component.
fn apply_sets(system: &mut System, sets: &[(String, String, String)]) -> Result<()> {
    for (instance, variable, value) in sets {
        let names: Vec<&str> = system.components.iter().map(|c| c.name.as_str()).collect();
        let known = names.join(", ");
        let c = system
            .components
            .iter_mut()
            .find(|c| c.name == *instance)
            .with_context(|| format!("--set {instance}.{variable}: no instance \"{instance}\" (instances: {known})"))?;
        c.parameters.push((variable.clone(), ParameterValue::parse_cli(value)));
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

fn parse_assignment(s: &str) -> Result<(String, String, String), String> {
    let (target, value) = s.split_once('=').ok_or("expected instance.variable=value")?;
    let (instance, variable) = target.split_once('.').ok_or("expected instance.variable=value")?;
    Ok((instance.to_string(), variable.to_string(), value.to_string()))
}

fn load_system(path: &Path) -> Result<System> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("fmu") => Ok(System::single(path)),
        Some("ssp") | Some("ssd") => Ok(System::read(path)?),
        _ => bail!("{}: expected an .ssp, .ssd or .fmu file", path.display()),
    }
}

fn run(args: RunArgs) -> Result<()> {
    let mut system = load_system(&args.system)?;
    apply_sets(&mut system, &args.set)?;
    let scenario = args.scenario.as_deref().map(Scenario::read).transpose()?;
    let mut settings = Settings::for_system(&system)?;
    let scenario_end = scenario.as_ref().and_then(|s| s.end).filter(|_| system.stop_time.is_none());
    settings.stop_time = args.stop_time.or(scenario_end).unwrap_or(settings.stop_time);
    settings.start_time = args.start_time.unwrap_or(settings.start_time);
    settings.step_size = args.step_size.unwrap_or(settings.step_size);
    settings.method = args.algorithm.into();
    settings.rates = args.rate.clone();
    settings.output_every = args.output_every;
    let mut simulation = Simulation::new(&system, &settings, args.observe.as_deref(), scenario.as_ref())?;

    let mut csv = args.output.as_deref().map(CsvObserver::create).transpose()?;
    let mut memory = MemoryObserver::default();
    let mut observers: Vec<&mut dyn Observer> = Vec::new();
    if let Some(csv) = csv.as_mut() {
        observers.push(csv);
    }
    if args.plot.is_some() {
        observers.push(&mut memory);
    }
    let mut all = Observers(observers);
    let bar = (std::io::stderr().is_terminal() && simulation.ticks() >= 10_000).then(|| indicatif::ProgressBar::new(simulation.ticks()));
    let clock = std::time::Instant::now();
    let result = simulation.run(&mut all, |done, _| {
        if let Some(bar) = &bar {
            bar.set_position(done);
        }
    });
    let elapsed = clock.elapsed().as_secs_f64();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    drop(all);
    if let Err(e) = result {
        if let Some(path) = &args.output {
            eprintln!("results up to the failure are in {}", path.display());
        }
        return Err(e.into());
    }
    simulation.terminate()?;
    if args.timing {
        let fmu_steps = simulation.ticks() as f64 * system.components.len() as f64;
        eprintln!(
            "timing: {} steps x {} instances in {elapsed:.6} s = {:.4} us per FMU-step",
            simulation.ticks(),
            system.components.len(),
            elapsed * 1e6 / fmu_steps.max(1.0)
        );
    }
    if let Some(path) = &args.plot {
        let wanted: Vec<String> = args.plot_vars.clone().unwrap_or_else(|| memory.columns.iter().take(6).cloned().collect());
        harness::plot::write_png(path, &memory.select(&wanted)?, &system.name)?;
    }
    if let Some(path) = &args.output {
        let rows = simulation.ticks() / args.output_every.max(1) + 1;
        eprintln!("{rows} rows to t = {} s written to {}", simulation.time_at(simulation.ticks()), path.display());
    }
    Ok(())
}

fn tune(args: TuneArgs) -> Result<()> {
    let mut system = load_system(&args.system)?;
    apply_sets(&mut system, &args.set)?;
    let mut settings = Settings::for_system(&system)?;
    settings.stop_time = args.stop_time.unwrap_or(settings.stop_time);
    settings.step_size = args.step_size.unwrap_or(settings.step_size);
    settings.method = args.algorithm.into();
    let (t0, tf) = (args.window[0], args.window[1]);
    let cost: Box<dyn harness::tune::Cost> = match args.cost {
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
    let tuned = harness::tune::tune(&system, &settings, &args.params, cost.as_ref(), args.max_evaluations)?;
    println!("{:<24} {:>14} {:>14}", "parameter", "start", "tuned");
    for (p, v) in args.params.iter().zip(&tuned.values) {
        println!("{:<24} {:>14.6} {:>14.6}", format!("{}.{}", p.instance, p.variable), p.start, v);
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

fn export_ssp(path: &Path, out: &Path, stop: Option<f64>, step: Option<f64>) -> Result<()> {
    let mut system = load_system(path)?;
    let defaults = Settings::for_system(&system)?;
    system.stop_time = Some(stop.or(system.stop_time).unwrap_or(defaults.stop_time));
    system.step_size = Some(step.or(system.step_size).unwrap_or(defaults.step_size));
    system.write_ssp(out)?;
    eprintln!("{} written ({} components, {} connections)", out.display(), system.components.len(), system.connections.len());
    Ok(())
}

/// stderr logging: FMU messages at info unless `quiet`, the harness's at info; `--log` or
/// RUST_LOG override.
fn init_logging(filter: Option<&str>, quiet: bool) {
    let default = if quiet { "warn" } else { "info" };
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
        Command::ExportSsp { system, out, stop_time, step_size } => export_ssp(&system, &out, stop_time, step_size),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // A closed pipe (inspect | head) is not an error worth a message.
            if e.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) {
                return std::process::ExitCode::SUCCESS;
            }
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
