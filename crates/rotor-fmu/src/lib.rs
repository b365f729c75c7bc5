//! `Rotor.fmu`: the FMI 2.0 Co-Simulation functions of [`rotor::fmi2::RotorFmu`]. The model lives in
//! the `rotor` crate, so that the packager and tests can link several models without their
//! exported symbols clashing.

fmi_layer::export_fmi2!(rotor::fmi2::RotorFmu);
