//! modelDescription.xml for FMI 2.0 and 3.0, generated from a model's variable table.
//!
//! The GUID (FMI 2.0) and instantiationToken (FMI 3.0) are a SHA-256 of the description itself
//! (written with a placeholder token), so any change of the interface changes the token and an
//! importer holding an old description is refused at instantiation.

use crate::logging::LOG_CATEGORIES;
use crate::units::base_unit;
pub use crate::variable::format_f64;
use crate::variable::{Access, Causality, EnumType, Initial, Value, Variability, Variable};
use crate::Model;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::path::Path;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl FmiVersion {
    pub fn from_major(major: i32) -> Option<Self> {
        match major {
            2 => Some(FmiVersion::V2),
            3 => Some(FmiVersion::V3),
            _ => None,
        }
    }

    pub fn dir(self) -> &'static str {
        match self {
            FmiVersion::V2 => "fmi2",
            FmiVersion::V3 => "fmi3",
        }
    }
}

const PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";
const GENERATION_TOOL: &str = concat!("fmu-abi ", env!("CARGO_PKG_VERSION"));

// ---- shared elements -------------------------------------------------------------------

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml>,
}

#[derive(Serialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base: BaseUnitXml,
}

#[derive(Serialize, Default)]
struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    kg: Option<i32>,
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    m: Option<i32>,
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    s: Option<i32>,
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    a: Option<i32>,
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    k: Option<i32>,
    #[serde(rename = "@mol", skip_serializing_if = "Option::is_none")]
    mol: Option<i32>,
    #[serde(rename = "@cd", skip_serializing_if = "Option::is_none")]
    cd: Option<i32>,
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    rad: Option<i32>,
}

#[derive(Serialize)]
struct ItemXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@value")]
    value: i64,
    #[serde(rename = "@description")]
    description: String,
}

fn items(ty: &EnumType) -> Vec<ItemXml> {
    ty.items.iter().map(|i| ItemXml { name: i.name.clone(), value: i.value, description: i.description.clone() }).collect()
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperimentXml {
    #[serde(rename = "@startTime")]
    start_time: String,
    #[serde(rename = "@stopTime")]
    stop_time: String,
    #[serde(rename = "@stepSize")]
    step_size: String,
}

// ---- FMI 2.0 -----------------------------------------------------------------------------

#[derive(Serialize)]
struct Fmi2Description {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: Fmi2CoSimulation,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    units: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    types: Option<Fmi2TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperimentXml,
    #[serde(rename = "ModelVariables")]
    variables: Fmi2Variables,
    #[serde(rename = "ModelStructure")]
    structure: Fmi2Structure,
}

#[derive(Serialize)]
struct Fmi2CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_management: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct Fmi2TypeDefinitions {
    #[serde(rename = "SimpleType")]
    types: Vec<Fmi2SimpleType>,
}

#[derive(Serialize)]
struct Fmi2SimpleType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "Enumeration")]
    enumeration: Fmi2EnumerationItems,
}

#[derive(Serialize)]
struct Fmi2EnumerationItems {
    #[serde(rename = "Item")]
    items: Vec<ItemXml>,
}

#[derive(Serialize)]
struct Fmi2Variables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<Fmi2ScalarVariable>,
}

#[derive(Serialize)]
struct Fmi2ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    value: Fmi2Type,
}

#[derive(Serialize)]
enum Fmi2Type {
    Real(TypedStart),
    Integer(TypedStart),
    Boolean(TypedStart),
    Enumeration(TypedStart),
}

#[derive(Serialize)]
struct TypedStart {
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

#[derive(Serialize)]
struct Fmi2Structure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    outputs: Option<Fmi2Unknowns>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    initial_unknowns: Option<Fmi2Unknowns>,
}

#[derive(Serialize)]
struct Fmi2Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Fmi2Unknown>,
}

