//! A model's variable table: what the model description lists and what get/set reach.
//!
//! Value references are assigned by position: the independent variable `time` is 0 and the
//! model's n-th variable is n (1-based), so a table can never hold a duplicate reference.

/// FMI causality, the same words in FMI 2.0 and 3.0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// Field accessor of a Float64 variable.
pub type F64Field<M> = Box<dyn Fn(&mut M) -> &mut f64 + Send + Sync>;
/// Field accessor of an Int32 variable.
pub type I32Field<M> = Box<dyn Fn(&mut M) -> &mut i32 + Send + Sync>;
/// Field accessor of a Boolean variable.
pub type BoolField<M> = Box<dyn Fn(&mut M) -> &mut bool + Send + Sync>;

/// Where a variable's value lives in the model, and so its FMI type.
pub enum Access<M> {
    Float64(F64Field<M>),
    Int32(I32Field<M>),
    Boolean(BoolField<M>),
}

impl<M> Access<M> {
    /// The FMI 3.0 type name (FMI 2.0: Real, Integer, Boolean).
    pub fn type_name(&self) -> &'static str {
        match self {
            Access::Float64(_) => "Float64",
            Access::Int32(_) => "Int32",
            Access::Boolean(_) => "Boolean",
        }
    }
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
    /// For outputs: the names of the inputs it depends on directly (feedthrough).
    pub depends_on: Vec<&'static str>,
}

impl<M> Variable<M> {
    fn new(
        name: impl Into<String>,
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
        unit: &'static str,
        description: impl Into<String>,
        access: Access<M>,
    ) -> Self {
        Variable {
            name: name.into(),
            causality,
            variability,
            initial,
            unit: (!unit.is_empty()).then_some(unit),
            description: description.into(),
            access,
            depends_on: Vec::new(),
        }
    }

    /// A fixed Float64 parameter whose start value is the field's value in `M::default()`.
    /// `unit` is a name from [`crate::units`], or "" for none.
    pub fn parameter(
        name: impl Into<String>,
        unit: &'static str,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static,
    ) -> Self {
        let access = Access::Float64(Box::new(field));
        Self::new(name, Causality::Parameter, Variability::Fixed, Some(Initial::Exact), unit, description, access)
    }

    /// A continuous Float64 input (start value from `M::default()`).
    pub fn input(
        name: impl Into<String>,
        unit: &'static str,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static,
    ) -> Self {
        let access = Access::Float64(Box::new(field));
        Self::new(name, Causality::Input, Variability::Continuous, None, unit, description, access)
    }

    /// A continuous Float64 output computed by the model (initial = calculated, no start).
    pub fn output(
        name: impl Into<String>,
        unit: &'static str,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut f64 + Send + Sync + 'static,
    ) -> Self {
        let access = Access::Float64(Box::new(field));
        Self::new(name, Causality::Output, Variability::Continuous, Some(Initial::Calculated), unit, description, access)
    }

    /// A fixed Int32 parameter.
    pub fn integer_parameter(
        name: impl Into<String>,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut i32 + Send + Sync + 'static,
    ) -> Self {
        let access = Access::Int32(Box::new(field));
        Self::new(name, Causality::Parameter, Variability::Fixed, Some(Initial::Exact), "", description, access)
    }

    /// A discrete Int32 input (modes, fault codes).
    pub fn integer_input(
        name: impl Into<String>,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut i32 + Send + Sync + 'static,
    ) -> Self {
        let access = Access::Int32(Box::new(field));
        Self::new(name, Causality::Input, Variability::Discrete, None, "", description, access)
    }

    /// A fixed Boolean parameter.
    pub fn boolean_parameter(
        name: impl Into<String>,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut bool + Send + Sync + 'static,
    ) -> Self {
        let access = Access::Boolean(Box::new(field));
        Self::new(name, Causality::Parameter, Variability::Fixed, Some(Initial::Exact), "", description, access)
    }

    /// A discrete Boolean output (flags).
    pub fn boolean_output(
        name: impl Into<String>,
        description: impl Into<String>,
        field: impl Fn(&mut M) -> &mut bool + Send + Sync + 'static,
    ) -> Self {
        let access = Access::Boolean(Box::new(field));
        Self::new(name, Causality::Output, Variability::Discrete, Some(Initial::Calculated), "", description, access)
    }

    /// Make a parameter tunable: settable between steps.
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Declare the inputs this output depends on within the same step (direct feedthrough).
    pub fn depends_on(mut self, inputs: &[&'static str]) -> Self {
        self.depends_on = inputs.to_vec();
        self
    }

    /// True where the variable has a start value (and so may be set before initialization).
    pub fn has_start(&self) -> bool {
        self.causality == Causality::Input || matches!(self.initial, Some(Initial::Exact | Initial::Approx))
    }
}

/// A value read from a variable, for descriptions and messages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Float64(f64),
    Int32(i32),
    Boolean(bool),
}

impl<M> Variable<M> {
    /// Read this variable's value from a model.
    pub fn read(&self, model: &mut M) -> Value {
        match &self.access {
            Access::Float64(f) => Value::Float64(*f(model)),
            Access::Int32(f) => Value::Int32(*f(model)),
            Access::Boolean(f) => Value::Boolean(*f(model)),
        }
    }
}
