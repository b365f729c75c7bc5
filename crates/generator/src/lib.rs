//! Electromagnetic torque of a 1.5 MW wind-turbine generator, as a Rust library ([`torque`])
//! and, through [`fmu`], the model of the FMU `Generator.fmu` (FMI 2.0 and 3.0) whose output `Q2` loads
//! `Gearbox.fmu`.
//!
//! ```
//! use generator::torque::{GeneratorParameters, OMEGA_RATED};
//! let t = GeneratorParameters::default().law(OMEGA_RATED);
//! assert!((t - 7957.747).abs() < 1e-3);
//! ```

#![warn(missing_docs)]

pub mod fmu;
pub mod torque;