#[derive(Serialize)]
struct Fmi2Unknown {
    #[serde(rename = "@index")]
    index: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

// ---- FMI 3.0 -----------------------------------------------------------------------------

#[derive(Serialize)]
struct Fmi3Description {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    token: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "CoSimulation")]
    co_simulation: Fmi3CoSimulation,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    units: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    types: Option<Fmi3TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperimentXml,
    #[serde(rename = "ModelVariables")]
    variables: Fmi3Variables,
    #[serde(rename = "ModelStructure")]
    structure: Fmi3Structure,
}

#[derive(Serialize)]
struct Fmi3CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    serialize_state: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional_derivatives: bool,
    #[serde(rename = "@hasEventMode")]
    event_mode: bool,
}

#[derive(Serialize)]
struct Fmi3TypeDefinitions {
    #[serde(rename = "EnumerationType")]
    types: Vec<Fmi3EnumerationType>,
}

#[derive(Serialize)]
struct Fmi3EnumerationType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "Item")]
    items: Vec<ItemXml>,
}

#[derive(Serialize)]
struct Fmi3Variables {
    #[serde(rename = "$value")]
    variables: Vec<Fmi3Variable>,
}

#[derive(Serialize)]
enum Fmi3Variable {
    Float64(Fmi3Scalar),
    Int32(Fmi3Scalar),
    Boolean(Fmi3Scalar),
    Enumeration(Fmi3Scalar),
}

#[derive(Serialize)]
struct Fmi3Scalar {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

#[derive(Serialize)]
struct Fmi3Structure {
    #[serde(rename = "Output")]
    outputs: Vec<Fmi3Unknown>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Fmi3Unknown>,
}

#[derive(Serialize)]
struct Fmi3Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

// ---- building ----------------------------------------------------------------------------

fn initial(i: Option<Initial>) -> Option<&'static str> {
    i.map(|i| match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    })
}

