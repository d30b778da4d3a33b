//! Observers: what a run records. CSV follows the fmi-cross-check layout: a header of quoted
//! names, `"time"` first and `"instance.variable"` after, then one row per observed tick. Rows
//! are written as they come, so a run that fails keeps everything up to the failure.

use crate::Error;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub trait Observer {
    /// Called once with the names of the observed variables (without "time").
    fn start(&mut self, columns: &[String]) -> Result<(), Error>;
    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error>;
    /// Called at the end of a run, also one that failed.
    fn finish(&mut self) -> Result<(), Error> {
        Ok(())
    }
}

pub struct CsvObserver {
    path: PathBuf,
    out: BufWriter<std::fs::File>,
    line: String,
}

impl CsvObserver {
    pub fn create(path: &Path) -> Result<CsvObserver, Error> {
        let file = std::fs::File::create(path).map_err(|e| Error::Config(format!("cannot write {}: {e}", path.display())))?;
        Ok(CsvObserver { path: path.to_path_buf(), out: BufWriter::with_capacity(1 << 16, file), line: String::new() })
    }

    fn io(&self, e: std::io::Error) -> Error {
        Error::Config(format!("writing {}: {e}", self.path.display()))
    }
}

impl Observer for CsvObserver {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        let header: Vec<String> = std::iter::once("time").chain(columns.iter().map(String::as_str)).map(|c| format!("\"{c}\"")).collect();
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
        result
    }

    fn finish(&mut self) -> Result<(), Error> {
        self.out.flush().map_err(|e| self.io(e))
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
