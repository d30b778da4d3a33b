//! Systems of FMUs: read from SSP 1.0 (an `.ssp` archive, or an `.ssd` file with its folder),
//! built from a single `.fmu`, and written back as SSP so that libcosim, ecos and fmpy can run
//! the very same system.
//!
//! Supported: one flat `System` of `Component`s (FMUs) with `Connectors`, `Connections` with an
//! optional `LinearTransformation`, `ParameterBindings` (inline `ParameterValues` or an `.ssv`
//! source, with `prefix`), `DefaultExperiment`. Harness settings that SSP 1.0 has no place for
//! (communication step, a component's rate) travel in an `Annotation` of type
//! [`ANNOTATION_TYPE`], which other tools ignore.

pub mod xml;

use crate::loading::{self, Causality, VarType};
use crate::units::Unit;
use crate::Error;
use std::path::{Path, PathBuf};
use xml::Element;

pub const ANNOTATION_TYPE: &str = "org.self-repairing-arm.harness";

/// A parameter value from a binding.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    /// Wide enough for every Int64 and UInt64.
    Integer(i128),
    Boolean(bool),
    String(String),
    /// An enumeration item by name (SSP's `ssv:Enumeration`), resolved against the FMU.
    Enumeration(String),
    /// Text as the user typed it on the command line, read by the variable's type: a number,
    /// true/false, an enumeration item, a string, hex bytes.
    Cli(String),
}

impl ParameterValue {
    /// A value as a user types it on the command line (`--set`).
    pub fn parse_cli(raw: &str) -> ParameterValue {
        ParameterValue::Cli(raw.to_string())
    }
}

#[derive(Clone, Debug)]
pub struct Component {
    pub name: String,
    /// The source as written in the file (relative to the SSD's folder).
    pub source: String,
    /// The resolved FMU file.
    pub path: PathBuf,
    pub parameters: Vec<(String, ParameterValue)>,
    /// Units its connectors declare (`<ssc:Real unit="mm"/>`), by connector name.
    pub connector_units: Vec<(String, String)>,
    /// Values the user gives for this run (`--set`), applied after the bindings.
    pub overrides: Vec<(String, ParameterValue)>,
    /// Steps once every `rate` base steps (multi-rate); 1 by default.
    pub rate: u32,
    /// Runs in a worker process of its own (annotation `isolate="true"`).
    pub isolate: bool,
    /// A call that does not return within this long [s] kills its worker (annotation
    /// `callTimeout`; implies isolation).
    pub call_timeout: Option<f64>,
    pub line: usize,
}

impl Component {
    /// An FMU with these parameter bindings and nothing else: one rate, in this process.
    fn of(name: &str, source: &str, path: PathBuf, parameters: &[(&str, ParameterValue)]) -> Component {
        Component {
            name: name.to_string(),
            source: source.to_string(),
            path,
            parameters: parameters.iter().map(|(n, v)| (n.to_string(), v.clone())).collect(),
            connector_units: vec![],
            overrides: vec![],
            rate: 1,
            isolate: false,
            call_timeout: None,
            line: 0,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Connection {
    pub from: (String, String),
    pub to: (String, String),
    /// `to = factor * from + offset` (SSP LinearTransformation).
    pub factor: f64,
    pub offset: f64,
    /// Whether the connection has a LinearTransformation (which numbers of different types
    /// need, even with factor 1 and offset 0).
    pub transformed: bool,
    pub line: usize,
}

/// The model descriptions of a system's FMUs, one per distinct archive ([`System::descriptions`]).
#[derive(Debug)]
pub struct Descriptions(Vec<(PathBuf, loading::ModelInfo)>);

impl Descriptions {
    /// The description of `c`'s FMU (read by [`System::descriptions`] from the same system).
    pub fn of(&self, c: &Component) -> &loading::ModelInfo {
        match self.0.iter().find(|(p, _)| *p == c.path) {
            Some((_, info)) => info,
            None => unreachable!("{} is a component of the system the descriptions were read from", c.name),
        }
    }
}

#[derive(Debug)]
pub struct System {
    pub name: String,
    /// The file it was read from (for messages).
    pub file: PathBuf,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
    /// The coupling the system needs ("jacobi" or "gauss-seidel"), from the harness annotation.
    pub algorithm: Option<String>,
    /// For a system that needs Gauss-Seidel: the largest step at which Jacobi (the coupling of
    /// libcosim, ecos and fmpy) stays stable, found at export (annotation `jacobiStepSize`).
    pub jacobi_step_size: Option<f64>,
    /// Discrete outputs whose changes the run logs as events ("instance.variable"), from the
    /// harness annotation's `events` (comma-separated).
    pub events: Vec<String>,
    /// The SSD's unit definitions (`ssd:Units`), over the FMUs' own.
    pub units: Vec<Unit>,
    /// An unpacked `.ssp` lives here as long as the system.
    _unpacked: Option<tempfile::TempDir>,
}

fn system_error(file: &Path, line: Option<usize>, message: impl Into<String>) -> Error {
    Error::System { file: file.display().to_string(), line, message: message.into() }
}

fn number(file: &Path, e: &Element, attribute: &str) -> Result<Option<f64>, Error> {
    e.attribute(attribute)
        .map(|v| match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(system_error(file, Some(e.line), format!("<{}> {attribute}=\"{v}\" is not a finite number", e.name))),
        })
        .transpose()
}

/// "instance.variable" as its two parts (a builder's argument).
fn split_end(end: &str) -> (String, String) {
    let (a, b) = end.split_once('.').unwrap_or((end, ""));
    (a.to_string(), b.to_string())
}

fn required<'a>(file: &Path, e: &'a Element, attribute: &str) -> Result<&'a str, Error> {
    e.attribute(attribute).ok_or_else(|| system_error(file, Some(e.line), format!("<{}> has no {attribute} attribute", e.name)))
}

