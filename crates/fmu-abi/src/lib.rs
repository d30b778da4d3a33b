//! The FMI 2.0 and FMI 3.0 co-simulation ABI for every FMU of this project, written once.
//!
//! A model is a Rust type implementing [`Model`]: one table of its variables (name, start, unit,
//! description and the field it lives in), its physics (`initialize`, `update_outputs`,
//! `do_step`) and its state (`Clone + serde`, which gives FMU-state support). [`export_fmu!`]
//! turns such a type into a shared library that exports the complete FMI 2.0 co-simulation
//! symbol set and the complete FMI 3.0 symbol set. Like the Modelica Association's Reference
//! FMUs (`fmi2Functions.c`, `fmi3Functions.c`) the glue lives here and never in a model:
//!
//! - [`variable`]: the table a model declares, FMI enumerations ([`enumeration!`]);
//! - [`instance`]: the version-independent instance: FMI state machine, get/set by value
//!   reference with checks, stepping, FMU state; [`handle`]: the live-instance registry;
//! - [`fmi2`], [`fmi3`]: the generic `extern "C"` bodies; every one catches unwinding, checks
//!   its pointers and lengths and returns an error status instead of crashing;
//! - [`description`]: modelDescription.xml for both versions, generated from the table, and
//!   the GUID / instantiationToken derived from it;
//! - [`logging`], [`ffi`], [`units`], [`resource`]: log categories and the host's logger, C
//!   argument conversion, SI units, resource URIs.

pub mod call;
pub mod description;
pub mod ffi;
pub mod fmi2;
pub mod fmi3;
pub mod handle;
pub mod instance;
pub mod logging;
pub mod resource;
pub mod units;
pub mod variable;

/// What the unit tests of more than one module share.
#[cfg(test)]
mod testing {
    /// The test models' default experiment.
    pub const EXPERIMENT: crate::DefaultExperiment = crate::DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 };

    crate::enumeration! {
        /// A test enumeration whose values are not 0, 1, ... (2 is its second item).
        pub enum Mode: "Mode", "how fast" {
            #[default]
            Slow = 0 => "slow", "slowly",
            Fast = 2 => "fast", "quickly",
        }
    }
}

pub use fmi_types;
pub use variable::{Access, Causality, EnumItem, EnumType, Enumeration, Initial, Value, Variability, Variable};

/// The experiment a model suggests (`DefaultExperiment` in the model description).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// A co-simulation model: variables, physics and state. The FMI glue is generic over it.
///
/// `Default` gives the fields the table does not hold (internal state, zeroed: `initialize`
/// derives them); [`Model::new`] is the model with every table start value applied, which is
/// what an FMU instance starts from.
pub trait Model: Default + Clone + serde::Serialize + serde::de::DeserializeOwned + Send + 'static {
    /// modelIdentifier and modelName (UpperCamelCase), also the shared library's file name.
    const NAME: &'static str;
    /// One sentence for the model description.
    const DESCRIPTION: &'static str;
    const DEFAULT_EXPERIMENT: DefaultExperiment;
    /// Declared as canHandleVariableCommunicationStepSize.
    const CAN_HANDLE_VARIABLE_STEP_SIZE: bool = true;

    /// The variable table, in value-reference order (the first entry gets value reference 1).
    fn variables() -> Vec<Variable<Self>>;

    /// The model with the table's start values: what an instance starts from.
    fn new() -> Self {
        let mut model = Self::default();
        for variable in Self::variables() {
            variable.apply_start(&mut model);
        }
        model
    }

    /// Derive the initial state from the parameters and check them. Called in initialization
    /// mode whenever a value was set, and once more on leaving it.
    fn initialize(&mut self) -> Result<(), String> {
        Ok(())
    }

    /// The start time of the run (fmi2SetupExperiment / fmi3EnterInitializationMode), for
    /// models whose outputs are functions of time.
    fn set_start_time(&mut self, _time: f64) {}

    /// Compute the outputs from the state and the inputs.
    fn update_outputs(&mut self) {}

    /// Refuse a step the model would not finish in bounded work (too many internal samples,
    /// say), before anything changes: the instance stays usable. The default takes any step.
    fn check_step(&self, _time: f64, _step: f64) -> Result<(), String> {
        Ok(())
    }

    /// Advance the state from `time` to `time + step` with the inputs held constant. Static
    /// maps (controllers without state) keep the default, which does nothing.
    fn do_step(&mut self, _time: f64, _step: f64) -> Result<(), String> {
        Ok(())
    }
}

/// Export a [`Model`] as an FMU: every FMI 2.0 co-simulation function, every FMI 3.0 function,
/// and `fmu_abi_model_description` (the packager reads the model description from the binary,
/// so the packaged XML and the GUID the binary checks can never disagree).
///
/// Use once per cdylib crate: `fmu_abi::export_fmu!(TwoMass);`
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::export_fmi2!($model);
        $crate::export_fmi3!($model);

        /// Writes the model description for FMI major version `major` (2 or 3) into `buffer`
        /// (NUL-terminated) when `size` is large enough; returns the size needed, or 0 on error.
        ///
        /// # Safety
        /// `buffer` must be null or hold `size` writable bytes.
        #[no_mangle]
        pub unsafe extern "C" fn fmu_abi_model_description(
            major: ::std::os::raw::c_int,
            buffer: *mut ::std::os::raw::c_char,
            size: usize,
        ) -> usize {
            // SAFETY: the caller's contract is this function's.
            unsafe { $crate::description::write_to_buffer::<$model>(major, buffer, size) }
        }

        #[cfg(test)]
        mod fmu_abi_committed_descriptions {
            #[allow(unused_imports)]
            use super::*;
            /// The committed modelDescriptions/ files are what this code generates.
            #[test]
            fn committed_model_descriptions_match_the_code() {
                $crate::description::assert_committed::<$model>(&$crate::description::committed_root(env!("CARGO_MANIFEST_DIR")));
            }
        }
    };
}

/// Export one C function, check its type against the `fmi_types` signature, and run its body.
/// The SAFETY of every body: the host passes FMI arguments, which each body checks as far as C
/// allows (NULL, counts, handles) before using them.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fn {
    ($name:ident: $ty:ty = ($($arg:ident: $argty:ty),*) $(-> $ret:ty)? $body:block) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $argty),*) $(-> $ret)? {
            // SAFETY: see the macro's comment.
            #[allow(unused_unsafe)]
            unsafe { $body }
        }
        const _: $ty = $name;
    };
}
