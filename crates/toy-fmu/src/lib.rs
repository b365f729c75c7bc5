//! `Oscillator.fmu`: the FMI 2.0 Co-Simulation exports for [`toy_model::Oscillator`].

fmi2_slave::export_fmi2!(toy_model::Oscillator);
