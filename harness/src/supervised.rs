//! A run's rows and FMI calls in memory shared with a process that supervises it.
//!
//! An FMU in the run's process can corrupt anything there, the CSV writer and its buffers
//! included, and an abort after a double free leaves the allocator's lock held. So `harness
//! run` forks before it loads any FMU: the child runs the simulation, the parent (the
//! supervisor) writes the file. [`Shared`] is one anonymous shared mapping, made before the
//! fork: a ring of records (the columns, then each row as the stepping thread observed it,
//! then the end) and the [`CallRecord`] of the call under way. The run's side, [`RowSender`],
//! is an [`Observer`] that copies each row into the ring: a row is safe once its record is
//! published, whatever happens to the process after. The supervisor's side, [`RowReader`],
//! replays the records into an observer of its own (the CSV), while the run goes on and once
//! more after it ended, however it ended.
//!
//! The ring holds bytes `tail..head` (positions counted from the start, taken modulo its
//! size); the run writes only past `head` and publishes with a release store, the supervisor
//! reads only up to `head` and frees with a release store of `tail`. Each side is one thread.

use crate::loading::calls::CallRecord;
use crate::loading::{Value, VarType};
use crate::observer::{Column, Observer, Row};
use crate::Error;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Bytes of rows in flight: about 1 300 rows of `fdi_ekf`'s 95 outputs. Small enough to stay in
/// the caches of both processes (16 MiB, a ring that misses them and takes a page fault per 4 KiB
/// on both sides, made a one-core run of `bench/recording.py` 1.5x slower).
const RING: usize = 1 << 20;

const COLUMNS: u8 = 1;
const ROW: u8 = 2;
const END: u8 = 3;

/// Two counters on cache lines of their own, so that the two sides do not share one.
#[repr(C, align(64))]
struct Counter(AtomicU64);

#[repr(C)]
struct Layout {
    head: Counter,
    tail: Counter,
    calls: CallRecord,
    ring: [u8; RING],
}

/// The shared mapping (zeroed when made; inherited by a forked child).
pub struct Shared {
    base: *mut Layout,
}

// SAFETY: the mapping is owned by this value; the two counters order every access to the ring
// between the processes, and within a process each side is used through &mut from one thread.
unsafe impl Send for Shared {}

impl Shared {
    pub fn new() -> std::io::Result<Shared> {
        // SAFETY: an anonymous shared mapping of the layout's size; checked before use.
        let base = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                size_of::<Layout>(),
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_SHARED | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        if base == libc::MAP_FAILED {
            return Err(std::io::Error::last_os_error());
        }
        Ok(Shared { base: base.cast() })
    }

    fn head(&self) -> &AtomicU64 {
        // SAFETY: the mapping holds a zeroed Layout for as long as self lives.
        unsafe { &(*self.base).head.0 }
    }

    fn tail(&self) -> &AtomicU64 {
        // SAFETY: as in `head`.
        unsafe { &(*self.base).tail.0 }
    }

    /// The record of the FMI call under way (`loading::calls::install` takes it in the run).
    pub fn calls(&self) -> *mut CallRecord {
        // SAFETY: a field of the mapping; no reference is made.
        unsafe { std::ptr::addr_of_mut!((*self.base).calls) }
    }

    /// What the run recorded of its calls (the supervisor reads it once the run ended).
    pub fn call_record(&self) -> &CallRecord {
        // SAFETY: the record lives in the mapping as long as self; its fields are atomics.
        unsafe { &*self.calls() }
    }

    fn ring(&self) -> *mut u8 {
        // SAFETY: a field of the mapping; no reference is made.
        unsafe { std::ptr::addr_of_mut!((*self.base).ring).cast() }
    }

    /// Copy `bytes` into the ring at position `at` (wrapping).
    fn put(&self, at: u64, bytes: &[u8]) {
        let start = (at % RING as u64) as usize;
        let first = bytes.len().min(RING - start);
        // SAFETY: both ranges lie inside the ring; the writer owns `head..tail + RING`, which
        // the caller checked holds `bytes`.
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), self.ring().add(start), first);
            std::ptr::copy_nonoverlapping(bytes.as_ptr().add(first), self.ring(), bytes.len() - first);
        }
    }

    /// Copy `out.len()` bytes from the ring at position `at` (wrapping).
    fn take(&self, at: u64, out: &mut [u8]) {
        let start = (at % RING as u64) as usize;
        let first = out.len().min(RING - start);
        // SAFETY: both ranges lie inside the ring, in `tail..head`, which the writer published
        // and does not touch until `tail` passes them.
        unsafe {
            std::ptr::copy_nonoverlapping(self.ring().add(start), out.as_mut_ptr(), first);
            std::ptr::copy_nonoverlapping(self.ring(), out.as_mut_ptr().add(first), out.len() - first);
        }
    }
}

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: the mapping made in `new`, unmapped once.
        unsafe { libc::munmap(self.base.cast(), size_of::<Layout>()) };
    }
}

