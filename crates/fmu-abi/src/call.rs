//! One exported call on an instance (every `fmi2*`/`fmi3*` body runs through [`guard`]): the
//! handle looked up in the registry (`handle`), the call run on the `Instance` with unwinding
//! caught, its failure logged and its status returned. Apart from both, so that the registry
//! and the state machine do not import each other.

use crate::instance::{Instance, Result, State, Status};
use crate::logging::LOG_CALLS;
use crate::Model;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Run one exported call on an instance: catch unwinding, log the failure, return the status.
/// A panic puts the instance into the `Error` state. A handle that is not a live instance of
/// this model (NULL, foreign, freed) is refused without being dereferenced.
///
/// # Safety
/// The host must not call the same instance from two threads at once (FMI 2.0 §2.1.4,
/// FMI 3.0 §2.2.1), so that the instance is borrowed exclusively here.
pub unsafe fn guard<M: Model>(handle: *mut c_void, function: &str, call: impl FnOnce(&mut Instance<M>) -> Result<Status>) -> Status {
    // SAFETY: exclusive use is the caller's contract.
    let Some(instance) = (unsafe { crate::handle::get::<M>(handle) }) else {
        return Status::Error;
    };
    if instance.log_mask & LOG_CALLS != 0 {
        instance.log(Status::Ok, "logCalls", function);
    }
    match catch_unwind(AssertUnwindSafe(|| call(&mut *instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(failure)) => {
            let category = if failure.status >= Status::Error { "logStatusError" } else { "logStatusWarning" };
            instance.log(failure.status, category, &format!("{function}: {}", failure.message));
            failure.status
        }
        Err(payload) => {
            instance.state = State::Error;
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            instance.log(Status::Error, "logStatusError", &format!("{function}: the model panicked: {message}"));
            Status::Error
        }
    }
}
