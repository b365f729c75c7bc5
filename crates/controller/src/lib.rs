//! A bridge from the FMI to the Bladed-style DISCON interface of wind-turbine controller
//! libraries, with NREL's ROSCO as the first controller: as a Rust library ([`bridge`]) and,
//! through [`fmu`], the model of the Co-Simulation FMU `Controller.fmu` (FMI 2.0 and 3.0) that closes the
//! loop of the Rotor ↔ Gearbox ↔ Generator system.
//!
//! - [`swap`]: the `avrSWAP` records the bridge writes and reads;
//! - [`discon`]: loading a private image of the library per instance and calling `DISCON`
//!   (the crate's only `unsafe` code);
//! - [`bridge`]: the sampled controller (first call with the real state, later calls every
//!   controller time step, demands held);
//! - [`fmu`]: the variable table and the [`fmi_layer::Model`] implementation.
//!
//! See `docs/controller.md`.

#![warn(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod bridge;
pub mod discon;
pub mod fmu;
pub mod swap;
