//! Everything that can go wrong, each variant naming what failed and where.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading or writing a file. The cause is in the message, and is not also the error's
    /// `source()`: a chain printed whole (`{:#}`) would say it twice.
    #[error("{action} {}: {cause}", path.display())]
    Io { action: &'static str, path: PathBuf, cause: std::io::Error },
    /// An output that would destroy something, or clash with another run's (`crate::output`).
    #[error("output {}: {message}", path.display())]
    Output { path: PathBuf, message: String },
    /// An FMU archive or binary that cannot be used.
    #[error("{}: {message}", path.display())]
    Load { path: PathBuf, message: String },
    /// A model description that cannot be read.
    #[error("{file}: modelDescription.xml: {message}")]
    Description { file: String, message: String },
    /// A system file (SSD, SSP, SSV) that cannot be read or resolved, with the line.
    #[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    System { file: String, line: Option<usize>, message: String },
    /// A data file of the cross-check rules (input signals, reference options), with the line.
    #[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Data { file: String, line: Option<usize>, message: String },
    /// A scenario file or event.
    #[error("{file}: {message}")]
    Scenario { file: String, message: String },
    /// A call of an FMU instance that did not return OK or Warning.
    #[error("instance \"{instance}\": {function} returned {status}{}{}",
        time.map(|t| format!(" at t = {t} s")).unwrap_or_default(),
        if log.is_empty() { String::new() } else { format!("; its log:\n  {}", log.join("\n  ")) })]
    Fmu { instance: String, function: String, status: String, time: Option<f64>, log: Vec<String> },
    /// Something an FMU does not offer (a function, a capability).
    #[error("instance \"{instance}\": {what}")]
    Unsupported { instance: String, what: String },
    /// Run settings that do not fit the system: times, step, rates, `--set` assignments.
    #[error("{0}")]
    Settings(String),
    /// A variable asked to be recorded that cannot be.
    #[error("observed variable \"{variable}\": {message}")]
    Observe { variable: String, message: String },
    /// Initialization or stepping that cannot go on (an algebraic loop that does not settle).
    #[error("{}{message}", time.map(|t| format!("at t = {t} s: ")).unwrap_or_default())]
    Algorithm { time: Option<f64>, message: String },
    /// A plot that cannot be drawn.
    #[error("plotting {}: {message}", path.display())]
    Plot { path: PathBuf, message: String },
    /// A parameter search that cannot run.
    #[error("tune: {0}")]
    Tune(String),
    /// An isolated instance's worker process that ended (a crash, an exit, a kill after the call
    /// timeout) while the master waited for `function`.
    #[error("instance \"{instance}\" died ({how}) in {function}{}{}",
        time.map(|t| format!(" at t = {t} s")).unwrap_or_default(),
        if log.is_empty() { String::new() } else { format!("; its last log lines:\n  {}", log.join("\n  ")) })]
    Died { instance: String, function: String, how: String, time: Option<f64>, log: Vec<String> },
    /// An output that is NaN or infinite, named by the instance that produced it.
    #[error("instance \"{instance}\": output {variable} is {value}{} (`allow_non_finite` lets it through)",
        time.map(|t| format!(" at t = {t} s")).unwrap_or_default())]
    NonFinite { instance: String, variable: String, value: f64, time: Option<f64> },
    /// The run was stopped by a signal (SIGINT, SIGTERM, SIGHUP) at a step boundary.
    #[error("stopped by signal {signal} at t = {time} s")]
    Interrupted { signal: i32, time: f64 },
}

impl Error {
    /// The same error, stamped with the simulation time it happened at.
    pub fn at(self, t: f64) -> Error {
        match self {
            Error::Fmu { instance, function, status, time: None, log } => Error::Fmu { instance, function, status, time: Some(t), log },
            Error::Algorithm { time: None, message } => Error::Algorithm { time: Some(t), message },
            Error::NonFinite { instance, variable, value, time: None } => Error::NonFinite { instance, variable, value, time: Some(t) },
            Error::Died { instance, function, how, time: None, log } => Error::Died { instance, function, how, time: Some(t), log },
            other => other,
        }
    }

    pub(crate) fn io(action: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |cause| Error::Io { action, path, cause }
    }
}

pub type Result<T> = std::result::Result<T, Error>;

/// The settings a message names, in backticks, as the library spells them (`Settings`,
/// `ReadOptions`, `output::Rules` fields, the parameter bindings), and the command line's
/// flags for them: a front end shows its own words ([`in_terms`]).
pub const SETTINGS_AND_FLAGS: [(&str, &str); 6] = [
    ("`allow_non_finite`", "--allow-non-finite"),
    ("`max_ticks`", "--max-steps"),
    ("`set`", "--set"),
    ("`follow_links`", "--force"),
    ("`max_unpacked_size`", "--max-unpacked-size"),
    ("`allow_outside_sources`", "--allow-outside-sources"),
];

/// A message with the settings it names in a front end's words (`terms`: the library's name,
/// the front end's), e.g. the command line's flags ([`SETTINGS_AND_FLAGS`]).
pub fn in_terms(message: &str, terms: &[(&str, &str)]) -> String {
    terms.iter().fold(message.to_string(), |m, (ours, theirs)| m.replace(ours, theirs))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The library names its own settings; the command line shows its flags for them.
    #[test]
    fn a_message_names_the_setting_and_the_command_line_shows_its_flag() {
        let e = Error::NonFinite { instance: "m".into(), variable: "y".into(), value: f64::NAN, time: Some(0.5) }.to_string();
        assert!(e.ends_with("(`allow_non_finite` lets it through)"), "{e}");
        assert!(!e.contains("--"), "{e}");
        let shown = in_terms(&e, &SETTINGS_AND_FLAGS);
        assert!(shown.ends_with("(--allow-non-finite lets it through)"), "{shown}");
        for (ours, flag) in SETTINGS_AND_FLAGS {
            assert!(ours.starts_with('`') && ours.ends_with('`') && flag.starts_with("--"));
        }
    }
}