fn malformed(what: &str) -> Error {
    Error::Settings(format!("the run's rows in shared memory are malformed ({what}): the run's process wrote over them"))
}

/// The run's side: each observed row copied into the ring.
pub struct RowSender {
    /// Never unmapped: the call record in it is recorded into until the process ends.
    shared: &'static Shared,
    record: Vec<u8>,
}

impl RowSender {
    pub fn new(shared: &'static Shared) -> RowSender {
        RowSender { shared, record: Vec::with_capacity(1 << 12) }
    }

    /// Publish `self.record` (its kind and fields) as one record, waiting while the ring is
    /// full.
    fn send(&mut self) -> Result<(), Error> {
        let len = self.record.len();
        if len + 4 > RING {
            return Err(Error::Settings(format!("a row of {len} bytes: more than the {} MiB the rows' ring holds", RING >> 20)));
        }
        let head = self.shared.head().load(Ordering::Relaxed);
        let mut waited = 0u32;
        while head + len as u64 + 4 - self.shared.tail().load(Ordering::Acquire) > RING as u64 {
            // The supervisor is behind: it is writing, so the wait is short.
            waited += 1;
            if waited < 100 {
                std::hint::spin_loop();
            } else {
                std::thread::sleep(Duration::from_micros(50));
            }
        }
        self.shared.put(head, &(len as u32).to_le_bytes());
        self.shared.put(head + 4, &self.record);
        self.shared.head().store(head + 4 + len as u64, Ordering::Release);
        Ok(())
    }
}

impl Observer for RowSender {
    fn start(&mut self, columns: &[Column]) -> Result<(), Error> {
        let names: Vec<(&str, VarType)> = columns.iter().map(|c| (c.name.as_str(), c.ty)).collect();
        self.record.clear();
        self.record.push(COLUMNS);
        self.record = postcard::to_extend(&names, std::mem::take(&mut self.record)).map_err(|e| malformed(&e.to_string()))?;
        self.send()
    }

    #[inline]
    fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error> {
        let r = &mut self.record;
        r.clear();
        r.push(ROW);
        r.extend_from_slice(&time.to_le_bytes());
        r.extend_from_slice(&(row.numbers.len() as u32).to_le_bytes());
        // SAFETY: the f64s' bytes, read as bytes (every bit pattern is a u8; the slice lives
        // for the call). In this machine's order, which is the supervisor's: it is this process.
        r.extend_from_slice(unsafe { std::slice::from_raw_parts(row.numbers.as_ptr().cast::<u8>(), size_of_val(row.numbers)) });
        if !row.exact.is_empty() {
            self.record = postcard::to_extend(row.exact, std::mem::take(&mut self.record)).map_err(|e| malformed(&e.to_string()))?;
        }
        self.send()
    }

    /// The end published, then waited for until the supervisor has written and flushed every
    /// row (so a run's timing includes its writing, as a writer thread's would, and the
    /// `.partial` file is whole), at most 10 s.
    fn finish(&mut self) -> Result<(), Error> {
        self.record.clear();
        self.record.push(END);
        self.send()?;
        let until = Instant::now() + Duration::from_secs(10);
        while self.shared.tail().load(Ordering::Acquire) < self.shared.head().load(Ordering::Relaxed) && Instant::now() < until {
            std::thread::sleep(Duration::from_micros(50));
        }
        Ok(())
    }
}

/// The supervisor's side: the records replayed into an observer.
pub struct RowReader {
    shared: Shared,
    record: Vec<u8>,
    numbers: Vec<f64>,
    started: bool,
    ended: bool,
    rows: u64,
}

/// What the run sent so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Received {
    /// The columns came (so the file was started).
    pub started: bool,
    /// The run's observers finished (it ended by itself, also after an error).
    pub ended: bool,
    pub rows: u64,
}

impl RowReader {
    pub fn new(shared: Shared) -> RowReader {
        RowReader { shared, record: Vec::new(), numbers: Vec::new(), started: false, ended: false, rows: 0 }
    }

    pub fn shared(&self) -> &Shared {
        &self.shared
    }

    /// Every record published so far, replayed into `to`; whether there was any.
    pub fn drain(&mut self, to: &mut dyn Observer) -> Result<bool, Error> {
        let head = self.shared.head().load(Ordering::Acquire);
        let mut tail = self.shared.tail().load(Ordering::Relaxed);
        let any = tail < head;
        while tail < head {
            if head - tail < 4 {
                return Err(malformed("a record cut short"));
            }
            let mut len = [0u8; 4];
            self.shared.take(tail, &mut len);
            let len = u32::from_le_bytes(len) as u64;
            if len == 0 || len > head - tail - 4 {
                return Err(malformed("a record's length"));
            }
            self.record.resize(len as usize, 0);
            self.shared.take(tail + 4, &mut self.record);
            tail += 4 + len;
            self.replay(to)?;
            // Freed once written out, so that a run whose end was freed knows its file is whole.
            self.shared.tail().store(tail, Ordering::Release);
        }
        Ok(any)
    }

