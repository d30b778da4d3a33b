//! The C types and function signatures of the FMI 2.0 co-simulation API and of the FMI 3.0 API,
//! declared once. The exporter (`fmu-abi`) checks its symbols against them at compile time; the
//! importer (`harness`) and the C-ABI tests load symbols with them.

pub mod fmi2;
pub mod fmi3;

/// FMI causality, the same words in FMI 2.0 and 3.0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    StructuralParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    /// The variable attribute's word, if it is one.
    pub fn parse(text: &str) -> Option<Causality> {
        Some(match text {
            "parameter" => Causality::Parameter,
            "calculatedParameter" => Causality::CalculatedParameter,
            "structuralParameter" => Causality::StructuralParameter,
            "input" => Causality::Input,
            "output" => Causality::Output,
            "local" => Causality::Local,
            "independent" => Causality::Independent,
            _ => return None,
        })
    }

    /// The word of the model description.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::StructuralParameter => "structuralParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

impl std::fmt::Display for Causality {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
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

impl Variability {
    /// The variable attribute's word, if it is one.
    pub fn parse(text: &str) -> Option<Variability> {
        Some(match text {
            "constant" => Variability::Constant,
            "fixed" => Variability::Fixed,
            "tunable" => Variability::Tunable,
            "discrete" => Variability::Discrete,
            "continuous" => Variability::Continuous,
            _ => return None,
        })
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// Status codes, the same numbers in FMI 2.0 (`fmi2Status`) and FMI 3.0 (`fmi3Status`).
pub mod status {
    use std::ffi::c_int;
    pub const OK: c_int = 0;
    pub const WARNING: c_int = 1;
    pub const DISCARD: c_int = 2;
    pub const ERROR: c_int = 3;
    pub const FATAL: c_int = 4;
    /// FMI 2.0 only (asynchronous steps).
    pub const PENDING: c_int = 5;

    /// The status's name as the standards spell it.
    pub fn name(status: c_int) -> &'static str {
        ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"].get(status as usize).copied().unwrap_or("unknown status")
    }
}
