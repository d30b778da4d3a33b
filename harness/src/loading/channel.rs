//! The channel between the master and a worker process: one message at a time in shared
//! memory (a memfd both map), handed over through a futex word. Each side spins a little, then
//! yields its core a little, before it blocks, so a worker on a free core answers in about a
//! microsecond and an idle one costs no CPU.
//!
//! The hot calls (get/set numbers, a step) are written as raw little-endian fields by
//! [`Writer`] and read by [`Reader`]; the rare ones are postcard-encoded serde values.

use std::os::fd::{AsRawFd, FromRawFd, OwnedFd, RawFd};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Duration;

/// Bytes a message may have. The mapping is this large but only touched pages cost memory.
pub const CAPACITY: usize = 64 << 20;

/// Who has handed the data area over: the master a request, the worker its reply (0 before
/// the first request).
pub const REQUEST: u32 = 1;
pub const REPLY: u32 = 2;

/// Spins, then yields of the core, before blocking. Measured on this 2-core machine (chain of
/// Gain FMUs, `bench/chain.py`): one worker answers in under 1 µs per FMU-step; a longer spin
/// only takes the core from the master when workers outnumber the cores; sleeping in the kernel
/// costs some 50 µs per wake-up here, so it comes last.
const SPINS: u32 = 200;
const YIELDS: u32 = 200;

#[repr(C)]
struct Header {
    state: AtomicU32,
    /// Set by a side before it blocks, so the other wakes it only then (no syscall otherwise).
    master_waiting: AtomicU32,
    worker_waiting: AtomicU32,
    len: AtomicU32,
    /// Which part of a request the worker is serving (a request may hold several calls): the
    /// master reads it to name the call a worker died or hung in.
    progress: AtomicU32,
}

const DATA: usize = 64; // the header, padded to a cache line

/// Which side of the channel this process is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Side {
    Master,
    Worker,
}

/// A mapped channel.
pub struct Channel {
    base: *mut u8,
    size: usize,
}

// SAFETY: the mapping is owned by this value; the atomics in it synchronise the two processes,
// and within a process the channel is used through &mut (one thread at a time).
unsafe impl Send for Channel {}

impl Channel {
    /// A new channel and the file descriptor a worker maps it from.
    pub fn create() -> std::io::Result<(Channel, OwnedFd)> {
        let size = DATA + CAPACITY;
        // SAFETY: a NUL-terminated name; the flags are valid.
        let fd = unsafe { libc::memfd_create(c"harness-channel".as_ptr(), libc::MFD_CLOEXEC) };
        if fd < 0 {
            return Err(std::io::Error::last_os_error());
        }
        // SAFETY: a file descriptor just created and owned by nobody else.
        let fd = unsafe { OwnedFd::from_raw_fd(fd) };
        // SAFETY: a valid descriptor; the size fits off_t.
        if unsafe { libc::ftruncate(fd.as_raw_fd(), size as libc::off_t) } != 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok((Self::map(fd.as_raw_fd(), size)?, fd))
    }

    /// Map the channel a master created (the worker's side).
    pub fn open(fd: RawFd) -> std::io::Result<Channel> {
        Self::map(fd, DATA + CAPACITY)
    }

    fn map(fd: RawFd, size: usize) -> std::io::Result<Channel> {
        // SAFETY: a shared mapping of `size` bytes of a file at least that long; the result is
        // checked before use.
        let base = unsafe { libc::mmap(std::ptr::null_mut(), size, libc::PROT_READ | libc::PROT_WRITE, libc::MAP_SHARED, fd, 0) };
        if base == libc::MAP_FAILED {
            return Err(std::io::Error::last_os_error());
        }
        Ok(Channel { base: base as *mut u8, size })
    }

    fn header(&self) -> &Header {
        // SAFETY: the mapping starts with a Header (zero-initialised by ftruncate),
        // page-aligned, and lives as long as self.
        unsafe { &*(self.base as *const Header) }
    }

    /// The message area.
    pub fn data(&mut self) -> &mut [u8] {
        // SAFETY: DATA..size is inside the mapping; &mut self makes this the only view here,
        // and the handshake makes the other process keep off while this side owns it.
        unsafe { std::slice::from_raw_parts_mut(self.base.add(DATA), self.size - DATA) }
    }

    /// The message in the area (after the handshake said it is there).
    pub fn message(&mut self) -> &[u8] {
        let len = (self.header().len.load(Ordering::Acquire) as usize).min(CAPACITY);
        &self.data()[..len]
    }

    /// Say which part of the request is being served (the worker's side).
    pub fn set_progress(&self, part: u32) {
        self.header().progress.store(part, Ordering::Relaxed);
    }

    /// The part of the request the worker last said it serves.
    pub fn progress(&self) -> u32 {
        self.header().progress.load(Ordering::Relaxed)
    }

