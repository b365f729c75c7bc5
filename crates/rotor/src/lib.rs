//! Aerodynamic torque of a 1.5 MW-class three-blade wind-turbine rotor by blade elements, as a
//! Rust library ([`aero`]) and, through [`fmu`], the model of the FMU `Rotor.fmu` (FMI 2.0 and 3.0)
//! whose output `Q1` drives `Gearbox.fmu`.
//!
//! ```
//! use rotor::aero::{Inflow, RotorParameters, RATED_OMEGA, RATED_TORQUE, RATED_WIND_SPEED};
//! let loads = RotorParameters::default()
//!     .loads(&Inflow { v: RATED_WIND_SPEED, omega: RATED_OMEGA, pitch: 0.0 })
//!     .unwrap();
//! assert!((loads.torque / RATED_TORQUE - 1.0).abs() < 0.03);
//! ```

#![warn(missing_docs)]

pub mod aero;
pub mod brent;
pub mod fmu;
