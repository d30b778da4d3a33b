//! Observation: what a run records. [`Probes`] say where each recorded column reads (a
//! published output's slot, or what an input is given); sinks take the rows. CSV follows the
//! fmi-cross-check rules: a header of quoted names, `"time"` first and `"instance.variable"`
//! after (an array's elements as `"instance.y[1]"`, `"instance.y[2]"`, …, 1-based, row-major
//! `A[1,2]` for more dimensions), then one row per observed tick. Each column is written as its
//! type reads back exactly: Float64 shortest round-trip, Float32 as the shortest decimal of the
//! float32, integers and enumerations as whole numbers (every digit of Int64 and UInt64),
//! Booleans as `0`/`1` (the cross-check rules' convention, which CSV compare tools and fmpy
//! read), Strings quoted (RFC 4180), Binary as `0x` and lowercase hex (so no reader takes it for
//! a number). Rows are written as they come, so a run that fails keeps everything up to the
//! failure.

use crate::loading::{Causality, Value, VarType};
use crate::wiring::{element_name, is_exact, Network};
use crate::Error;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A recorded column: its name and FMI type.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    pub ty: VarType,
}

/// One row of the observed values: a number per column (for an Int64 or UInt64 column the
/// nearest f64, for String and Binary NaN), and the exact value of each column of an exact type
/// (Int64, UInt64, String, Binary), in column order.
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    pub numbers: &'a [f64],
    pub exact: &'a [Value],
}

/// What an observed column reads.
enum Probe {
    Slot(usize),
    Input { node: usize, port: usize, index: usize },
    Exact { slot: usize, shadow: Option<usize> },
    ExactInput { node: usize, port: usize, index: usize },
}

/// The recorded columns of a run and where each reads.
pub struct Probes {
    pub columns: Vec<Column>,
    probes: Vec<Probe>,
    numbers: Vec<f64>,
    exact: Vec<Value>,
}

impl Probes {
    /// Resolve "instance.variable" names (`None`: every output of every component) against
    /// the network, publishing the outputs and adding the inputs they need. A whole array is
    /// one column per element.
    pub fn new(observe: Option<&[String]>, network: &mut Network) -> Result<Probes, Error> {
        let wanted: Vec<String> = match observe {
            Some(list) => list.to_vec(),
            None => network
                .names
                .iter()
                .zip(&network.nodes)
                .flat_map(|(n, node)| {
                    node.instance
                        .info
                        .variables
                        .iter()
                        .filter(|v| v.causality == Causality::Output && v.ty != VarType::Other)
                        .map(move |v| format!("{n}.{}", v.name))
                })
                .collect(),
        };
        let (mut columns, mut probes) = (Vec::with_capacity(wanted.len()), Vec::with_capacity(wanted.len()));
        for full in &wanted {
            let bad = |message: String| Error::Observe { variable: full.clone(), message };
            let (node, var) =
                network.split(full).ok_or_else(|| bad(format!("no instance of that name (instances: {})", network.names.join(", "))))?;
            let target = network.target(node, &var).map_err(bad)?;
            let v = &target.var;
            if v.ty == VarType::Other {
                return Err(bad(format!("it has type {}, which cannot be recorded", v.type_name)));
            }
            let info = network.nodes[node].instance.info.clone();
            let instance = &network.names[node];
            for e in target.first..target.first + target.count {
                let name =
                    if v.is_array() && target.count > 1 { format!("{instance}.{}", element_name(&info, v, e)) } else { full.clone() };
                columns.push(Column { name, ty: v.ty });
            }
            match v.causality {
                Causality::Output => {
                    let first = network.publish(node, v, target.total);
                    let n = &network.nodes[node];
                    for e in target.first..target.first + target.count {
                        probes.push(if is_exact(v.ty) {
                            let p = n.exact_ports.iter().find(|p| p.ty == Some(v.ty));
                            let shadow = p.and_then(|p| p.shadow(first + e));
                            Probe::Exact { slot: first + e, shadow }
                        } else {
                            Probe::Slot(first + e)
                        });
                    }
                }
                Causality::Input => {
                    let n = &mut network.nodes[node];
                    for e in target.first..target.first + target.count {
                        probes.push(if is_exact(v.ty) {
                            let port = n.exact_port(v.ty);
                            Probe::ExactInput { node, port, index: n.exact_ports[port].input(v.vr, target.total) + e }
                        } else {
                            let port = n.number_port(v.ty);
                            Probe::Input { node, port, index: n.ports[port].input(v.vr, target.total) + e }
                        });
                    }
                }
                other => return Err(bad(format!("it is a {other}; outputs and inputs can be observed"))),
            }
        }
        let exact = vec![Value::Number(f64::NAN); columns.iter().filter(|c| is_exact(c.ty)).count()];
        Ok(Probes { numbers: vec![0.0; columns.len()], columns, probes, exact })
    }

