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
use crate::output::Output;
use crate::wiring::{element_name, is_exact, Network};
use crate::Error;
use std::io::{BufWriter, Write};
use std::path::Path;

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

/// Where a CSV's rows are formatted and written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Writing {
    /// On a thread of their own where the process may run on more than one core
    /// (`std::thread::available_parallelism`, which a `taskset` to one core makes 1), else in
    /// the stepping thread.
    #[default]
    Auto,
    /// On a thread of their own: the stepping thread only copies each row's numbers.
    Thread,
    /// In the stepping thread, as each row comes.
    Inline,
}

impl Writing {
    fn threaded(self) -> bool {
        match self {
            Writing::Auto => std::thread::available_parallelism().is_ok_and(|n| n.get() > 1),
            Writing::Thread => true,
            Writing::Inline => false,
        }
    }
}

/// A CSV file written as `<path>.partial` and renamed to `<path>` by [`CsvObserver::commit`]
/// (or when dropped) after the run ended (also a failed or interrupted one), so a reader never
/// takes a half-written file for a result. The rows are flushed at least every
/// [`CsvObserver::FLUSH_EVERY`] of the run, so a process killed hard loses at most about that
/// much of them (the rest are in the `.partial` file). Formatting takes about as long as
/// stepping `fdi_ekf` does, so on a machine with a free core it is done there ([`Writing`]).
pub struct CsvObserver {
    /// Where the rows go, and how they reach their name (`crate::output`).
    output: Output,
    /// The run ended (the rows are flushed); the file is renamed (once: `Output::commit` is).
    finished: bool,
    /// Rows go to a writer thread (what `Writing` came to on this machine).
    threaded: bool,
    sink: Sink,
    pace: Pace,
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

/// The CSV text of a run: the header, then a line per row, with each column's last field.
struct CsvText<W> {
    out: W,
    line: Vec<u8>,
    texts: Texts,
    formats: Vec<Format>,
    recent: Vec<Recent>,
}

impl<W: Write> CsvText<W> {
    fn start(mut out: W, columns: &[Column]) -> std::io::Result<Self> {
        let header: Vec<String> = std::iter::once("time").chain(columns.iter().map(|c| c.name.as_str())).map(quoted).collect();
        writeln!(out, "{}", header.join(","))?;
        let formats: Vec<Format> = columns.iter().map(|c| Format::of(c.ty)).collect();
        Ok(CsvText { out, line: Vec::new(), texts: Texts::default(), recent: vec![Recent::NONE; formats.len()], formats })
    }

    #[inline]
    fn row(&mut self, time: f64, row: Row<'_>) -> std::io::Result<()> {
        self.line.clear();
        self.line.extend_from_slice(self.texts.of(Format::Float64, time).as_bytes());
        write_fields(&mut self.line, &mut self.texts, &self.formats, &mut self.recent, row);
        self.line.push(b'\n');
        self.out.write_all(&self.line)
    }
}

/// Rows on their way to the writer thread: their times, then each row's numbers and exact
/// values one row after another; `flush` once they are written.
#[derive(Default)]
struct Batch {
    times: Vec<f64>,
    numbers: Vec<f64>,
    exact: Vec<Value>,
    flush: bool,
}

impl Batch {
    fn clear(&mut self) {
        self.times.clear();
        self.numbers.clear();
        self.exact.clear();
        self.flush = false;
    }
}

/// The stepping thread's end of a writer thread. Batches go over a channel of two, so the
/// stepping thread waits when the writer is behind (memory stays a few batches), and come back
/// emptied to be filled again (no allocation per batch). The thread starts with the first batch
/// sent: a run whose few rows fit in one (a benchmark's, a short test's) is written at its end
/// without one.
struct Writer<W> {
    batch: Batch,
    /// Rows per batch: about 256 KiB of numbers.
    rows: usize,
    stage: Stage<W>,
}

/// Where a writer's rows go.
enum Stage<W> {
    /// No batch sent yet: the text is here, for the thread to take.
    Waiting(CsvText<W>),
    Running(Running),
    /// No thread could be started: the rows are written here.
    Here(CsvText<W>),
    /// The thread ended (or `end` wrote the rows here).
    Ended,
}

/// A writer thread and the channels to and from it.
struct Running {
    to_writer: std::sync::mpsc::SyncSender<Batch>,
    emptied: std::sync::mpsc::Receiver<Batch>,
    handle: std::thread::JoinHandle<std::io::Result<()>>,
}

fn stopped() -> std::io::Error {
    std::io::Error::other("the CSV writer had stopped after an earlier error")
}

impl<W: Write + Send + 'static> Writer<W> {
    fn new(text: CsvText<W>) -> Writer<W> {
        let rows = ((1 << 15) / (text.formats.len() + 1)).max(1);
        Writer { batch: Batch::default(), rows, stage: Stage::Waiting(text) }
    }

