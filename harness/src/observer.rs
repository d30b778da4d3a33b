//! Observation: what a run records. [`Probes`] say where each recorded column reads (a
//! published output's slot, or what an input is given); sinks take the rows. CSV follows the
//! fmi-cross-check layout: a header of quoted names, `"time"` first and `"instance.variable"`
//! after, then one row per observed tick. Rows are written as they come, so a run that fails
//! keeps everything up to the failure.

use crate::loading::Causality;
use crate::wiring::{type_index, Network};
use crate::Error;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// What an observed column reads.
enum Probe {
    Slot(usize),
    Input { node: usize, ty: usize, index: usize },
}

/// The recorded columns of a run and where each reads.
pub struct Probes {
    pub columns: Vec<String>,
    probes: Vec<Probe>,
    row: Vec<f64>,
}

impl Probes {
    /// Resolve "instance.variable" names (`None`: every output of every component) against
    /// the network, publishing the outputs and adding the inputs they need.
    pub fn new(observe: Option<&[String]>, network: &mut Network) -> Result<Probes, Error> {
        let wanted: Vec<String> = match observe {
            Some(list) => list.to_vec(),
            None => network
                .names
                .iter()
                .zip(&network.nodes)
                .flat_map(|(n, node)| {
                    node.instance
                        .fmu
                        .info
                        .variables
                        .iter()
                        .filter(|v| v.causality == Causality::Output && type_index(v.ty).is_some() && !v.is_array)
                        .map(move |v| format!("{n}.{}", v.name))
                })
                .collect(),
        };
        let mut probes = Vec::with_capacity(wanted.len());
        for full in &wanted {
            let bad = |message: String| Error::Observe { variable: full.clone(), message };
            let (node, var) =
                network.split(full).ok_or_else(|| bad(format!("no instance of that name (instances: {})", network.names.join(", "))))?;
            let v = network.variable(node, &var).ok_or_else(|| bad(format!("{} has no variable \"{var}\"", network.names[node])))?;
            let ty = type_index(v.ty).ok_or_else(|| bad(format!("it has type {}, which cannot be recorded", v.type_name)))?;
            probes.push(match v.causality {
                Causality::Output => Probe::Slot(network.output_slot(node, ty, v.vr)),
                Causality::Input => Probe::Input { node, ty, index: network.nodes[node].ports[ty].input(v.vr) },
                other => return Err(bad(format!("it is a {other}; outputs and inputs can be observed"))),
            });
        }
        let row = vec![0.0; probes.len()];
        Ok(Probes { columns: wanted, probes, row })
    }

    /// The current row.
    #[inline]
    pub fn read(&mut self, network: &Network) -> &[f64] {
        for (value, probe) in self.row.iter_mut().zip(&self.probes) {
            *value = match *probe {
                Probe::Slot(slot) => network.values[slot],
                Probe::Input { node, ty, index } => network.nodes[node].ports[ty].input_value(index, &network.values),
            };
        }
        &self.row
    }
}

pub trait Observer {
    /// Called once with the names of the observed variables (without "time").
    fn start(&mut self, columns: &[String]) -> Result<(), Error>;
    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error>;
    /// Called at the end of a run, also one that failed.
    fn finish(&mut self) -> Result<(), Error> {
        Ok(())
    }
}

/// A CSV file written as `<path>.partial` and renamed to `<path>` when the run ends (also a
/// failed or interrupted one), so a reader never takes a half-written file for a result. The
/// buffer is flushed at least every [`CsvObserver::FLUSH_EVERY`], so a process killed hard
/// loses at most that much of its rows (they are in the `.partial` file).
pub struct CsvObserver {
    path: PathBuf,
    partial: PathBuf,
    out: BufWriter<std::fs::File>,
    line: String,
    /// Rows until the clock is read again, and how many rows that is each time: adapted so that
    /// the clock is read about every 10 ms whatever the row rate.
    until_check: u32,
    check_every: u32,
    checked: std::time::Instant,
    flushed: std::time::Instant,
}

/// A CSV field: quoted, inner quotes doubled (RFC 4180).
fn quoted(field: &str) -> String {
    format!("\"{}\"", field.replace('"', "\"\""))
}

