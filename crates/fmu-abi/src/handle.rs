//! The live-instance registry: the handle a host holds is the address of a slot in a static
//! table, never of the instance itself. Checking a handle is arithmetic on that address and
//! one atomic load, so a NULL, foreign or freed handle is refused without reading memory that
//! is not ours (`fmi2FreeInstance` empties the slot before the instance is dropped).
//!
//! Slots are handed out in order and reused first-in first-out only once all 65 536 have been
//! used, so a stale handle meets a new instance only after that many instantiations. The table
//! is zero-initialised (.bss): only the pages of slots in use are ever touched.
//!
//! The table is the library's own memory, so it must outlive every instance: a host that
//! unloads the library while an instance lives and loads it again (ecos does, between two
//! instances of one FMU) would find it empty, hand the next instance the first slot again, and
//! two components would be one instance. So while any instance lives the library holds a
//! reference to itself (`dlopen` with `RTLD_NOLOAD`), taken by the first instance and given back
//! by the last one freed: a host's `dlclose` then unloads it only once no instance is left, and
//! a host that loads and frees FMUs in a loop (fmpy's `simulate_fmu`) still unloads each.

use crate::instance::Instance;
use crate::Model;
use std::collections::VecDeque;
use std::ffi::c_void;
use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Instances alive at once per FMU library.
pub const CAPACITY: usize = 1 << 16;

struct Slot {
    instance: AtomicPtr<c_void>,
    /// Which model the instance is (its NAME's address): a test binary may hold several.
    model: AtomicUsize,
}

#[allow(clippy::declare_interior_mutable_const)] // the template of each slot, on purpose
const EMPTY: Slot = Slot { instance: AtomicPtr::new(std::ptr::null_mut()), model: AtomicUsize::new(0) };
static SLOTS: [Slot; CAPACITY] = [EMPTY; CAPACITY];

struct Free {
    /// Slots below this index have been used.
    fresh: usize,
    released: VecDeque<usize>,
    /// Instances alive.
    live: usize,
    /// The library's reference to itself while `live` > 0 (module doc).
    pin: Pin,
}

static FREE: Mutex<Free> = Mutex::new(Free { fresh: 0, released: VecDeque::new(), live: 0, pin: Pin::NONE });

fn model_tag<M: Model>() -> usize {
    M::NAME.as_ptr() as usize
}

fn index(handle: *mut c_void) -> Option<usize> {
    let offset = (handle as usize).wrapping_sub(SLOTS.as_ptr() as usize);
    let size = size_of::<Slot>();
    (offset.is_multiple_of(size) && offset / size < CAPACITY).then_some(offset / size)
}

/// A reference of the loader's to this library (a `dlopen` handle), or none.
struct Pin(*mut c_void);

// SAFETY: a dlopen handle is a token of the process's loader, valid on any thread.
unsafe impl Send for Pin {}

impl Pin {
    const NONE: Pin = Pin(std::ptr::null_mut());

    /// One more reference to the object that holds this code; none where it is not a library of
    /// its own (a test binary) or the loader refuses.
    #[cfg(unix)]
    fn take() -> Pin {
        // SAFETY: all-zero is a valid Dl_info (null pointers), which dladdr fills in.
        let mut info: libc::Dl_info = unsafe { std::mem::zeroed() };
        // SAFETY: dladdr only looks the address up (a function of this library) and writes
        // `info`, a valid out-parameter.
        if unsafe { libc::dladdr(Pin::take as *const c_void, &mut info) } == 0 || info.dli_fname.is_null() {
            return Pin::NONE;
        }
        // SAFETY: dli_fname is the loader's NUL-terminated path of the object that holds this
        // function. RTLD_NOLOAD loads nothing: it takes one more reference to that object, which
        // is loaded, or returns null.
        Pin(unsafe { libc::dlopen(info.dli_fname, libc::RTLD_NOW | libc::RTLD_NOLOAD) })
    }

    #[cfg(not(unix))]
    fn take() -> Pin {
        Pin::NONE
    }

    /// Give the reference back. Called from this library's code while the host calls it, so
    /// through a handle of its own: the count does not reach zero here.
    fn give_back(&mut self) {
        #[cfg(unix)]
        if !self.0.is_null() {
            // SAFETY: a handle `take` got from dlopen, closed once (it is nulled).
            unsafe { libc::dlclose(self.0) };
        }
        self.0 = std::ptr::null_mut();
    }
}

/// Give an instance a handle; `None` when all slots are taken.
pub fn register<M: Model>(instance: Box<Instance<M>>) -> Option<*mut c_void> {
    let i = {
        let mut free = FREE.lock().unwrap_or_else(|e| e.into_inner());
        let i = if free.fresh < CAPACITY {
            free.fresh += 1;
            free.fresh - 1
        } else {
            free.released.pop_front()?
        };
        free.live += 1;
        if free.live == 1 {
            free.pin = Pin::take();
        }
        i
    };
    let slot = &SLOTS[i];
    slot.model.store(model_tag::<M>(), Ordering::Relaxed);
    slot.instance.store(Box::into_raw(instance) as *mut c_void, Ordering::Release);
    Some(slot as *const Slot as *mut c_void)
}

/// The live instance behind a handle, or `None` for a null, foreign or freed handle.
///
/// # Safety
/// No other reference to the same instance may be in use: FMI forbids calling one instance
/// from two threads at once.
pub unsafe fn get<'a, M: Model>(handle: *mut c_void) -> Option<&'a mut Instance<M>> {
    let slot = &SLOTS[index(handle)?];
    let ptr = slot.instance.load(Ordering::Acquire) as *mut Instance<M>;
    if ptr.is_null() || slot.model.load(Ordering::Relaxed) != model_tag::<M>() {
        return None;
    }
    // SAFETY: a non-null slot holds a live Box<Instance<M>> of this model (register), and the
    // caller guarantees exclusive use.
    Some(unsafe { &mut *ptr })
}

/// Take the instance out of its slot (freeing the slot); `None` if the handle is not live.
pub fn release<M: Model>(handle: *mut c_void) -> Option<Box<Instance<M>>> {
    let i = index(handle)?;
    let slot = &SLOTS[i];
    if slot.model.load(Ordering::Relaxed) != model_tag::<M>() {
        return None;
    }
    let ptr = slot.instance.swap(std::ptr::null_mut(), Ordering::AcqRel) as *mut Instance<M>;
    if ptr.is_null() {
        return None;
    }
    let mut free = FREE.lock().unwrap_or_else(|e| e.into_inner());
    free.released.push_back(i);
    free.live -= 1;
    if free.live == 0 {
        free.pin.give_back();
    }
    drop(free);
    // SAFETY: the slot held this Box (register) and the swap made us its only owner.
    Some(unsafe { Box::from_raw(ptr) })
}
