//! `Controller.fmu`: the FMI 2.0 (or, with `--features fmi3`, FMI 3.0) Co-Simulation functions of [`controller::fmu::ControllerFmu`].
//! The model lives in the `controller` crate, so that the packager and tests can link several
//! models without their exported symbols clashing.

// One binary per FMI version, from the same model: the default build exports the FMI 2.0
// functions, `--features fmi3` the FMI 3.0 ones (the packager builds both).
#[cfg(not(feature = "fmi3"))]
fmi_layer::export_fmi2!(controller::fmu::ControllerFmu);
#[cfg(feature = "fmi3")]
fmi_layer::export_fmi3!(controller::fmu::ControllerFmu);
