//! The FMI cross-check rules (fmi-cross-check, rules 4.1): a reference run's options
//! (`<Model>_ref.opt`) and input signals (`<Model>_in.csv`), as a run takes them.
//!
//! The rules' CSV (their Appendix B): a header of double-quoted variable names, `time` first;
//! then numbers only (Booleans 0 and 1, enumerations by value); time never decreasing, a time
//! written twice for a jump (the first row its left limit, the second its right one); at most
//! 1 MB. Continuous inputs are interpolated linearly between rows.

use crate::loading::{Causality, VarType};
use crate::manipulator::{Action, Event, EventValue, Scenario};
use crate::observer::MemoryObserver;
use crate::system::System;
use crate::Error;
use serde::Serialize;
use std::path::Path;

/// The rules' size cap on every CSV file, "1 Megabyte" [bytes] (fmpy's validation reads it as 10^6).
pub const MAX_CSV_BYTES: u64 = 1_000_000;

/// `<Model>_ref.opt`: the settings that reproduce a reference result.
#[derive(Clone, Debug, PartialEq)]
pub struct RefOpt {
    pub start_time: f64,
    pub stop_time: f64,
    /// 0 means a variable-step solver (a co-simulation run then keeps its own step).
    pub step_size: f64,
    pub rel_tol: f64,
    pub abs_tol: Option<f64>,
}

impl RefOpt {
    pub fn read(path: &Path) -> Result<RefOpt, Error> {
        let text = std::fs::read_to_string(path).map_err(Error::io("reading", path))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Lines `Name, value`; StartTime, StopTime, StepSize and RelTol are required, AbsTol is
    /// read, other names (SolverType, OutputIntervalLength) are left to their readers.
    pub fn parse(text: &str, file: &str) -> Result<RefOpt, Error> {
        let bad = |line: Option<usize>, message: String| Error::Data { file: file.to_string(), line, message };
        let mut values: Vec<(&str, f64)> = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.split("//").next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let (name, value) = line.split_once(',').ok_or_else(|| bad(Some(i + 1), format!("\"{line}\" is not \"Name, value\"")))?;
            let name = name.trim();
            if matches!(name, "StartTime" | "StopTime" | "StepSize" | "RelTol" | "AbsTol") {
                let x: f64 = value.trim().parse().map_err(|_| bad(Some(i + 1), format!("{name}: \"{}\" is not a number", value.trim())))?;
                if !x.is_finite() {
                    return Err(bad(Some(i + 1), format!("{name} = {x} is not finite")));
                }
                values.push((name, x));
            }
        }
        let get = |name: &str| values.iter().rev().find(|(n, _)| *n == name).map(|(_, x)| *x);
        let required = |name: &str| get(name).ok_or_else(|| bad(None, format!("{name} is missing")));
        let opt = RefOpt {
            start_time: required("StartTime")?,
            stop_time: required("StopTime")?,
            step_size: required("StepSize")?,
            rel_tol: required("RelTol")?,
            abs_tol: get("AbsTol"),
        };
        if !(opt.stop_time > opt.start_time) {
            return Err(bad(None, format!("StopTime {} must be after StartTime {}", opt.stop_time, opt.start_time)));
        }
        if !(opt.step_size >= 0.0 && opt.step_size <= opt.stop_time - opt.start_time) {
            return Err(bad(None, format!("StepSize {} must be in [0, StopTime - StartTime]", opt.step_size)));
        }
        if !(opt.rel_tol > 0.0) {
            return Err(bad(None, format!("RelTol {} must be positive", opt.rel_tol)));
        }
        Ok(opt)
    }

    /// The file's text, as `parse` reads it back.
    pub fn to_text(&self) -> String {
        let mut text = format!(
            "StartTime, {:?}\nStopTime, {:?}\nStepSize, {:?}\nRelTol, {:?}\n",
            self.start_time, self.stop_time, self.step_size, self.rel_tol
        );
        if let Some(a) = self.abs_tol {
            text += &format!("AbsTol, {a:?}\n");
        }
        text
    }
}

/// Input signals: a time column and one column per input.
#[derive(Clone, Debug)]
pub struct InputTable {
    file: String,
    time: Vec<f64>,
    /// (name as written, values by row).
    columns: Vec<(String, Vec<f64>)>,
}

