//! Lenient reading of any exporter's modelDescription.xml (FMI 2.0 and 3.0) with quick-xml +
//! serde: unknown elements and attributes are ignored; what the master needs and is missing is
//! an error naming the file and the element.

use crate::units::Unit;
use crate::Error;
use serde::{Deserialize, Serialize};

/// Variable types the master can exchange.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum VarType {
    /// FMI 2.0 Real, FMI 3.0 Float64.
    Real,
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    /// FMI 2.0 Integer, FMI 3.0 Int32.
    Integer,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    /// An enumeration: FMI 2.0 through the Integer functions, FMI 3.0 through the Int64 ones.
    Enumeration,
    /// What the master does not exchange (FMI 3.0 Clock): listed, never connected.
    Other,
}

impl VarType {
    /// Every type, in declaration order (`ALL[t as usize] == t`).
    pub const ALL: [VarType; 15] = [
        VarType::Real,
        VarType::Float32,
        VarType::Int8,
        VarType::UInt8,
        VarType::Int16,
        VarType::UInt16,
        VarType::Integer,
        VarType::UInt32,
        VarType::Int64,
        VarType::UInt64,
        VarType::Boolean,
        VarType::String,
        VarType::Binary,
        VarType::Enumeration,
        VarType::Other,
    ];

    /// The FMI 3.0 name of the type (FMI 2.0's Real is Float64, its Integer Int32), for messages.
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Float64",
            VarType::Float32 => "Float32",
            VarType::Int8 => "Int8",
            VarType::UInt8 => "UInt8",
            VarType::Int16 => "Int16",
            VarType::UInt16 => "UInt16",
            VarType::Integer => "Int32",
            VarType::UInt32 => "UInt32",
            VarType::Int64 => "Int64",
            VarType::UInt64 => "UInt64",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Binary => "Binary",
            VarType::Enumeration => "Enumeration",
            VarType::Other => "Clock",
        }
    }

    /// Whole numbers, whatever their width.
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            VarType::Int8
                | VarType::UInt8
                | VarType::Int16
                | VarType::UInt16
                | VarType::Integer
                | VarType::UInt32
                | VarType::Int64
                | VarType::UInt64
        )
    }

    /// Numbers of any kind (a Boolean and an enumeration count as numbers).
    pub fn is_numeric(self) -> bool {
        self.is_integer() || matches!(self, VarType::Real | VarType::Float32 | VarType::Boolean | VarType::Enumeration)
    }

    /// The range of an integer type.
    pub fn integer_range(self) -> Option<(i128, i128)> {
        Some(match self {
            VarType::Int8 => (i8::MIN as i128, i8::MAX as i128),
            VarType::UInt8 => (0, u8::MAX as i128),
            VarType::Int16 => (i16::MIN as i128, i16::MAX as i128),
            VarType::UInt16 => (0, u16::MAX as i128),
            VarType::Integer => (i32::MIN as i128, i32::MAX as i128),
            VarType::UInt32 => (0, u32::MAX as i128),
            VarType::Int64 | VarType::Enumeration => (i64::MIN as i128, i64::MAX as i128),
            VarType::UInt64 => (0, u64::MAX as i128),
            _ => return None,
        })
    }
}

/// The size of one dimension of an array variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    Fixed(u64),
    /// The value of a structural parameter (its value reference).
    Parameter(u32),
}

pub use fmi_types::{Causality, Variability};

/// An enumeration type of the model description: items (name, value).
#[derive(Clone, Debug, PartialEq)]
pub struct EnumerationType {
    pub name: String,
    pub items: Vec<(String, i64)>,
    /// The type's own description and each item's (in `items`' order), for documentation.
    pub description: Option<String>,
    pub item_descriptions: Vec<Option<String>>,
}

impl EnumerationType {
    pub fn value_of(&self, item: &str) -> Option<i64> {
        self.items.iter().find(|(n, _)| n == item).map(|(_, v)| *v)
    }

