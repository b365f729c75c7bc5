//! `Gearbox.fmu`: the FMI 2.0 or FMI 3.0 functions of [`gearbox::fmu::GearboxFmu`]. The model
//! lives in the `gearbox` crate, so that the packager and tests can link several models without
//! their exported symbols clashing (every model has this shape: a library crate with an `fmu`
//! glue module, and a cdylib crate of one export line per FMI version).

// One binary per FMI version, from the same model: the default build exports the FMI 2.0
// functions, `--features fmi3` the FMI 3.0 ones (the packager builds both).
#[cfg(not(feature = "fmi3"))]
fmi_layer::export_fmi2!(gearbox::fmu::GearboxFmu);
#[cfg(feature = "fmi3")]
fmi_layer::export_fmi3!(gearbox::fmu::GearboxFmu);
