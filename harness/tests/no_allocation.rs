//! Stepping allocates nothing: a run of 2000 steps makes exactly as many allocations as a run
//! of 20 (everything is set up before the first step). Counted with a global allocator.

use harness::execution::{Settings, Simulation};
use harness::observer::{Column, Observer, Row};
use harness::system::System;
use std::alloc::{GlobalAlloc, Layout, System as Heap};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded unchanged to the system allocator, which upholds the contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's layout, forwarded.
        unsafe { Heap.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: a pointer this allocator (the system's) gave out, with its layout.
        unsafe { Heap.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The count is global: the tests take turns, so that one's allocations do not land in the
/// other's count.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Counts calls and keeps nothing.
struct Discard(usize);
impl Observer for Discard {
    fn start(&mut self, _: &[Column]) -> Result<(), harness::Error> {
        Ok(())
    }
    fn observe(&mut self, _: f64, _: Row<'_>) -> Result<(), harness::Error> {
        self.0 += 1;
        Ok(())
    }
}

fn fmu(version: &str, model: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../dist/{version}/{model}.fmu"))
}

/// Allocations made by `run` alone, for a closed loop of TwoMass (FMI 3.0) and Gain (FMI 2.0).
fn allocations_while_running(steps: u32) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let system = System::new("loop", root)
        .component("TwoMass", fmu("fmi3", "TwoMass").to_str().unwrap(), &[])
        .component("ctrl", fmu("fmi2", "Gain").to_str().unwrap(), &[])
        .connect_linear("TwoMass.x1", "ctrl.u", -5.0, 0.0)
        .connect_linear("ctrl.y", "TwoMass.F", -5.0, 0.0);
    let settings = Settings::new(0.0, steps as f64 * 1e-3, 1e-3);
    let mut simulation = Simulation::new(&system, &settings, None, None).unwrap();
    simulation.initialize().unwrap();
    let mut observer = Discard(0);
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    simulation.run(&mut observer, |_, _| {}).unwrap();
    let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(observer.0, steps as usize + 1);
    during
}

#[test]
fn stepping_does_not_allocate() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let short = allocations_while_running(20);
    let long = allocations_while_running(2000);
    assert_eq!(short, long, "allocations grow with the number of steps");
}

/// Allocations made by `run` alone of the FDI example (`systems/fdi_ekf.ssd`: Float64,
/// Boolean and Enumeration connections, with the FMUs `xtask package` put beside it).
fn fdi_allocations_while_running(steps: u32) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../systems/fdi_ekf.ssd");
    let system = System::read(&root).unwrap();
    // Its own settings (Gauss-Seidel, 1 ms), to `steps` steps.
    let settings = Settings { stop_time: steps as f64 * 1e-3, ..Settings::for_system(&system).unwrap() };
    let mut simulation = Simulation::new(&system, &settings, None, None).unwrap();
    simulation.initialize().unwrap();
    let mut observer = Discard(0);
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    simulation.run(&mut observer, |_, _| {}).unwrap();
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn stepping_other_types_does_not_allocate() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (short, long) = (fdi_allocations_while_running(20), fdi_allocations_while_running(2000));
    assert_eq!(short, long, "allocations grow with the number of steps");
}