    pub fn name_of(&self, value: i64) -> Option<&str> {
        self.items.iter().find(|(_, v)| *v == value).map(|(n, _)| n.as_str())
    }

    /// "0 none, 1 stuck, ..." for messages.
    pub fn listing(&self) -> String {
        self.items.iter().map(|(n, v)| format!("{v} {n}")).collect::<Vec<_>>().join(", ")
    }
}

#[derive(Clone, Debug)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    /// The element name as written (Real, Float64, Int16, ...), for messages.
    pub type_name: String,
    /// The declared type (an enumeration's name), if any.
    pub declared_type: Option<String>,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<String>,
    pub start: Option<String>,
    pub unit: Option<String>,
    /// The declared bounds, as written (`min`, `max`), if any.
    pub min: Option<String>,
    pub max: Option<String>,
    pub description: Option<String>,
    /// Array dimensions (FMI 3.0 `<Dimension>`); empty for a scalar.
    pub dimensions: Vec<Dimension>,
}

impl VarInfo {
    pub fn is_array(&self) -> bool {
        !self.dimensions.is_empty()
    }
}

#[derive(Clone, Debug)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
}

/// What the master uses of a model description.
#[derive(Clone, Debug)]
pub struct ModelInfo {
    pub fmi_major: u8,
    pub model_name: String,
    /// The model description's own description of the model.
    pub description: Option<String>,
    pub model_identifier: String,
    /// GUID (FMI 2.0) or instantiationToken (FMI 3.0).
    pub token: String,
    pub can_handle_variable_step: bool,
    pub can_get_and_set_state: bool,
    pub can_serialize_state: bool,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<VarInfo>,
    pub enumerations: Vec<EnumerationType>,
    /// ModelStructure outputs: value reference and, where declared, the value references of
    /// the variables it depends on (`None`: depends on everything).
    pub outputs: Vec<(u32, Option<Vec<u32>>)>,
    /// UnitDefinitions with a BaseUnit (a unit without one cannot convert).
    pub units: Vec<Unit>,
}

impl ModelInfo {
    pub fn variable(&self, name: &str) -> Option<&VarInfo> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The definition of unit `name`, if the description gives one.
    pub fn unit(&self, name: &str) -> Option<&Unit> {
        self.units.iter().find(|u| u.name == name)
    }

    /// How many values an array variable holds (1 for a scalar). A dimension given by a
    /// structural parameter takes that parameter's start value (the harness does not enter
    /// configuration mode to change it).
    pub fn element_count(&self, var: &VarInfo) -> Result<usize, String> {
        let mut count: u64 = 1;
        for d in &var.dimensions {
            let n = match *d {
                Dimension::Fixed(n) => n,
                Dimension::Parameter(vr) => {
                    let p = self.variables.iter().find(|v| v.vr == vr).ok_or_else(|| {
                        format!("variable \"{}\": its dimension names value reference {vr}, which no variable has", var.name)
                    })?;
                    p.start.as_deref().and_then(|s| s.trim().parse::<u64>().ok()).ok_or_else(|| {
                        format!(
                            "variable \"{}\": its dimension is structural parameter \"{}\", which has no integer start",
                            var.name, p.name
                        )
                    })?
                }
            };
            count = count
                .checked_mul(n)
                .filter(|c| *c <= 1 << 24)
                .ok_or_else(|| format!("variable \"{}\": more than 2^24 elements", var.name))?;
        }
        Ok(count as usize)
    }

    /// The enumeration type of a variable, if it has one.
    pub fn enumeration(&self, var: &VarInfo) -> Option<&EnumerationType> {
        let name = var.declared_type.as_deref()?;
        self.enumerations.iter().find(|e| e.name == name)
    }