impl InputTable {
    pub fn read(path: &Path) -> Result<InputTable, Error> {
        let file = path.display().to_string();
        let bad = |line: Option<usize>, message: String| Error::Data { file: file.clone(), line, message };
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(|e| bad(None, e.to_string()))?;
        let names: Vec<String> = reader.headers().map_err(|e| bad(Some(1), e.to_string()))?.iter().map(str::to_string).collect();
        if names.len() < 2 {
            return Err(bad(Some(1), "the header names no input after the time".into()));
        }
        let mut time = Vec::new();
        let mut columns: Vec<(String, Vec<f64>)> = names[1..].iter().map(|n| (n.clone(), Vec::new())).collect();
        for record in reader.records() {
            let record = record.map_err(|e| bad(e.position().map(|p| p.line() as usize), e.to_string()))?;
            let line = record.position().map(|p| p.line() as usize);
            if record.len() != names.len() {
                return Err(bad(line, format!("{} values for {} columns", record.len(), names.len())));
            }
            let mut row = record.iter().zip(&names).map(|(cell, name)| {
                cell.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(line, format!("{name}: \"{cell}\" is not a finite number (the rules allow numbers only)")))
            });
            let t = row.next().unwrap_or_else(|| unreachable!("at least two columns"))?;
            if time.last().is_some_and(|&last| t < last) {
                return Err(bad(line, format!("time {t} is before the row above's {}", time.last().copied().unwrap_or(t))));
            }
            time.push(t);
            for (column, value) in columns.iter_mut().zip(row) {
                column.1.push(value?);
            }
        }
        if time.is_empty() {
            return Err(bad(None, "no rows".into()));
        }
        Ok(InputTable { file, time, columns })
    }

    /// Column `j` at time `t`: a continuous one interpolated linearly, a discrete one held from
    /// the last row at or before `t`. At a time written twice the later row holds from then on;
    /// before the first row the first value holds, after the last the last.
    pub fn value(&self, j: usize, t: f64, continuous: bool) -> f64 {
        let (time, y) = (&self.time, &self.columns[j].1);
        // The rows at or before t.
        let after = time.partition_point(|&s| s <= t);
        match after {
            0 => y[0],
            n if n == time.len() => y[n - 1],
            n if !continuous || time[n] == time[n - 1] => y[n - 1],
            n => {
                let (t0, t1) = (time[n - 1], time[n]);
                y[n - 1] + (y[n] - y[n - 1]) * (t - t0) / (t1 - t0)
            }
        }
    }

    /// Apply the table to `system`: each input's value at the start becomes its start value
    /// (set before initialization, as an importer of the rules sets it), and the returned
    /// scenario overrides it at each tick `start + k·step` (k = 1..=ticks) where it changes. A
    /// column names an input as `instance.variable`, or bare when the system is a single FMU.
    pub fn apply(&self, system: &mut System, start: f64, step: f64, ticks: u64) -> Result<Scenario, Error> {
        let bad = |message: String| Error::Data { file: self.file.clone(), line: Some(1), message };
        let mut events = Vec::new();
        let mut starts = Vec::new();
        let infos = system.descriptions()?;
        for (j, (name, _)) in self.columns.iter().enumerate() {
            let (component, variable) = match system.single_fmu() {
                Some(c) => (c, name.strip_prefix(&format!("{}.", c.name)).unwrap_or(name)),
                None => {
                    let c = system
                        .components
                        .iter()
                        .filter(|c| name.starts_with(&format!("{}.", c.name)))
                        .max_by_key(|c| c.name.len())
                        .ok_or_else(|| bad(format!("column \"{name}\" names no instance.variable of the system")))?;
                    (c, &name[c.name.len() + 1..])
                }
            };
            let info = infos.of(component);
            let inputs = || {
                info.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.as_str()).collect::<Vec<_>>().join(", ")
            };
            let v = info
                .variable(variable)
                .filter(|v| v.causality == Causality::Input)
                .ok_or_else(|| bad(format!("column \"{name}\" is not an input of {} (its inputs: {})", component.name, inputs())))?;
            let continuous = matches!(v.ty, VarType::Real | VarType::Float32);
            let typed = |x: f64| if continuous || x.fract() != 0.0 { EventValue::Number(x) } else { EventValue::Integer(x as i128) };
            let mut last = self.value(j, start, continuous);
            starts.push((component.name.clone(), variable.to_string(), typed(last)));
            for k in 1..=ticks {
                let t = start + k as f64 * step;
                let x = self.value(j, t, continuous);
                if x != last {
                    events.push(Event {
                        time: Some(t),
                        when: None,
                        model: component.name.clone(),
                        variable: variable.to_string(),
                        action: Action::Override(typed(x)),
                        index: events.len() + 1,
                    });
                    last = x;
                }
            }
        }
        for (instance, variable, value) in starts {
            if let Some(c) = system.components.iter_mut().find(|c| c.name == instance) {
                c.overrides.push((variable, value.as_parameter()));
            }
        }
        Ok(Scenario::from_events(&self.file, events))
    }
}

