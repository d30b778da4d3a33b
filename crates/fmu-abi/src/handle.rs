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
//! two components would be one instance. So the first instance pins the library
//! (`RTLD_NODELETE`): it stays loaded for the rest of the process, as a library with live
//! instances must.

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
}

static FREE: Mutex<Free> = Mutex::new(Free { fresh: 0, released: VecDeque::new() });

fn model_tag<M: Model>() -> usize {
    M::NAME.as_ptr() as usize
}

fn index(handle: *mut c_void) -> Option<usize> {
    let offset = (handle as usize).wrapping_sub(SLOTS.as_ptr() as usize);
    let size = size_of::<Slot>();
    (offset.is_multiple_of(size) && offset / size < CAPACITY).then_some(offset / size)
}

/// Keep this library loaded for the rest of the process (module doc). Where it is not a
/// library of its own (a test binary), or the loader refuses, nothing changes.
#[cfg(unix)]
fn pin_library() {
    static PINNED: std::sync::Once = std::sync::Once::new();
    PINNED.call_once(|| {
        // SAFETY: all-zero is a valid Dl_info (null pointers), which dladdr fills in.
        let mut info: libc::Dl_info = unsafe { std::mem::zeroed() };
        // SAFETY: dladdr only looks the address up (one of this library's functions) and
        // writes `info`, a valid out-parameter.
        if unsafe { libc::dladdr(pin_library as *const c_void, &mut info) } == 0 || info.dli_fname.is_null() {
            return;
        }
        // SAFETY: dli_fname is the loader's NUL-terminated path of the object that holds this
        // function. RTLD_NOLOAD loads nothing: it takes one more reference to that object,
        // already loaded, and RTLD_NODELETE marks it never to be unloaded. The reference is
        // kept on purpose (never closed).
        let _ = unsafe { libc::dlopen(info.dli_fname, libc::RTLD_NOW | libc::RTLD_NOLOAD | libc::RTLD_NODELETE) };
    });
}

#[cfg(not(unix))]
fn pin_library() {}

/// Give an instance a handle; `None` when all slots are taken.
pub fn register<M: Model>(instance: Box<Instance<M>>) -> Option<*mut c_void> {
    pin_library();
    let i = {
        let mut free = FREE.lock().unwrap_or_else(|e| e.into_inner());
        if free.fresh < CAPACITY {
            free.fresh += 1;
            free.fresh - 1
        } else {
            free.released.pop_front()?
        }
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
    FREE.lock().unwrap_or_else(|e| e.into_inner()).released.push_back(i);
    // SAFETY: the slot held this Box (register) and the swap made us its only owner.
    Some(unsafe { Box::from_raw(ptr) })
}