    /// Whether output `vr` depends on an input within the same step (direct feedthrough).
    pub fn has_feedthrough(&self, vr: u32) -> bool {
        let inputs: Vec<u32> = self.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.vr).collect();
        match self.outputs.iter().find(|(o, _)| *o == vr) {
            Some((_, Some(deps))) => deps.iter().any(|d| inputs.contains(d)),
            _ => !inputs.is_empty(),
        }
    }
}

#[derive(Deserialize)]
struct Root {
    #[serde(rename = "@fmiVersion")]
    fmi_version: Option<String>,
    #[serde(rename = "@modelName")]
    model_name: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@guid")]
    guid: Option<String>,
    #[serde(rename = "@instantiationToken")]
    token: Option<String>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<CoSimulation>,
    #[serde(rename = "ModelExchange")]
    model_exchange: Option<serde::de::IgnoredAny>,
    #[serde(rename = "ScheduledExecution")]
    scheduled_execution: Option<serde::de::IgnoredAny>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<Experiment>,
    #[serde(rename = "UnitDefinitions")]
    units: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions")]
    types: Option<TypeDefinitions>,
    #[serde(rename = "ModelVariables")]
    variables: Option<Variables>,
    #[serde(rename = "ModelStructure")]
    structure: Option<Structure>,
}

#[derive(Deserialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: Option<bool>,
    #[serde(rename = "@canGetAndSetFMUstate", alias = "@canGetAndSetFMUState")]
    get_set_state: Option<bool>,
    #[serde(rename = "@canSerializeFMUstate", alias = "@canSerializeFMUState")]
    serialize_state: Option<bool>,
}

#[derive(Deserialize)]
struct Experiment {
    #[serde(rename = "@startTime")]
    start_time: Option<f64>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<f64>,
    #[serde(rename = "@stepSize")]
    step_size: Option<f64>,
}

#[derive(Deserialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    units: Vec<UnitElement>,
}

#[derive(Deserialize)]
struct UnitElement {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "BaseUnit")]
    base: Option<BaseUnitElement>,
}

/// The attributes of [`crate::units::BASE`], then factor and offset.
#[derive(Deserialize)]
struct BaseUnitElement {
    #[serde(rename = "@kg")]
    kg: Option<String>,
    #[serde(rename = "@m")]
    m: Option<String>,
    #[serde(rename = "@s")]
    s: Option<String>,
    #[serde(rename = "@A")]
    a: Option<String>,
    #[serde(rename = "@K")]
    k: Option<String>,
    #[serde(rename = "@mol")]
    mol: Option<String>,
    #[serde(rename = "@cd")]
    cd: Option<String>,
    #[serde(rename = "@rad")]
    rad: Option<String>,
    #[serde(rename = "@factor")]
    factor: Option<String>,
    #[serde(rename = "@offset")]
    offset: Option<String>,
}

impl BaseUnitElement {
    fn attribute(&self, key: &str) -> Option<String> {
        let value = match key {
            "kg" => &self.kg,
            "m" => &self.m,
            "s" => &self.s,
            "A" => &self.a,
            "K" => &self.k,
            "mol" => &self.mol,
            "cd" => &self.cd,
            "rad" => &self.rad,
            "factor" => &self.factor,
            _ => &self.offset,
        };
        value.clone()
    }
}

#[derive(Deserialize)]
struct TypeDefinitions {
    /// FMI 2.0: `SimpleType` with an `Enumeration` child.
    #[serde(rename = "SimpleType", default)]
    simple: Vec<SimpleType>,
    /// FMI 3.0.
    #[serde(rename = "EnumerationType", default)]
    enumerations: Vec<EnumerationElement>,
}

#[derive(Deserialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: Option<String>,
    /// FMI 2.0 describes the type here, not on its Enumeration child.
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<EnumerationElement>,
}

#[derive(Deserialize)]
struct EnumerationElement {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "Item", default)]
    items: Vec<Item>,
}

#[derive(Deserialize)]
struct Item {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@value")]
    value: Option<i64>,
    #[serde(rename = "@description")]
    description: Option<String>,
}

