//! FMI 3.0: a faulty host calls the packaged FMUs' C ABI.

use c_abi_tests::*;
use std::ffi::{c_char, c_int, c_void};

use fmi_types::fmi3::{
    DoStep, EnterInitializationMode as EnterInit, FreeInstance as Free, Getter, InstanceCall as Call,
    InstantiateCoSimulation as InstantiateCs, InstantiateModelExchange as InstantiateMe, LogMessageCallback as LogMessage, Setter,
};

type GetF64 = Getter<f64>;
type SetF64 = Setter<f64>;
type GetF32 = Getter<f32>;

struct Host {
    fmu: Fmu,
    log: Box<LogBuffer>,
    c: *mut c_void,
}

impl Host {
    fn new(model: &str) -> Host {
        let mut host = Host { fmu: Fmu::load("fmi3", model), log: LogBuffer::new(), c: std::ptr::null_mut() };
        let token = host.fmu.token.clone();
        host.c = host.instantiate(token.as_ptr(), 0);
        assert!(!host.c.is_null(), "{}", host.log.text());
        host
    }

    fn instantiate(&mut self, token: *const c_char, event_mode: u8) -> *mut c_void {
        let name = cstr("inst3");
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe {
            let f: InstantiateCs = self.fmu.get("fmi3InstantiateCoSimulation");
            let logger: LogMessage = fmi3_test_logger;
            f(
                name.as_ptr(),
                token,
                self.fmu.resources.as_ptr(),
                0,
                0,
                event_mode,
                0,
                std::ptr::null(),
                0,
                self.log.env(),
                Some(logger),
                None,
            )
        }
    }

    fn init(&self) {
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe {
            assert_eq!(self.fmu.get::<EnterInit>("fmi3EnterInitializationMode")(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(self.fmu.get::<Call>("fmi3ExitInitializationMode")(self.c), OK, "{}", self.log.text());
        }
    }

    fn set(&self, name: &str, value: f64) -> c_int {
        let vr = self.fmu.vr(name);
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { self.fmu.get::<SetF64>("fmi3SetFloat64")(self.c, &vr, 1, &value, 1) }
    }

    fn get(&self, name: &str) -> f64 {
        let (vr, mut value) = (self.fmu.vr(name), f64::NAN);
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { assert_eq!(self.fmu.get::<GetF64>("fmi3GetFloat64")(self.c, &vr, 1, &mut value, 1), OK) };
        value
    }

    fn step(&self, t: f64, h: f64) -> (c_int, f64) {
        let (mut event, mut terminate, mut early, mut last) = (9u8, 9u8, 9u8, f64::NAN);
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        let status = unsafe { self.fmu.get::<DoStep>("fmi3DoStep")(self.c, t, h, 1, &mut event, &mut terminate, &mut early, &mut last) };
        if status == OK {
            assert_eq!((event, terminate, early), (0, 0, 0));
        }
        (status, last)
    }

    fn logged(&self, text: &str) -> bool {
        self.log.text().contains(text)
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
        unsafe { self.fmu.get::<Free>("fmi3FreeInstance")(self.c) }
    }
}

#[test]
fn a_wrong_token_and_event_mode_are_refused_with_messages() {
    let mut host = Host::new("Gain");
    let bad = cstr("{not-the-token}");
    assert!(host.instantiate(bad.as_ptr(), 0).is_null());
    assert!(host.logged("inst3: fmi3InstantiateCoSimulation: instantiationToken {not-the-token} does not match"), "{}", host.log.text());
    let token = host.fmu.token.clone();
    assert!(host.instantiate(token.as_ptr(), 1).is_null());
    assert!(host.logged("hasEventMode is false"));
}

#[test]
fn model_exchange_instantiation_returns_null_with_a_message() {
    let mut host = Host::new("Gain");
    let name = cstr("me");
    let logger: LogMessage = fmi3_test_logger;
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    let c = unsafe {
        host.fmu.get::<InstantiateMe>("fmi3InstantiateModelExchange")(
            name.as_ptr(),
            host.fmu.token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            host.log.env(),
            Some(logger),
        )
    };
    assert!(c.is_null());
    assert!(host.logged("model exchange is not supported"), "{}", host.log.text());
}

#[test]
fn value_references_counts_and_types_are_checked() {
    let host = Host::new("Gain");
    host.init();
    let vr = [host.fmu.vr("y"), 77];
    let mut out = [0.0; 2];
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe {
        let get: GetF64 = host.fmu.get("fmi3GetFloat64");
        assert_eq!(get(host.c, vr.as_ptr(), 2, out.as_mut_ptr(), 2), ERROR);
        assert!(host.logged("unknown value reference 77"));
        assert_eq!(get(host.c, vr.as_ptr(), 1, out.as_mut_ptr(), 2), ERROR);
        assert!(host.logged("1 value references but 2 values"), "{}", host.log.text());
        let mut f = [0f32];
        assert_eq!(host.fmu.get::<GetF32>("fmi3GetFloat32")(host.c, vr.as_ptr(), 1, f.as_mut_ptr(), 1), ERROR);
        assert!(host.logged("is of type Float64, not Float32"), "{}", host.log.text());
    }
    assert_eq!(host.get("time"), 0.0);
}

#[test]
fn nan_negative_steps_and_missing_out_pointers_are_refused() {
    let host = Host::new("Gain");
    host.init();
    assert_eq!(host.set("u", f64::NAN), ERROR);
    assert!(host.logged("is not finite"));
    assert_eq!(host.step(0.0, -0.1).0, ERROR);
    assert_eq!(host.step(0.0, 0.0).0, ERROR);
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    let status = unsafe {
        host.fmu.get::<DoStep>("fmi3DoStep")(
            host.c,
            0.0,
            0.1,
            1,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        )
    };
    assert_eq!(status, ERROR);
    assert!(host.logged("eventHandlingNeeded is NULL"));
    assert_eq!(host.step(0.0, 0.1), (OK, 0.1));
}

#[test]
fn a_panic_is_an_error_then_reset_restores_time_zero() {
    let host = Host::new("Gain");
    assert_eq!(host.set("panic_at_time", 0.2), OK);
    host.init();
    assert_eq!(host.step(0.0, 0.1).0, OK);
    assert_eq!(host.step(0.1, 0.1).0, OK);
    assert_eq!(host.step(0.2, 0.1).0, ERROR);
    assert!(host.logged("the model panicked"), "{}", host.log.text());
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe { assert_eq!(host.fmu.get::<Call>("fmi3Reset")(host.c), OK) };
    host.init();
    assert_eq!(host.get("time"), 0.0);
    assert_eq!(host.get("k"), 1.0, "reset restores the start values");
}

#[test]
fn optional_functions_refuse_with_the_capability_named() {
    let host = Host::new("Gain");
    host.init();
    // SAFETY: the FMU's C ABI with the header's types; bad arguments are bad on purpose, for the FMU to refuse
    unsafe {
        assert_eq!(host.fmu.get::<Call>("fmi3EnterEventMode")(host.c), ERROR);
        assert!(host.logged("hasEventMode is false"));
        assert_eq!(host.fmu.get::<Call>("fmi3EnterConfigurationMode")(host.c), ERROR);
        assert_eq!(host.fmu.get::<Call>("fmi3EnterContinuousTimeMode")(host.c), ERROR);
        assert!(host.logged("not supported: model exchange"));
    }
}