/// Parameters of an `ssv:ParameterSet` element (or of the document root of an `.ssv`).
fn parameter_set(file: &Path, set: &Element) -> Result<Vec<(String, ParameterValue)>, Error> {
    let mut out = Vec::new();
    for parameters in set.children_named("Parameters") {
        for p in parameters.children_named("Parameter") {
            let name = required(file, p, "name")?.to_string();
            let typed = p
                .children
                .iter()
                .find(|c| matches!(c.name.as_str(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration"))
                .ok_or_else(|| system_error(file, Some(p.line), format!("parameter \"{name}\" has no value element")))?;
            let raw = required(file, typed, "value")?;
            let bad = || system_error(file, Some(typed.line), format!("parameter \"{name}\": \"{raw}\" is not a valid {}", typed.name));
            let value = match typed.name.as_str() {
                "Real" => ParameterValue::Real(raw.trim().parse().map_err(|_| bad())?),
                "Integer" => ParameterValue::Integer(raw.trim().parse().map_err(|_| bad())?),
                // SSP writes an enumeration's item name; a number is accepted as its value.
                "Enumeration" => match raw.trim().parse() {
                    Ok(v) => ParameterValue::Integer(v),
                    Err(_) => ParameterValue::Enumeration(raw.trim().to_string()),
                },
                "Boolean" => ParameterValue::Boolean(match raw.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(bad()),
                }),
                _ => ParameterValue::String(raw.to_string()),
            };
            out.push((name, value));
        }
    }
    Ok(out)
}

/// A binding as written, with the description the `ssv:Parameter` gets (an item's name).
type Written = (String, ParameterValue, Option<String>);

/// An `ssv:ParameterSet` of these parameters.
fn parameter_set_element(name: &str, parameters: &[Written]) -> Element {
    let mut list = Element::new("ssv:Parameters");
    for (name, value, description) in parameters {
        let typed = match value {
            ParameterValue::Real(r) => Element::new("ssv:Real").with("value", format!("{r:?}")),
            ParameterValue::Integer(i) => Element::new("ssv:Integer").with("value", i),
            ParameterValue::Boolean(b) => Element::new("ssv:Boolean").with("value", b),
            ParameterValue::String(s) | ParameterValue::Cli(s) => Element::new("ssv:String").with("value", s),
            ParameterValue::Enumeration(s) => Element::new("ssv:Enumeration").with("value", s),
        };
        let mut parameter = Element::new("ssv:Parameter").with("name", name);
        if let Some(d) = description {
            parameter = parameter.with("description", d);
        }
        list.push(parameter.containing(typed));
    }
    Element::new("ssv:ParameterSet").with("version", "1.0").with("name", name).containing(list)
}

/// A component's bindings as the harness writes them. An enumeration item becomes the
/// `ssv:Integer` FMI sets it with, its name the description: libcosim aborts on `ssv:Enumeration`
/// and ecos refuses the file (both tested), whereas every reader takes an integer. (Neither of
/// them sets an FMI 2 Enumeration variable at all: they leave such variables out, warn, and run
/// on with the FMU's start value.)
fn written(c: &Component, info: &loading::ModelInfo) -> Vec<Written> {
    c.parameters
        .iter()
        .map(|(name, value)| {
            let value = &typed(info, name, value);
            let item = match value {
                ParameterValue::Enumeration(item) => info
                    .variable(name)
                    .and_then(|v| info.enumeration(v))
                    .and_then(|e| e.value_of(item))
                    .filter(|v| i32::try_from(*v).is_ok())
                    .map(|v| (ParameterValue::Integer(v as i128), item.clone())),
                _ => None,
            };
            match item {
                Some((integer, item)) => (name.clone(), integer, Some(item)),
                // Not an item of the variable's type: written as it is, for the reader to name.
                None => (name.clone(), value.clone(), None),
            }
        })
        .collect()
}

/// A command-line value (`--set`) as the SSP type of its variable reads it; other values as
/// they are (text that does not read is written as it is, for the reader to name).
fn typed(info: &loading::ModelInfo, name: &str, value: &ParameterValue) -> ParameterValue {
    let ParameterValue::Cli(text) = value else { return value.clone() };
    let text = text.trim();
    let Some(ty) = info.variable(name).map(|v| v.ty) else { return value.clone() };
    match ty {
        VarType::Real | VarType::Float32 => text.parse().map(ParameterValue::Real).unwrap_or_else(|_| value.clone()),
        VarType::Boolean => match text {
            "true" | "1" => ParameterValue::Boolean(true),
            "false" | "0" => ParameterValue::Boolean(false),
            _ => value.clone(),
        },
        VarType::Enumeration => text.parse().map(ParameterValue::Integer).unwrap_or_else(|_| ParameterValue::Enumeration(text.into())),
        t if t.is_integer() => text.parse().map(ParameterValue::Integer).unwrap_or_else(|_| value.clone()),
        _ => ParameterValue::String(text.into()),
    }
}

/// The name every written ParameterSet has. ecos applies only the set named at its start-up
/// (`init(parameter_set="parameters")`, tested): one name for all components' sets lets that
/// one name apply them all.
pub const PARAMETER_SET: &str = "parameters";

/// The text of a stand-alone SSP parameter file (`.ssv`).
fn ssv_document(name: &str, parameters: &[Written]) -> String {
    parameter_set_element(name, parameters).with("xmlns:ssv", "http://ssp-standard.org/SSP1/SystemStructureParameterValues").to_document()
}

/// Write a stand-alone SSP parameter file (`.ssv`): a ParameterSet a system's ParameterBinding
/// can name as its source.
pub fn write_ssv(path: &Path, name: &str, parameters: &[(String, ParameterValue)]) -> Result<(), Error> {
    let parameters: Vec<Written> = parameters.iter().map(|(n, v)| (n.clone(), v.clone(), None)).collect();
    std::fs::write(path, ssv_document(name, &parameters)).map_err(Error::io("writing", path))
}

fn harness_settings(e: &Element) -> Option<&Element> {
    e.child("Annotations")?.children_named("Annotation").find(|a| a.attribute("type") == Some(ANNOTATION_TYPE))?.children.first()
}

/// How far a system file is trusted.
#[derive(Clone, Debug)]
pub struct ReadOptions {
    /// Let component and parameter-file sources point outside the SSD's folder (or the SSP
    /// archive): absolute paths, `../`, symbolic links leading out. Off by default: a system
    /// from elsewhere must not load an FMU from anywhere.
    pub allow_outside_sources: bool,
    /// Cap on what an `.ssp` archive unpacks to.
    pub max_unpacked: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions { allow_outside_sources: false, max_unpacked: loading::archive::DEFAULT_MAX_UNPACKED }
    }
}

/// A path without `.` and with each `..` applied to what came before (no file system access).
fn normalized(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other),
        }
    }
    out
}

