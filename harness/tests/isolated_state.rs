//! FMU state through an isolated instance (a worker process): get, set, serialize and
//! deserialize give the same trajectories as in process, for FMI 2.0 and 3.0. Needs the packaged
//! FMUs (`make fmus`) and the worker binary (`cargo build --release`).

use harness::loading::{Fmu, Instance, Isolation, VarType};
use std::path::PathBuf;

fn dist(version: &str, model: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("dist").join(version).join(format!("{model}.fmu"))
}

/// x1 after each of three stretches of 50 steps: straight on, after restoring the state saved
/// before the second, and after restoring it from its serialized bytes.
fn trajectory(instance: &mut Instance) -> [f64; 3] {
    let info = instance.info.clone();
    let vr = |name: &str| info.variable(name).map(|v| v.vr).unwrap_or_else(|| panic!("no {name}"));
    instance.set_numbers(VarType::Real, &[vr("z2_dot_0")], &[0.5]).unwrap();
    instance.enter_initialization_mode(0.0, None, None).unwrap();
    instance.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    let stretch = |instance: &mut Instance, t: &mut f64| {
        for _ in 0..50 {
            instance.do_step(*t, 1e-3).unwrap();
            *t += 1e-3;
        }
        let mut x1 = [0.0];
        instance.get_real(&[vr("x1")], &mut x1).unwrap();
        x1[0]
    };
    stretch(instance, &mut t);
    let saved = instance.get_state().unwrap();
    let bytes = instance.serialize_state(&saved).unwrap();
    let t_saved = t;
    let straight = stretch(instance, &mut t);
    instance.set_state(&saved).unwrap();
    t = t_saved;
    let restored = stretch(instance, &mut t);
    let from_bytes = instance.deserialize_state(&bytes).unwrap();
    instance.set_state(&from_bytes).unwrap();
    t = t_saved;
    let deserialized = stretch(instance, &mut t);
    instance.free_state(saved).unwrap();
    instance.free_state(from_bytes).unwrap();
    [straight, restored, deserialized]
}

#[test]
fn fmu_state_round_trips_in_a_worker_as_in_process() {
    for version in ["fmi2", "fmi3"] {
        let path = dist(version, "TwoMass");
        assert!(path.exists(), "{} is missing: run `make fmus`", path.display());
        let mut local = Instance::instantiate(&Fmu::load(&path).unwrap(), "plant").unwrap();
        let mut isolated = Instance::isolated(&path, "plant", &Isolation::default()).unwrap();
        assert!(isolated.is_isolated() && !local.is_isolated());
        let (a, b) = (trajectory(&mut local), trajectory(&mut isolated));
        assert!(a[0] != 0.0, "the plant moved");
        // Restoring gives the same trajectory again, exactly (the same FMU, the same steps).
        assert_eq!(a, [a[0]; 3], "{version} in process");
        assert_eq!(a, b, "{version}: isolated differs from in process");
    }
}

#[test]
fn errors_of_an_isolated_fmu_are_its_own() {
    let path = dist("fmi3", "TwoMass");
    let mut isolated = Instance::isolated(&path, "plant", &Isolation::default()).unwrap();
    // A set is queued, and goes with the next call that needs an answer: that call returns the
    // set's error, named as the set.
    isolated.set_numbers(VarType::Real, &[9999], &[1.0]).unwrap();
    let err = isolated.do_step(0.0, 1e-3).unwrap_err().to_string();
    assert!(err.contains("instance \"plant\": set Real/Float64 returned Error") && err.contains("unknown value reference 9999"), "{err}");
    // Nothing of the failed request is left queued: the next call answers for itself (a get
    // before initialization, refused by the FMU as such).
    let err = isolated.get_numbers(VarType::Real, &[0], &mut [0.0]).unwrap_err().to_string();
    assert!(err.contains("get Real/Float64 returned Error") && err.contains("illegal call sequence"), "{err}");
    let err = isolated.get_values(VarType::String, &[1], &mut [Default::default()]).unwrap_err().to_string();
    assert!(err.contains("plant"), "{err}");
}
