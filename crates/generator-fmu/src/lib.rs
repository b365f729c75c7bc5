//! `Generator.fmu`: the FMI 2.0 Co-Simulation functions of [`generator::fmi2::GeneratorFmu`]. The model lives in
//! the `generator` crate, so that the packager and tests can link several models without their
//! exported symbols clashing.

fmi_layer::export_fmi2!(generator::fmi2::GeneratorFmu);