/// Where a source of the system file resolves, checked to stay inside `base` unless allowed.
fn resolve(base: &Path, source: &str, options: &ReadOptions) -> Result<PathBuf, String> {
    let relative = source.strip_prefix("file:").unwrap_or(source);
    let path = normalized(&base.join(relative));
    if options.allow_outside_sources {
        return Ok(path);
    }
    let root = normalized(base);
    // Lexically inside, and still inside once symbolic links are followed.
    let inside = path.starts_with(&root)
        && match (path.canonicalize(), root.canonicalize()) {
            (Ok(real), Ok(real_root)) => real.starts_with(real_root),
            _ => true,
        };
    if inside {
        Ok(path)
    } else {
        Err(format!(
            "source \"{source}\" resolves to {}, outside the system's folder {} (`allow_outside_sources` allows it)",
            path.display(),
            root.display()
        ))
    }
}

impl System {
    /// Read an `.ssp` archive or an `.ssd` file, sources kept inside its folder.
    pub fn read(path: &Path) -> Result<System, Error> {
        Self::read_with(path, &ReadOptions::default())
    }

    /// Read an `.ssp` archive or an `.ssd` file.
    pub fn read_with(path: &Path, options: &ReadOptions) -> Result<System, Error> {
        let is_archive = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        let (ssd, unpacked) = if is_archive {
            let mut archive = loading::archive::open(path)?;
            let dir = tempfile::Builder::new().prefix("harness-ssp-").tempdir().map_err(Error::io("creating a directory for", path))?;
            loading::archive::unpack(path, &mut archive, dir.path(), options.max_unpacked, |_| true)?;
            let ssd = dir.path().join("SystemStructure.ssd");
            if !ssd.is_file() {
                return Err(system_error(path, None, "the archive has no SystemStructure.ssd"));
            }
            (ssd, Some(dir))
        } else {
            let metadata = std::fs::metadata(path).map_err(Error::io("opening", path))?;
            if !metadata.is_file() {
                return Err(system_error(path, None, "is not a regular file (a directory, a FIFO or a device)"));
            }
            (path.to_path_buf(), None)
        };
        let text = std::fs::read_to_string(&ssd).map_err(Error::io("reading", &ssd))?;
        let mut system = Self::parse_with(&text, path, ssd.parent().unwrap_or(Path::new(".")), options)?;
        system._unpacked = unpacked;
        Ok(system)
    }

    /// Parse SSD text; component sources resolve against `base` and must stay inside it.
    /// `file` names the file in errors.
    pub fn parse(text: &str, file: &Path, base: &Path) -> Result<System, Error> {
        Self::parse_with(text, file, base, &ReadOptions::default())
    }