    /// Hand the message of `len` bytes over: a request from the master, a reply from the worker.
    pub fn post(&self, side: Side, len: usize) {
        let h = self.header();
        h.len.store(len as u32, Ordering::Release);
        let (state, other) = match side {
            Side::Master => (REQUEST, &h.worker_waiting),
            Side::Worker => (REPLY, &h.master_waiting),
        };
        h.state.store(state, Ordering::SeqCst);
        if other.load(Ordering::SeqCst) != 0 {
            futex_wake(&h.state);
        }
    }

    /// Wait until the other side has handed a message over: spin, then block in slices of
    /// `slice` (None: until it comes). Returns whether it came; a caller that gets false checks
    /// whether the other side is still alive and calls again.
    pub fn wait(&self, side: Side, slice: Option<Duration>) -> bool {
        let h = self.header();
        let (want, me) = match side {
            Side::Master => (REPLY, &h.master_waiting),
            Side::Worker => (REQUEST, &h.worker_waiting),
        };
        for _ in 0..SPINS {
            if h.state.load(Ordering::Acquire) == want {
                return true;
            }
            std::hint::spin_loop();
        }
        // When there are more workers than cores, the one that would answer may be waiting
        // for this core: give it away for a while before sleeping.
        for _ in 0..YIELDS {
            if h.state.load(Ordering::Acquire) == want {
                return true;
            }
            std::thread::yield_now();
        }
        me.store(1, Ordering::SeqCst);
        let current = h.state.load(Ordering::SeqCst);
        if current != want {
            futex_wait(&h.state, current, slice);
        }
        me.store(0, Ordering::SeqCst);
        h.state.load(Ordering::Acquire) == want
    }
}

impl Drop for Channel {
    fn drop(&mut self) {
        // SAFETY: the mapping this value made, unmapped once.
        unsafe { libc::munmap(self.base as *mut libc::c_void, self.size) };
    }
}

fn futex_wait(word: &AtomicU32, expected: u32, timeout: Option<Duration>) {
    let ts = timeout.map(|t| libc::timespec { tv_sec: t.as_secs() as libc::time_t, tv_nsec: t.subsec_nanos() as libc::c_long });
    let ts_ptr = ts.as_ref().map_or(std::ptr::null(), |t| t as *const libc::timespec);
    // SAFETY: a futex word in shared memory (not FUTEX_PRIVATE: two processes use it); the
    // kernel only reads it and the timespec, which outlives the call.
    unsafe { libc::syscall(libc::SYS_futex, word.as_ptr(), libc::FUTEX_WAIT, expected, ts_ptr, std::ptr::null::<u32>(), 0) };
}

fn futex_wake(word: &AtomicU32) {
    // SAFETY: as in futex_wait; waking touches no memory.
    unsafe {
        libc::syscall(libc::SYS_futex, word.as_ptr(), libc::FUTEX_WAKE, 1, std::ptr::null::<libc::timespec>(), std::ptr::null::<u32>(), 0)
    };
}

/// A message too large for the channel.
#[derive(Debug)]
pub struct Overflow;

/// Writes a message's fields.
pub struct Writer<'a> {
    buf: &'a mut [u8],
    at: usize,
}

