//! A host that uses instances after freeing them (and frees them twice), for valgrind: every
//! such call must return Error without reading freed memory. Exit code 0 when every call was
//! refused; run by `tests/valgrind.rs` under `valgrind --error-exitcode=99`.

use c_abi_tests::*;
use fmi_types::{fmi2, fmi3};

fn main() {
    let mut refused = 0;
    for _ in 0..3 {
        let fmu = Fmu::load("fmi2", "Gain");
        let mut log = LogBuffer::new();
        let callbacks = fmi2::CallbackFunctions {
            logger: Some(fmi2_test_logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: log.env(),
        };
        let name = cstr("freed");
        // SAFETY: FMI 2.0 calls with the header's types; the handle is used after free on
        // purpose, which the FMU must refuse without touching the freed instance.
        unsafe {
            let c = fmu.get::<fmi2::Instantiate>("fmi2Instantiate")(
                name.as_ptr(),
                1,
                fmu.token.as_ptr(),
                fmu.resources.as_ptr(),
                &callbacks,
                0,
                0,
            );
            assert!(!c.is_null());
            fmu.get::<fmi2::FreeInstance>("fmi2FreeInstance")(c);
            let (vr, mut value) = (1u32, 0.0);
            refused += (fmu.get::<fmi2::GetReal>("fmi2GetReal")(c, &vr, 1, &mut value) == ERROR) as u32;
            refused += (fmu.get::<fmi2::DoStep>("fmi2DoStep")(c, 0.0, 1e-3, 1) == ERROR) as u32;
            refused += (fmu.get::<fmi2::ComponentCall>("fmi2Terminate")(c) == ERROR) as u32;
            fmu.get::<fmi2::FreeInstance>("fmi2FreeInstance")(c); // twice: ignored
        }
        let fmu = Fmu::load("fmi3", "Gain");
        let logger: fmi3::LogMessageCallback = fmi3_test_logger;
        // SAFETY: as above, FMI 3.0.
        unsafe {
            let c = fmu.get::<fmi3::InstantiateCoSimulation>("fmi3InstantiateCoSimulation")(
                name.as_ptr(),
                fmu.token.as_ptr(),
                fmu.resources.as_ptr(),
                0,
                0,
                0,
                0,
                std::ptr::null(),
                0,
                log.env(),
                Some(logger),
                None,
            );
            assert!(!c.is_null());
            fmu.get::<fmi3::FreeInstance>("fmi3FreeInstance")(c);
            let (vr, mut value) = (1u32, 0.0);
            refused += (fmu.get::<fmi3::Getter<f64>>("fmi3GetFloat64")(c, &vr, 1, &mut value, 1) == ERROR) as u32;
            refused += (fmu.get::<fmi3::InstanceCall>("fmi3Reset")(c) == ERROR) as u32;
            fmu.get::<fmi3::FreeInstance>("fmi3FreeInstance")(c);
        }
    }
    std::process::exit(if refused == 15 { 0 } else { 1 });
}