    /// As [`System::parse`], with `options`.
    pub fn parse_with(text: &str, file: &Path, base: &Path, options: &ReadOptions) -> Result<System, Error> {
        let root = xml::parse(text).map_err(|m| system_error(file, None, m))?;
        if root.name != "SystemStructureDescription" {
            return Err(system_error(file, Some(root.line), format!("root element is <{}>, not <SystemStructureDescription>", root.name)));
        }
        let sys = root.child("System").ok_or_else(|| system_error(file, Some(root.line), "no <System> element"))?;
        let mut components = Vec::new();
        let mut names = std::collections::HashSet::new();
        if let Some(elements) = sys.child("Elements") {
            for e in &elements.children {
                match e.name.as_str() {
                    "Component" => {}
                    "System" => return Err(system_error(file, Some(e.line), "nested systems are not supported")),
                    "SignalDictionaryReference" => continue,
                    other => return Err(system_error(file, Some(e.line), format!("element <{other}> is not supported"))),
                }
                let name = required(file, e, "name")?.to_string();
                if !names.insert(name.clone()) {
                    return Err(system_error(file, Some(e.line), format!("component name \"{name}\" is used twice")));
                }
                if let Some(kind) = e.attribute("type") {
                    if kind != "application/x-fmu-sharedlibrary" {
                        return Err(system_error(
                            file,
                            Some(e.line),
                            format!("component \"{name}\" has type {kind}; only FMUs are supported"),
                        ));
                    }
                }
                let source = required(file, e, "source")?.to_string();
                let path =
                    resolve(base, &source, options).map_err(|m| system_error(file, Some(e.line), format!("component \"{name}\": {m}")))?;
                let mut parameters = Vec::new();
                if let Some(bindings) = e.child("ParameterBindings") {
                    for binding in bindings.children_named("ParameterBinding") {
                        let prefix = binding.attribute("prefix").unwrap_or("");
                        let values = match binding.attribute("source") {
                            Some(ssv) => {
                                let ssv_path = resolve(base, ssv, options)
                                    .map_err(|m| system_error(file, Some(binding.line), format!("parameter file: {m}")))?;
                                let text = std::fs::read_to_string(&ssv_path).map_err(|err| {
                                    system_error(file, Some(binding.line), format!("parameter file {}: {err}", ssv_path.display()))
                                })?;
                                let ssv_root = xml::parse(&text).map_err(|m| system_error(&ssv_path, None, m))?;
                                parameter_set(&ssv_path, &ssv_root)?
                            }
                            None => {
                                let mut values = Vec::new();
                                if let Some(inline) = binding.child("ParameterValues") {
                                    for set in inline.children_named("ParameterSet") {
                                        values.extend(parameter_set(file, set)?);
                                    }
                                }
                                values
                            }
                        };
                        for (n, v) in values {
                            parameters.push((n.strip_prefix(prefix).unwrap_or(&n).to_string(), v));
                        }
                    }
                }
                let settings = harness_settings(e);
                let setting = |key: &str| settings.and_then(|s| s.attribute(key));
                let bad = |key: &str, value: &str, what: &str| {
                    system_error(file, Some(e.line), format!("component \"{name}\": {key} \"{value}\" is not {what}"))
                };
                let rate = match setting("rate") {
                    Some(r) => r.parse().ok().filter(|r| *r >= 1).ok_or_else(|| bad("rate", r, "a positive integer"))?,
                    None => 1,
                };
                let isolate = match setting("isolate") {
                    Some("true") => true,
                    Some("false") | None => false,
                    Some(other) => return Err(bad("isolate", other, "true or false")),
                };
                let call_timeout = match setting("callTimeout") {
                    Some(t) => Some(
                        t.parse::<f64>()
                            .ok()
                            .filter(|t| *t > 0.0 && t.is_finite())
                            .ok_or_else(|| bad("callTimeout", t, "a positive number of seconds"))?,
                    ),
                    None => None,
                };
                let mut connector_units = Vec::new();
                for connector in e.child("Connectors").into_iter().flat_map(|c| c.children_named("Connector")) {
                    let unit = connector.children.iter().find_map(|typed| typed.attribute("unit"));
                    if let (Some(name), Some(unit)) = (connector.attribute("name"), unit) {
                        connector_units.push((name.to_string(), unit.to_string()));
                    }
                }
                components.push(Component {
                    name,
                    source,
                    path,
                    parameters,
                    connector_units,
                    overrides: vec![],
                    rate,
                    isolate,
                    call_timeout,
                    line: e.line,
                });
            }
        }
        let mut connections = Vec::new();
        let mut connected = std::collections::HashSet::new();
        if let Some(list) = sys.child("Connections") {
            for c in list.children_named("Connection") {
                let end = |element: &str, connector: &str| -> Result<(String, String), Error> {
                    let e = c.attribute(element).unwrap_or("");
                    let k = required(file, c, connector)?;
                    if e.is_empty() {
                        return Err(system_error(
                            file,
                            Some(c.line),
                            format!("connection {k}: connectors of the system itself are not supported"),
                        ));
                    }
                    if !names.contains(e) {
                        return Err(system_error(
                            file,
                            Some(c.line),
                            format!("connection names component \"{e}\", which is not in the system"),
                        ));
                    }
                    Ok((e.to_string(), k.to_string()))
                };
                let from = end("startElement", "startConnector")?;
                let to = end("endElement", "endConnector")?;
                let (mut factor, mut offset) = (1.0, 0.0);
                let transformation = c.child("LinearTransformation");
                if let Some(t) = transformation {
                    factor = number(file, t, "factor")?.unwrap_or(1.0);
                    offset = number(file, t, "offset")?.unwrap_or(0.0);
                }
                if !connected.insert(to.clone()) {
                    return Err(system_error(file, Some(c.line), format!("input {}.{} is connected twice", to.0, to.1)));
                }
                connections.push(Connection { from, to, factor, offset, transformed: transformation.is_some(), line: c.line });
            }
        }
        let mut units: Vec<Unit> = Vec::new();
        let mut unit_lines: Vec<usize> = Vec::new();
        for u in root.child("Units").into_iter().flat_map(|list| list.children_named("Unit")) {
            let name = required(file, u, "name")?;
            let base = u.child("BaseUnit").ok_or_else(|| system_error(file, Some(u.line), format!("unit \"{name}\" has no <BaseUnit>")))?;
            let unit = Unit::from_attributes(name, |k| base.attribute(k).map(str::to_string))
                .map_err(|m| system_error(file, Some(base.line), m))?;
            // Exporters repeat a definition; two that disagree would convert by whichever came
            // first.
            match units.iter().position(|d| d.name == unit.name) {
                Some(k) if units[k].same_as(&unit) => continue,
                Some(k) => {
                    return Err(system_error(
                        file,
                        Some(u.line),
                        format!(
                            "unit \"{name}\" is defined as {} here and as {} at line {}: one unit, one definition",
                            unit.definition(),
                            units[k].definition(),
                            unit_lines[k]
                        ),
                    ))
                }
                None => {}
            }
            units.push(unit);
            unit_lines.push(u.line);
        }
        let experiment = root.child("DefaultExperiment");
        let settings = experiment.and_then(harness_settings);
        // Each named at its line: a run would refuse them later without it.
        let start_time = experiment.map(|e| number(file, e, "startTime")).transpose()?.flatten();
        let stop_time = experiment.map(|e| number(file, e, "stopTime")).transpose()?.flatten();
        if let (Some(e), Some(start), Some(stop)) = (experiment, start_time, stop_time) {
            if stop < start {
                return Err(system_error(file, Some(e.line), format!("<{}> stopTime={stop} is before startTime={start}", e.name)));
            }
        }
        let step = |attribute: &str| -> Result<Option<f64>, Error> {
            let Some(s) = settings else { return Ok(None) };
            match number(file, s, attribute)? {
                Some(h) if h <= 0.0 => Err(system_error(file, Some(s.line), format!("<{}> {attribute}={h} must be positive", s.name))),
                h => Ok(h),
            }
        };
        Ok(System {
            name: sys.attribute("name").or(root.attribute("name")).unwrap_or("system").to_string(),
            file: file.to_path_buf(),
            components,
            connections,
            start_time,
            stop_time,
            step_size: step("stepSize")?,
            algorithm: settings.and_then(|s| s.attribute("algorithm")).map(str::to_string),
            jacobi_step_size: step("jacobiStepSize")?,
            events: settings
                .and_then(|s| s.attribute("events"))
                .map(|v| v.split(',').map(|e| e.trim().to_string()).filter(|e| !e.is_empty()).collect())
                .unwrap_or_default(),
            units,
            _unpacked: None,
        })
    }