impl<'a> Writer<'a> {
    pub fn new(buf: &'a mut [u8]) -> Writer<'a> {
        Writer { buf, at: 0 }
    }

    pub fn len(&self) -> usize {
        self.at
    }

    pub fn bytes(&mut self, bytes: &[u8]) -> Result<(), Overflow> {
        let end = self.at.checked_add(bytes.len()).filter(|e| *e <= self.buf.len()).ok_or(Overflow)?;
        self.buf[self.at..end].copy_from_slice(bytes);
        self.at = end;
        Ok(())
    }

    pub fn u8(&mut self, x: u8) -> Result<(), Overflow> {
        self.bytes(&[x])
    }

    pub fn u32(&mut self, x: u32) -> Result<(), Overflow> {
        self.bytes(&x.to_le_bytes())
    }

    pub fn f64(&mut self, x: f64) -> Result<(), Overflow> {
        self.bytes(&x.to_le_bytes())
    }

    /// A count, then the values.
    pub fn u32s(&mut self, xs: &[u32]) -> Result<(), Overflow> {
        self.u32(xs.len() as u32)?;
        xs.iter().try_for_each(|x| self.u32(*x))
    }

    pub fn f64s(&mut self, xs: &[f64]) -> Result<(), Overflow> {
        self.u32(xs.len() as u32)?;
        xs.iter().try_for_each(|x| self.f64(*x))
    }

    /// A serde value, postcard-encoded (the rest of the area).
    pub fn value<T: serde::Serialize>(&mut self, value: &T) -> Result<(), Overflow> {
        let used = postcard::to_slice(value, &mut self.buf[self.at..]).map_err(|_| Overflow)?.len();
        self.at += used;
        Ok(())
    }
}

/// A message that ends early or holds what it should not.
#[derive(Debug)]
pub struct Malformed;

/// Reads a message's fields.
pub struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub fn new(buf: &'a [u8]) -> Reader<'a> {
        Reader { buf, at: 0 }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], Malformed> {
        let end = self.at.checked_add(n).filter(|e| *e <= self.buf.len()).ok_or(Malformed)?;
        let bytes = &self.buf[self.at..end];
        self.at = end;
        Ok(bytes)
    }

    pub fn u8(&mut self) -> Result<u8, Malformed> {
        Ok(self.take(1)?[0])
    }

    pub fn u32(&mut self) -> Result<u32, Malformed> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().map_err(|_| Malformed)?))
    }

    pub fn f64(&mut self) -> Result<f64, Malformed> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().map_err(|_| Malformed)?))
    }

    /// A count and the values, into `out` (reused).
    pub fn u32s(&mut self, out: &mut Vec<u32>) -> Result<(), Malformed> {
        let n = self.u32()? as usize;
        let bytes = self.take(n.checked_mul(4).ok_or(Malformed)?)?;
        out.clear();
        out.extend(bytes.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])));
        Ok(())
    }

    fn f64_values(&mut self, out: &mut [f64]) -> Result<(), Malformed> {
        let bytes = self.take(out.len().checked_mul(8).ok_or(Malformed)?)?;
        for (o, c) in out.iter_mut().zip(bytes.chunks_exact(8)) {
            *o = f64::from_le_bytes(c.try_into().map_err(|_| Malformed)?);
        }
        Ok(())
    }

    /// A count and the values, into `out`, which must have that length.
    pub fn f64s_into(&mut self, out: &mut [f64]) -> Result<(), Malformed> {
        if self.u32()? as usize != out.len() {
            return Err(Malformed);
        }
        self.f64_values(out)
    }

    /// A count and the values, into `out` (reused).
    pub fn f64s(&mut self, out: &mut Vec<f64>) -> Result<(), Malformed> {
        let n = self.u32()? as usize;
        if n > self.buf.len() / 8 {
            return Err(Malformed);
        }
        out.resize(n, 0.0);
        self.f64_values(out)
    }

    /// How many bytes were read.
    pub fn position(&self) -> usize {
        self.at
    }

    /// The rest, as a postcard-encoded serde value.
    pub fn value<T: serde::de::DeserializeOwned>(&mut self) -> Result<T, Malformed> {
        let rest = &self.buf[self.at..];
        self.at = self.buf.len();
        postcard::from_bytes(rest).map_err(|_| Malformed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_come_back_as_written() {
        let mut buf = vec![0u8; 256];
        let mut w = Writer::new(&mut buf);
        w.u8(7).unwrap();
        w.u32s(&[1, 2, 3]).unwrap();
        w.f64s(&[0.5, f64::NAN]).unwrap();
        w.value(&("text", Some(2.5f64))).unwrap();
        let n = w.len();
        let mut r = Reader::new(&buf[..n]);
        let (mut vrs, mut xs) = (vec![], vec![]);
        assert_eq!(r.u8().unwrap(), 7);
        r.u32s(&mut vrs).unwrap();
        r.f64s(&mut xs).unwrap();
        assert_eq!(vrs, [1, 2, 3]);
        assert!(xs[0] == 0.5 && xs[1].is_nan());
        assert_eq!(r.value::<(String, Option<f64>)>().unwrap(), ("text".to_string(), Some(2.5)));
    }

    #[test]
    fn short_and_oversized_messages_are_refused() {
        let mut small = [0u8; 6];
        let mut w = Writer::new(&mut small);
        assert!(w.u32s(&[1, 2]).is_err());
        let mut r = Reader::new(&[5, 0, 0, 0, 1]);
        assert!(r.u32s(&mut vec![]).is_err());
        let mut r = Reader::new(&[0xff, 0xff, 0xff, 0xff]);
        assert!(r.f64s(&mut vec![]).is_err(), "a count beyond the message");
    }

    #[test]
    fn a_message_crosses_the_channel_between_threads() {
        let (mut master, fd) = Channel::create().unwrap();
        let mut worker = Channel::open(fd.as_raw_fd()).unwrap();
        let echo = std::thread::spawn(move || {
            for _ in 0..1000 {
                assert!(worker.wait(Side::Worker, None));
                let n = worker.message().len();
                let doubled: Vec<u8> = worker.message().iter().map(|b| b.wrapping_mul(2)).collect();
                worker.data()[..n].copy_from_slice(&doubled);
                worker.post(Side::Worker, n);
            }
        });
        for i in 0..1000u32 {
            master.data()[..4].copy_from_slice(&i.to_le_bytes());
            master.post(Side::Master, 4);
            while !master.wait(Side::Master, Some(Duration::from_millis(10))) {}
            let back: [u8; 4] = master.message()[..4].try_into().unwrap();
            assert_eq!(back, i.to_le_bytes().map(|b| b.wrapping_mul(2)));
        }
        echo.join().unwrap();
    }
}