    #[inline]
    fn push(&mut self, time: f64, row: Row<'_>, flush: bool) -> std::io::Result<()> {
        self.batch.times.push(time);
        self.batch.numbers.extend_from_slice(row.numbers);
        self.batch.exact.extend_from_slice(row.exact);
        if flush || self.batch.times.len() >= self.rows {
            self.send(flush)?;
        }
        Ok(())
    }

    fn send(&mut self, flush: bool) -> std::io::Result<()> {
        self.batch.flush = flush;
        self.stage = match std::mem::replace(&mut self.stage, Stage::Ended) {
            Stage::Waiting(text) => start_thread(text),
            stage => stage,
        };
        match &mut self.stage {
            Stage::Running(running) => {
                let next = running.emptied.try_recv().unwrap_or_default();
                match running.to_writer.send(std::mem::replace(&mut self.batch, next)) {
                    Ok(()) => Ok(()),
                    // The writer stopped: its error says why.
                    Err(_) => self.end(),
                }
            }
            Stage::Here(text) => {
                let written = write_batch(text, &self.batch);
                self.batch.clear();
                written
            }
            Stage::Waiting(_) | Stage::Ended => Err(stopped()),
        }
    }

    /// The rows still here written (by the thread, or here if it never ran), the thread's end
    /// waited for: the result (an error once).
    fn end(&mut self) -> std::io::Result<()> {
        let batch = std::mem::take(&mut self.batch);
        match std::mem::replace(&mut self.stage, Stage::Ended) {
            Stage::Waiting(mut text) | Stage::Here(mut text) => write_batch(&mut text, &batch).and_then(|()| text.out.flush()),
            Stage::Running(running) => {
                if !batch.times.is_empty() {
                    let _ = running.to_writer.send(batch);
                }
                drop(running.to_writer);
                running.handle.join().unwrap_or_else(|_| Err(std::io::Error::other("the CSV writer thread panicked")))
            }
            Stage::Ended => Err(stopped()),
        }
    }
}

/// The writer thread started with `text`; if it cannot be, the text stays here and the rows are
/// written here from then on.
fn start_thread<W: Write + Send + 'static>(text: CsvText<W>) -> Stage<W> {
    // The text goes to the thread through a slot, so that it is still here if the spawn fails.
    let slot = std::sync::Arc::new(std::sync::Mutex::new(Some(text)));
    let theirs = std::sync::Arc::clone(&slot);
    let (to_writer, batches) = std::sync::mpsc::sync_channel::<Batch>(2);
    let (to_stepping, emptied) = std::sync::mpsc::channel();
    let spawned = std::thread::Builder::new().name("csv-writer".into()).spawn(move || {
        let text = theirs.lock().unwrap_or_else(|e| e.into_inner()).take();
        text.map_or(Ok(()), |text| write_batches(text, batches, to_stepping))
    });
    match spawned {
        Ok(handle) => Stage::Running(Running { to_writer, emptied, handle }),
        Err(e) => {
            log::warn!(target: "harness", "no thread for the CSV writer ({e}): its rows are written as stepping goes");
            slot.lock().unwrap_or_else(|e| e.into_inner()).take().map_or(Stage::Ended, Stage::Here)
        }
    }
}