    /// A system of one FMU, named after its file.
    pub fn single(fmu: &Path) -> System {
        let name = fmu.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "fmu".into());
        let mut system = System { file: fmu.to_path_buf(), ..System::new(&name, Path::new("")) };
        system.components.push(Component::of(&name, &fmu.display().to_string(), fmu.to_path_buf(), &[]));
        system
    }

    /// The component of a system made of one FMU (`harness run X.fmu`), whose names are bare
    /// (`theta`, as the cross-check rules and fmpy's results write them).
    pub fn single_fmu(&self) -> Option<&Component> {
        match self.components.as_slice() {
            [c] if self.connections.is_empty() && c.path == self.file => Some(c),
            _ => None,
        }
    }

    /// A system with no components yet (to be built with [`System::component`] and
    /// [`System::connect`]); `base` is the folder component sources are relative to.
    pub fn new(name: &str, base: &Path) -> System {
        System {
            name: name.to_string(),
            file: base.join(format!("{name}.ssd")),
            components: vec![],
            connections: vec![],
            start_time: None,
            stop_time: None,
            step_size: None,
            algorithm: None,
            jacobi_step_size: None,
            events: Vec::new(),
            units: Vec::new(),
            _unpacked: None,
        }
    }

    /// Add a component; `source` is written as given and resolved against the system's folder.
    pub fn component(mut self, name: &str, source: &str, parameters: &[(&str, ParameterValue)]) -> System {
        let base = self.file.parent().unwrap_or(Path::new(".")).to_path_buf();
        self.components.push(Component::of(name, source, base.join(source), parameters));
        self
    }

    /// Connect `from` ("instance.output") to `to` ("instance.input").
    pub fn connect(mut self, from: &str, to: &str) -> System {
        self.connections.push(Connection {
            from: split_end(from),
            to: split_end(to),
            factor: 1.0,
            offset: 0.0,
            transformed: false,
            line: 0,
        });
        self
    }

    /// Connect with `to = factor * from + offset` (SSP LinearTransformation).
    pub fn connect_linear(mut self, from: &str, to: &str, factor: f64, offset: f64) -> System {
        self.connections.push(Connection { from: split_end(from), to: split_end(to), factor, offset, transformed: true, line: 0 });
        self
    }

    /// The SSD text of this system, component sources as they are. Every component declares
    /// its connectors (the inputs and outputs its FMU has that SSP can type), read from the
    /// FMU's model description.
    pub fn to_ssd(&self) -> Result<String, Error> {
        self.to_ssd_with(&self.descriptions()?)
    }

    /// As [`System::to_ssd`], with the descriptions already read.
    pub fn to_ssd_with(&self, infos: &Descriptions) -> Result<String, Error> {
        let mut root = Element::new("ssd:SystemStructureDescription")
            .with("xmlns:ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon")
            .with("xmlns:ssd", "http://ssp-standard.org/SSP1/SystemStructureDescription")
            .with("xmlns:ssv", "http://ssp-standard.org/SSP1/SystemStructureParameterValues")
            .with("version", "1.0")
            .with("name", &self.name);
        let system = root.push(Element::new("ssd:System").with("name", &self.name));
        let elements = system.push(Element::new("ssd:Elements"));
        // The units the connectors name, defined once for the whole SSD (`ssd:Units`).
        let mut units: Vec<Unit> = Vec::new();
        for c in &self.components {
            let info = infos.of(c);
            let component = elements.push(
                Element::new("ssd:Component")
                    .with("name", &c.name)
                    .with("type", "application/x-fmu-sharedlibrary")
                    .with("source", &c.source),
            );
            let connectors = component.push(Element::new("ssd:Connectors"));
            // SSP 1.0 connector types; FMI 3.0's narrower numbers map to the nearest (arrays
            // and clocks SSP 1.0 cannot type). SSP connectors are optional, and two are left
            // out unless connected: an input (fmpy's simulate_ssp sets every input connector
            // at every step, to 0 when unconnected, overriding the FMU's start value and any
            // binding) and an enumeration (libcosim aborts on `ssc:Enumeration`).
            let connected = |v: &str| self.connections.iter().any(|k| [&k.from, &k.to].iter().any(|(i, n)| *i == c.name && n == v));
            for v in info
                .variables
                .iter()
                .filter(|v| matches!(v.causality, Causality::Input | Causality::Output) && !v.is_array())
                .filter(|v| (v.causality == Causality::Output && v.ty != VarType::Enumeration) || connected(&v.name))
            {
                let ty = match v.ty {
                    VarType::Real | VarType::Float32 => "ssc:Real",
                    VarType::Enumeration => "ssc:Enumeration",
                    VarType::Boolean => "ssc:Boolean",
                    VarType::String => "ssc:String",
                    VarType::Binary => "ssc:Binary",
                    VarType::Other => continue,
                    _ => "ssc:Integer",
                };
                let mut typed = Element::new(ty);
                if let (VarType::Enumeration, Some(name)) = (v.ty, &v.declared_type) {
                    typed = typed.with("name", name);
                }
                let unit = c.connector_units.iter().find(|(n, _)| *n == v.name).map(|(_, u)| u).or(v.unit.as_ref());
                let defined = unit.and_then(|u| self.units.iter().find(|d| d.name == *u).or_else(|| info.unit(u)));
                if let (Some(definition), "ssc:Real") = (defined, ty) {
                    typed = typed.with("unit", &definition.name);
                    if !units.iter().any(|d| d.name == definition.name) {
                        units.push(definition.clone());
                    }
                }
                connectors.push(Element::new("ssd:Connector").with("name", &v.name).with("kind", v.causality.as_str()).containing(typed));
            }
            if !c.parameters.is_empty() {
                let set = parameter_set_element(PARAMETER_SET, &written(c, info));
                component.push(
                    Element::new("ssd:ParameterBindings")
                        .containing(Element::new("ssd:ParameterBinding").containing(Element::new("ssd:ParameterValues").containing(set))),
                );
            }
            if c.rate != 1 || c.isolate || c.call_timeout.is_some() {
                let mut settings = Element::new("Harness");
                if c.rate != 1 {
                    settings = settings.with("rate", c.rate);
                }
                if c.isolate {
                    settings = settings.with("isolate", "true");
                }
                if let Some(t) = c.call_timeout {
                    settings = settings.with("callTimeout", format!("{t:?}"));
                }
                component.push(annotation(settings));
            }
        }
        if !self.connections.is_empty() {
            let list = system.push(Element::new("ssd:Connections"));
            for c in &self.connections {
                let connection = list.push(
                    Element::new("ssd:Connection")
                        .with("startElement", &c.from.0)
                        .with("startConnector", &c.from.1)
                        .with("endElement", &c.to.0)
                        .with("endConnector", &c.to.1),
                );
                if c.transformed {
                    connection.push(
                        Element::new("ssc:LinearTransformation")
                            .with("factor", format!("{:?}", c.factor))
                            .with("offset", format!("{:?}", c.offset)),
                    );
                }
            }
        }
        if !units.is_empty() {
            let list = root.push(Element::new("ssd:Units"));
            for unit in &units {
                let mut base = Element::new("ssc:BaseUnit");
                for (name, exponent) in crate::units::BASE.iter().zip(unit.exponents).filter(|(_, e)| *e != 0) {
                    base = base.with(name, exponent);
                }
                if unit.factor != 1.0 {
                    base = base.with("factor", format!("{:?}", unit.factor));
                }
                if unit.offset != 0.0 {
                    base = base.with("offset", format!("{:?}", unit.offset));
                }
                list.push(Element::new("ssc:Unit").with("name", &unit.name).containing(base));
            }
        }
        let mut experiment = Element::new("ssd:DefaultExperiment");
        if let Some(t) = self.start_time {
            experiment = experiment.with("startTime", format!("{t:?}"));
        }
        if let Some(t) = self.stop_time {
            experiment = experiment.with("stopTime", format!("{t:?}"));
        }
        if self.step_size.is_some() || self.algorithm.is_some() || self.jacobi_step_size.is_some() || !self.events.is_empty() {
            let mut settings = Element::new("Harness");
            if let Some(h) = self.step_size {
                settings = settings.with("stepSize", format!("{h:?}"));
            }
            if let Some(a) = &self.algorithm {
                settings = settings.with("algorithm", a);
            }
            if let Some(h) = self.jacobi_step_size {
                settings = settings.with("jacobiStepSize", format!("{h:?}"));
            }
            if !self.events.is_empty() {
                settings = settings.with("events", self.events.join(","));
            }
            experiment.push(annotation(settings));
        }
        root.push(experiment);
        Ok(root.to_document())
    }

    /// The bindings libcosim and ecos do not apply, as (instance.variable, item, the FMU's
    /// start item): items of FMI 2 Enumeration variables other than their start value (both
    /// leave such variables out, tested; see `written`).
    pub fn enumerations_peers_drop(&self, infos: &Descriptions) -> Vec<(String, String, String)> {
        let mut out = Vec::new();
        for c in &self.components {
            let info = infos.of(c);
            for (name, value) in &c.parameters {
                let (Some(v), 2) = (info.variable(name), info.fmi_major) else { continue };
                let Some(e) = info.enumeration(v) else { continue };
                // Read back, an item the harness wrote is its integer (`written`).
                let item = match value {
                    ParameterValue::Enumeration(item) => item.as_str(),
                    ParameterValue::Integer(i) => i64::try_from(*i).ok().and_then(|i| e.name_of(i)).unwrap_or("?"),
                    _ => continue,
                };
                let start = v.start.as_deref().and_then(|s| s.trim().parse().ok()).and_then(|s| e.name_of(s)).unwrap_or("?");
                if start != item {
                    out.push((format!("{}.{name}", c.name), item.to_string(), start.to_string()));
                }
            }
        }
        out
    }

    /// The model description of each distinct FMU of the system, read from its archive once.
    pub fn descriptions(&self) -> Result<Descriptions, Error> {
        let mut read: Vec<(PathBuf, loading::ModelInfo)> = Vec::new();
        for c in &self.components {
            if !read.iter().any(|(p, _)| *p == c.path) {
                read.push((c.path.clone(), loading::read_description(&c.path)?));
            }
        }
        Ok(Descriptions(read))
    }

    /// The file name a component's FMU gets under `resources/` (shared by instances of one FMU).
    pub fn resource_name(c: &Component) -> String {
        c.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| format!("{}.fmu", c.name))
    }

    /// Write an `.ssp` archive: SystemStructure.ssd plus every FMU under resources/ (sources
    /// become `resources/<file name>`), from the descriptions of [`System::descriptions`].
    pub fn write_ssp(&self, out: &Path, infos: &Descriptions) -> Result<(), Error> {
        use std::io::Write;
        let io = Error::io("writing", out);
        let zip_error = |e: zip::result::ZipError| system_error(out, None, e.to_string());
        let mut packed = self.clone_structure();
        for c in &mut packed.components {
            c.source = format!("resources/{}", Self::resource_name(c));
        }
        let ssd = packed.to_ssd_with(infos)?;
        // Packed into a new file beside `out`, renamed when complete (crate::output), and never
        // onto one of the FMUs it packs.
        let fmus: Vec<&Path> = self.components.iter().map(|c| c.path.as_path()).collect();
        let mut output = crate::output::Output::create(out, crate::output::Rules { inputs: &fmus, follow_links: false })?;
        let mut zip = zip::ZipWriter::new(output.file()?);
        let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("SystemStructure.ssd", options).map_err(zip_error)?;
        zip.write_all(ssd.as_bytes()).map_err(io)?;
        let mut packed_fmus = Vec::new();
        for c in &self.components {
            let name = Self::resource_name(c);
            if packed_fmus.contains(&name) {
                continue;
            }
            let bytes = std::fs::read(&c.path).map_err(Error::io("reading", &c.path))?;
            zip.start_file(format!("resources/{name}"), options).map_err(zip_error)?;
            zip.write_all(&bytes).map_err(Error::io("writing", out))?;
            packed_fmus.push(name);
        }
        // The same values once more, named instance.variable, for masters that take a set for
        // the whole system and ignore the components' bindings (fmpy's simulate_ssp:
        // parameter_set=read_ssv(ssp, resource="resources/parameters.ssv")).
        let mut all: Vec<Written> = Vec::new();
        for c in &self.components {
            all.extend(written(c, infos.of(c)).into_iter().map(|(n, v, d)| (format!("{}.{n}", c.name), v, d)));
        }

        if !all.is_empty() {
            zip.start_file(format!("resources/{PARAMETER_SET}.ssv"), options).map_err(zip_error)?;
            zip.write_all(ssv_document(PARAMETER_SET, &all).as_bytes()).map_err(Error::io("writing", out))?;
        }
        zip.finish().map_err(zip_error)?;
        output.commit()
    }

    /// The system without its unpacked archive (which only the original owns).
    fn clone_structure(&self) -> System {
        System {
            name: self.name.clone(),
            file: self.file.clone(),
            components: self.components.clone(),
            connections: self.connections.clone(),
            start_time: self.start_time,
            stop_time: self.stop_time,
            step_size: self.step_size,
            algorithm: self.algorithm.clone(),
            jacobi_step_size: self.jacobi_step_size,
            events: self.events.clone(),
            units: self.units.clone(),
            _unpacked: None,
        }
    }
}