#[derive(Deserialize)]
struct Variables {
    #[serde(rename = "$value", default)]
    variables: Vec<VariableElement>,
}

/// FMI 2.0 `ScalarVariable` or one of FMI 3.0's typed elements.
#[derive(Deserialize)]
enum VariableElement {
    ScalarVariable(Attributes),
    Float32(Attributes),
    Float64(Attributes),
    Int8(Attributes),
    UInt8(Attributes),
    Int16(Attributes),
    UInt16(Attributes),
    Int32(Attributes),
    UInt32(Attributes),
    Int64(Attributes),
    UInt64(Attributes),
    Boolean(Attributes),
    String(Attributes),
    Binary(Attributes),
    Clock(Attributes),
    Enumeration(Attributes),
    #[serde(other)]
    Unknown,
}

#[derive(Deserialize, Default)]
struct Attributes {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<u32>,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    // FMI 3.0 keeps these on the variable element, FMI 2.0 on its type child.
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "Dimension", default)]
    dimensions: Vec<DimensionElement>,
    /// FMI 3.0 String and Binary starts are child elements.
    #[serde(rename = "Start", default)]
    starts: Vec<StartElement>,
    #[serde(rename = "Real")]
    real: Option<TypeAttributes>,
    #[serde(rename = "Integer")]
    integer: Option<TypeAttributes>,
    #[serde(rename = "Boolean")]
    boolean: Option<TypeAttributes>,
    #[serde(rename = "String")]
    string: Option<TypeAttributes>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<TypeAttributes>,
}

#[derive(Deserialize)]
struct DimensionElement {
    #[serde(rename = "@start")]
    start: Option<u64>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<u32>,
}

#[derive(Deserialize)]
struct StartElement {
    #[serde(rename = "@value")]
    value: Option<String>,
}

#[derive(Deserialize)]
struct TypeAttributes {
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
}

#[derive(Deserialize)]
struct Structure {
    /// FMI 2.0
    #[serde(rename = "Outputs")]
    outputs: Option<Unknowns>,
    /// FMI 3.0
    #[serde(rename = "Output", default)]
    output: Vec<Unknown>,
}

#[derive(Deserialize)]
struct Unknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<Unknown>,
}

#[derive(Deserialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: Option<u32>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<u32>,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
}

fn numbers(list: &str) -> Result<Vec<u32>, std::num::ParseIntError> {
    list.split_whitespace().map(str::parse).collect()
}