    /// The current row.
    #[inline]
    pub fn read(&mut self, network: &Network) -> Row<'_> {
        let mut j = 0;
        for (value, probe) in self.numbers.iter_mut().zip(&self.probes) {
            *value = match *probe {
                Probe::Slot(slot) => network.values[slot],
                Probe::Input { node, port, index } => network.nodes[node].ports[port].input_value(index, &network.values),
                Probe::Exact { slot, shadow } => {
                    self.exact[j].clone_from(&network.exact[slot]);
                    j += 1;
                    shadow.map_or(f64::NAN, |s| network.values[s])
                }
                Probe::ExactInput { node, port, index } => {
                    let p = &network.nodes[node].exact_ports[port];
                    // A value that does not fit is reported when it is set; here it shows as is.
                    let _ = p.input_value(index, &network.values, &network.exact, &mut self.exact[j]);
                    j += 1;
                    self.exact[j - 1].number().unwrap_or(f64::NAN)
                }
            };
        }
        Row { numbers: &self.numbers, exact: &self.exact }
    }
}

pub trait Observer {
    /// Called once with the observed columns (without "time").
    fn start(&mut self, columns: &[Column]) -> Result<(), Error>;
    fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error>;
    /// Called at the end of a run, also one that failed.
    fn finish(&mut self) -> Result<(), Error> {
        Ok(())
    }
}

/// One change of a discrete output, as its type reads (an enumeration by its item's name).
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    pub time: f64,
    pub variable: String,
    pub from: String,
    pub to: String,
}

/// The timeline of a run: every change of the watched discrete variables (enumerations,
/// Booleans, integers; outputs, or inputs such as an injected fault), checked at every
/// communication point whatever `output_every`.
pub struct EventLog {
    probes: Probes,
    /// Per column, its enumeration's items (name, value).
    items: Vec<Option<Vec<(String, i64)>>>,
    /// The values at the last sample (empty before the first): compared in place every step.
    last: Vec<f64>,
    pub events: Vec<Event>,
}

impl EventLog {
    pub fn new(names: &[String], network: &mut Network) -> Result<EventLog, Error> {
        let probes = Probes::new(Some(names), network)?;
        let mut items = Vec::with_capacity(probes.columns.len());
        for column in &probes.columns {
            let discrete = column.ty == VarType::Enumeration || column.ty == VarType::Boolean || column.ty.is_integer();
            if !discrete || is_exact(column.ty) {
                return Err(Error::Observe {
                    variable: column.name.clone(),
                    message: "an event is a change of a discrete variable: an enumeration, a Boolean or an integer of 32 bits or fewer"
                        .into(),
                });
            }
            let enumeration = network.split(&column.name).and_then(|(node, var)| {
                let base = var.split('[').next().unwrap_or(&var).to_string();
                let info = &network.nodes[node].instance.info;
                info.variable(&base).and_then(|v| info.enumeration(v)).map(|e| e.items.clone())
            });
            items.push(enumeration);
        }
        Ok(EventLog { probes, items, last: Vec::new(), events: Vec::new() })
    }