/// A batch's rows written.
fn write_batch<W: Write>(text: &mut CsvText<W>, batch: &Batch) -> std::io::Result<()> {
    let width = text.formats.len();
    let exact = text.formats.iter().filter(|f| **f == Format::Exact).count();
    for (k, &time) in batch.times.iter().enumerate() {
        text.row(time, Row { numbers: &batch.numbers[k * width..(k + 1) * width], exact: &batch.exact[k * exact..(k + 1) * exact] })?;
    }
    if batch.flush {
        text.out.flush()?;
    }
    Ok(())
}

/// The writer thread: every batch written, and flushed at the end.
fn write_batches<W: Write>(
    mut text: CsvText<W>,
    batches: std::sync::mpsc::Receiver<Batch>,
    emptied: std::sync::mpsc::Sender<Batch>,
) -> std::io::Result<()> {
    for mut batch in batches {
        write_batch(&mut text, &batch)?;
        batch.clear();
        // The stepping thread may have ended (after an error of its own); nothing to return to.
        let _ = emptied.send(batch);
    }
    text.out.flush()
}

/// Where the rows go.
enum Sink {
    /// Before [`Observer::start`].
    File(BufWriter<std::fs::File>),
    Inline(CsvText<BufWriter<std::fs::File>>),
    Thread(Writer<BufWriter<std::fs::File>>),
    /// After a second `start`, or once a writer thread has ended (the run finished, or it failed).
    Gone,
}

/// Says when a flush is due: the clock is read about every 10 ms of rows (adapted to the row
/// rate), and a flush is due once [`CsvObserver::FLUSH_EVERY`] has passed.
struct Pace {
    until_check: u32,
    check_every: u32,
    checked: std::time::Instant,
    flushed: std::time::Instant,
}

impl Pace {
    fn new() -> Pace {
        let now = std::time::Instant::now();
        Pace { until_check: 1, check_every: 1, checked: now, flushed: now }
    }

    #[inline]
    fn flush_due(&mut self) -> bool {
        self.until_check -= 1;
        if self.until_check != 0 {
            return false;
        }
        let now = std::time::Instant::now();
        let since = now - self.checked;
        self.check_every =
            if since < std::time::Duration::from_millis(10) { (self.check_every * 2).min(4096) } else { (self.check_every / 2).max(1) };
        (self.until_check, self.checked) = (self.check_every, now);
        let due = now - self.flushed >= CsvObserver::FLUSH_EVERY;
        if due {
            self.flushed = now;
        }
        due
    }
}

impl CsvObserver {
    pub const FLUSH_EVERY: std::time::Duration = std::time::Duration::from_millis(100);

    /// The rows to `output` (its `.partial` file until the run ends), formatted where `writing`
    /// says.
    pub fn create(mut output: Output, writing: Writing) -> Result<CsvObserver, Error> {
        let file = output.file()?;
        Ok(CsvObserver {
            output,
            finished: false,
            // Decided here, out of the run's timing: `available_parallelism` reads the
            // cgroup's files (about 0.1 ms).
            threaded: writing.threaded(),
            sink: Sink::File(BufWriter::with_capacity(1 << 16, file)),
            pace: Pace::new(),
        })
    }

    /// Where the rows are while the run goes on.
    pub fn partial_path(&self) -> &Path {
        self.output.in_progress()
    }

    fn io(&self, e: std::io::Error) -> Error {
        Error::Io { action: "writing", path: self.output.in_progress().to_path_buf(), cause: e }
    }

    /// The rows written (a writer thread's waited for) and flushed: any error on the way.
    fn end(&mut self) -> std::io::Result<()> {
        match &mut self.sink {
            Sink::File(out) => out.flush(),
            Sink::Inline(text) => text.out.flush(),
            Sink::Thread(writer) => {
                let ended = writer.end();
                self.sink = Sink::Gone;
                ended
            }
            Sink::Gone => Ok(()),
        }
    }
}

impl Observer for CsvObserver {
    fn start(&mut self, columns: &[Column]) -> Result<(), Error> {
        let Sink::File(out) = std::mem::replace(&mut self.sink, Sink::Gone) else {
            return Err(self.io(std::io::Error::other("the CSV was started twice")));
        };
        let text = CsvText::start(out, columns).map_err(|e| self.io(e))?;
        self.sink = if self.threaded { Sink::Thread(Writer::new(text)) } else { Sink::Inline(text) };
        Ok(())
    }

    fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error> {
        let flush = self.pace.flush_due();
        let written = match &mut self.sink {
            Sink::Inline(text) => text.row(time, row).and_then(|()| if flush { text.out.flush() } else { Ok(()) }),
            Sink::Thread(writer) => writer.push(time, row, flush),
            Sink::File(_) | Sink::Gone => Err(std::io::Error::other("a row for a CSV that was not started")),
        };
        written.map_err(|e| self.io(e))
    }

    fn finish(&mut self) -> Result<(), Error> {
        self.end().map_err(|e| self.io(e))?;
        self.finished = true;
        Ok(())
    }
}

impl CsvObserver {
    /// Give the finished file its name (kept out of `finish`, so that a run's timing does not
    /// include the file system's rename).
    pub fn commit(&mut self) -> Result<(), Error> {
        if self.finished {
            self.output.commit()?;
        }
        Ok(())
    }
}

impl CsvObserver {
    /// No run came: the `.partial` file removed, the target left as it was.
    pub fn abandon(mut self) {
        self.sink = Sink::Gone;
        self.finished = false;
        self.output.abandon();
    }
}

impl Drop for CsvObserver {
    fn drop(&mut self) {
        // Rows still with a writer thread reach the `.partial` file even if the run never
        // finished.
        if let Err(e) = self.end() {
            log::error!(target: "harness", "{}", self.io(e));
        }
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

    /// A writer others can read while a thread holds it, failing once `room` bytes are taken.
    #[derive(Clone)]
    struct Shared {
        bytes: std::sync::Arc<std::sync::Mutex<Vec<u8>>>,
        room: usize,
    }

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            let mut bytes = self.bytes.lock().unwrap();
            let n = buf.len().min(self.room - bytes.len());
            if n == 0 && !buf.is_empty() {
                return Err(std::io::Error::other("disk full"));
            }
            bytes.extend_from_slice(&buf[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    fn shared(room: usize) -> Shared {
        Shared { bytes: Default::default(), room }
    }

    /// Columns of every format, and rows of them whose values repeat, change and go non-finite.
    /// A row: its time, numbers and exact values.
    type Owned = (f64, Vec<f64>, Vec<Value>);

    fn columns_and_rows(count: usize) -> (Vec<Column>, Vec<Owned>) {
        let types = [VarType::Real, VarType::Boolean, VarType::String, VarType::Float32, VarType::Int64, VarType::Real];
        let columns = types.iter().enumerate().map(|(i, &ty)| Column { name: format!("c{i}"), ty }).collect();
        let rows = (0..count)
            .map(|k| {
                let x = (k as f64 * 0.37).sin() * 10f64.powi((k % 7) as i32 - 3);
                let numbers = vec![x, (k / 5 % 2) as f64, f64::NAN, x as f32 as f64, -(k as f64), if k % 11 == 0 { f64::NAN } else { 0.5 }];
                (k as f64 * 1e-3, numbers, vec![Value::Text(format!("s{}", k / 3)), Value::Integer(-(k as i128) - (1 << 60))])
            })
            .collect();
        (columns, rows)
    }

    #[test]
    fn a_writer_thread_writes_what_the_stepping_thread_would() {
        // 10 000 rows are three batches (one holds (1 << 15) / 7 = 4681 of these), one more
        // sent early with a flush; 3000 rows are written at the end without a thread, and
        // 10 000 by a writer whose thread could not start. Each text equals the text written
        // row by row, with the exact values (strings, Int64) of every row in place.
        for (count, threaded) in [(10_000, true), (3000, false), (10_000, false)] {
            let (columns, rows) = columns_and_rows(count);
            let inline = shared(usize::MAX);
            let mut text = CsvText::start(inline.clone(), &columns).unwrap();
            let written = shared(usize::MAX);
            let mut writer = Writer::new(CsvText::start(written.clone(), &columns).unwrap());
            if !threaded && count > 3000 {
                // As after a failed spawn.
                if let Stage::Waiting(text) = std::mem::replace(&mut writer.stage, Stage::Ended) {
                    writer.stage = Stage::Here(text);
                }
            }
            for (k, (time, numbers, exact)) in rows.iter().enumerate() {
                let row = Row { numbers, exact };
                text.row(*time, row).unwrap();
                writer.push(*time, row, count > 3000 && k == 1234).unwrap();
            }
            assert_eq!(matches!(writer.stage, Stage::Running(_)), threaded);
            writer.end().unwrap();
            let (inline, written) = (inline.bytes.lock().unwrap().clone(), written.bytes.lock().unwrap().clone());
            assert_eq!(String::from_utf8(inline.clone()).unwrap().lines().count(), count + 1);
            assert!(inline == written, "{count} rows: the writer's text differs");
            if threaded {
                let last = String::from_utf8(inline).unwrap().lines().last().unwrap().to_string();
                assert!(last.starts_with("9.999") && last.contains(",\"s3333\",") && last.contains(",-1152921504606856975,"), "{last}");
            }
        }
    }

    #[test]
    fn a_writers_error_comes_back_with_the_rows_before_it_kept() {
        // The file takes 50 000 bytes, then fails: a later push or the end returns the error
        // (once; after it, the writer says it had stopped), and the bytes before it are the
        // inline text's first 50 000. With a thread (10 000 rows) and without (3000).
        for count in [10_000, 3000] {
            let (columns, rows) = columns_and_rows(count);
            let all = shared(usize::MAX);
            let mut text = CsvText::start(all.clone(), &columns).unwrap();
            let failing = shared(50_000);
            let mut writer = Writer::new(CsvText::start(failing.clone(), &columns).unwrap());
            let mut error = None;
            for (time, numbers, exact) in &rows {
                text.row(*time, Row { numbers, exact }).unwrap();
                if let Err(e) = writer.push(*time, Row { numbers, exact }, false) {
                    error = Some(e);
                    break;
                }
            }
            let error = error.or_else(|| writer.end().err()).expect("the error is returned");
            assert_eq!(error.to_string(), "disk full");
            assert_eq!(writer.end().unwrap_err().to_string(), "the CSV writer had stopped after an earlier error");
            let written = failing.bytes.lock().unwrap().clone();
            assert_eq!(written.len(), 50_000);
            assert!(all.bytes.lock().unwrap()[..50_000] == written[..], "{count} rows");
        }
    }

    #[test]
    fn every_writing_gives_the_same_file_and_an_unfinished_one_keeps_its_rows() {
        // The observer with each writing: the same committed file; dropped without `finish`,
        // the rows given it are all in the `.partial` file, which keeps that name.
        let dir = std::env::temp_dir().join(format!("harness-csv-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (columns, rows) = columns_and_rows(10_000);
        let mut files = vec![];
        for (i, writing) in [Writing::Inline, Writing::Thread, Writing::Auto].into_iter().enumerate() {
            for finished in [true, false] {
                let path = dir.join(format!("out{i}{finished}.csv"));
                let mut csv = CsvObserver::create(Output::create(&path, Default::default()).unwrap(), writing).unwrap();
                csv.start(&columns).unwrap();
                for (time, numbers, exact) in &rows {
                    csv.observe(*time, Row { numbers, exact }).unwrap();
                }
                if finished {
                    csv.finish().unwrap();
                }
                let partial = csv.partial_path().to_path_buf();
                drop(csv);
                let kept = if finished { path } else { partial };
                files.push(std::fs::read(&kept).unwrap_or_else(|e| panic!("{}: {e}", kept.display())));
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(String::from_utf8_lossy(&files[0]).lines().count(), 10_001);
        assert!(files.iter().all(|f| *f == files[0]), "the files differ");
    }

    #[test]
    fn header_names_are_quoted_with_inner_quotes_doubled() {
        assert_eq!(quoted("a.y"), "\"a.y\"");
        assert_eq!(quoted("odd\",\"name.y"), "\"odd\"\",\"\"name.y\"");
    }
}
