//! A model's variable table: what the model description lists, what get/set reach, and the start
//! value each variable has in a new instance. Each variable is declared once, in one row:
//!
//! ```ignore
//! V::parameter("P_s", 21e6, "Pa", "Supply pressure", |m| &mut m.supply_pressure),
//! V::enumeration_input("fault_A", ActuatorFault::None, "Fault of actuator A", |m| &mut m.fault[0]),
//! ```
//!
//! Value references are assigned by position: the independent variable `time` is 0 and the
//! model's n-th variable is n (1-based), so a table can never hold a duplicate reference.

use std::sync::Arc;

pub use fmi_types::{Causality, Variability};

/// FMI `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// One named value of an FMI enumeration type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EnumItem {
    pub name: String,
    pub value: i64,
    pub description: String,
}

/// An FMI enumeration type (FMI 2.0 `SimpleType`/`Enumeration`, FMI 3.0 `EnumerationType`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EnumType {
    pub name: String,
    pub description: String,
    pub items: Vec<EnumItem>,
}

impl EnumType {
    /// A type from (name, value, description) items.
    pub fn new(name: impl Into<String>, description: impl Into<String>, items: impl IntoIterator<Item = (String, i64, String)>) -> Self {
        let items = items.into_iter().map(|(name, value, description)| EnumItem { name, value, description }).collect();
        EnumType { name: name.into(), description: description.into(), items }
    }

    pub fn item(&self, value: i64) -> Option<&EnumItem> {
        self.items.iter().find(|i| i.value == value)
    }

    /// "0 none, 1 stuck, ..." for messages.
    pub fn listing(&self) -> String {
        self.items.iter().map(|i| format!("{} {}", i.value, i.name)).collect::<Vec<_>>().join(", ")
    }
}

/// A Rust enum that is an FMI enumeration; implemented by [`enumeration!`](crate::enumeration).
pub trait Enumeration: Copy + Send + Sync + 'static {
    fn enum_type() -> EnumType;
    fn value(self) -> i64;
    fn from_value(value: i64) -> Option<Self>;
}

/// Declare a Rust enum that is also an FMI enumeration type, with named, described items:
///
/// ```ignore
/// fmu_abi::enumeration! {
///     /// What a sensor does wrong.
///     pub enum SensorFault: "SensorFault", "Fault of a joint sensor" {
///         #[default] None = 0 => "none", "healthy",
///         Stuck = 1 => "stuck", "holds its last reading",
///     }
/// }
/// ```
#[macro_export]
macro_rules! enumeration {
    ($(#[$meta:meta])* $vis:vis enum $name:ident : $type_name:literal, $description:literal {
        $($(#[$item_meta:meta])* $item:ident = $value:literal => $item_name:literal, $item_description:literal),+ $(,)?
    }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, ::serde::Serialize, ::serde::Deserialize)]
        $vis enum $name {
            $($(#[$item_meta])* $item = $value),+
        }

        impl $crate::Enumeration for $name {
            fn enum_type() -> $crate::EnumType {
                $crate::EnumType::new($type_name, $description, [$(($item_name.to_string(), $value, $item_description.to_string())),+])
            }
            fn value(self) -> i64 {
                self as i64
            }
            fn from_value(value: i64) -> Option<Self> {
                match value {
                    $($value => Some($name::$item),)+
                    _ => None,
                }
            }
        }

        /// The item's name in the model description.
        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(match self {
                    $($name::$item => $item_name,)+
                })
            }
        }
    };
}

/// Field accessor of a variable of Rust type `T`.
pub type Field<M, T> = Box<dyn Fn(&mut M) -> &mut T + Send + Sync>;
/// An enumeration's value, read and written as its integer.
pub type EnumGet<M> = Box<dyn Fn(&mut M) -> i64 + Send + Sync>;
pub type EnumSet<M> = Box<dyn Fn(&mut M, i64) + Send + Sync>;

/// Where a variable's value lives in the model, and so its FMI type.
pub enum Access<M> {
    Float64(Field<M, f64>),
    Int32(Field<M, i32>),
    Boolean(Field<M, bool>),
    /// An enumeration: read and written as its integer value, which `set` is only given once
    /// it was checked to be an item of `ty`.
    Enumeration {
        ty: Arc<EnumType>,
        get: EnumGet<M>,
        set: EnumSet<M>,
    },
}

impl<M> Access<M> {
    /// The FMI 3.0 type name (FMI 2.0: Real, Integer, Boolean, Enumeration).
    pub fn type_name(&self) -> &'static str {
        match self {
            Access::Float64(_) => "Float64",
            Access::Int32(_) => "Int32",
            Access::Boolean(_) => "Boolean",
            Access::Enumeration { .. } => "Enumeration",
        }
    }
}

/// A value read from a variable, or a start value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Float64(f64),
    Int32(i32),
    Boolean(bool),
    Enumeration(i64),
}