/// Reads a CSV of numbers with a header (`time` first), as the peers' runs write it.
pub fn read_trace(path: &Path) -> Result<MemoryObserver, Error> {
    let file = path.display().to_string();
    let bad = |line: Option<usize>, message: String| Error::Data { file: file.clone(), line, message };
    let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(|e| bad(None, e.to_string()))?;
    let names: Vec<String> = reader.headers().map_err(|e| bad(Some(1), e.to_string()))?.iter().map(str::to_string).collect();
    let mut trace = MemoryObserver::from_rows(names.iter().skip(1).cloned().collect(), vec![], &[]);
    for record in reader.records() {
        let record = record.map_err(|e| bad(None, e.to_string()))?;
        let line = record.position().map(|p| p.line() as usize);
        // A value a tool cannot give (NaN, a blank) reads as NaN: it then disagrees.
        let numbers: Vec<f64> = record.iter().map(|cell| cell.parse().unwrap_or(f64::NAN)).collect();
        if numbers.len() != names.len() {
            return Err(bad(line, format!("{} values for {} columns", numbers.len(), names.len())));
        }
        trace.push(numbers[0], &numbers[1..]);
    }
    Ok(trace)
}

/// How far one tool's signal may be from the harness's: `atol + rtol · range`, the range being
/// the harness's max − min of that signal.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Band {
    pub rtol: f64,
    pub atol: f64,
}

/// One signal of one tool against the harness's run.
#[derive(Clone, Debug, Serialize)]
pub struct Agreement {
    pub signal: String,
    /// Their row i is our row i + shift (inferred: the shift within the bound that fits best).
    pub shift: i64,
    /// The largest difference at that shift, over the rows both have.
    pub error: f64,
    pub allowed: f64,
    pub pass: bool,
    /// The first time at which the difference exceeds what is allowed.
    pub first_miss: Option<f64>,
}

/// `theirs` against `ours` signal by signal: for each, the shift in `-max_shift..=max_shift`
/// rows with the least largest difference (the smaller shift on a tie), so that what differs
/// by design (a delay, labels one step apart, an extra set/get pass) is found from the data
/// and reported rather than assumed. A signal that `theirs` lacks fails with an infinite error.
pub fn compare(ours: &MemoryObserver, theirs: &MemoryObserver, band: Band, max_shift: i64) -> Vec<Agreement> {
    ours.columns
        .iter()
        .enumerate()
        .map(|(j, signal)| {
            let reference: Vec<f64> = ours.rows().map(|r| r[j]).collect();
            let range = reference.iter().fold(f64::NEG_INFINITY, |m, x| m.max(*x)) - reference.iter().fold(f64::INFINITY, |m, x| m.min(*x));
            let allowed = band.atol + band.rtol * range.abs();
            let Some(k) = theirs.columns.iter().position(|c| c == signal) else {
                return Agreement { signal: signal.clone(), shift: 0, error: f64::INFINITY, allowed, pass: false, first_miss: None };
            };
            let other: Vec<f64> = theirs.rows().map(|r| r[k]).collect();
            // Rows i of theirs and i + s of ours, where both exist; NaN counts as infinitely far.
            let (other, reference) = (&other, &reference);
            let differences = move |s: i64| {
                let n = reference.len() as i64;
                (0..other.len() as i64).filter(move |i| (0..n).contains(&(i + s))).map(move |i| {
                    let d = (other[i as usize] - reference[(i + s) as usize]).abs();
                    (i, if d.is_nan() { f64::INFINITY } else { d })
                })
            };
            let worst = |s: i64| differences(s).map(|(_, d)| d).fold(0.0, f64::max);
            let shift = (-max_shift..=max_shift).min_by(|a, b| worst(*a).total_cmp(&worst(*b)).then(a.abs().cmp(&b.abs()))).unwrap_or(0);
            let error = worst(shift);
            let first_miss = differences(shift).find(|(_, d)| *d > allowed).map(|(i, _)| theirs.time[i as usize]);
            Agreement { signal: signal.clone(), shift, error, allowed, pass: error <= allowed, first_miss }
        })
        .collect()
}