    fn text(&self, column: usize, value: f64) -> String {
        if let Some(items) = &self.items[column] {
            if let Some((name, _)) = items.iter().find(|(_, v)| *v as f64 == value) {
                return name.clone();
            }
        }
        match self.probes.columns[column].ty {
            VarType::Boolean => (value != 0.0).to_string(),
            _ => format!("{value}"),
        }
    }

    /// Forget the last run (a new one starts).
    pub fn restart(&mut self) {
        (self.events, self.last) = (Vec::new(), Vec::new());
    }

    /// Compare the watched values at `time` with the last ones.
    pub fn sample(&mut self, time: f64, network: &Network) {
        let now = self.probes.read(network).numbers;
        if self.last.is_empty() {
            self.last = now.to_vec();
            return;
        }
        for c in 0..now.len() {
            let (a, b) = (self.last[c], self.probes.numbers[c]);
            if a != b {
                let (from, to) = (self.text(c, a), self.text(c, b));
                self.events.push(Event { time, variable: self.probes.columns[c].name.clone(), from, to });
                self.last[c] = b;
            }
        }
    }

    /// The watched values at the last sample, as their types read.
    pub fn values(&self) -> Vec<(String, String)> {
        self.last.iter().enumerate().map(|(c, v)| (self.probes.columns[c].name.clone(), self.text(c, *v))).collect()
    }
}

/// A CSV file written as `<path>.partial` and renamed to `<path>` by [`CsvObserver::commit`]
/// (or when dropped) after the run ended (also a failed or interrupted one), so a reader never
/// takes a half-written file for a result. The buffer is flushed at least every
/// [`CsvObserver::FLUSH_EVERY`], so a process killed hard loses at most that much of its rows
/// (they are in the `.partial` file).
pub struct CsvObserver {
    path: PathBuf,
    partial: PathBuf,
    /// The run ended (the rows are flushed); the file is renamed.
    finished: bool,
    committed: bool,
    out: BufWriter<std::fs::File>,
    line: Vec<u8>,
    texts: Texts,
    formats: Vec<Format>,
    recent: Vec<Recent>,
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

/// How a column's values are written.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Float64,
    Float32,
    /// Integers (up to 32 bits), Booleans, enumerations: exact in the f64.
    Whole,
    /// Int64, UInt64, String, Binary: from the exact values.
    Exact,
}

impl Format {
    fn of(ty: VarType) -> Format {
        match ty {
            VarType::Real => Format::Float64,
            VarType::Float32 => Format::Float32,
            t if is_exact(t) => Format::Exact,
            _ => Format::Whole,
        }
    }
}

/// The text of a number: Float64 and Float32 the shortest that reads back as the value
/// (`zmij`; NaN and inf as Rust writes them), whole numbers as integers (`itoa`).
#[derive(Default)]
struct Texts {
    float: zmij::Buffer,
    whole: itoa::Buffer,
}

impl Texts {
    #[inline]
    fn of(&mut self, format: Format, x: f64) -> &str {
        match format {
            Format::Float32 => self.float.format(x as f32),
            Format::Whole if x.is_finite() => self.whole.format(x as i64),
            _ => self.float.format(x),
        }
    }
}

/// A column's last value and its field (`,` and the text). A value that repeats (a flag, a
/// filter's output held between its samples, a settled output: about half of `fdi_ekf`'s
/// values) is copied rather than formatted again. The field is copied whole, a fixed 32 bytes
/// and then cut to its length, which is two moves where a copy of its length is a call.
#[derive(Clone, Copy)]
struct Recent {
    bits: u64,
    len: usize,
    field: [u8; Recent::ROOM],
}

