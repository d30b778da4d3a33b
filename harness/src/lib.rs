//! The master algorithm that couples FMUs (fmu, system, algorithm, scenario, observer).
//! Not built yet: see issue #3. Packaging of our own FMUs lives in `xtask`.
