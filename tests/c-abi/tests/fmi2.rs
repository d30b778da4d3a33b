//! FMI 2.0: a faulty host calls the packaged FMUs' C ABI. Every bad call returns fmi2Error
//! with a log message that names the problem, and the process survives.

use c_abi_tests::*;
use std::ffi::{c_char, c_int, c_void};

use fmi_types::fmi2::{
    CallbackFunctions as Fmi2Callbacks, ComponentCall as Call, DeSerializeFmuState as Deserialize, DoStep, FreeFmuState as FreeState,
    FreeInstance as Free, GetFmuState as GetState, GetReal, GetString, Instantiate, SerializeFmuState as Serialize,
    SerializedFmuStateSize as StateSize, SetDebugLogging as Logging, SetFmuState as SetState, SetReal, SetupExperiment as Setup,
};

struct Host {
    fmu: Fmu,
    log: Box<LogBuffer>,
    callbacks: Box<Fmi2Callbacks>,
    c: *mut c_void,
}

impl Host {
    fn new(model: &str) -> Host {
        let fmu = Fmu::load("fmi2", model);
        let mut log = LogBuffer::new();
        let callbacks = Box::new(Fmi2Callbacks {
            logger: Some(fmi2_test_logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: log.env(),
        });
        let mut host = Host { fmu, log, callbacks, c: std::ptr::null_mut() };
        let guid = host.fmu.token.clone();
        host.c = host.instantiate(guid.as_ptr(), 1);
        assert!(!host.c.is_null(), "{}", host.log.text());
        host
    }

    fn instantiate(&self, guid: *const c_char, fmu_type: c_int) -> *mut c_void {
        let name = cstr("inst");
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe {
            let f: Instantiate = self.fmu.get("fmi2Instantiate");
            f(name.as_ptr(), fmu_type, guid, self.fmu.resources.as_ptr(), &*self.callbacks, 0, 0)
        }
    }

    fn call(&self, name: &str) -> c_int {
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { self.fmu.get::<Call>(name)(self.c) }
    }

    fn init(&self) {
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { assert_eq!(self.fmu.get::<Setup>("fmi2SetupExperiment")(self.c, 0, 0.0, 0.0, 0, 0.0), OK) };
        assert_eq!(self.call("fmi2EnterInitializationMode"), OK);
        assert_eq!(self.call("fmi2ExitInitializationMode"), OK, "{}", self.log.text());
    }

    fn get(&self, name: &str) -> f64 {
        let (vr, mut value) = (self.fmu.vr(name), f64::NAN);
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { assert_eq!(self.fmu.get::<GetReal>("fmi2GetReal")(self.c, &vr, 1, &mut value), OK) };
        value
    }

    fn set(&self, name: &str, value: f64) -> c_int {
        let vr = self.fmu.vr(name);
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { self.fmu.get::<SetReal>("fmi2SetReal")(self.c, &vr, 1, &value) }
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { self.fmu.get::<DoStep>("fmi2DoStep")(self.c, t, h, 1) }
    }

    /// The log written since the last call, and whether it mentions `text`.
    fn logged(&self, text: &str) -> bool {
        self.log.text().contains(text)
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { self.fmu.get::<Free>("fmi2FreeInstance")(self.c) }
    }
}

#[test]
fn a_wrong_guid_is_refused_with_a_message() {
    let host = Host::new("Gain");
    let bad = cstr("{00000000-0000-0000-0000-000000000000}");
    assert!(host.instantiate(bad.as_ptr(), 1).is_null());
    assert!(host.logged("does not match"), "{}", host.log.text());
    assert!(host.instantiate(std::ptr::null(), 1).is_null());
    assert!(host.logged("fmuGUID is NULL"));
}

#[test]
fn model_exchange_is_refused() {
    let host = Host::new("Gain");
    assert!(host.instantiate(host.fmu.token.as_ptr(), 0).is_null());
    assert!(host.logged("co-simulation only"), "{}", host.log.text());
}

#[test]
fn an_unknown_value_reference_is_an_error_and_changes_nothing() {
    let host = Host::new("Gain");
    host.init();
    let (vrs, mut out) = ([host.fmu.vr("y"), 99], [0.0; 2]);
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe { assert_eq!(host.fmu.get::<GetReal>("fmi2GetReal")(host.c, vrs.as_ptr(), 2, out.as_mut_ptr()), ERROR) };
    assert!(host.logged("unknown value reference 99"), "{}", host.log.text());
    let (vrs, values) = ([host.fmu.vr("u"), 99], [5.0, 1.0]);
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe { assert_eq!(host.fmu.get::<SetReal>("fmi2SetReal")(host.c, vrs.as_ptr(), 2, values.as_ptr()), ERROR) };
    assert_eq!(host.get("u"), 0.0, "a refused set must not write its valid part");
    assert_eq!(host.step(0.0, 1e-3), OK, "the instance stays usable");
}

#[test]
fn calls_out_of_order_are_illegal_call_sequences_not_crashes() {
    let host = Host::new("Gain");
    assert_eq!(host.step(0.0, 1e-3), ERROR);
    assert!(host.logged("illegal call sequence"), "{}", host.log.text());
    assert_eq!(host.call("fmi2ExitInitializationMode"), ERROR);
    let mut value = 0.0;
    let vr = host.fmu.vr("y");
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe { assert_eq!(host.fmu.get::<GetReal>("fmi2GetReal")(host.c, &vr, 1, &mut value), ERROR) };
    host.init();
    assert_eq!(host.call("fmi2EnterInitializationMode"), ERROR);
    assert_eq!(host.step(0.0, 1e-3), OK);
    assert_eq!(host.call("fmi2Terminate"), OK);
    assert_eq!(host.step(1e-3, 1e-3), ERROR);
}

#[test]
fn nan_and_infinite_inputs_are_refused() {
    let host = Host::new("Gain");
    host.init();
    assert_eq!(host.set("u", f64::NAN), ERROR);
    assert!(host.logged("is not finite"), "{}", host.log.text());
    assert_eq!(host.set("u", f64::INFINITY), ERROR);
    assert_eq!(host.get("u"), 0.0);
    assert_eq!(host.set("u", 2.0), OK);
    assert_eq!(host.get("y"), 2.0);
}

#[test]
fn negative_zero_nan_and_mismatched_steps_are_refused() {
    let host = Host::new("Gain");
    host.init();
    assert_eq!(host.step(0.0, -1e-3), ERROR);
    assert!(host.logged("must be positive"));
    assert_eq!(host.step(0.0, 0.0), ERROR);
    assert_eq!(host.step(0.0, f64::NAN), ERROR);
    assert!(host.logged("must be finite"));
    assert_eq!(host.step(0.5, 1e-3), ERROR);
    assert!(host.logged("does not match the FMU's time"), "{}", host.log.text());
    assert_eq!(host.step(0.0, 1e-3), OK);
}

#[test]
fn a_panic_in_the_model_is_an_error_and_the_host_survives() {
    let host = Host::new("Gain");
    assert_eq!(host.set("panic_at_time", 0.5), OK);
    host.init();
    let h = 0.1;
    for k in 0..5 {
        assert_eq!(host.step(k as f64 * h, h), OK);
    }
    assert_eq!(host.step(0.5, h), ERROR);
    assert!(host.logged("the model panicked: test hook: panic_at_time = 0.5 s reached"), "{}", host.log.text());
    // The instance is in the error state: stepping is refused, reset brings it back.
    assert_eq!(host.step(0.5, h), ERROR);
    assert!(host.logged("not allowed in state Error"));
    assert_eq!(host.call("fmi2Reset"), OK);
    host.init();
    assert_eq!(host.step(0.0, h), OK);
}

#[test]
fn a_failing_step_is_an_error_with_the_models_message() {
    let host = Host::new("Gain");
    assert_eq!(host.set("fail_at_time", 0.5), OK);
    host.init();
    for k in 0..500 {
        assert_eq!(host.step(k as f64 * 1e-3, 1e-3), OK);
    }
    assert_eq!(host.step(0.5, 1e-3), ERROR);
    assert!(host.logged("step from t = 0.5 s failed: test hook: fail_at_time = 0.5 s reached"), "{}", host.log.text());
}

#[test]
fn null_pointers_and_short_arrays_are_refused() {
    let host = Host::new("Gain");
    host.init();
    let mut value = 0.0;
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe {
        let get: GetReal = host.fmu.get("fmi2GetReal");
        assert_eq!(get(host.c, std::ptr::null(), 1, &mut value), ERROR);
        assert!(host.logged("vr is NULL"));
        let vr = host.fmu.vr("y");
        assert_eq!(get(host.c, &vr, 1, std::ptr::null_mut()), ERROR);
        assert_eq!(get(host.c, std::ptr::null(), 0, std::ptr::null_mut()), OK, "an empty call is fine");
        assert_eq!(get(std::ptr::null_mut(), &vr, 1, &mut value), ERROR);
        host.fmu.get::<Free>("fmi2FreeInstance")(std::ptr::null_mut());
        let mut bogus = [0u64; 16];
        assert_eq!(host.fmu.get::<Call>("fmi2Terminate")(bogus.as_mut_ptr() as *mut c_void), ERROR, "a foreign pointer");
    }
}

#[test]
fn causality_and_variability_decide_what_may_be_set() {
    let host = Host::new("Gain");
    assert_eq!(host.set("y", 1.0), ERROR, "an output");
    assert!(host.logged("cannot be set"), "{}", host.log.text());
    host.init();
    assert_eq!(host.set("fail_at_time", 3.0), ERROR, "a fixed parameter after initialization");
    assert_eq!(host.set("k", 3.0), OK, "a tunable parameter");
    assert_eq!(host.set("u", 2.0), OK);
    assert_eq!(host.get("y"), 6.0);
    let vr = [0u32];
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe { assert_eq!(host.fmu.get::<SetReal>("fmi2SetReal")(host.c, vr.as_ptr(), 1, &1.0), ERROR) };
    let mut s = std::ptr::null();
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe { assert_eq!(host.fmu.get::<GetString>("fmi2GetString")(host.c, &host.fmu.vr("y"), 1, &mut s), ERROR) };
    assert!(host.logged("is of type Float64, not String"), "{}", host.log.text());
}

#[test]
fn debug_logging_categories_are_declared_and_honoured() {
    let host = Host::new("Gain");
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    let set: Logging = unsafe { host.fmu.get("fmi2SetDebugLogging") };
    let bogus = [cstr("logNothingOfThatName")];
    let ptrs: Vec<*const c_char> = bogus.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    assert_eq!(unsafe { set(host.c, 1, 1, ptrs.as_ptr()) }, ERROR);
    assert!(host.logged("unknown log category"), "{}", host.log.text());
    let before = host.log.count;
    host.init();
    assert_eq!(host.log.count, before, "logging is off: nothing but errors");
    let calls = [cstr("logCalls")];
    let ptrs: Vec<*const c_char> = calls.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    assert_eq!(unsafe { set(host.c, 1, 1, ptrs.as_ptr()) }, OK);
    assert_eq!(host.step(0.0, 1e-3), OK);
    assert!(host.logged("[inst|logCalls|0] fmi2DoStep"), "{}", host.log.text());
}

#[test]
fn a_serialized_state_of_garbage_or_of_another_model_is_refused() {
    let gain = Host::new("Gain");
    let two_mass = Host::new("TwoMass");
    gain.init();
    two_mass.init();
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe {
        let mut state = std::ptr::null_mut();
        assert_eq!(two_mass.fmu.get::<GetState>("fmi2GetFMUstate")(two_mass.c, &mut state), OK);
        let mut size = 0;
        assert_eq!(two_mass.fmu.get::<StateSize>("fmi2SerializedFMUstateSize")(two_mass.c, state, &mut size), OK);
        let mut bytes = vec![0 as c_char; size];
        let serialize: Serialize = two_mass.fmu.get("fmi2SerializeFMUstate");
        assert_eq!(serialize(two_mass.c, state, bytes.as_mut_ptr(), size - 1), ERROR, "buffer too small");
        assert_eq!(serialize(two_mass.c, state, bytes.as_mut_ptr(), size), OK);
        let deserialize: Deserialize = gain.fmu.get("fmi2DeSerializeFMUstate");
        let mut into_gain = std::ptr::null_mut();
        assert_eq!(deserialize(gain.c, bytes.as_ptr(), size, &mut into_gain), ERROR);
        assert!(gain.logged("belongs to an FMU with token"), "{}", gain.log.text());
        let garbage = [7 as c_char; 40];
        assert_eq!(deserialize(gain.c, garbage.as_ptr(), garbage.len(), &mut into_gain), ERROR);
        assert!(gain.logged("is not valid"));
        assert!(into_gain.is_null());
        // The same bytes restore the TwoMass instance.
        let mut back = std::ptr::null_mut();
        assert_eq!(two_mass.fmu.get::<Deserialize>("fmi2DeSerializeFMUstate")(two_mass.c, bytes.as_ptr(), size, &mut back), OK);
        assert_eq!(two_mass.fmu.get::<SetState>("fmi2SetFMUstate")(two_mass.c, back), OK);
        let free: FreeState = two_mass.fmu.get("fmi2FreeFMUstate");
        assert_eq!(free(two_mass.c, &mut state), OK);
        assert_eq!(free(two_mass.c, &mut back), OK);
        assert!(state.is_null() && back.is_null());
        assert_eq!(free(two_mass.c, &mut back), OK, "freeing NULL is a no-op");
    }
}

/// Runs TwoMass with a disturbance for 2 s and returns x2 at every step.
fn two_mass_run() -> Vec<f64> {
    let host = Host::new("TwoMass");
    assert_eq!(host.set("z2_dot_0", 0.5), OK);
    host.init();
    assert_eq!(host.set("F", 0.3), OK);
    (0..2000)
        .map(|k| {
            assert_eq!(host.step(k as f64 * 1e-3, 1e-3), OK);
            host.get("x2")
        })
        .collect()
}

#[test]
fn instances_on_two_threads_give_the_same_results_as_one_at_a_time() {
    let sequential = [two_mass_run(), two_mass_run()];
    let threads: Vec<_> = (0..2).map(|_| std::thread::spawn(two_mass_run)).collect();
    for (thread, expected) in threads.into_iter().zip(sequential.iter()) {
        assert_eq!(&thread.join().unwrap(), expected);
    }
    assert!(sequential[0].iter().any(|x| x.abs() > 1e-3));
}

/// ecos, given two components of one FMU, loads the FMU's library for the first instance,
/// unloads it with that instance alive, and loads it again for the second. Before the library
/// held a reference to itself while instances live, that unloaded it: the second load started
/// from an empty handle table, handed out the first slot again, and the two components were one
/// instance (ecos then ran `fdi_ekf`'s two joints as one). Now both keep their own values, and
/// once both are freed the host's close unloads the library (as fmpy's loops need).
#[test]
fn an_instance_outlives_the_host_unloading_and_loading_the_library_again() {
    let fmu = Fmu::load("fmi2", "Gain");
    // A copy of the binary that only this test loads, so that closing it unloads it (a library
    // another test holds open would stay loaded anyway).
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("Gain.so");
    std::fs::copy(&fmu.binary, &copy).unwrap();
    let mut log = LogBuffer::new();
    let callbacks = Fmi2Callbacks {
        logger: Some(fmi2_test_logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log.env(),
    };
    let u = fmu.vr("u");
    let y = fmu.vr("y");
    // SAFETY: the FMU's C ABI with the header's types, on a library loaded here.
    let instantiate = |lib: &libloading::Library, name: &str, value: f64| unsafe {
        let name = cstr(name);
        let c = (*lib.get::<Instantiate>(b"fmi2Instantiate").unwrap())(
            name.as_ptr(),
            1,
            fmu.token.as_ptr(),
            fmu.resources.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!((*lib.get::<SetReal>(b"fmi2SetReal").unwrap())(c, &u, 1, &value), OK);
        assert_eq!((*lib.get::<Setup>(b"fmi2SetupExperiment").unwrap())(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((*lib.get::<Call>(b"fmi2EnterInitializationMode").unwrap())(c), OK);
        c
    };
    // SAFETY: as above.
    let first = unsafe { libloading::Library::new(&copy) }.unwrap();
    let a = instantiate(&first, "a", 1.0);
    drop(first);
    let path = cstr(copy.to_str().unwrap());
    // SAFETY: RTLD_NOLOAD loads nothing: a reference to the library if it is loaded, else null.
    let loaded = || unsafe {
        let h = libc::dlopen(path.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD);
        if !h.is_null() {
            libc::dlclose(h);
        }
        !h.is_null()
    };
    assert!(loaded(), "instance a keeps the library loaded after the host's close");
    // SAFETY: as above.
    let second = unsafe { libloading::Library::new(&copy) }.unwrap();
    let b = instantiate(&second, "b", 5.0);
    assert_ne!(a, b);
    // SAFETY: as above; `a` is called through the second load, as ecos does.
    unsafe {
        let get = *second.get::<GetReal>(b"fmi2GetReal").unwrap();
        let (mut ya, mut yb) = (f64::NAN, f64::NAN);
        assert_eq!(get(a, &y, 1, &mut ya), OK, "{}", log.text());
        assert_eq!(get(b, &y, 1, &mut yb), OK, "{}", log.text());
        assert_eq!((ya, yb), (1.0, 5.0), "k = 1: y = u of each instance");
        let free = *second.get::<Free>(b"fmi2FreeInstance").unwrap();
        free(a);
        free(b);
    }
    assert!(loaded(), "the host still holds its second load");
    drop(second);
    assert!(!loaded(), "with no instance left, the host's close unloads the library");
}
