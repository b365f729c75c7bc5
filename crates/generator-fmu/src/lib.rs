//! `Generator.fmu`: the FMI 2.0 or FMI 3.0 functions of [`generator::fmu::GeneratorFmu`]. The model lives in
//! the `generator` crate, so that the packager and tests can link several models without their
//! exported symbols clashing.

// One binary per FMI version, from the same model: the default build exports the FMI 2.0
// functions, `--features fmi3` the FMI 3.0 ones (the packager builds both).
#[cfg(not(feature = "fmi3"))]
fmi_layer::export_fmi2!(generator::fmu::GeneratorFmu);
#[cfg(feature = "fmi3")]
fmi_layer::export_fmi3!(generator::fmu::GeneratorFmu);