/// `text` safe inside HTML text and attribute values (the reports and the artefacts' pages).
pub fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_read_back_what_they_write_and_name_what_is_wrong() {
        let opt = RefOpt { start_time: 0.0, stop_time: 4.0, step_size: 1e-3, rel_tol: 1e-8, abs_tol: Some(1e-10) };
        assert_eq!(RefOpt::parse(&opt.to_text(), "m_ref.opt").unwrap(), opt);
        // Comments and other names (SolverType) are left alone, as in the rules' example.
        let text = "StartTime, 0.0 // s\nStopTime, 2\nStepSize, 0.01\nRelTol, 0.0001\nSolverType, FixedStep\n";
        assert_eq!(RefOpt::parse(text, "m_ref.opt").unwrap().stop_time, 2.0);
        let missing = RefOpt::parse("StartTime, 0\nStopTime, 1\nStepSize, 0.1\n", "m_ref.opt").unwrap_err().to_string();
        assert_eq!(missing, "m_ref.opt: RelTol is missing");
        let bad = RefOpt::parse("StartTime, 0\nStopTime, x\n", "m_ref.opt").unwrap_err().to_string();
        assert_eq!(bad, "m_ref.opt:2: StopTime: \"x\" is not a number");
    }

    #[test]
    fn inputs_interpolate_hold_and_jump_at_a_repeated_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("in.csv");
        std::fs::write(&path, "\"time\",\"u\"\n0,0\n1,1\n1,3\n2,5\n").unwrap();
        let table = InputTable::read(&path).unwrap();
        let (continuous, discrete) = (|t| table.value(0, t, true), |t| table.value(0, t, false));
        assert_eq!([continuous(-1.0), continuous(0.5), continuous(1.0), continuous(1.5), continuous(9.0)], [0.0, 0.5, 3.0, 4.0, 5.0]);
        assert_eq!([discrete(0.5), discrete(1.0), discrete(1.99)], [0.0, 3.0, 3.0]);
    }

    #[test]
    fn the_shift_that_fits_is_found_and_a_planted_difference_is_not_shifted_away() {
        let trace = |values: Vec<f64>| {
            let rows: Vec<Vec<f64>> = values.iter().map(|v| vec![*v]).collect();
            MemoryObserver::from_rows(vec!["a.y".into()], (0..values.len()).map(|i| i as f64 * 0.1).collect(), &rows)
        };
        let ours = trace((0..50).map(|i| (i as f64 * 0.3).sin()).collect());
        // Two steps late (a chain of two Jacobi delays): their row i is our row i - 2.
        let late = trace((0..50).map(|i| ((i as f64 - 2.0) * 0.3).sin()).collect());
        let band = Band { rtol: 1e-9, atol: 1e-12 };
        let found = &compare(&ours, &late, band, 3)[0];
        assert_eq!((found.shift, found.pass), (-2, true));
        assert!(found.error <= 1e-15);
        let off = trace((0..50).map(|i| (i as f64 * 0.3).sin() + if i >= 30 { 0.01 } else { 0.0 }).collect());
        let planted = &compare(&ours, &off, band, 3)[0];
        assert!(!planted.pass && (planted.error - 0.01).abs() < 1e-12, "{planted:?}");
        assert_eq!(planted.first_miss, Some(3.0));
        let mut missing = ours.clone();
        missing.columns = vec!["b.z".into()];
        assert!(compare(&ours, &missing, band, 3)[0].error.is_infinite());
    }
}
