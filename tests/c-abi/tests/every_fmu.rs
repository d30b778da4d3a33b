//! Every packaged FMU, FMI 2.0 and 3.0, through the same faulty-host sequence: calls out of
//! order, NULL arrays with huge counts on every getter and setter, values that are not items
//! of an enumeration, a run of steps with every variable read by its own type, FMU state
//! restored and serialized, and a call on a freed handle. Each bad call returns Error and the
//! process survives.

use c_abi_tests::*;
use fmi_types::{fmi2, fmi3};
use std::ffi::c_void;

const HUGE: usize = 1 << 44;

struct Fmi2Host {
    fmu: Fmu,
    log: Box<LogBuffer>,
    _callbacks: Box<fmi2::CallbackFunctions>,
    c: *mut c_void,
}

impl Fmi2Host {
    fn new(model: &str) -> Fmi2Host {
        let fmu = Fmu::load("fmi2", model);
        let mut log = LogBuffer::new();
        let callbacks = Box::new(fmi2::CallbackFunctions {
            logger: Some(fmi2_test_logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: log.env(),
        });
        let mut host = Fmi2Host { fmu, log, _callbacks: callbacks, c: std::ptr::null_mut() };
        host.c = host.instantiate();
        host
    }

    /// A new instance of the loaded FMU, logging into the host's buffer.
    fn instantiate(&self) -> *mut c_void {
        let name = cstr("sweep");
        // SAFETY: FMI 2.0 arguments that live through the call.
        let c = unsafe {
            self.fmu.get::<fmi2::Instantiate>("fmi2Instantiate")(
                name.as_ptr(),
                fmi2::CO_SIMULATION,
                self.fmu.token.as_ptr(),
                self.fmu.resources.as_ptr(),
                &*self._callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{}", self.log.text());
        c
    }

    /// Read every variable with the getter of its type; return the Real ones.
    fn read_all(&self, model: &str) -> Vec<f64> {
        let mut reals = Vec::new();
        for v in &self.fmu.variables {
            // SAFETY: one value reference and one value slot of the right C type.
            let status = unsafe {
                match v.ty.as_str() {
                    "Real" => {
                        let mut x = f64::NAN;
                        let s = self.fmu.get::<fmi2::GetReal>("fmi2GetReal")(self.c, &v.vr, 1, &mut x);
                        assert!(x.is_finite(), "{model}.{} = {x}", v.name);
                        reals.push(x);
                        s
                    }
                    "Integer" | "Enumeration" => {
                        let mut x = 0;
                        self.fmu.get::<fmi2::GetInteger>("fmi2GetInteger")(self.c, &v.vr, 1, &mut x)
                    }
                    _ => {
                        let mut x = 7;
                        let s = self.fmu.get::<fmi2::GetBoolean>("fmi2GetBoolean")(self.c, &v.vr, 1, &mut x);
                        assert!(x == 0 || x == 1, "{model}.{}", v.name);
                        s
                    }
                }
            };
            assert_eq!(status, OK, "{model}: get {}: {}", v.name, self.log.text());
        }
        reals
    }

    fn step(&self, t: f64, h: f64) -> i32 {
        // SAFETY: a live instance.
        unsafe { self.fmu.get::<fmi2::DoStep>("fmi2DoStep")(self.c, t, h, 1) }
    }
}

#[test]
fn every_fmi2_fmu_survives_a_faulty_host() {
    for model in Fmu::all("fmi2") {
        let host = Fmi2Host::new(&model);
        let f = &host.fmu;
        let c = host.c;
        // SAFETY: every call below passes the FMI 2.0 types; the bad ones are bad on purpose
        // (NULL with huge counts), which the FMU must refuse without touching memory.
        unsafe {
            assert_eq!(host.step(0.0, 1e-3), ERROR, "{model}: a step before initialization");
            assert_eq!(f.get::<fmi2::GetReal>("fmi2GetReal")(c, std::ptr::null(), HUGE, std::ptr::null_mut()), ERROR, "{model}");
            assert_eq!(f.get::<fmi2::GetInteger>("fmi2GetInteger")(c, std::ptr::null(), HUGE, std::ptr::null_mut()), ERROR, "{model}");
            assert_eq!(f.get::<fmi2::GetBoolean>("fmi2GetBoolean")(c, std::ptr::null(), HUGE, std::ptr::null_mut()), ERROR, "{model}");
            assert_eq!(f.get::<fmi2::GetString>("fmi2GetString")(c, std::ptr::null(), HUGE, std::ptr::null_mut()), ERROR, "{model}");
            assert_eq!(f.get::<fmi2::SetReal>("fmi2SetReal")(c, std::ptr::null(), HUGE, std::ptr::null()), ERROR, "{model}");
            assert_eq!(f.get::<fmi2::SetInteger>("fmi2SetInteger")(c, std::ptr::null(), HUGE, std::ptr::null()), ERROR, "{model}");
            assert_eq!(f.get::<fmi2::SetBoolean>("fmi2SetBoolean")(c, std::ptr::null(), HUGE, std::ptr::null()), ERROR, "{model}");
            assert_eq!(f.get::<fmi2::SetString>("fmi2SetString")(c, std::ptr::null(), HUGE, std::ptr::null()), ERROR, "{model}");
            for v in f.variables.iter().filter(|v| v.ty == "Enumeration" && v.causality != "output") {
                let (_, past) = f.enumerations[v.declared_type.as_ref().unwrap()];
                let bad = past as i32 + 100;
                assert_eq!(f.get::<fmi2::SetInteger>("fmi2SetInteger")(c, &v.vr, 1, &bad), ERROR, "{model}.{}", v.name);
                assert!(host.log.text().contains("is not an item of enumeration"), "{model}: {}", host.log.text());
            }
            assert_eq!(f.get::<fmi2::SetupExperiment>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), OK, "{model}");
            assert_eq!(f.get::<fmi2::ComponentCall>("fmi2EnterInitializationMode")(c), OK, "{model}");
            assert_eq!(f.get::<fmi2::ComponentCall>("fmi2ExitInitializationMode")(c), OK, "{model}: {}", host.log.text());
            for k in 0..10 {
                assert_eq!(host.step(k as f64 * 1e-3, 1e-3), OK, "{model}: {}", host.log.text());
            }
            state_round_trip(&host, &model);
            f.get::<fmi2::FreeInstance>("fmi2FreeInstance")(c);
            // The handle is dead: refused, not dereferenced.
            assert_eq!(host.step(0.015, 1e-3), ERROR, "{model}: a call on a freed instance");
        }
        std::mem::forget(host); // already freed
    }
}

struct Fmi3Host {
    fmu: Fmu,
    log: Box<LogBuffer>,
    c: *mut c_void,
}

impl Fmi3Host {
    fn new(model: &str) -> Fmi3Host {
        let mut host = Fmi3Host { fmu: Fmu::load("fmi3", model), log: LogBuffer::new(), c: std::ptr::null_mut() };
        host.c = host.instantiate();
        host
    }

    /// A new instance of the loaded FMU, logging into the host's buffer.
    fn instantiate(&mut self) -> *mut c_void {
        let name = cstr("sweep3");
        let logger: fmi3::LogMessageCallback = fmi3_test_logger;
        // SAFETY: FMI 3.0 arguments that live through the call.
        let c = unsafe {
            self.fmu.get::<fmi3::InstantiateCoSimulation>("fmi3InstantiateCoSimulation")(
                name.as_ptr(),
                self.fmu.token.as_ptr(),
                self.fmu.resources.as_ptr(),
                0,
                0,
                0,
                0,
                std::ptr::null(),
                0,
                self.log.env(),
                Some(logger),
                None,
            )
        };
        assert!(!c.is_null(), "{}", self.log.text());
        c
    }

    fn read_all(&self, model: &str) -> Vec<f64> {
        let mut reals = Vec::new();
        for v in &self.fmu.variables {
            // SAFETY: one value reference and one value slot of the right C type.
            let status = unsafe {
                match v.ty.as_str() {
                    "Float64" => {
                        let mut x = f64::NAN;
                        let s = self.fmu.get::<fmi3::Getter<f64>>("fmi3GetFloat64")(self.c, &v.vr, 1, &mut x, 1);
                        assert!(x.is_finite(), "{model}.{} = {x}", v.name);
                        reals.push(x);
                        s
                    }
                    "Int32" => {
                        let mut x = 0;
                        self.fmu.get::<fmi3::Getter<i32>>("fmi3GetInt32")(self.c, &v.vr, 1, &mut x, 1)
                    }
                    "Enumeration" => {
                        let mut x = 0;
                        self.fmu.get::<fmi3::Getter<i64>>("fmi3GetInt64")(self.c, &v.vr, 1, &mut x, 1)
                    }
                    _ => {
                        let mut x = 7;
                        let s = self.fmu.get::<fmi3::Getter<u8>>("fmi3GetBoolean")(self.c, &v.vr, 1, &mut x, 1);
                        assert!(x <= 1, "{model}.{}", v.name);
                        s
                    }
                }
            };
            assert_eq!(status, OK, "{model}: get {}: {}", v.name, self.log.text());
        }
        reals
    }

    fn step(&self, t: f64, h: f64) -> i32 {
        let (mut event, mut terminate, mut early, mut last) = (0, 0, 0, 0.0);
        // SAFETY: a live instance and writable out arguments.
        unsafe { self.fmu.get::<fmi3::DoStep>("fmi3DoStep")(self.c, t, h, 1, &mut event, &mut terminate, &mut early, &mut last) }
    }
}

/// What the sweeps and the state round trip ask of a host, in either FMI version.
trait Host {
    /// The FMI version's names of the Real / Float64 and Integer / Int32 types.
    const TYPES: [&'static str; 2];
    fn load(model: &str) -> Self;
    fn fmu(&self) -> &Fmu;
    fn log(&self) -> &LogBuffer;
    /// A fresh instance with `vr` set to `value` (a Real or an Integer) in initialization mode:
    /// the set's and the initialization's statuses.
    fn begin(&mut self, vr: u32, value: Extreme) -> (i32, i32);
    fn step(&self, t: f64, h: f64) -> i32;
    /// Every Real / Float64 variable's value, by name (the getter's status must be OK).
    fn reals(&self) -> Vec<(String, f64)>;
    fn free(&mut self);
    /// Every variable read by its own type (asserting finite Reals); the Reals.
    fn read_all(&self, model: &str) -> Vec<f64>;
    /// FMU state: taken, restored, freed (NULL after), serialized, deserialized, by the
    /// version's functions; each asserts its status is OK.
    fn get_state(&self) -> *mut c_void;
    fn set_state(&self, state: *mut c_void);
    fn free_state(&self, state: &mut *mut c_void);
    fn serialize(&self, state: *mut c_void) -> Vec<u8>;
    fn deserialize(&self, bytes: &[u8]) -> *mut c_void;
}

/// FMU state on an initialized instance of `host` stepped to 10 ms: a step of 1e6 s does
/// bounded work (done or refused, never a hang) and the state taken before undoes it; a state
/// taken, the outputs of the five steps after it are repeated bit for bit after restoring it and
/// after restoring its serialized copy; both freed to NULL.
fn state_round_trip<H: Host>(host: &H, model: &str) {
    host.read_all(model);
    let clock = std::time::Instant::now();
    let mut saved = host.get_state();
    let huge = host.step(0.01, 1e6);
    assert!(huge == OK || huge == ERROR, "{model}: {huge}");
    assert!(clock.elapsed().as_secs_f64() < 10.0, "{model}: a step of 1e6 s took {:?}", clock.elapsed());
    host.set_state(saved);
    host.free_state(&mut saved);
    let mut state = host.get_state();
    let five = || {
        for k in 10..15 {
            host.step(k as f64 * 1e-3, 1e-3);
        }
        host.read_all(model)
    };
    let first = five();
    let mut copy = host.deserialize(&host.serialize(state));
    for restore in [state, copy] {
        host.set_state(restore);
        assert_eq!(five(), first, "{model}: a restored state repeats the run bit for bit");
    }
    host.free_state(&mut state);
    host.free_state(&mut copy);
    assert!(state.is_null() && copy.is_null(), "{model}: freed states are NULL");
}

#[derive(Clone, Copy, Debug)]
enum Extreme {
    Real(f64),
    Integer(i32),
}

impl Host for Fmi2Host {
    const TYPES: [&'static str; 2] = ["Real", "Integer"];
    fn load(model: &str) -> Self {
        Fmi2Host::new(model)
    }
    fn fmu(&self) -> &Fmu {
        &self.fmu
    }
    fn log(&self) -> &LogBuffer {
        &self.log
    }
    fn begin(&mut self, vr: u32, value: Extreme) -> (i32, i32) {
        // A fresh log per instance (the last one was freed), so its messages are this one's.
        self.log = LogBuffer::new();
        self._callbacks.component_environment = self.log.env();
        self.c = self.instantiate();
        let (f, c) = (&self.fmu, self.c);
        // SAFETY: FMI 2.0 calls on the live instance, one value reference and one value.
        unsafe {
            assert_eq!(f.get::<fmi2::SetupExperiment>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(f.get::<fmi2::ComponentCall>("fmi2EnterInitializationMode")(c), OK);
            let set = match value {
                Extreme::Real(x) => f.get::<fmi2::SetReal>("fmi2SetReal")(c, &vr, 1, &x),
                Extreme::Integer(i) => f.get::<fmi2::SetInteger>("fmi2SetInteger")(c, &vr, 1, &i),
            };
            (set, f.get::<fmi2::ComponentCall>("fmi2ExitInitializationMode")(c))
        }
    }
    fn step(&self, t: f64, h: f64) -> i32 {
        Fmi2Host::step(self, t, h)
    }
    fn read_all(&self, model: &str) -> Vec<f64> {
        Fmi2Host::read_all(self, model)
    }
    fn get_state(&self) -> *mut c_void {
        let mut state = std::ptr::null_mut();
        // SAFETY: the live instance and a writable slot for the state.
        let status = unsafe { self.fmu.get::<fmi2::GetFmuState>("fmi2GetFMUstate")(self.c, &mut state) };
        assert_eq!(status, OK, "get FMU state: {}", self.log.text());
        state
    }
    fn set_state(&self, state: *mut c_void) {
        // SAFETY: a state of this instance.
        let status = unsafe { self.fmu.get::<fmi2::SetFmuState>("fmi2SetFMUstate")(self.c, state) };
        assert_eq!(status, OK, "set FMU state: {}", self.log.text());
    }
    fn free_state(&self, state: &mut *mut c_void) {
        // SAFETY: a state of this instance, freed once (the FMU sets it to NULL).
        unsafe { self.fmu.get::<fmi2::FreeFmuState>("fmi2FreeFMUstate")(self.c, state) };
    }
    fn serialize(&self, state: *mut c_void) -> Vec<u8> {
        let f = &self.fmu;
        let mut size = 0;
        // SAFETY: a state of this instance, and a buffer of the size the FMU asked for.
        unsafe {
            assert_eq!(f.get::<fmi2::SerializedFmuStateSize>("fmi2SerializedFMUstateSize")(self.c, state, &mut size), OK);
            let mut bytes = vec![0i8; size];
            assert_eq!(f.get::<fmi2::SerializeFmuState>("fmi2SerializeFMUstate")(self.c, state, bytes.as_mut_ptr(), size), OK);
            bytes.into_iter().map(|b| b as u8).collect()
        }
    }
    fn deserialize(&self, bytes: &[u8]) -> *mut c_void {
        let mut copy = std::ptr::null_mut();
        // SAFETY: the bytes a serialization of this FMU gave, and a writable slot.
        let status = unsafe {
            self.fmu.get::<fmi2::DeSerializeFmuState>("fmi2DeSerializeFMUstate")(self.c, bytes.as_ptr().cast(), bytes.len(), &mut copy)
        };
        assert_eq!(status, OK, "deserialize FMU state: {}", self.log.text());
        copy
    }
    fn reals(&self) -> Vec<(String, f64)> {
        let get = |vr: &u32| {
            let mut x = f64::NAN;
            // SAFETY: one value reference and one value slot.
            let status = unsafe { self.fmu.get::<fmi2::GetReal>("fmi2GetReal")(self.c, vr, 1, &mut x) };
            if status == OK {
                x
            } else {
                f64::NAN
            }
        };
        self.fmu.variables.iter().filter(|v| v.ty == "Real").map(|v| (v.name.clone(), get(&v.vr))).collect()
    }
    fn free(&mut self) {
        // SAFETY: the live instance, freed once (the next `begin` makes another).
        unsafe { self.fmu.get::<fmi2::FreeInstance>("fmi2FreeInstance")(self.c) };
    }
}

impl Host for Fmi3Host {
    const TYPES: [&'static str; 2] = ["Float64", "Int32"];
    fn load(model: &str) -> Self {
        Fmi3Host::new(model)
    }
    fn fmu(&self) -> &Fmu {
        &self.fmu
    }
    fn log(&self) -> &LogBuffer {
        &self.log
    }
    fn begin(&mut self, vr: u32, value: Extreme) -> (i32, i32) {
        self.log = LogBuffer::new();
        self.c = self.instantiate();
        let (f, c) = (&self.fmu, self.c);
        // SAFETY: FMI 3.0 calls on the live instance, one value reference and one value.
        unsafe {
            assert_eq!(f.get::<fmi3::EnterInitializationMode>("fmi3EnterInitializationMode")(c, 0, 0.0, 0.0, 0, 0.0), OK);
            let set = match value {
                Extreme::Real(x) => f.get::<fmi3::Setter<f64>>("fmi3SetFloat64")(c, &vr, 1, &x, 1),
                Extreme::Integer(i) => f.get::<fmi3::Setter<i32>>("fmi3SetInt32")(c, &vr, 1, &i, 1),
            };
            (set, f.get::<fmi3::InstanceCall>("fmi3ExitInitializationMode")(c))
        }
    }
    fn step(&self, t: f64, h: f64) -> i32 {
        Fmi3Host::step(self, t, h)
    }
    fn read_all(&self, model: &str) -> Vec<f64> {
        Fmi3Host::read_all(self, model)
    }
    fn get_state(&self) -> *mut c_void {
        let mut state = std::ptr::null_mut();
        // SAFETY: the live instance and a writable slot for the state.
        let status = unsafe { self.fmu.get::<fmi3::GetFmuState>("fmi3GetFMUState")(self.c, &mut state) };
        assert_eq!(status, OK, "get FMU state: {}", self.log.text());
        state
    }
    fn set_state(&self, state: *mut c_void) {
        // SAFETY: a state of this instance.
        let status = unsafe { self.fmu.get::<fmi3::SetFmuState>("fmi3SetFMUState")(self.c, state) };
        assert_eq!(status, OK, "set FMU state: {}", self.log.text());
    }
    fn free_state(&self, state: &mut *mut c_void) {
        // SAFETY: a state of this instance, freed once (the FMU sets it to NULL).
        unsafe { self.fmu.get::<fmi3::FreeFmuState>("fmi3FreeFMUState")(self.c, state) };
    }
    fn serialize(&self, state: *mut c_void) -> Vec<u8> {
        let f = &self.fmu;
        let mut size = 0;
        // SAFETY: a state of this instance, and a buffer of the size the FMU asked for.
        unsafe {
            assert_eq!(f.get::<fmi3::SerializedFmuStateSize>("fmi3SerializedFMUStateSize")(self.c, state, &mut size), OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(f.get::<fmi3::SerializeFmuState>("fmi3SerializeFMUState")(self.c, state, bytes.as_mut_ptr(), size), OK);
            bytes
        }
    }
    fn deserialize(&self, bytes: &[u8]) -> *mut c_void {
        let mut copy = std::ptr::null_mut();
        // SAFETY: the bytes a serialization of this FMU gave, and a writable slot.
        let status =
            unsafe { self.fmu.get::<fmi3::DeserializeFmuState>("fmi3DeserializeFMUState")(self.c, bytes.as_ptr(), bytes.len(), &mut copy) };
        assert_eq!(status, OK, "deserialize FMU state: {}", self.log.text());
        copy
    }
    fn reals(&self) -> Vec<(String, f64)> {
        let get = |vr: &u32| {
            let mut x = f64::NAN;
            // SAFETY: one value reference and one value slot.
            let status = unsafe { self.fmu.get::<fmi3::Getter<f64>>("fmi3GetFloat64")(self.c, vr, 1, &mut x, 1) };
            if status == OK {
                x
            } else {
                f64::NAN
            }
        };
        self.fmu.variables.iter().filter(|v| v.ty == "Float64").map(|v| (v.name.clone(), get(&v.vr))).collect()
    }
    fn free(&mut self) {
        // SAFETY: the live instance, freed once (the next `begin` makes another).
        unsafe { self.fmu.get::<fmi3::FreeInstance>("fmi3FreeInstance")(self.c) };
    }
}

/// Each Real and Integer parameter and input of every FMU of `version` at values a typo or a
/// wrong unit gives (an input set before the first step, as a master's first value): the FMU
/// refuses it (at the set or at initialization) with a message, or steps with
/// it; nothing aborts (a Butterworth order of i32::MAX once did, allocating its polynomial) or
/// hangs (a Simpson window of i32::MAX samples). What an accepted extreme computes is the
/// model's business: a non-finite output is the master's to catch (harness:
/// `--allow-non-finite`). The number of settings tried.
fn sweep_extremes<H: Host>(version: &str) -> usize {
    const REALS: [f64; 4] = [-1.0, 0.0, 1e300, -1e300];
    const INTEGERS: [i32; 4] = [-1, 0, i32::MAX, i32::MIN];
    let mut tried = 0;
    for model in Fmu::all(version) {
        let mut host = H::load(&model);
        host.free();
        let parameters: Vec<(String, u32, bool)> = host
            .fmu()
            .variables
            .iter()
            .filter(|v| (v.causality == "parameter" || v.causality == "input") && H::TYPES.contains(&v.ty.as_str()))
            // Gain's hook that ends the host on purpose (the isolation tests' faulty FMU).
            .filter(|v| !(model == "Gain" && v.name == "exit_at_time"))
            .map(|v| (v.name.clone(), v.vr, v.ty == H::TYPES[0]))
            .collect();
        for (name, vr, real) in parameters {
            for k in 0..4 {
                let value = if real { Extreme::Real(REALS[k]) } else { Extreme::Integer(INTEGERS[k]) };
                let what = format!("{version} {model}.{name} = {value:?}");
                let clock = std::time::Instant::now();
                let (set, init) = host.begin(vr, value);
                assert!([OK, ERROR].contains(&set) && [OK, ERROR].contains(&init), "{what}: {set}, {init}: {}", host.log().text());
                if set == OK && init == OK {
                    for step in 0..10 {
                        let status = host.step(step as f64 * 1e-3, 1e-3);
                        assert!([OK, ERROR].contains(&status), "{what}: step {step} returned {status}");
                        if status == ERROR {
                            break;
                        }
                    }
                } else {
                    // The refusal is in the log (its words are each model's: "link 1: mass").
                    let log = host.log();
                    assert!(log.count > 0 && log.last_status == ERROR, "{what}: refused without an error message");
                }
                assert!(clock.elapsed().as_secs_f64() < 5.0, "{what}: bounded work, took {:?}", clock.elapsed());
                host.free();
                tried += 1;
            }
        }
    }
    tried
}

/// Each Real and Integer parameter of every FMU of `version` declares a `min` and `max`. At
/// each of them (the others at their starts) the FMU initializes and every Real is finite at
/// t = 0 and after stepping 1 s at the default step size; just beyond either (the next
/// integer, or a millionth of the value's size) the set is refused with a message naming the
/// variable and its range. The failures, one line each.
fn sweep_declared_ranges<H: Host>(version: &str) -> (usize, Vec<String>) {
    let (mut tried, mut failures) = (0, Vec::new());
    for model in Fmu::all(version) {
        let mut host = H::load(&model);
        host.free();
        let h = host.fmu().step_size;
        let parameters: Vec<_> = host
            .fmu()
            .variables
            .iter()
            .filter(|v| v.causality == "parameter" && H::TYPES.contains(&v.ty.as_str()))
            // Gain's hook that ends the host on purpose (the isolation tests' faulty FMU).
            .filter(|v| !(model == "Gain" && v.name == "exit_at_time"))
            .cloned()
            .collect();
        for v in parameters {
            let (Some(min), Some(max)) = (v.min, v.max) else {
                failures.push(format!("{version} {model}.{}: no min and max declared", v.name));
                continue;
            };
            let real = v.ty == H::TYPES[0];
            let value = |x: f64| if real { Extreme::Real(x) } else { Extreme::Integer(x as i32) };
            for end in [min, max] {
                let what = format!("{version} {model}.{} = {end} (declared [{min}, {max}])", v.name);
                let clock = std::time::Instant::now();
                let (set, init) = host.begin(v.vr, value(end));
                tried += 1;
                if (set, init) != (OK, OK) {
                    failures.push(format!("{what}: set {set}, initialization {init}: {}", host.log().text()));
                    host.free();
                    continue;
                }
                let mut bad = |at: &str, reals: Vec<(String, f64)>| {
                    let wrong: Vec<String> = reals.into_iter().filter(|(_, x)| !x.is_finite()).map(|(n, x)| format!("{n} = {x}")).collect();
                    if !wrong.is_empty() {
                        failures.push(format!("{what}: at {at}: {}", wrong.join(", ")));
                    }
                    !wrong.is_empty()
                };
                if !bad("t = 0", host.reals()) {
                    let steps = (1.0 / h).round() as usize;
                    match (0..steps).map(|k| (k, host.step(k as f64 * h, h))).find(|(_, status)| *status != OK) {
                        Some((k, status)) => failures.push(format!("{what}: step {k} returned {status}: {}", host.log().text())),
                        None => {
                            bad("t = 1 s", host.reals());
                        }
                    }
                }
                if clock.elapsed().as_secs_f64() > 5.0 {
                    failures.push(format!("{what}: 1 s took {:?}", clock.elapsed()));
                }
                host.free();
            }
            let beyond = |x: f64, sign: f64| if real { x + sign * x.abs().max(1.0) * 1e-6 } else { x + sign };
            for outside in [beyond(min, -1.0), beyond(max, 1.0)] {
                if !real && !(i32::MIN as f64..=i32::MAX as f64).contains(&outside) {
                    continue;
                }
                let what = format!("{version} {model}.{} = {outside} (declared [{min}, {max}])", v.name);
                let (set, _) = host.begin(v.vr, value(outside));
                let log = host.log().text();
                if set != ERROR || !log.contains(&format!("\"{}\"", v.name)) || !log.contains("outside its declared range") {
                    failures.push(format!("{what}: set {set}, not refused by name and range: {log}"));
                }
                host.free();
                tried += 1;
            }
        }
    }
    (tried, failures)
}

#[test]
fn every_parameter_computes_finite_outputs_at_its_declared_ends_and_is_refused_beyond() {
    for (version, (tried, failures)) in
        [("fmi2", sweep_declared_ranges::<Fmi2Host>("fmi2")), ("fmi3", sweep_declared_ranges::<Fmi3Host>("fmi3"))]
    {
        assert!(failures.is_empty(), "{version}: {} of {tried} settings failed:\n{}", failures.len(), failures.join("\n"));
        assert!(tried > 1500, "{version}: {tried} settings, four per parameter of every FMU");
    }
}

#[test]
fn every_parameter_and_input_at_an_extreme_is_refused_or_stepped_and_never_aborts() {
    for (version, tried) in [("fmi2", sweep_extremes::<Fmi2Host>("fmi2")), ("fmi3", sweep_extremes::<Fmi3Host>("fmi3"))] {
        assert!(tried > 1000, "{version}: {tried} settings, every FMU's parameters and inputs");
    }
}

#[test]
fn every_fmi3_fmu_survives_a_faulty_host() {
    for model in Fmu::all("fmi3") {
        let host = Fmi3Host::new(&model);
        let f = &host.fmu;
        let c = host.c;
        // SAFETY: FMI 3.0 types throughout; the NULL/huge calls are bad on purpose.
        unsafe {
            assert_eq!(host.step(0.0, 1e-3), ERROR, "{model}: a step before initialization");
            macro_rules! null_calls {
                ($($name:literal: $t:ty),*) => {$(
                    assert_eq!(f.get::<fmi3::Getter<$t>>(concat!("fmi3Get", $name))(c, std::ptr::null(), HUGE, std::ptr::null_mut(), HUGE), ERROR, "{model}: Get{}", $name);
                    assert_eq!(f.get::<fmi3::Setter<$t>>(concat!("fmi3Set", $name))(c, std::ptr::null(), HUGE, std::ptr::null(), HUGE), ERROR, "{model}: Set{}", $name);
                )*};
            }
            null_calls!("Float32": f32, "Float64": f64, "Int8": i8, "UInt8": u8, "Int16": i16, "UInt16": u16, "Int32": i32, "UInt32": u32,
                "Int64": i64, "UInt64": u64, "Boolean": u8, "String": fmi3::String);
            for v in f.variables.iter().filter(|v| v.ty == "Enumeration" && v.causality != "output") {
                let (_, past) = f.enumerations[v.declared_type.as_ref().unwrap()];
                let bad = past + 100;
                assert_eq!(f.get::<fmi3::Setter<i64>>("fmi3SetInt64")(c, &v.vr, 1, &bad, 1), ERROR, "{model}.{}", v.name);
                assert!(host.log.text().contains("is not an item of enumeration"), "{model}: {}", host.log.text());
                // FMI 3.0 enumerations are Int64: the Int32 functions refuse them.
                let narrow = 0i32;
                assert_eq!(f.get::<fmi3::Setter<i32>>("fmi3SetInt32")(c, &v.vr, 1, &narrow, 1), ERROR, "{model}.{}", v.name);
            }
            assert_eq!(f.get::<fmi3::EnterInitializationMode>("fmi3EnterInitializationMode")(c, 0, 0.0, 0.0, 0, 0.0), OK, "{model}");
            assert_eq!(f.get::<fmi3::InstanceCall>("fmi3ExitInitializationMode")(c), OK, "{model}: {}", host.log.text());
            for k in 0..10 {
                assert_eq!(host.step(k as f64 * 1e-3, 1e-3), OK, "{model}: {}", host.log.text());
            }
            state_round_trip(&host, &model);
            f.get::<fmi3::FreeInstance>("fmi3FreeInstance")(c);
            assert_eq!(host.step(0.015, 1e-3), ERROR, "{model}: a call on a freed instance");
        }
        std::mem::forget(host);
    }
}
