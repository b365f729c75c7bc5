//! Torsional dynamics of a 1.5 MW wind-turbine drive train with a flexible sun-gear shaft,
//! after Liu, Zhao and Zheng, "Research on dynamical characteristics of wind turbine drive train
//! with flexible shaft", with the corrections documented in `docs/model.md`.
//!
//! The crate is both a Rust library and, through [`fmu`], the FMU `Gearbox.fmu` (FMI 2.0 and
//! 3.0, Co-Simulation and Model Exchange).
//!
//! ```
//! use gearbox::{Drivetrain, Parameters};
//! let mut sim = Drivetrain::new(Parameters::default()).unwrap();
//! sim.set_inputs(768.7e3, 7958.0).unwrap();
//! for _ in 0..1000 {
//!     sim.step(1e-3).unwrap();
//! }
//! let y = sim.outputs();
//! assert!(y.m > 0.0);
//! ```

#![warn(missing_docs)]

pub mod drivetrain;
pub mod model;
pub mod solver;

pub use drivetrain::{Drivetrain, Error, ExactMethod};
pub use model::params::{ModelKind, ParameterError, Parameters, SolverKind, SunShaftGeometry};
pub use model::system::{Output, Outputs};
pub mod fmu;
