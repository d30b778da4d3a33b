//! Log categories and the host's logger. FMI 2.0's logger is variadic and takes the instance
//! name; FMI 3.0's is not and does not.

use fmi_types::{fmi2, fmi3};
use std::ffi::{c_void, CString};

/// The log categories every FMU declares (name, description).
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "Initialization, reset and termination"),
    ("logStatusWarning", "Calls that returned a warning"),
    ("logStatusError", "Calls that returned an error; always logged"),
    ("logCalls", "Every call of the FMI interface"),
];
pub(crate) const LOG_ALL: u8 = 0b1111;
pub(crate) const LOG_ERROR: u8 = 0b0100;
pub(crate) const LOG_CALLS: u8 = 0b1000;

pub(crate) fn category_bit(name: &str) -> Option<u8> {
    LOG_CATEGORIES.iter().position(|(n, _)| *n == name).map(|i| 1 << i)
}

/// The host's logger.
#[derive(Clone, Copy)]
pub enum LogSink {
    None,
    Fmi2 { callback: fmi2::CallbackLogger, environment: *mut c_void },
    Fmi3 { callback: fmi3::LogMessageCallback, environment: *mut c_void },
}

/// Send one message to the host's logger. FMI 2.0's logger is variadic: the message goes in as
/// the argument of a "%s" format, never as the format itself. FMI 3.0's logger has no instance
/// name, so the message starts with it.
pub fn emit(sink: LogSink, instance_name: &CString, status: i32, category: &str, message: &str) {
    let category = CString::new(category).unwrap_or_default();
    match sink {
        LogSink::None => {}
        LogSink::Fmi2 { callback, environment } => {
            let message = CString::new(message.replace('\0', "")).unwrap_or_default();
            // SAFETY: the host gave us this callback and environment for exactly this call;
            // every string is NUL-terminated and outlives the call.
            unsafe { callback(environment, instance_name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), message.as_ptr()) }
        }
        LogSink::Fmi3 { callback, environment } => {
            let text = format!("{}: {message}", instance_name.to_string_lossy());
            let message = CString::new(text.replace('\0', "")).unwrap_or_default();
            // SAFETY: as above.
            unsafe { callback(environment, status, category.as_ptr(), message.as_ptr()) }
        }
    }
}