impl Recent {
    /// Room for `,` and the longest text: 24 bytes for an f64 (`-2.2250738585072014e-308`),
    /// 20 for an i64. A longer one is written but not kept.
    const ROOM: usize = 32;
    const NONE: Recent = Recent { bits: 0, len: 0, field: [b','; Recent::ROOM] };

    /// `,` and the text of `x` in `format` (the column's, always the same).
    #[inline]
    fn push(&mut self, line: &mut Vec<u8>, texts: &mut Texts, format: Format, x: f64) {
        let bits = x.to_bits();
        if self.len == 0 || self.bits != bits {
            let text = texts.of(format, x).as_bytes();
            match self.field.get_mut(1..=text.len()) {
                Some(room) => {
                    room.copy_from_slice(text);
                    (self.bits, self.len) = (bits, 1 + text.len());
                }
                None => {
                    self.len = 0;
                    line.push(b',');
                    line.extend_from_slice(text);
                    return;
                }
            }
        }
        let end = line.len() + self.len;
        line.extend_from_slice(&self.field);
        line.truncate(end);
    }
}

/// A row's fields after the time: each number as its column's format says, the exact types
/// from `row.exact`.
fn write_fields(line: &mut Vec<u8>, texts: &mut Texts, formats: &[Format], recent: &mut [Recent], row: Row<'_>) {
    let mut exact = row.exact.iter();
    for ((format, recent), x) in formats.iter().zip(recent).zip(row.numbers) {
        if *format == Format::Exact {
            write_exact(line, texts, exact.next());
        } else {
            recent.push(line, texts, *format, *x);
        }
    }
}

/// An Int64, UInt64, String or Binary field (Writes to a `Vec` cannot fail.)
#[cold]
fn write_exact(line: &mut Vec<u8>, texts: &mut Texts, value: Option<&Value>) {
    line.push(b',');
    let _ = match value {
        Some(Value::Integer(i)) => write!(line, "{i}"),
        Some(Value::Text(t)) => line.write_all(quoted(t).as_bytes()),
        Some(Value::Bytes(b)) => {
            line.extend_from_slice(b"0x");
            b.iter().try_for_each(|x| write!(line, "{x:02x}"))
        }
        Some(Value::Number(x)) => line.write_all(texts.of(Format::Float64, *x).as_bytes()),
        None => Ok(()),
    };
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
            finished: false,
            committed: false,
            out: BufWriter::with_capacity(1 << 16, file),
            line: Vec::new(),
            texts: Texts::default(),
            formats: vec![],
            recent: vec![],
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
    fn start(&mut self, columns: &[Column]) -> Result<(), Error> {
        let header: Vec<String> = std::iter::once("time").chain(columns.iter().map(|c| c.name.as_str())).map(quoted).collect();
        self.formats = columns.iter().map(|c| Format::of(c.ty)).collect();
        self.recent = vec![Recent::NONE; columns.len()];
        writeln!(self.out, "{}", header.join(",")).map_err(|e| self.io(e))
    }

    fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error> {
        self.line.clear();
        self.line.extend_from_slice(self.texts.of(Format::Float64, time).as_bytes());
        write_fields(&mut self.line, &mut self.texts, &self.formats, &mut self.recent, row);
        self.line.push(b'\n');
        let line = std::mem::take(&mut self.line);
        let result = self.out.write_all(&line).map_err(|e| self.io(e));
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
        self.finished = true;
        Ok(())
    }
}

impl CsvObserver {
    /// Give the finished file its name (kept out of `finish`, so that a run's timing does not
    /// include the file system's rename).
    pub fn commit(&mut self) -> Result<(), Error> {
        if self.finished && !self.committed {
            self.committed = true;
            std::fs::rename(&self.partial, &self.path).map_err(Error::io("renaming the results to", &self.path))?;
        }
        Ok(())
    }
}

impl Drop for CsvObserver {
    fn drop(&mut self) {
        if let Err(e) = self.commit() {
            log::error!(target: "harness", "{e}");
        }
    }
}