    fn replay(&mut self, to: &mut dyn Observer) -> Result<(), Error> {
        let (kind, fields) = self.record.split_first().ok_or_else(|| malformed("an empty record"))?;
        match *kind {
            COLUMNS => {
                let names: Vec<(String, VarType)> = postcard::from_bytes(fields).map_err(|_| malformed("the columns"))?;
                let columns: Vec<Column> = names.into_iter().map(|(name, ty)| Column { name, ty }).collect();
                self.started = true;
                to.start(&columns)
            }
            ROW => {
                let time = fields
                    .get(..8)
                    .map(|b| f64::from_le_bytes(b.try_into().unwrap_or_default()))
                    .ok_or_else(|| malformed("a row's time"))?;
                let n = fields.get(8..12).map(|b| u32::from_le_bytes(b.try_into().unwrap_or_default()) as usize).unwrap_or(usize::MAX);
                let end = n
                    .checked_mul(8)
                    .and_then(|b| b.checked_add(12))
                    .filter(|e| *e <= fields.len())
                    .ok_or_else(|| malformed("a row's numbers"))?;
                self.numbers.clear();
                self.numbers.extend(fields[12..end].chunks_exact(8).map(|b| f64::from_ne_bytes(b.try_into().unwrap_or_default())));
                let exact: Vec<Value> = if end < fields.len() {
                    postcard::from_bytes(&fields[end..]).map_err(|_| malformed("a row's exact values"))?
                } else {
                    Vec::new()
                };
                self.rows += 1;
                to.observe(time, Row { numbers: &self.numbers, exact: &exact })
            }
            END => {
                self.ended = true;
                to.finish()
            }
            _ => Err(malformed("a record's kind")),
        }
    }

    pub fn received(&self) -> Received {
        Received { started: self.started, ended: self.ended, rows: self.rows }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::MemoryObserver;

    /// The numbers in memory, and each row's exact values as text.
    #[derive(Default)]
    struct Kept {
        memory: MemoryObserver,
        exact: Vec<String>,
        finished: bool,
    }

    impl Observer for Kept {
        fn start(&mut self, columns: &[Column]) -> Result<(), Error> {
            self.memory.start(columns)
        }
        fn observe(&mut self, time: f64, row: Row<'_>) -> Result<(), Error> {
            self.exact.extend(row.exact.iter().map(Value::text));
            self.memory.observe(time, row)
        }
        fn finish(&mut self) -> Result<(), Error> {
            self.finished = true;
            Ok(())
        }
    }

    /// Rows through the ring, more than it holds at once (the sender waits for the reader on
    /// another thread), arrive as they were sent, exact values included, then the end.
    #[test]
    fn rows_pass_the_ring_in_order_and_whole() {
        let sender: &'static Shared = Box::leak(Box::new(Shared::new().unwrap()));
        // One mapping, two sides, as after a fork (the reader's copy is forgotten, not unmapped).
        let mut read = RowReader::new(Shared { base: sender.base });
        let mut send = RowSender::new(sender);
        let mut columns: Vec<Column> = (0..119).map(|k| Column { name: format!("x{k}"), ty: VarType::Real }).collect();
        columns.push(Column { name: "s".into(), ty: VarType::String });
        // 5 000 rows of about 1 kB: the ring fills and wraps five times.
        let rows = 5_000u32;
        let reading = std::thread::spawn(move || {
            let mut kept = Kept::default();
            while !read.received().ended {
                read.drain(&mut kept).unwrap();
            }
            assert_eq!(read.received().rows, 5_000);
            std::mem::forget(read);
            kept
        });
        send.start(&columns).unwrap();
        for k in 0..rows {
            let mut numbers: Vec<f64> = (0..120).map(f64::from).collect();
            numbers[0] = k as f64;
            numbers[119] = f64::NAN;
            send.observe(k as f64 * 0.5, Row { numbers: &numbers, exact: &[Value::Text(format!("row {k}"))] }).unwrap();
        }
        send.finish().unwrap();
        let kept = reading.join().unwrap();
        assert!(kept.finished);
        assert_eq!(kept.memory.time.len(), rows as usize);
        for (k, t) in kept.memory.time.iter().enumerate() {
            assert_eq!(*t, k as f64 * 0.5);
            assert_eq!(kept.memory.row(k)[0], k as f64);
            assert_eq!(kept.memory.row(k)[118], 118.0);
            assert_eq!(kept.exact[k], format!("\"row {k}\""));
        }
    }
}