fn format_value(v: Value) -> String {
    match v {
        Value::Float64(x) => format_f64(x),
        Value::Int32(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
        Value::Enumeration(i) => i.to_string(),
    }
}

/// The table rows a description needs, checked: unique names, a description on every
/// variable, known units, dependencies that name inputs.
struct Row {
    vr: u32,
    name: String,
    description: String,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    type_name: &'static str,
    enumeration: Option<Arc<EnumType>>,
    start: Option<String>,
    unit: Option<&'static str>,
    /// The declared (min, max), as description text.
    range: Option<(String, String)>,
    /// Value references of the inputs an output depends on.
    depends_on: Vec<u32>,
}

fn rows<M: Model>() -> Result<Vec<Row>, String> {
    let vars: Vec<Variable<M>> = M::variables();
    let mut fresh = M::new();
    let mut defaults = fresh.clone();
    defaults.initialize().map_err(|e| format!("{}: default parameters do not initialize: {e}", M::NAME))?;
    let mut out = vec![Row {
        vr: 0,
        name: "time".into(),
        description: "Simulation time".into(),
        causality: Causality::Independent,
        variability: Variability::Continuous,
        initial: None,
        type_name: "Float64",
        enumeration: None,
        start: None,
        unit: Some("s"),
        range: None,
        depends_on: vec![],
    }];
    for (i, var) in vars.iter().enumerate() {
        let vr = i as u32 + 1;
        let place = format!("{}: variable \"{}\" (vr {vr})", M::NAME, var.name);
        if var.description.trim().is_empty() {
            return Err(format!("{place} has no description"));
        }
        if out.iter().any(|r| r.name == var.name) {
            return Err(format!("{place}: the name is not unique"));
        }
        if let Some(unit) = var.unit {
            base_unit(unit).ok_or_else(|| format!("{place}: unit \"{unit}\" is not in fmu_abi::units"))?;
        }
        if !matches!(var.access, Access::Float64(_)) && var.variability == Variability::Continuous {
            return Err(format!("{place}: only Float64 variables can be continuous"));
        }
        if var.causality == Causality::Input && var.start.is_none() {
            return Err(format!("{place}: an input needs a start value"));
        }
        let enumeration = match &var.access {
            Access::Enumeration { ty, .. } => {
                if ty.items.is_empty() {
                    return Err(format!("{place}: enumeration {} has no items", ty.name));
                }
                if let Some(Value::Enumeration(v)) = var.start {
                    ty.item(v).ok_or_else(|| format!("{place}: start {v} is not an item of {} ({})", ty.name, ty.listing()))?;
                }
                Some(ty.clone())
            }
            _ => None,
        };
        // The model starts where the table says (Model::new applies the starts).
        if let Some(start) = var.start {
            let held = var.read(&mut fresh);
            if held != start && !matches!((held, start), (Value::Float64(a), Value::Float64(b)) if a.is_nan() && b.is_nan()) {
                return Err(format!("{place}: the model holds {held:?} after Model::new, but the table's start is {start:?}"));
            }
        }
        let range = declared_range(var, &place)?;
        let mut depends_on = Vec::new();
        for input in &var.depends_on {
            let j = vars
                .iter()
                .position(|v| v.name == *input && v.causality == Causality::Input)
                .ok_or_else(|| format!("{place} depends on \"{input}\", which is not an input"))?;
            depends_on.push(j as u32 + 1);
        }
        out.push(Row {
            vr,
            name: var.name.clone(),
            description: var.description.clone(),
            causality: var.causality,
            variability: var.variability,
            initial: var.initial,
            type_name: var.access.type_name(),
            enumeration,
            start: var.start.map(format_value),
            unit: var.unit,
            range,
            depends_on,
        });
    }
    Ok(out)
}

/// A parameter's declared (min, max) as text: every Float64 and Int32 parameter declares one
/// that holds its start (so an importer and the docs show what the model computes), and no
/// other variable does.
fn declared_range<M>(var: &Variable<M>, place: &str) -> Result<Option<(String, String)>, String> {
    let numeric = matches!(var.access, Access::Float64(_) | Access::Int32(_));
    let Some((min, max)) = var.range else {
        return match numeric && var.causality == Causality::Parameter {
            true => Err(format!("{place}: a Float64 or Int32 parameter declares min and max (Variable::within)")),
            false => Ok(None),
        };
    };
    if !numeric || var.causality != Causality::Parameter {
        return Err(format!("{place}: only Float64 and Int32 parameters declare a range"));
    }
    if !(min <= max) {
        return Err(format!("{place}: min {min} is not at most max {max}"));
    }
    let start = match var.start {
        Some(Value::Float64(x)) => x,
        Some(Value::Int32(i)) => i as f64,
        _ => f64::NAN,
    };
    if !(min..=max).contains(&start) {
        return Err(format!("{place}: start {start} is outside [{min}, {max}]"));
    }
    let text = |x: f64| match var.access {
        Access::Int32(_) => format_value(Value::Int32(x as i32)),
        _ => format_f64(x),
    };
    if let Access::Int32(_) = var.access {
        if min.fract() != 0.0 || max.fract() != 0.0 || min < i32::MIN as f64 || max > i32::MAX as f64 {
            return Err(format!("{place}: an Int32 range [{min}, {max}] of whole Int32 values"));
        }
    }
    Ok(Some((text(min), text(max))))
}

fn unit_definitions<'a>(rows: impl Iterator<Item = &'a Row>) -> Option<UnitDefinitions> {
    let mut names: Vec<&'static str> = Vec::new();
    for unit in rows.filter_map(|r| r.unit) {
        if !names.contains(&unit) {
            names.push(unit);
        }
    }
    let nz = |x: i32| (x != 0).then_some(x);
    let units: Vec<UnitXml> = names
        .into_iter()
        .map(|name| {
            let b = base_unit(name).unwrap_or_default();
            let base =
                BaseUnitXml { kg: nz(b.kg), m: nz(b.m), s: nz(b.s), a: nz(b.a), k: nz(b.k), mol: nz(b.mol), cd: nz(b.cd), rad: nz(b.rad) };
            UnitXml { name, base }
        })
        .collect();
    (!units.is_empty()).then_some(UnitDefinitions { units })
}

