//! FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`): every function of the API.

use std::ffi::{c_char, c_int, c_void};

pub type Instance = *mut c_void;
pub type InstanceEnvironment = *mut c_void;
pub type FmuState = *mut c_void;
pub type ValueReference = u32;
pub type Float32 = f32;
pub type Float64 = f64;
pub type Int8 = i8;
pub type UInt8 = u8;
pub type Int16 = i16;
pub type UInt16 = u16;
pub type Int32 = i32;
pub type UInt32 = u32;
pub type Int64 = i64;
pub type UInt64 = u64;
/// C99 `bool`. Read as a byte: a host's 2 must not be undefined behaviour in Rust.
pub type Boolean = u8;
pub type Char = c_char;
pub type String = *const c_char;
pub type Byte = u8;
pub type Binary = *const u8;
pub type Clock = u8;
pub type Status = c_int;
pub type DependencyKind = c_int;
pub type IntervalQualifier = c_int;

pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;

pub type LogMessageCallback = unsafe extern "C" fn(InstanceEnvironment, Status, String, String);
pub type IntermediateUpdateCallback =
    unsafe extern "C" fn(InstanceEnvironment, Float64, Boolean, Boolean, Boolean, Boolean, *mut Boolean, *mut Float64);
pub type ClockUpdateCallback = unsafe extern "C" fn(InstanceEnvironment);
pub type LockPreemptionCallback = unsafe extern "C" fn();
pub type UnlockPreemptionCallback = unsafe extern "C" fn();

pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
pub type SetDebugLogging = unsafe extern "C" fn(Instance, Boolean, usize, *const String) -> Status;
pub type InstantiateModelExchange =
    unsafe extern "C" fn(String, String, String, Boolean, Boolean, InstanceEnvironment, Option<LogMessageCallback>) -> Instance;
pub type InstantiateCoSimulation = unsafe extern "C" fn(
    String,
    String,
    String,
    Boolean,
    Boolean,
    Boolean,
    Boolean,
    *const ValueReference,
    usize,
    InstanceEnvironment,
    Option<LogMessageCallback>,
    Option<IntermediateUpdateCallback>,
) -> Instance;
pub type InstantiateScheduledExecution = unsafe extern "C" fn(
    String,
    String,
    String,
    Boolean,
    Boolean,
    InstanceEnvironment,
    Option<LogMessageCallback>,
    Option<ClockUpdateCallback>,
    Option<LockPreemptionCallback>,
    Option<UnlockPreemptionCallback>,
) -> Instance;
pub type FreeInstance = unsafe extern "C" fn(Instance);
pub type EnterInitializationMode = unsafe extern "C" fn(Instance, Boolean, Float64, Float64, Boolean, Float64) -> Status;
/// ExitInitializationMode, EnterEventMode, Terminate, Reset, EnterConfigurationMode,
/// ExitConfigurationMode, EvaluateDiscreteStates, EnterContinuousTimeMode, EnterStepMode.
pub type InstanceCall = unsafe extern "C" fn(Instance) -> Status;

/// `fmi3Get<T>(instance, valueReferences, nValueReferences, values, nValues)`.
pub type Getter<T> = unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut T, usize) -> Status;
/// `fmi3Set<T>(instance, valueReferences, nValueReferences, values, nValues)`.
pub type Setter<T> = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const T, usize) -> Status;
pub type GetBinary = unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut usize, *mut Binary, usize) -> Status;
pub type SetBinary = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const usize, *const Binary, usize) -> Status;
pub type GetClock = unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut Clock) -> Status;
pub type SetClock = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const Clock) -> Status;

pub type GetNumberOfVariableDependencies = unsafe extern "C" fn(Instance, ValueReference, *mut usize) -> Status;
pub type GetVariableDependencies =
    unsafe extern "C" fn(Instance, ValueReference, *mut usize, *mut ValueReference, *mut usize, *mut DependencyKind, usize) -> Status;
pub type GetFmuState = unsafe extern "C" fn(Instance, *mut FmuState) -> Status;
pub type SetFmuState = unsafe extern "C" fn(Instance, FmuState) -> Status;
pub type FreeFmuState = unsafe extern "C" fn(Instance, *mut FmuState) -> Status;
pub type SerializedFmuStateSize = unsafe extern "C" fn(Instance, FmuState, *mut usize) -> Status;
pub type SerializeFmuState = unsafe extern "C" fn(Instance, FmuState, *mut Byte, usize) -> Status;
pub type DeserializeFmuState = unsafe extern "C" fn(Instance, *const Byte, usize, *mut FmuState) -> Status;
/// GetDirectionalDerivative and GetAdjointDerivative.
pub type Derivative = unsafe extern "C" fn(
    Instance,
    *const ValueReference,
    usize,
    *const ValueReference,
    usize,
    *const Float64,
    usize,
    *mut Float64,
    usize,
) -> Status;
pub type GetIntervalDecimal = unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut Float64, *mut IntervalQualifier) -> Status;
pub type GetIntervalFraction =
    unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut UInt64, *mut UInt64, *mut IntervalQualifier) -> Status;
pub type GetShiftDecimal = unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut Float64) -> Status;
pub type GetShiftFraction = unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut UInt64, *mut UInt64) -> Status;
pub type SetIntervalDecimal = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const Float64) -> Status;
pub type SetIntervalFraction = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const UInt64, *const UInt64) -> Status;
pub type SetShiftDecimal = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const Float64) -> Status;
pub type SetShiftFraction = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const UInt64, *const UInt64) -> Status;
pub type UpdateDiscreteStates =
    unsafe extern "C" fn(Instance, *mut Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut Float64) -> Status;
pub type CompletedIntegratorStep = unsafe extern "C" fn(Instance, Boolean, *mut Boolean, *mut Boolean) -> Status;
pub type SetTime = unsafe extern "C" fn(Instance, Float64) -> Status;
pub type SetContinuousStates = unsafe extern "C" fn(Instance, *const Float64, usize) -> Status;
/// GetContinuousStateDerivatives, GetEventIndicators, GetContinuousStates, GetNominalsOfContinuousStates.
pub type GetStates = unsafe extern "C" fn(Instance, *mut Float64, usize) -> Status;
/// GetNumberOfEventIndicators, GetNumberOfContinuousStates.
pub type GetCount = unsafe extern "C" fn(Instance, *mut usize) -> Status;
pub type GetOutputDerivatives = unsafe extern "C" fn(Instance, *const ValueReference, usize, *const Int32, *mut Float64, usize) -> Status;
pub type DoStep =
    unsafe extern "C" fn(Instance, Float64, Float64, Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut Float64) -> Status;
pub type ActivateModelPartition = unsafe extern "C" fn(Instance, ValueReference, Float64) -> Status;