/// Parse `xml`, the modelDescription.xml of `file` (named in errors).
pub fn parse(xml: &str, file: &str) -> Result<ModelInfo, Error> {
    let bad = |message: String| Error::Description { file: file.to_string(), message };
    let root: Root = quick_xml::de::from_str(xml).map_err(|e| bad(format!("not a readable model description: {e}")))?;
    let version = root.fmi_version.ok_or_else(|| bad("fmiModelDescription has no fmiVersion".into()))?;
    let fmi_major = match version.split('.').next() {
        Some("2") => 2,
        Some("3") => 3,
        _ => return Err(bad(format!("fmiVersion \"{version}\" is not supported (2.0 and 3.0 are)"))),
    };
    let token = if fmi_major == 2 { root.guid } else { root.token }
        .ok_or_else(|| bad(format!("fmiModelDescription has no {}", if fmi_major == 2 { "guid" } else { "instantiationToken" })))?;
    let cs = root.co_simulation.ok_or_else(|| {
        let offered: Vec<&str> =
            [(root.model_exchange.is_some(), "ModelExchange"), (root.scheduled_execution.is_some(), "ScheduledExecution")]
                .into_iter()
                .filter_map(|(has, name)| has.then_some(name))
                .collect();
        let model = root.model_name.clone().unwrap_or_else(|| "the FMU".into());
        bad(if offered.is_empty() {
            format!("{model} declares no interface (no CoSimulation element); the harness drives CoSimulation")
        } else {
            format!("{model} offers only {}; the harness drives CoSimulation", offered.join(" and "))
        })
    })?;
    let model_identifier = cs.model_identifier.ok_or_else(|| bad("CoSimulation has no modelIdentifier".into()))?;
    // It names the binary: a path or anything but a C identifier would load something else.
    let identifier = |s: &str| {
        let mut chars = s.chars();
        chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_') && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    if !identifier(&model_identifier) {
        return Err(bad(format!("modelIdentifier \"{model_identifier}\" is not a C identifier (it names the binary to load)")));
    }
    let elements = root.variables.ok_or_else(|| bad("no ModelVariables element".into()))?.variables;
    let mut variables = Vec::with_capacity(elements.len());
    let mut seen = std::collections::HashSet::new();
    for (i, element) in elements.into_iter().enumerate() {
        use VariableElement as E;
        let (type_name, a) = match element {
            E::ScalarVariable(a) => {
                let t = match (&a.real, &a.integer, &a.boolean, &a.string, &a.enumeration) {
                    (Some(_), ..) => "Real",
                    (_, Some(_), ..) => "Integer",
                    (_, _, Some(_), ..) => "Boolean",
                    (_, _, _, Some(_), _) => "String",
                    (.., Some(_)) => "Enumeration",
                    _ => return Err(bad(format!("ScalarVariable #{} has no type element", i + 1))),
                };
                (t, a)
            }
            E::Float32(a) => ("Float32", a),
            E::Float64(a) => ("Float64", a),
            E::Int8(a) => ("Int8", a),
            E::UInt8(a) => ("UInt8", a),
            E::Int16(a) => ("Int16", a),
            E::UInt16(a) => ("UInt16", a),
            E::Int32(a) => ("Int32", a),
            E::UInt32(a) => ("UInt32", a),
            E::Int64(a) => ("Int64", a),
            E::UInt64(a) => ("UInt64", a),
            E::Boolean(a) => ("Boolean", a),
            E::String(a) => ("String", a),
            E::Binary(a) => ("Binary", a),
            E::Clock(a) => ("Clock", a),
            E::Enumeration(a) => ("Enumeration", a),
            E::Unknown => ("Unknown", Attributes::default()),
        };
        let name = a.name.clone().ok_or_else(|| bad(format!("variable #{} ({type_name}) has no name", i + 1)))?;
        if !seen.insert(name.clone()) {
            return Err(bad(format!("variable name \"{name}\" is used twice (variable #{})", i + 1)));
        }
        let vr = a.value_reference.ok_or_else(|| bad(format!("variable \"{name}\" has no valueReference")))?;
        let typed = a.real.as_ref().or(a.integer.as_ref()).or(a.boolean.as_ref()).or(a.string.as_ref()).or(a.enumeration.as_ref());
        let ty = match type_name {
            "Real" | "Float64" => VarType::Real,
            "Float32" => VarType::Float32,
            "Int8" => VarType::Int8,
            "UInt8" => VarType::UInt8,
            "Int16" => VarType::Int16,
            "UInt16" => VarType::UInt16,
            "Integer" | "Int32" => VarType::Integer,
            "UInt32" => VarType::UInt32,
            "Int64" => VarType::Int64,
            "UInt64" => VarType::UInt64,
            "Enumeration" => VarType::Enumeration,
            "Boolean" => VarType::Boolean,
            "String" => VarType::String,
            "Binary" => VarType::Binary,
            _ => VarType::Other,
        };
        let dimensions = a
            .dimensions
            .iter()
            .map(|d| match (d.start, d.value_reference) {
                (Some(n), _) => Ok(Dimension::Fixed(n)),
                (None, Some(vr)) => Ok(Dimension::Parameter(vr)),
                (None, None) => Err(bad(format!("variable \"{name}\": a <Dimension> has neither start nor valueReference"))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let causality = match a.causality.as_deref() {
            None => Causality::Local,
            Some(c) => Causality::parse(c).ok_or_else(|| bad(format!("variable \"{name}\": causality \"{c}\" is not an FMI causality")))?,
        };
        let default_variability = if matches!(ty, VarType::Real) { Variability::Continuous } else { Variability::Discrete };
        let variability = match a.variability.as_deref() {
            None => default_variability,
            Some(v) => {
                Variability::parse(v).ok_or_else(|| bad(format!("variable \"{name}\": variability \"{v}\" is not an FMI variability")))?
            }
        };
        variables.push(VarInfo {
            name,
            vr,
            ty,
            type_name: type_name.to_string(),
            declared_type: a.declared_type.clone().or_else(|| typed.and_then(|t| t.declared_type.clone())),
            causality,
            variability,
            initial: a.initial.clone(),
            start: a
                .start
                .clone()
                .or_else(|| typed.and_then(|t| t.start.clone()))
                .or_else(|| a.starts.first().and_then(|s| s.value.clone())),
            unit: a.unit.clone().or_else(|| typed.and_then(|t| t.unit.clone())),
            min: a.min.clone().or_else(|| typed.and_then(|t| t.min.clone())),
            max: a.max.clone().or_else(|| typed.and_then(|t| t.max.clone())),
            description: a.description.clone(),
            dimensions,
        });
    }
    let mut enumerations = Vec::new();
    if let Some(types) = root.types {
        let named = types.simple.into_iter().filter_map(|s| {
            let description = s.description;
            s.enumeration.map(|mut e| {
                e.description = e.description.or(description);
                (s.name, e)
            })
        });
        let fmi3 = types.enumerations.into_iter().map(|e| (e.name.clone(), e));
        for (name, e) in named.chain(fmi3) {
            let name = name.ok_or_else(|| bad("an enumeration type has no name".into()))?;
            let item_descriptions = e.items.iter().map(|i| i.description.clone()).collect();
            let items = e
                .items
                .into_iter()
                .map(|i| match (i.name, i.value) {
                    (Some(n), Some(v)) => Ok((n, v)),
                    _ => Err(bad(format!("enumeration {name}: an Item lacks its name or integer value"))),
                })
                .collect::<Result<_, _>>()?;
            enumerations.push(EnumerationType { name, items, description: e.description, item_descriptions });
        }
    }
    let mut outputs = Vec::new();
    if let Some(structure) = root.structure {
        for u in structure.outputs.map(|o| o.unknowns).unwrap_or_default() {
            // FMI 2.0: 1-based indices into ModelVariables.
            let at = |index: u32| variables.get(index as usize - 1).map(|v: &VarInfo| v.vr);
            let index = u.index.ok_or_else(|| bad("ModelStructure/Outputs/Unknown has no index".into()))?;
            let vr =
                (index >= 1).then(|| at(index)).flatten().ok_or_else(|| bad(format!("Outputs/Unknown index {index} names no variable")))?;
            let deps = match u.dependencies {
                None => None,
                Some(d) => Some(
                    numbers(&d)
                        .map_err(|e| bad(format!("Outputs/Unknown index {index}: dependencies \"{d}\": {e}")))?
                        .into_iter()
                        .map(|i| (i >= 1).then(|| at(i)).flatten().ok_or_else(|| bad(format!("dependency index {i} names no variable"))))
                        .collect::<Result<Vec<_>, _>>()?,
                ),
            };
            outputs.push((vr, deps));
        }
        for u in structure.output {
            let vr = u.value_reference.ok_or_else(|| bad("ModelStructure/Output has no valueReference".into()))?;
            let deps = match u.dependencies {
                None => None,
                Some(d) => Some(numbers(&d).map_err(|e| bad(format!("Output {vr}: dependencies \"{d}\": {e}")))?),
            };
            outputs.push((vr, deps));
        }
    }
    let mut units = Vec::new();
    for u in root.units.map(|d| d.units).unwrap_or_default() {
        if let (Some(name), Some(base)) = (u.name, u.base) {
            units.push(Unit::from_attributes(&name, |k| base.attribute(k)).map_err(|m| bad(format!("UnitDefinitions: {m}")))?);
        }
    }
    Ok(ModelInfo {
        fmi_major,
        model_name: root.model_name.unwrap_or_else(|| model_identifier.clone()),
        description: root.description,
        model_identifier,
        token,
        can_handle_variable_step: cs.variable_step.unwrap_or(false),
        can_get_and_set_state: cs.get_set_state.unwrap_or(false),
        can_serialize_state: cs.serialize_state.unwrap_or(false),
        default_experiment: root.default_experiment.map(|e| DefaultExperiment {
            start_time: e.start_time,
            stop_time: e.stop_time,
            step_size: e.step_size,
        }),
        variables,
        enumerations,
        outputs,
        units,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_type_is_listed_at_its_index() {
        assert!(VarType::ALL.iter().enumerate().all(|(i, t)| *t as usize == i));
    }

    const FMI2: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}" vendorThing="ignored">
  <CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true"/>
  <VendorAnnotations><Tool name="x"><Whatever/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="7" causality="input"><Real start="1.5" unit="N"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="n" valueReference="4" causality="parameter" variability="fixed"><Integer start="2"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="5"><String start="x"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn fmi2_is_read_with_unknown_parts_ignored() {
        let m = parse(FMI2, "m.fmu").unwrap();
        assert_eq!((m.fmi_major, m.token.as_str(), m.model_identifier.as_str()), (2, "{g}", "M"));
        let u = m.variable("u").unwrap();
        assert_eq!((u.vr, u.ty, u.start.as_deref(), u.unit.as_deref()), (7, VarType::Real, Some("1.5"), Some("N")));
        assert_eq!(m.variable("n").unwrap().ty, VarType::Integer);
        assert_eq!(m.variable("n").unwrap().causality, Causality::Parameter);
        assert_eq!(m.variable("s").unwrap().ty, VarType::String);
        assert_eq!(m.outputs, vec![(3, Some(vec![7]))]);
        assert!(m.has_feedthrough(3));
        assert!(m.can_get_and_set_state && m.can_handle_variable_step);
    }

    #[test]
    fn fmi3_typed_elements_are_read() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
          <CoSimulation modelIdentifier="M3"/>
          <DefaultExperiment stopTime="4" stepSize="0.001"/>
          <ModelVariables>
            <Float64 name="time" valueReference="0" causality="independent"/>
            <Float64 name="x" valueReference="1" causality="output"><Dimension start="3"/></Float64>
            <Int32 name="k" valueReference="2" causality="parameter" start="4"/>
            <UInt16 name="w" valueReference="3"/>
            <Boolean name="b" valueReference="4" causality="output"/>
          </ModelVariables>
          <ModelStructure><Output valueReference="1" dependencies=""/><Output valueReference="4"/></ModelStructure>
        </fmiModelDescription>"#;
        let m = parse(xml, "m3.fmu").unwrap();
        assert_eq!(m.fmi_major, 3);
        assert!(m.variable("x").unwrap().is_array());
        assert_eq!(m.element_count(m.variable("x").unwrap()), Ok(3));
        assert_eq!(m.variable("k").unwrap().start.as_deref(), Some("4"));
        assert_eq!(m.variable("w").unwrap().ty, VarType::UInt16);
        assert_eq!(m.outputs, vec![(1, Some(vec![])), (4, None)]);
        assert!(!m.has_feedthrough(1));
        assert_eq!(m.default_experiment.unwrap().step_size, Some(0.001));
    }

    #[test]
    fn enumerations_of_both_versions_are_read_with_their_items() {
        let fmi2 = FMI2.replace(
            "<ModelVariables>",
            r#"<TypeDefinitions><SimpleType name="Fault"><Enumeration><Item name="none" value="0"/><Item name="zero" value="2"/></Enumeration></SimpleType></TypeDefinitions>
            <ModelVariables><ScalarVariable name="f" valueReference="9" causality="input"><Enumeration declaredType="Fault" start="0"/></ScalarVariable>"#,
        );
        let m = parse(&fmi2, "m.fmu").unwrap();
        let f = m.variable("f").unwrap();
        assert_eq!((f.ty, f.declared_type.as_deref()), (VarType::Enumeration, Some("Fault")));
        assert_eq!(m.enumeration(f).unwrap().value_of("zero"), Some(2));
        let fmi3 = r#"<fmiModelDescription fmiVersion="3.0" instantiationToken="{t}"><CoSimulation modelIdentifier="M"/>
            <TypeDefinitions><EnumerationType name="Mode"><Item name="off" value="1"/><Item name="on" value="7"/></EnumerationType></TypeDefinitions>
            <ModelVariables><Enumeration name="mode" valueReference="1" causality="parameter" variability="fixed" declaredType="Mode" start="7"/></ModelVariables>
        </fmiModelDescription>"#;
        let m = parse(fmi3, "m3.fmu").unwrap();
        let mode = m.variable("mode").unwrap();
        assert_eq!(m.enumeration(mode).unwrap().name_of(7), Some("on"));
        assert_eq!(m.enumeration(mode).unwrap().listing(), "1 off, 7 on");
    }

    #[test]
    fn an_fmu_without_co_simulation_is_refused_by_what_it_offers() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="Clocks" instantiationToken="{t}"><ScheduledExecution modelIdentifier="Clocks"/><ModelVariables/></fmiModelDescription>"#;
        let err = parse(xml, "c.fmu").unwrap_err().to_string();
        assert!(err.contains("Clocks offers only ScheduledExecution; the harness drives CoSimulation"), "{err}");
    }

    #[test]
    fn structural_parameters_size_arrays_and_strings_have_child_starts() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" instantiationToken="{t}"><CoSimulation modelIdentifier="M"/>
          <ModelVariables>
            <UInt64 name="n" valueReference="1" causality="structuralParameter" variability="fixed" start="4"/>
            <Float64 name="y" valueReference="2" causality="output"><Dimension valueReference="1"/><Dimension start="2"/></Float64>
            <String name="s" valueReference="3" causality="parameter" variability="fixed"><Start value="hello"/></String>
          </ModelVariables></fmiModelDescription>"#;
        let m = parse(xml, "m.fmu").unwrap();
        assert_eq!(m.element_count(m.variable("y").unwrap()), Ok(8));
        assert_eq!(m.variable("s").unwrap().start.as_deref(), Some("hello"));
        assert_eq!(m.variable("n").unwrap().causality, Causality::StructuralParameter);
    }

    #[test]
    fn missing_required_parts_are_errors_naming_them() {
        let cases = [
            ("<fmiModelDescription fmiVersion=\"2.0\"><CoSimulation modelIdentifier=\"M\"/><ModelVariables/></fmiModelDescription>", "no guid"),
            ("<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\"><ModelVariables/></fmiModelDescription>", "declares no interface (no CoSimulation element)"),
            ("<fmiModelDescription fmiVersion=\"1.0\" guid=\"g\"/>", "not supported"),
            ("<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\"><CoSimulation modelIdentifier=\"M\"/><ModelVariables><ScalarVariable name=\"a\"><Real/></ScalarVariable></ModelVariables></fmiModelDescription>", "\"a\" has no valueReference"),
            ("<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\"><CoSimulation", "not a readable model description"),
        ];
        for (xml, message) in cases {
            let err = parse(xml, "bad.fmu").unwrap_err().to_string();
            assert!(err.contains(message) && err.contains("bad.fmu"), "{err}");
        }
    }
}