/// Keeps every observed row in memory (tests, tuning, plots, campaigns): the numbers of each
/// row (an Int64 or UInt64 as the nearest f64, a String or Binary as NaN), one row after
/// another in one buffer: a row costs no allocation, and a copy of the record (a campaign's
/// prefix, at every forked run) copies two buffers rather than a row at a time.
#[derive(Clone, Default, Debug)]
pub struct MemoryObserver {
    pub columns: Vec<String>,
    pub time: Vec<f64>,
    /// The rows' numbers, one per column.
    values: Vec<f64>,
}

impl MemoryObserver {
    /// A record of `rows` (each as long as `columns`) at `time`.
    pub fn from_rows(columns: Vec<String>, time: Vec<f64>, rows: &[Vec<f64>]) -> Self {
        let mut record = MemoryObserver { columns, ..Default::default() };
        for (t, row) in time.into_iter().zip(rows) {
            record.push(t, row);
        }
        record
    }

    /// Add a row at `time`: a number per column.
    pub fn push(&mut self, time: f64, numbers: &[f64]) {
        debug_assert_eq!(numbers.len(), self.columns.len(), "a row of another width");
        self.time.push(time);
        self.values.extend_from_slice(numbers);
    }

    /// Row k's numbers.
    pub fn row(&self, k: usize) -> &[f64] {
        let width = self.columns.len();
        &self.values[k * width..(k + 1) * width]
    }

    /// The rows in order.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        (0..self.time.len()).map(|k| self.row(k))
    }

    /// Every row's numbers, one row after another.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The series of one column.
    pub fn series(&self, column: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == column)?;
        Some(self.rows().map(|r| r[i]).collect())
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
            values: self.rows().flat_map(|r| index.iter().map(|i| r[*i])).collect(),
        })
    }
}

impl Observer for MemoryObserver {
    fn start(&mut self, columns: &[Column]) -> Result<(), Error> {
        self.columns = columns.iter().map(|c| c.name.clone()).collect();
        Ok(())
    }

    fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error> {
        self.push(time, row.numbers);
        Ok(())
    }
}

/// Several observers as one.
pub struct Observers<'a>(pub Vec<&'a mut dyn Observer>);

impl Observer for Observers<'_> {
    fn start(&mut self, columns: &[Column]) -> Result<(), Error> {
        self.0.iter_mut().try_for_each(|o| o.start(columns))
    }
    fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error> {
        self.0.iter_mut().try_for_each(|o| o.observe(time, row))
    }
    fn finish(&mut self) -> Result<(), Error> {
        // Finish all, report the first failure.
        let results: Vec<_> = self.0.iter_mut().map(|o| o.finish()).collect();
        results.into_iter().collect()
    }
}

/// An observer that sees the columns without a prefix: a single FMU's `Instance.`, so that its
/// names are bare, as the cross-check rules and fmpy's results write them.
pub struct Unprefixed<O> {
    pub prefix: String,
    pub inner: O,
}

