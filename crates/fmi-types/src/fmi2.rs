//! FMI 2.0 (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), co-simulation functions.

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type FmuState = *mut c_void;
pub type ValueReference = c_uint;
pub type Real = f64;
pub type Integer = c_int;
pub type Boolean = c_int;
pub type Char = c_char;
pub type String = *const c_char;
pub type Byte = c_char;
pub type Status = c_int;
pub type Type = c_int;
pub type StatusKind = c_int;

pub const MODEL_EXCHANGE: Type = 0;
pub const CO_SIMULATION: Type = 1;
pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;

/// `fmi2StatusKind`.
pub const DO_STEP_STATUS: StatusKind = 0;
pub const PENDING_STATUS: StatusKind = 1;
pub const LAST_SUCCESSFUL_TIME: StatusKind = 2;
pub const TERMINATED: StatusKind = 3;

/// `fmi2CallbackLogger`: variadic, its message is a printf format.
pub type CallbackLogger = unsafe extern "C" fn(ComponentEnvironment, String, Status, String, String, ...);
pub type CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type StepFinished = unsafe extern "C" fn(ComponentEnvironment, Status);

/// `fmi2CallbackFunctions`. Every field may be NULL in a faulty host, hence the options.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<CallbackLogger>,
    pub allocate_memory: Option<CallbackAllocateMemory>,
    pub free_memory: Option<CallbackFreeMemory>,
    pub step_finished: Option<StepFinished>,
    pub component_environment: ComponentEnvironment,
}

pub type GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
pub type SetDebugLogging = unsafe extern "C" fn(Component, Boolean, usize, *const String) -> Status;
pub type Instantiate = unsafe extern "C" fn(String, Type, String, String, *const CallbackFunctions, Boolean, Boolean) -> Component;
pub type FreeInstance = unsafe extern "C" fn(Component);
pub type SetupExperiment = unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> Status;
/// EnterInitializationMode, ExitInitializationMode, Terminate, Reset, CancelStep.
pub type ComponentCall = unsafe extern "C" fn(Component) -> Status;
pub type GetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Real) -> Status;
pub type GetInteger = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Integer) -> Status;
pub type GetBoolean = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Boolean) -> Status;
pub type GetString = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut String) -> Status;
pub type SetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Real) -> Status;
pub type SetInteger = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer) -> Status;
pub type SetBoolean = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Boolean) -> Status;
pub type SetString = unsafe extern "C" fn(Component, *const ValueReference, usize, *const String) -> Status;
pub type GetFmuState = unsafe extern "C" fn(Component, *mut FmuState) -> Status;
pub type SetFmuState = unsafe extern "C" fn(Component, FmuState) -> Status;
pub type FreeFmuState = unsafe extern "C" fn(Component, *mut FmuState) -> Status;
pub type SerializedFmuStateSize = unsafe extern "C" fn(Component, FmuState, *mut usize) -> Status;
pub type SerializeFmuState = unsafe extern "C" fn(Component, FmuState, *mut Byte, usize) -> Status;
pub type DeSerializeFmuState = unsafe extern "C" fn(Component, *const Byte, usize, *mut FmuState) -> Status;
pub type GetDirectionalDerivative =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const ValueReference, usize, *const Real, *mut Real) -> Status;
pub type SetRealInputDerivatives = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer, *const Real) -> Status;
pub type GetRealOutputDerivatives = unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer, *mut Real) -> Status;
pub type DoStep = unsafe extern "C" fn(Component, Real, Real, Boolean) -> Status;
pub type GetStatus = unsafe extern "C" fn(Component, StatusKind, *mut Status) -> Status;
pub type GetRealStatus = unsafe extern "C" fn(Component, StatusKind, *mut Real) -> Status;
pub type GetIntegerStatus = unsafe extern "C" fn(Component, StatusKind, *mut Integer) -> Status;
pub type GetBooleanStatus = unsafe extern "C" fn(Component, StatusKind, *mut Boolean) -> Status;
pub type GetStringStatus = unsafe extern "C" fn(Component, StatusKind, *mut String) -> Status;