/// The enumeration types the variables use, each once; two different types of one name are
/// an error.
fn enumeration_types(rows: &[Row]) -> Result<Vec<Arc<EnumType>>, String> {
    let mut types: Vec<Arc<EnumType>> = Vec::new();
    for ty in rows.iter().filter_map(|r| r.enumeration.as_ref()) {
        match types.iter().find(|t| t.name == ty.name) {
            Some(known) if **known != **ty => return Err(format!("two different enumeration types are named {}", ty.name)),
            Some(_) => {}
            None => types.push(ty.clone()),
        }
    }
    Ok(types)
}

fn log_categories() -> LogCategories {
    let categories = LOG_CATEGORIES.iter().map(|(name, description)| Category { name, description }).collect();
    LogCategories { categories }
}

fn default_experiment<M: Model>() -> DefaultExperimentXml {
    let e = M::DEFAULT_EXPERIMENT;
    DefaultExperimentXml { start_time: format_f64(e.start_time), stop_time: format_f64(e.stop_time), step_size: format_f64(e.step_size) }
}

/// Outputs, and what FMI calls initial unknowns: outputs with initial approx or calculated, and
/// calculated parameters.
fn is_output(r: &Row) -> bool {
    r.causality == Causality::Output
}

fn is_initial_unknown(r: &Row) -> bool {
    (is_output(r) && matches!(r.initial, Some(Initial::Approx | Initial::Calculated))) || r.causality == Causality::CalculatedParameter
}

fn join(numbers: impl Iterator<Item = u32>) -> String {
    numbers.map(|n| n.to_string()).collect::<Vec<_>>().join(" ")
}

fn fmi2_xml<M: Model>(rows: &[Row], enumerations: &[Arc<EnumType>]) -> Fmi2Description {
    // FMI 2.0 does not need the independent variable, and FMI Library (libcosim's importer)
    // reports an FMI 2.0 `time` without a start value as an error although the standard
    // forbids one: leave it out. Variables are referred to by 1-based position, which is then
    // the value reference.
    let rows: Vec<&Row> = rows.iter().filter(|r| r.causality != Causality::Independent).collect();
    let index = |vr: u32| vr;
    let variables = rows
        .iter()
        .map(|r| {
            let typed = TypedStart {
                declared_type: r.enumeration.as_ref().map(|t| t.name.clone()),
                start: r.start.clone(),
                unit: r.unit,
                min: r.range.as_ref().map(|r| r.0.clone()),
                max: r.range.as_ref().map(|r| r.1.clone()),
            };
            Fmi2ScalarVariable {
                name: r.name.clone(),
                value_reference: r.vr,
                description: r.description.clone(),
                causality: r.causality.as_str(),
                variability: r.variability.as_str(),
                initial: initial(r.initial),
                value: match r.type_name {
                    "Int32" => Fmi2Type::Integer(typed),
                    "Boolean" => Fmi2Type::Boolean(typed),
                    "Enumeration" => Fmi2Type::Enumeration(typed),
                    _ => Fmi2Type::Real(typed),
                },
            }
        })
        .collect();
    let outputs: Vec<Fmi2Unknown> = rows
        .iter()
        .filter(|r| is_output(r))
        .map(|r| Fmi2Unknown { index: index(r.vr), dependencies: Some(join(r.depends_on.iter().map(|d| index(*d)))) })
        .collect();
    let initial_unknowns: Vec<Fmi2Unknown> =
        rows.iter().filter(|r| is_initial_unknown(r)).map(|r| Fmi2Unknown { index: index(r.vr), dependencies: None }).collect();
    Fmi2Description {
        fmi_version: "2.0",
        model_name: M::NAME,
        guid: PLACEHOLDER,
        description: M::DESCRIPTION,
        generation_tool: GENERATION_TOOL,
        naming: "flat",
        event_indicators: 0,
        co_simulation: Fmi2CoSimulation {
            model_identifier: M::NAME,
            variable_step: M::CAN_HANDLE_VARIABLE_STEP_SIZE,
            get_set_state: true,
            serialize_state: true,
            no_memory_management: true,
            once_per_process: false,
            directional_derivative: false,
        },
        units: unit_definitions(rows.iter().copied()),
        types: (!enumerations.is_empty()).then(|| Fmi2TypeDefinitions {
            types: enumerations
                .iter()
                .map(|t| Fmi2SimpleType {
                    name: t.name.clone(),
                    description: t.description.clone(),
                    enumeration: Fmi2EnumerationItems { items: items(t) },
                })
                .collect(),
        }),
        log_categories: log_categories(),
        default_experiment: default_experiment::<M>(),
        variables: Fmi2Variables { variables },
        structure: Fmi2Structure {
            outputs: (!outputs.is_empty()).then_some(Fmi2Unknowns { unknowns: outputs }),
            initial_unknowns: (!initial_unknowns.is_empty()).then_some(Fmi2Unknowns { unknowns: initial_unknowns }),
        },
    }
}