impl CsvObserver {
    pub const FLUSH_EVERY: std::time::Duration = std::time::Duration::from_millis(100);

    pub fn create(path: &Path) -> Result<CsvObserver, Error> {
        let mut partial = path.as_os_str().to_owned();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        let file = std::fs::File::create(&partial).map_err(Error::io("creating", &partial))?;
        Ok(CsvObserver {
            path: path.to_path_buf(),
            partial,
            out: BufWriter::with_capacity(1 << 16, file),
            line: String::new(),
            until_check: 1,
            check_every: 1,
            checked: std::time::Instant::now(),
            flushed: std::time::Instant::now(),
        })
    }

    /// Where the rows are while the run goes on.
    pub fn partial_path(&self) -> &Path {
        &self.partial
    }

    fn io(&self, e: std::io::Error) -> Error {
        Error::Io { action: "writing", path: self.partial.clone(), source: e }
    }
}

impl Observer for CsvObserver {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        let header: Vec<String> = std::iter::once("time").chain(columns.iter().map(String::as_str)).map(quoted).collect();
        writeln!(self.out, "{}", header.join(",")).map_err(|e| self.io(e))
    }

    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        use std::fmt::Write as _;
        self.line.clear();
        let _ = write!(self.line, "{time:?}");
        for v in values {
            let _ = write!(self.line, ",{v:?}");
        }
        self.line.push('\n');
        let line = std::mem::take(&mut self.line);
        let result = self.out.write_all(line.as_bytes()).map_err(|e| self.io(e));
        self.line = line;
        self.until_check -= 1;
        if self.until_check == 0 {
            let now = std::time::Instant::now();
            let since = now - self.checked;
            self.check_every =
                if since < std::time::Duration::from_millis(10) { (self.check_every * 2).min(4096) } else { (self.check_every / 2).max(1) };
            (self.until_check, self.checked) = (self.check_every, now);
            if now - self.flushed >= Self::FLUSH_EVERY {
                self.out.flush().map_err(|e| self.io(e))?;
                self.flushed = now;
            }
        }
        result
    }

    fn finish(&mut self) -> Result<(), Error> {
        self.out.flush().map_err(|e| self.io(e))?;
        std::fs::rename(&self.partial, &self.path).map_err(Error::io("renaming the results to", &self.path))
    }
}

/// Keeps every observed row in memory (tests, tuning, plots).
#[derive(Default, Debug)]
pub struct MemoryObserver {
    pub columns: Vec<String>,
    pub time: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
}

impl MemoryObserver {
    /// The series of one column.
    pub fn series(&self, column: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == column)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }

    /// The same record with only `columns`, in that order.
    pub fn select(&self, columns: &[String]) -> Result<MemoryObserver, Error> {
        let index: Vec<usize> = columns
            .iter()
            .map(|w| {
                self.columns.iter().position(|c| c == w).ok_or_else(|| Error::Observe {
                    variable: w.clone(),
                    message: "it is not recorded (add it to the observed variables)".into(),
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(MemoryObserver {
            columns: columns.to_vec(),
            time: self.time.clone(),
            rows: self.rows.iter().map(|r| index.iter().map(|i| r[*i]).collect()).collect(),
        })
    }
}

impl Observer for MemoryObserver {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        self.columns = columns.to_vec();
        Ok(())
    }

    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.time.push(time);
        self.rows.push(values.to_vec());
        Ok(())
    }
}

/// Several observers as one.
pub struct Observers<'a>(pub Vec<&'a mut dyn Observer>);

impl Observer for Observers<'_> {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        self.0.iter_mut().try_for_each(|o| o.start(columns))
    }
    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.0.iter_mut().try_for_each(|o| o.observe(time, values))
    }
    fn finish(&mut self) -> Result<(), Error> {
        // Finish all, report the first failure.
        let results: Vec<_> = self.0.iter_mut().map(|o| o.finish()).collect();
        results.into_iter().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_names_are_quoted_with_inner_quotes_doubled() {
        assert_eq!(quoted("a.y"), "\"a.y\"");
        assert_eq!(quoted("odd\",\"name.y"), "\"odd\"\",\"\"name.y\"");
    }
}