/// One variable of a model: metadata for the description plus the field it reads and writes.
pub struct Variable<M> {
    pub name: String,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` leaves the attribute out (required for inputs and the independent variable).
    pub initial: Option<Initial>,
    pub unit: Option<&'static str>,
    pub description: String,
    pub access: Access<M>,
    /// The value a new instance holds; `None` for calculated variables.
    pub start: Option<Value>,
    /// For outputs: the names of the inputs it depends on directly (feedthrough).
    pub depends_on: Vec<String>,
    /// For Float64 and Int32 parameters: the declared `min` and `max` (both inclusive), within
    /// which the model computes finite outputs; a value outside is refused when it is set.
    pub range: Option<(f64, f64)>,
}

/// xs:double text that reads back to the same f64.
pub fn format_f64(x: f64) -> String {
    if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The name of a model's integrator tolerance ([`Variable::integrator_tolerance`]).
pub const RTOL: &str = "rtol";

/// (causality, variability, initial) of the row kinds below.
const PARAMETER: (Causality, Variability, Option<Initial>) = (Causality::Parameter, Variability::Fixed, Some(Initial::Exact));
const CONTINUOUS_INPUT: (Causality, Variability, Option<Initial>) = (Causality::Input, Variability::Continuous, None);
const DISCRETE_INPUT: (Causality, Variability, Option<Initial>) = (Causality::Input, Variability::Discrete, None);
const CONTINUOUS_OUTPUT: (Causality, Variability, Option<Initial>) =
    (Causality::Output, Variability::Continuous, Some(Initial::Calculated));
const DISCRETE_OUTPUT: (Causality, Variability, Option<Initial>) = (Causality::Output, Variability::Discrete, Some(Initial::Calculated));

impl<M: 'static> Variable<M> {
    fn new(
        name: impl Into<String>,
        (causality, variability, initial): (Causality, Variability, Option<Initial>),
        unit: &'static str,
        description: impl Into<String>,
        access: Access<M>,
        start: Option<Value>,
    ) -> Self {
        Variable {
            name: name.into(),
            causality,
            variability,
            initial,
            unit: (!unit.is_empty()).then_some(unit),
            description: description.into(),
            access,
            start,
            depends_on: Vec::new(),
            range: None,
        }
    }

    fn float64(field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static) -> Access<M> {
        Access::Float64(Box::new(field))
    }

    /// A fixed Float64 parameter. `unit` is a name from [`crate::units`], or "" for none.
    pub fn parameter(
        name: impl Into<String>,
        start: f64,
        unit: &'static str,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, PARAMETER, unit, description, Self::float64(field), Some(Value::Float64(start)))
    }

    /// A continuous Float64 input.
    pub fn input(
        name: impl Into<String>,
        start: f64,
        unit: &'static str,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, CONTINUOUS_INPUT, unit, description, Self::float64(field), Some(Value::Float64(start)))
    }

    /// A continuous Float64 output computed by the model (initial = calculated, no start).
    pub fn output(
        name: impl Into<String>,
        unit: &'static str,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, CONTINUOUS_OUTPUT, unit, description, Self::float64(field), None)
    }

    /// A fixed Int32 parameter (a count, a seed).
    pub fn integer_parameter(
        name: impl Into<String>,
        start: i32,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut i32 + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, PARAMETER, "", description, Access::Int32(Box::new(field)), Some(Value::Int32(start)))
    }

    /// A discrete Int32 output (a count).
    pub fn integer_output(
        name: impl Into<String>,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut i32 + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, DISCRETE_OUTPUT, "", description, Access::Int32(Box::new(field)), None)
    }

    /// A fixed Boolean parameter.
    pub fn boolean_parameter(
        name: impl Into<String>,
        start: bool,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut bool + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, PARAMETER, "", description, Access::Boolean(Box::new(field)), Some(Value::Boolean(start)))
    }

    /// A discrete Int32 input (an index another FMU sets).
    pub fn integer_input(
        name: impl Into<String>,
        start: i32,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut i32 + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, DISCRETE_INPUT, "", description, Access::Int32(Box::new(field)), Some(Value::Int32(start)))
    }

    /// A discrete Boolean input (a flag another FMU raises).
    pub fn boolean_input(
        name: impl Into<String>,
        start: bool,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut bool + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, DISCRETE_INPUT, "", description, Access::Boolean(Box::new(field)), Some(Value::Boolean(start)))
    }

    /// A discrete Boolean output (a flag).
    pub fn boolean_output(
        name: impl Into<String>,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut bool + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, DISCRETE_OUTPUT, "", description, Access::Boolean(Box::new(field)), None)
    }

    fn enumeration<E: Enumeration>(field: impl Fn(&mut M) -> &mut E + Send + Sync + 'static) -> Access<M> {
        let field = Arc::new(field);
        let writer = field.clone();
        Access::Enumeration {
            ty: Arc::new(E::enum_type()),
            get: Box::new(move |m| field(m).value()),
            // Only called with a checked item, so the fallback never applies.
            set: Box::new(move |m, v| {
                if let Some(e) = E::from_value(v) {
                    *writer(m) = e;
                }
            }),
        }
    }

    /// A fixed enumeration parameter (a design, a mode).
    pub fn enumeration_parameter<E: Enumeration>(
        name: impl Into<String>,
        start: E,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut E + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, PARAMETER, "", description, Self::enumeration(field), Some(Value::Enumeration(start.value())))
    }

    /// A discrete enumeration input (a fault a scenario switches).
    pub fn enumeration_input<E: Enumeration>(
        name: impl Into<String>,
        start: E,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut E + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, DISCRETE_INPUT, "", description, Self::enumeration(field), Some(Value::Enumeration(start.value())))
    }

    /// A discrete enumeration output (a status, a diagnosis).
    pub fn enumeration_output<E: Enumeration>(
        name: impl Into<String>,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut E + Send + Sync + 'static,
    ) -> Self {
        Self::new(name, DISCRETE_OUTPUT, "", description, Self::enumeration(field), None)
    }

    /// A discrete enumeration output whose items are only known at run time (one per sensor of
    /// an n-joint arm, say), held as its integer value.
    pub fn enumeration_output_of(
        name: impl Into<String>,
        ty: EnumType,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut i64 + Send + Sync + 'static,
    ) -> Self {
        let field = Arc::new(field);
        let writer = field.clone();
        let access = Access::Enumeration { ty: Arc::new(ty), get: Box::new(move |m| *field(m)), set: Box::new(move |m, v| *writer(m) = v) };
        Self::new(name, DISCRETE_OUTPUT, "", description, access, None)
    }

    /// Fixed parameters of a physics struct `T` the model holds in a field (`outer`), from rows
    /// of (name, start, unit, description, (min, max), field of `T`): physics crates describe
    /// their parameters so without depending on this crate. `whose` starts each description.
    #[allow(clippy::type_complexity)]
    pub fn parameters_of<T: 'static>(
        rows: Vec<(String, f64, &'static str, String, (f64, f64), Box<dyn Fn(&mut T) -> &mut f64 + Send + Sync>)>,
        whose: &str,
        outer: impl Fn(&mut M) -> &mut T + Copy + Send + Sync + 'static,
    ) -> Vec<Self> {
        rows.into_iter()
            .map(|(name, start, unit, description, (min, max), inner)| {
                let description = if whose.is_empty() { description } else { format!("{whose}: {description}") };
                Self::parameter(name, start, unit, description, move |m| inner(outer(m))).within((min, max))
            })
            .collect()
    }

    /// The model's integrator tolerance `rtol` within `range`: where an importer's tolerance
    /// goes (toleranceDefined, `Instance::setup_experiment`), if it is within the range.
    pub fn integrator_tolerance(start: f64, range: (f64, f64), field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static) -> Self {
        let what = "Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)";
        Self::parameter(RTOL, start, "", what, field).within(range)
    }

    /// Declare a Float64 or Int32 parameter's `min` and `max` (inclusive): the values within
    /// which the model computes finite outputs (the C-ABI tests step every FMU at each of them).
    /// The FMU refuses a value outside when it is set, naming the variable and the range.
    pub fn within(mut self, (min, max): (f64, f64)) -> Self {
        self.range = Some((min, max));
        self
    }

    /// Declare that this output depends on no input within the same step.
    pub fn without_feedthrough(mut self) -> Self {
        self.depends_on.clear();
        self
    }

    /// Make a parameter tunable: settable between steps.
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Declare the inputs this output depends on within the same step (direct feedthrough).
    pub fn depends_on<S: AsRef<str>>(mut self, inputs: &[S]) -> Self {
        self.depends_on = inputs.iter().map(|s| s.as_ref().to_string()).collect();
        self
    }
}

impl<M> Variable<M> {
    /// Why `value` is outside the declared range, if it is.
    pub fn out_of_range(&self, value: f64) -> Option<String> {
        let (min, max) = self.range?;
        let text = format_f64;
        (!(min..=max).contains(&value))
            .then(|| format!("{} is outside its declared range [{}, {}] (min and max)", text(value), text(min), text(max)))
    }

    /// True where the variable has a start value (and so may be set before initialization).
    pub fn has_start(&self) -> bool {
        self.start.is_some()
    }

    /// Read this variable's value from a model.
    pub fn read(&self, model: &mut M) -> Value {
        match &self.access {
            Access::Float64(f) => Value::Float64(*f(model)),
            Access::Int32(f) => Value::Int32(*f(model)),
            Access::Boolean(f) => Value::Boolean(*f(model)),
            Access::Enumeration { get, .. } => Value::Enumeration(get(model)),
        }
    }

    /// Write the start value (if any) into a model.
    pub fn apply_start(&self, model: &mut M) {
        match (&self.access, self.start) {
            (Access::Float64(f), Some(Value::Float64(x))) => *f(model) = x,
            (Access::Int32(f), Some(Value::Int32(x))) => *f(model) = x,
            (Access::Boolean(f), Some(Value::Boolean(x))) => *f(model) = x,
            (Access::Enumeration { set, .. }, Some(Value::Enumeration(x))) => set(model, x),
            _ => {}
        }
    }
}