fn fmi3_xml<M: Model>(rows: &[Row], enumerations: &[Arc<EnumType>]) -> Fmi3Description {
    let variables = rows
        .iter()
        .map(|r| {
            let scalar = Fmi3Scalar {
                name: r.name.clone(),
                value_reference: r.vr,
                description: r.description.clone(),
                causality: r.causality.as_str(),
                variability: r.variability.as_str(),
                initial: initial(r.initial),
                declared_type: r.enumeration.as_ref().map(|t| t.name.clone()),
                start: r.start.clone(),
                unit: r.unit,
                min: r.range.as_ref().map(|r| r.0.clone()),
                max: r.range.as_ref().map(|r| r.1.clone()),
            };
            match r.type_name {
                "Int32" => Fmi3Variable::Int32(scalar),
                "Boolean" => Fmi3Variable::Boolean(scalar),
                "Enumeration" => Fmi3Variable::Enumeration(scalar),
                _ => Fmi3Variable::Float64(scalar),
            }
        })
        .collect();
    Fmi3Description {
        fmi_version: "3.0",
        model_name: M::NAME,
        token: PLACEHOLDER,
        description: M::DESCRIPTION,
        generation_tool: GENERATION_TOOL,
        naming: "flat",
        co_simulation: Fmi3CoSimulation {
            model_identifier: M::NAME,
            variable_step: M::CAN_HANDLE_VARIABLE_STEP_SIZE,
            get_set_state: true,
            serialize_state: true,
            once_per_process: false,
            directional_derivatives: false,
            event_mode: false,
        },
        units: unit_definitions(rows.iter()),
        types: (!enumerations.is_empty()).then(|| Fmi3TypeDefinitions {
            types: enumerations
                .iter()
                .map(|t| Fmi3EnumerationType { name: t.name.clone(), description: t.description.clone(), items: items(t) })
                .collect(),
        }),
        log_categories: log_categories(),
        default_experiment: default_experiment::<M>(),
        variables: Fmi3Variables { variables },
        structure: Fmi3Structure {
            outputs: rows
                .iter()
                .filter(|r| is_output(r))
                .map(|r| Fmi3Unknown { value_reference: r.vr, dependencies: Some(join(r.depends_on.iter().copied())) })
                .collect(),
            initial_unknowns: rows
                .iter()
                .filter(|r| is_initial_unknown(r))
                .map(|r| Fmi3Unknown { value_reference: r.vr, dependencies: None })
                .collect(),
        },
    }
}

