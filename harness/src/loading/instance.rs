//! An FMU instance as the master uses it: in this process ([`Local`]), or in a worker process
//! of its own ([`Isolated`]), where a crash, an `exit()` or a hang of the FMU becomes an error
//! instead of the master's end. The calls are the same either way.

use super::calls::{self, Function};
use super::description::{ModelInfo, VarType};
use super::fmu::Fmu;
use super::isolated::{Isolated, Isolation, WorkerPool};
use super::local::Local;
pub use super::values::{SavedState, StepEnd, Value};
use crate::Error;
use std::path::Path;
use std::sync::Arc;

// The in-process variant is the hot path: inline, no pointer to follow per call.
#[allow(clippy::large_enum_variant)]
enum Backend {
    Local(Local),
    Isolated(Box<Isolated>),
}

/// One FMU instance.
pub struct Instance {
    pub name: String,
    pub info: Arc<ModelInfo>,
    /// Where its in-process calls are recorded (`calls`): a worker names its own.
    slot: u32,
    /// Dropped by hand, so that freeing an in-process instance is recorded as its call.
    backend: std::mem::ManuallyDrop<Backend>,
}

/// The calls both backends have, forwarded; an in-process one recorded as `$function` while
/// it is under way.
macro_rules! forward {
    ($( $(#[$m:meta])* fn $name:ident(&mut self $(, $arg:ident : $ty:ty)*) -> $ret:ty = $function:expr; )*) => {$(
        $(#[$m])*
        pub fn $name(&mut self $(, $arg: $ty)*) -> $ret {
            match &mut *self.backend {
                Backend::Local(b) => {
                    let _call = calls::enter(self.slot, self.info.fmi_major, $function);
                    b.$name($($arg),*)
                }
                Backend::Isolated(b) => b.$name($($arg),*),
            }
        }
    )*};
}

impl Instance {
    /// Instantiate in this process.
    pub fn instantiate(fmu: &Fmu, name: &str) -> Result<Instance, Error> {
        let slot = calls::register(name);
        let local = {
            let _call = calls::enter(slot, fmu.info.fmi_major, Function::Instantiate);
            Local::instantiate(fmu, name)?
        };
        Ok(Instance { name: name.to_string(), info: fmu.info.clone(), slot, backend: std::mem::ManuallyDrop::new(Backend::Local(local)) })
    }

    /// Instantiate in a worker process of its own (the FMU is unpacked and loaded there, never
    /// in this process).
    pub fn isolated(path: &Path, name: &str, isolation: &Isolation) -> Result<Instance, Error> {
        let (isolated, info) = Isolated::spawn(path, name, isolation)?;
        Ok(Instance {
            name: name.to_string(),
            info,
            slot: u32::MAX,
            backend: std::mem::ManuallyDrop::new(Backend::Isolated(Box::new(isolated))),
        })
    }

    /// Instantiate in the next worker of `pool`, which it shares with other instances.
    pub fn isolated_in(pool: &mut WorkerPool, path: &Path, name: &str, isolation: &Isolation) -> Result<Instance, Error> {
        let (isolated, info) = Isolated::spawn_in_pool(pool, path, name, isolation)?;
        Ok(Instance {
            name: name.to_string(),
            info,
            slot: u32::MAX,
            backend: std::mem::ManuallyDrop::new(Backend::Isolated(Box::new(isolated))),
        })
    }

    /// Send the calls queued for the instance's worker (sets, a step) without waiting, so that
    /// workers step while the master goes on; nothing in this process.
    #[inline]
    pub fn post(&mut self) {
        if let Backend::Isolated(b) = &mut *self.backend {
            b.post();
        }
    }

    /// Whether the instance runs in a worker process.
    pub fn is_isolated(&self) -> bool {
        matches!(*self.backend, Backend::Isolated(_))
    }

    pub fn fmi_major(&self) -> u8 {
        self.info.fmi_major
    }

    forward! {
        /// `tolerance`: the relative tolerance the FMU's integrator is given, if any.
        fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>, tolerance: Option<f64>) -> Result<(), Error> = {
            calls::at_time(start);
            Function::EnterInitializationMode
        };
        fn exit_initialization_mode(&mut self) -> Result<(), Error> = Function::ExitInitializationMode;
        fn terminate(&mut self) -> Result<(), Error> = Function::Terminate;
        /// fmi2Reset / fmi3Reset.
        fn reset(&mut self) -> Result<(), Error> = Function::Reset;
        /// Get variables of one type that numbers hold exactly (every type but Int64, UInt64,
        /// String and Binary); `out` has one slot per value (array elements included).
        fn get_numbers(&mut self, ty: VarType, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> = Function::Get(ty);
        /// Set variables of one type from numbers (already checked to fit the type).
        fn set_numbers(&mut self, ty: VarType, vrs: &[u32], values: &[f64]) -> Result<(), Error> = Function::Set(ty);
        /// Get Int64, UInt64 (exactly), String or Binary variables; one slot per value.
        fn get_values(&mut self, ty: VarType, vrs: &[u32], out: &mut [Value]) -> Result<(), Error> = Function::Get(ty);
        /// Set Int64, UInt64, String or Binary variables (Int64/UInt64 already checked to fit).
        fn set_values(&mut self, ty: VarType, vrs: &[u32], values: &[Value]) -> Result<(), Error> = Function::Set(ty);
        /// Save the instance's state (needs canGetAndSetFMUstate).
        fn get_state(&mut self) -> Result<SavedState, Error> = Function::GetState;
        fn set_state(&mut self, state: &SavedState) -> Result<(), Error> = Function::SetState;
        fn free_state(&mut self, state: SavedState) -> Result<(), Error> = Function::FreeState;
        /// The bytes of a saved state (needs canSerializeFMUstate).
        fn serialize_state(&mut self, state: &SavedState) -> Result<Vec<u8>, Error> = Function::SerializeState;
        /// A state from bytes that [`Instance::serialize_state`] gave (of this model).
        fn deserialize_state(&mut self, bytes: &[u8]) -> Result<SavedState, Error> = Function::DeserializeState;
    }

    /// Gauss-Seidel's step: inlined, as [`Instance::begin_step`] is for Jacobi.
    #[inline(always)]
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<StepEnd, Error> {
        match &mut *self.backend {
            Backend::Local(b) => Self::step_here(b, self.slot, self.info.fmi_major, time, step),
            Backend::Isolated(b) => b.do_step(time, step),
        }
    }

    /// An in-process step, recorded with its time; the calls after it are at its end.
    #[inline(always)]
    fn step_here(local: &mut Local, slot: u32, major: u8, time: f64, step: f64) -> Result<StepEnd, Error> {
        calls::at_time(time);
        let ended = {
            let _call = calls::enter(slot, major, Function::DoStep);
            local.do_step(time, step)
        };
        calls::at_time(time + step);
        ended
    }

    /// Set Float64 variables: the hot path.
    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        match &mut *self.backend {
            Backend::Local(b) => {
                let _call = calls::enter(self.slot, self.info.fmi_major, Function::Set(VarType::Real));
                b.set_real(vrs, values)
            }
            Backend::Isolated(b) => b.set_numbers(VarType::Real, vrs, values),
        }
    }

    /// Get Float64 variables: the hot path.
    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Error> {
        match &mut *self.backend {
            Backend::Local(b) => {
                let _call = calls::enter(self.slot, self.info.fmi_major, Function::Get(VarType::Real));
                b.get_real(vrs, values)
            }
            Backend::Isolated(b) => b.get_numbers(VarType::Real, vrs, values),
        }
    }

    /// Start a step. In this process it is taken at once, and how it ended is returned; in
    /// a worker it runs while the master starts the steps of the others (so isolated
    /// components step in parallel under Jacobi), and `None` says to ask
    /// [`Instance::end_step`].
    #[inline(always)]
    pub fn begin_step(&mut self, time: f64, step: f64) -> Result<Option<StepEnd>, Error> {
        match &mut *self.backend {
            Backend::Local(b) => Self::step_here(b, self.slot, self.info.fmi_major, time, step).map(Some),
            Backend::Isolated(b) => b.begin_step(time, step).map(|()| None),
        }
    }

    /// How a step that [`Instance::begin_step`] left running ended.
    #[inline]
    pub fn end_step(&mut self) -> Result<StepEnd, Error> {
        match &mut *self.backend {
            Backend::Local(_) => Ok(StepEnd::Done),
            Backend::Isolated(b) => b.end_step(),
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let _call =
            matches!(*self.backend, Backend::Local(_)).then(|| calls::enter(self.slot, self.info.fmi_major, Function::FreeInstance));
        // SAFETY: the backend is dropped once, here, and never used again (`self` is going).
        unsafe { std::mem::ManuallyDrop::drop(&mut self.backend) };
    }
}