impl<O: Observer> Observer for Unprefixed<O> {
    fn start(&mut self, columns: &[Column]) -> Result<(), Error> {
        let bare: Vec<Column> =
            columns.iter().map(|c| Column { name: c.name.strip_prefix(&self.prefix).unwrap_or(&c.name).to_string(), ty: c.ty }).collect();
        self.inner.start(&bare)
    }
    fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error> {
        self.inner.observe(time, row)
    }
    fn finish(&mut self) -> Result<(), Error> {
        self.inner.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row's fields as the observer writes them, with fresh caches.
    fn fields(formats: &[Format], numbers: &[f64], exact: &[Value]) -> String {
        let mut line = Vec::new();
        let mut recent = vec![Recent::NONE; formats.len()];
        write_fields(&mut line, &mut Texts::default(), formats, &mut recent, Row { numbers, exact });
        String::from_utf8(line).unwrap()
    }

    #[test]
    fn each_type_is_written_as_it_reads_back() {
        let formats: Vec<Format> = [
            VarType::Real,
            VarType::Float32,
            VarType::UInt8,
            VarType::Boolean,
            VarType::Enumeration,
            VarType::UInt64,
            VarType::String,
            VarType::Binary,
            VarType::Integer,
        ]
        .into_iter()
        .map(Format::of)
        .collect();
        let numbers = [0.1, 0.1f32 as f64, 255.0, 1.0, 3.0, 1.8446744073709552e19, f64::NAN, f64::NAN, -2147483648.0];
        let exact = [Value::Integer(u64::MAX as i128), Value::Text("a,\"b\"".into()), Value::Bytes(vec![0, 0xab])];
        assert_eq!(fields(&formats, &numbers, &exact), ",0.1,0.1,255,1,3,18446744073709551615,\"a,\"\"b\"\"\",0x00ab,-2147483648");
    }

    #[test]
    fn numbers_read_back_exactly_and_non_finite_ones_as_rust_writes_them() {
        // zmij's shortest digits: every value reads back bit for bit, and the text is Rust's
        // `{:?}` but for a `+` in a positive exponent (1e+16 where Rust writes 1e16; C's,
        // Python's and numpy's readers take both). NaN and the infinities as Rust's parse takes.
        let mut texts = Texts::default();
        for x in [0.001, 1.0010000000000001, -0.0, 5e-324, 1e-7, 1e16, 123456789.0, 2.0f64.sqrt(), f64::MAX, -f64::MIN_POSITIVE] {
            let text = texts.of(Format::Float64, x);
            assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{text}");
            assert_eq!(text.replace("e+", "e"), format!("{x:?}"));
        }
        for (x, text) in [(f64::NAN, "NaN"), (f64::INFINITY, "inf"), (f64::NEG_INFINITY, "-inf"), (0.5, "0.5"), (3.0, "3.0")] {
            assert_eq!(texts.of(Format::Float64, x), text);
        }
        // A whole-number column that is not finite (a NaN output) is written as a float.
        assert_eq!(texts.of(Format::Whole, f64::NAN), "NaN");
    }

    #[test]
    fn a_repeated_value_is_written_as_a_fresh_one() {
        // Rows of values that repeat, change sign (0 and -0 are different bits) and turn NaN:
        // the rows written one after another, with each column's last text kept, are each the
        // row written alone; every float field is Rust's `{:?}` of its value (but `e+`).
        let formats = [Format::Float64, Format::Whole, Format::Float32, Format::Float64];
        let values = [0.0, -0.0, 1.5, 1.5, 1e300, f64::NAN, f64::NAN, 2.0, -0.0, 0.0];
        let (mut line, mut texts, mut recent) = (Vec::new(), Texts::default(), vec![Recent::NONE; formats.len()]);
        for k in 0..values.len() {
            let numbers = [values[k], values[(k / 2) % 3] * 4.0, values[k] as f32 as f64, values[(k * 7) % values.len()]];
            line.clear();
            write_fields(&mut line, &mut texts, &formats, &mut recent, Row { numbers: &numbers, exact: &[] });
            let written = String::from_utf8(line.clone()).unwrap();
            assert_eq!(written, fields(&formats, &numbers, &[]), "row {k}");
            let parts: Vec<&str> = written[1..].split(',').collect();
            for j in [0, 3] {
                assert_eq!(parts[j].replace("e+", "e"), format!("{:?}", numbers[j]), "row {k}, column {j}");
            }
        }
    }

    #[test]
    fn header_names_are_quoted_with_inner_quotes_doubled() {
        assert_eq!(quoted("a.y"), "\"a.y\"");
        assert_eq!(quoted("odd\",\"name.y"), "\"odd\"\",\"\"name.y\"");
    }
}