fn to_xml<T: Serialize>(value: &T) -> Result<String, String> {
    let mut body = String::new();
    let mut serializer = quick_xml::se::Serializer::with_root(&mut body, Some("fmiModelDescription")).map_err(|e| e.to_string())?;
    serializer.indent(' ', 2);
    value.serialize(serializer).map_err(|e| e.to_string())?;
    Ok(format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"))
}

fn with_placeholder<M: Model>(version: FmiVersion) -> Result<String, String> {
    let rows = rows::<M>()?;
    let enumerations = enumeration_types(&rows)?;
    match version {
        FmiVersion::V2 => to_xml(&fmi2_xml::<M>(&rows, &enumerations)),
        FmiVersion::V3 => to_xml(&fmi3_xml::<M>(&rows, &enumerations)),
    }
}

fn token_of(xml: &str) -> String {
    let h = Sha256::digest(xml.as_bytes());
    let hex: String = h.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

/// The GUID (FMI 2.0) or instantiationToken (FMI 3.0) of a model, computed once per model and
/// version (instantiation checks it; a system of 10 000 instances must not hash 10 000 times).
pub fn token<M: Model>(version: FmiVersion) -> Result<String, String> {
    type Cache = std::sync::Mutex<Vec<(std::any::TypeId, FmiVersion, String)>>;
    static CACHE: Cache = std::sync::Mutex::new(Vec::new());
    let key = std::any::TypeId::of::<M>();
    let cached =
        |c: &Vec<(std::any::TypeId, FmiVersion, String)>| c.iter().find(|(k, v, _)| *k == key && *v == version).map(|(_, _, t)| t.clone());
    if let Some(t) = cached(&CACHE.lock().unwrap_or_else(|e| e.into_inner())) {
        return Ok(t);
    }
    let t = token_of(&with_placeholder::<M>(version)?);
    CACHE.lock().unwrap_or_else(|e| e.into_inner()).push((key, version, t.clone()));
    Ok(t)
}

/// The complete modelDescription.xml of a model.
pub fn model_description<M: Model>(version: FmiVersion) -> Result<String, String> {
    let xml = with_placeholder::<M>(version)?;
    Ok(xml.replace(PLACEHOLDER, &token_of(&xml)))
}

/// Body of the exported `fmu_abi_model_description`.
///
/// # Safety
/// `buffer` must be null or hold `size` writable bytes.
pub unsafe fn write_to_buffer<M: Model>(major: i32, buffer: *mut std::ffi::c_char, size: usize) -> usize {
    let Some(version) = FmiVersion::from_major(major) else {
        return 0;
    };
    let Ok(Ok(xml)) = std::panic::catch_unwind(|| model_description::<M>(version)) else {
        return 0;
    };
    let needed = xml.len() + 1;
    if !buffer.is_null() && size >= needed {
        // SAFETY: the buffer holds `size` >= len + 1 writable bytes (caller's contract).
        unsafe {
            std::ptr::copy_nonoverlapping(xml.as_ptr(), buffer as *mut u8, xml.len());
            *buffer.add(xml.len()) = 0;
        }
    }
    needed
}

/// The committed `modeldescriptions/` folder, found from a crate's manifest directory (FMU
/// crates sit at different depths).
pub fn committed_root(manifest_dir: &str) -> std::path::PathBuf {
    Path::new(manifest_dir)
        .ancestors()
        .map(|a| a.join("modeldescriptions"))
        .find(|p| p.is_dir())
        .unwrap_or_else(|| Path::new(manifest_dir).join("modeldescriptions"))
}

/// Test helper: the committed `root/fmi2/NAME.xml` and `root/fmi3/NAME.xml` equal what the code
/// generates. With `UPDATE_DESCRIPTIONS=1` in the environment the files are written instead.
pub fn assert_committed<M: Model>(root: &Path) {
    for version in [FmiVersion::V2, FmiVersion::V3] {
        let generated = model_description::<M>(version).unwrap_or_else(|e| panic!("{e}"));
        let path = root.join(version.dir()).join(format!("{}.xml", M::NAME));
        if std::env::var_os("UPDATE_DESCRIPTIONS").is_some() {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &generated).unwrap();
            continue;
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(committed == generated, "{} differs from the generated description; run `make descriptions` and commit it", path.display());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DefaultExperiment, Variable};
    use serde::{Deserialize, Serialize};

    use crate::testing::Mode;

    /// A model whose table a test can break: `variant` picks the defect.
    #[derive(Clone, Default, Serialize, Deserialize)]
    struct Probe {
        a: f64,
        b: f64,
        n: i32,
        flag: bool,
        mode: Mode,
    }

    thread_local! {
        static DEFECT: std::cell::Cell<u8> = const { std::cell::Cell::new(0) };
    }

    impl Model for Probe {
        const NAME: &'static str = "Probe";
        const DESCRIPTION: &'static str = "test model";
        const DEFAULT_EXPERIMENT: DefaultExperiment = crate::testing::EXPERIMENT;

        fn variables() -> Vec<Variable<Self>> {
            type V = Variable<Probe>;
            let defect = DEFECT.with(|d| d.get());
            let mut vars = vec![
                V::parameter("a", 0.0, "m", "a length", |m| &mut m.a).within((-1.0, 1.0)),
                V::integer_parameter("n", 0, "a count", |m| &mut m.n).within((0.0, 10.0)),
                V::boolean_output("flag", "a flag", |m| &mut m.flag),
                V::input("u", 0.0, "N", "a force", |m| &mut m.b),
                V::output("y", "m", "an output", |m| &mut m.a).depends_on(&["u"]),
                V::enumeration_input("mode", Mode::Fast, "a mode", |m| &mut m.mode),
            ];
            match defect {
                1 => vars.push(V::output("z", "m", "", |m| &mut m.a)),
                2 => vars.push(V::output("z", "furlong", "unknown unit", |m| &mut m.a)),
                3 => vars.push(V::output("z", "m", "depends on a parameter", |m| &mut m.a).depends_on(&["a"])),
                4 => vars.push(V::output("a", "m", "a second a", |m| &mut m.a)),
                5 => vars.push(V::parameter("a2", 3.0, "m", "a second start on the field of a", |m| &mut m.a).within((0.0, 9.0))),
                6 => vars.push(V::parameter("a3", 0.0, "m", "a parameter without a range", |m| &mut m.a)),
                7 => vars.push(V::parameter("a4", 0.0, "m", "a start outside the range", |m| &mut m.a).within((1.0, 2.0))),
                8 => vars.push(V::integer_parameter("n2", 0, "a fractional range", |m| &mut m.n).within((-0.5, 2.0))),
                9 => vars.push(V::input("u2", 0.0, "m", "an input with a range", |m| &mut m.a).within((-1.0, 1.0))),
                _ => {}
            }
            vars
        }

        fn do_step(&mut self, _: f64, _: f64) -> Result<(), String> {
            Ok(())
        }
    }

    fn with_defect<T>(defect: u8, f: impl FnOnce() -> T) -> T {
        DEFECT.with(|d| d.set(defect));
        let out = f();
        DEFECT.with(|d| d.set(0));
        out
    }

    #[test]
    fn defects_in_a_table_are_errors_naming_the_variable() {
        let cases = [
            (1, "variable \"z\" (vr 7) has no description"),
            (2, "unit \"furlong\" is not in fmu_abi::units"),
            (3, "depends on \"a\", which is not an input"),
            (4, "the name is not unique"),
            (5, "variable \"a\" (vr 1): the model holds Float64(3.0) after Model::new, but the table's start is Float64(0.0)"),
            (6, "variable \"a3\" (vr 7): a Float64 or Int32 parameter declares min and max"),
            (7, "variable \"a4\" (vr 7): start 0 is outside [1, 2]"),
            (8, "variable \"n2\" (vr 7): an Int32 range [-0.5, 2] of whole Int32 values"),
            (9, "variable \"u2\" (vr 7): only Float64 and Int32 parameters declare a range"),
        ];
        for (defect, message) in cases {
            let err = with_defect(defect, || model_description::<Probe>(FmiVersion::V2)).unwrap_err();
            assert!(err.contains(message), "{defect}: {err}");
        }
    }

    #[test]
    fn the_token_is_a_hash_of_the_interface() {
        let v2 = token::<Probe>(FmiVersion::V2).unwrap();
        assert_eq!(v2, token::<Probe>(FmiVersion::V2).unwrap(), "deterministic");
        assert_ne!(v2, token::<Probe>(FmiVersion::V3).unwrap());
        assert_eq!(v2.len(), 38);
        let xml = model_description::<Probe>(FmiVersion::V2).unwrap();
        assert!(xml.contains(&format!("guid=\"{v2}\"")));
        assert!(!xml.contains(PLACEHOLDER));
    }

    #[test]
    fn structure_lists_outputs_with_their_feedthrough_and_types_by_version() {
        let v2 = model_description::<Probe>(FmiVersion::V2).unwrap();
        // FMI 2.0 leaves time out, so index = value reference: y (5) depends on u (4).
        assert!(!v2.contains("name=\"time\""));
        assert!(v2.contains("<Unknown index=\"3\" dependencies=\"\"/>"), "{v2}");
        assert!(v2.contains("<Unknown index=\"5\" dependencies=\"4\"/>"), "{v2}");
        assert!(v2.contains("<Integer start=\"0\" min=\"0\" max=\"10\"/>") && v2.contains("<Boolean/>"));
        assert!(v2.contains("<Real start=\"0\" unit=\"N\"/>"));
        let v3 = model_description::<Probe>(FmiVersion::V3).unwrap();
        assert!(v3.contains("<Output valueReference=\"5\" dependencies=\"4\"/>"), "{v3}");
        assert!(v3.contains("<Int32 name=\"n\""));
        assert!(v3.contains("<Boolean name=\"flag\" valueReference=\"3\" description=\"a flag\" causality=\"output\" variability=\"discrete\" initial=\"calculated\"/>"));
        assert!(v3.contains("<BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/>"), "N in SI base units");
    }

    #[test]
    fn enumerations_are_declared_types_with_named_items() {
        let v2 = model_description::<Probe>(FmiVersion::V2).unwrap();
        assert!(v2.contains("<SimpleType name=\"Mode\" description=\"how fast\">"), "{v2}");
        assert!(v2.contains("<Item name=\"fast\" value=\"2\" description=\"quickly\"/>"), "{v2}");
        assert!(v2.contains("<Enumeration declaredType=\"Mode\" start=\"2\"/>"), "{v2}");
        let v3 = model_description::<Probe>(FmiVersion::V3).unwrap();
        assert!(v3.contains("<EnumerationType name=\"Mode\" description=\"how fast\">"), "{v3}");
        assert!(v3.contains("variability=\"discrete\" declaredType=\"Mode\" start=\"2\"/>"), "{v3}");
        // TypeDefinitions sit between UnitDefinitions and LogCategories (both schemas).
        for xml in [v2, v3] {
            let (units, types, logs) =
                (xml.find("<UnitDefinitions").unwrap(), xml.find("<TypeDefinitions").unwrap(), xml.find("<LogCategories").unwrap());
            assert!(units < types && types < logs);
        }
    }

    #[test]
    fn doubles_are_written_so_that_they_read_back_exactly() {
        for x in [0.0, 1.0, 0.1, -2.5e-7, 1e-300, 6.02214076e23, 26507.5, f64::MIN_POSITIVE] {
            assert_eq!(format_f64(x).parse::<f64>().unwrap(), x, "{x}");
        }
    }
}