/// An annotation of the harness's type around `settings`.
fn annotation(settings: Element) -> Element {
    Element::new("ssd:Annotations").containing(Element::new("ssc:Annotation").with("type", ANNOTATION_TYPE).containing(settings))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="s">
  <ssd:System name="loop">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/Gain.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding prefix="a."><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="a.k"><ssv:Real value="2.5"/></ssv:Parameter>
            <ssv:Parameter name="a.n"><ssv:Integer value="3"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
        <ssd:Annotations><ssc:Annotation type="org.self-repairing-arm.harness"><Harness rate="2" isolate="true" callTimeout="2.5"/></ssc:Annotation></ssd:Annotations>
      </ssd:Component>
      <ssd:Component name="b" source="resources/Gain.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
        <ssc:LinearTransformation factor="2" offset="-1"/>
      </ssd:Connection>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2"/>
</ssd:SystemStructureDescription>"#;

    #[test]
    fn components_connections_bindings_and_experiment_are_read() {
        let s = System::parse(SSD, Path::new("s.ssd"), Path::new("/x")).unwrap();
        assert_eq!(s.components.len(), 2);
        let a = &s.components[0];
        assert_eq!(a.path, Path::new("/x/resources/Gain.fmu"));
        assert_eq!(a.parameters, vec![("k".into(), ParameterValue::Real(2.5)), ("n".into(), ParameterValue::Integer(3))]);
        assert_eq!((a.rate, a.isolate, a.call_timeout), (2, true, Some(2.5)));
        assert!(!s.components[1].isolate);
        let c = &s.connections[0];
        assert_eq!((c.factor, c.offset, c.line), (2.0, -1.0, 17));
        assert_eq!((s.start_time, s.stop_time), (Some(0.0), Some(2.0)));
    }

    #[test]
    fn ssv_parameter_files_are_bound_with_their_prefix() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("gains.ssv"),
            r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="g">
                 <ssv:Parameters><ssv:Parameter name="b.k"><ssv:Real value="-3"/></ssv:Parameter>
                 <ssv:Parameter name="b.on"><ssv:Boolean value="true"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#,
        )
        .unwrap();
        let text = SSD.replace(
            r#"<ssd:Component name="b" source="resources/Gain.fmu"/>"#,
            r#"<ssd:Component name="b" source="resources/Gain.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="gains.ssv" prefix="b."/></ssd:ParameterBindings></ssd:Component>"#,
        );
        let s = System::parse(&text, Path::new("s.ssd"), dir.path()).unwrap();
        assert_eq!(
            s.components[1].parameters,
            vec![("k".into(), ParameterValue::Real(-3.0)), ("on".into(), ParameterValue::Boolean(true))]
        );
        let missing = text.replace("gains.ssv", "nothere.ssv");
        let err = System::parse(&missing, Path::new("s.ssd"), dir.path()).unwrap_err().to_string();
        assert!(err.contains("s.ssd:14: parameter file") && err.contains("nothere.ssv"), "{err}");
    }

    #[test]
    fn written_ssd_reads_back_the_same() {
        // The writer reads each FMU's description for the connectors: give it a minimal FMU.
        let dir = tempfile::tempdir().unwrap();
        let fmu = dir.path().join("resources").join("Gain.fmu");
        std::fs::create_dir_all(fmu.parent().unwrap()).unwrap();
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
        zip.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
        std::io::Write::write_all(
            &mut zip,
            br#"<fmiModelDescription fmiVersion="2.0" guid="g"><CoSimulation modelIdentifier="Gain"/>
                <TypeDefinitions><SimpleType name="Mode"><Enumeration><Item name="slow" value="1"/><Item name="fast" value="2"/></Enumeration></SimpleType></TypeDefinitions>
                <ModelVariables>
                <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
                <ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>
                <ScalarVariable name="mode" valueReference="3" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
                <ScalarVariable name="state" valueReference="4" causality="output"><Enumeration declaredType="Mode"/></ScalarVariable></ModelVariables></fmiModelDescription>"#,
        )
        .unwrap();
        zip.finish().unwrap();
        let with_item = SSD.replace(
            r#"<ssv:Parameter name="a.n">"#,
            r#"<ssv:Parameter name="a.mode"><ssv:Enumeration value="fast"/></ssv:Parameter><ssv:Parameter name="a.n">"#,
        );
        let s = System::parse(&with_item, Path::new("s.ssd"), dir.path()).unwrap();
        let text = s.to_ssd().unwrap();
        // Connectors: b's connected input u, every Real output; not a's unconnected input u nor
        // the enumeration output (fmpy and libcosim, see to_ssd).
        let (a, b) = text.split_once(r#"<ssd:Component name="b""#).unwrap();
        assert!(b.contains(r#"<ssd:Connector name="u" kind="input">"#) && !a.contains(r#"name="u""#), "{text}");
        assert!(a.contains(r#"<ssd:Connector name="y" kind="output">"#) && !text.contains("state"), "{text}");
        // The item as the integer FMI sets, named in the description.
        assert!(a.contains(r#"<ssv:Parameter name="mode" description="fast">"#) && a.contains(r#"<ssv:Integer value="2"/>"#), "{text}");
        let back = System::parse(&text, Path::new("back.ssd"), dir.path()).unwrap();
        assert_eq!(back.components[0].parameters[1], ("mode".into(), ParameterValue::Integer(2)));
        assert_eq!(back.components[0].rate, 2);
        assert_eq!((back.components[0].isolate, back.components[0].call_timeout), (true, Some(2.5)));
        assert_eq!(back.connections[0].factor, 2.0);
        assert_eq!(back.stop_time, Some(2.0));
    }

    #[test]
    fn errors_name_the_file_and_line() {
        let unknown = SSD.replace("endElement=\"b\"", "endElement=\"c\"");
        let err = System::parse(&unknown, Path::new("s.ssd"), Path::new(".")).unwrap_err().to_string();
        assert_eq!(err, "s.ssd:17: connection names component \"c\", which is not in the system");
        let broken = SSD.replace("</ssd:Connections>", "");
        let err = System::parse(&broken, Path::new("s.ssd"), Path::new(".")).unwrap_err().to_string();
        assert!(err.starts_with("s.ssd: line"), "{err}");
        let bad_value = SSD.replace("value=\"2.5\"", "value=\"two\"");
        let err = System::parse(&bad_value, Path::new("s.ssd"), Path::new(".")).unwrap_err().to_string();
        assert!(err.contains("s.ssd:8: parameter \"a.k\": \"two\" is not a valid Real"), "{err}");
        for factor in ["NaN", "inf", "-INF"] {
            let bad = SSD.replace("factor=\"2\"", &format!("factor=\"{factor}\""));
            let err = System::parse(&bad, Path::new("s.ssd"), Path::new(".")).unwrap_err().to_string();
            assert_eq!(err, format!("s.ssd:18: <LinearTransformation> factor=\"{factor}\" is not a finite number"));
        }
        let bad = SSD.replace("offset=\"-1\"", "offset=\"nan\"");
        let err = System::parse(&bad, Path::new("s.ssd"), Path::new(".")).unwrap_err().to_string();
        assert!(err.starts_with("s.ssd:18: <LinearTransformation> offset=\"nan\""), "{err}");
        // The experiment's times, at the line that gives them.
        let experiment = |start: &str, stop: &str, step: &str| {
            let annotation = format!(
                r#"<ssd:DefaultExperiment startTime="{start}" stopTime="{stop}">
    <ssd:Annotations><ssc:Annotation type="org.self-repairing-arm.harness"><Harness stepSize="{step}"/></ssc:Annotation></ssd:Annotations>
  </ssd:DefaultExperiment>"#
            );
            let text = SSD.replace(r#"<ssd:DefaultExperiment startTime="0" stopTime="2"/>"#, &annotation);
            System::parse(&text, Path::new("s.ssd"), Path::new(".")).map(|s| s.step_size).map_err(|e| e.to_string())
        };
        assert_eq!(experiment("0", "2", "0.001"), Ok(Some(0.001)));
        assert_eq!(experiment("0", "2", "-0.001"), Err("s.ssd:23: <Harness> stepSize=-0.001 must be positive".into()));
        assert_eq!(experiment("0", "2", "0"), Err("s.ssd:23: <Harness> stepSize=0 must be positive".into()));
        assert_eq!(experiment("3", "2", "0.001"), Err("s.ssd:22: <DefaultExperiment> stopTime=2 is before startTime=3".into()));
    }

    #[test]
    fn a_transformation_is_kept_even_when_it_is_the_identity() {
        let identity = SSD.replace("factor=\"2\" offset=\"-1\"", "");
        let s = System::parse(&identity, Path::new("s.ssd"), Path::new(".")).unwrap();
        assert!(s.connections[0].transformed && s.connections[0].factor == 1.0);
        let bare = SSD.replace("<ssc:LinearTransformation factor=\"2\" offset=\"-1\"/>", "");
        assert!(!System::parse(&bare, Path::new("s.ssd"), Path::new(".")).unwrap().connections[0].transformed);
    }
}
