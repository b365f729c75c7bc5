//! `Rotor.fmu`: the FMI 2.0 or FMI 3.0 functions of [`rotor::fmu::RotorFmu`]. The model lives in
//! the `rotor` crate, so that the packager and tests can link several models without their
//! exported symbols clashing.

// One binary per FMI version, from the same model: the default build exports the FMI 2.0
// functions, `--features fmi3` the FMI 3.0 ones (the packager builds both).
#[cfg(not(feature = "fmi3"))]
fmi_layer::export_fmi2!(rotor::fmu::RotorFmu);
#[cfg(feature = "fmi3")]
fmi_layer::export_fmi3!(rotor::fmu::RotorFmu);
