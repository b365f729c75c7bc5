//! `Controller.fmu`: the FMI 2.0 Co-Simulation functions of [`controller::fmi2::ControllerFmu`].
//! The model lives in the `controller` crate, so that the packager and tests can link several
//! models without their exported symbols clashing.

fmi_layer::export_fmi2!(controller::fmi2::ControllerFmu);
