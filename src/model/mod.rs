//! The physics of the drive train, free of any FMI concern.
//!
//! - [`params`]: parameters, defaults and validation;
//! - [`geometry`]: ratios, base radii, shaft stiffness (eqs. 1–2, 10–14);
//! - [`chain`]: the full and two-mass chains as inertias, springs and loads (eqs. 3–7, 16–17);
//! - [`system`]: state space in rigid-relative coordinates and the outputs (eqs. 19, 23, 24);
//! - [`modal`]: natural frequencies (eq. 25);
//! - [`loads`]: generator torque (eq. 8);
//! - [`cache`]: a small process-wide cache of models assembled per parameter set.

pub mod cache;
pub mod chain;
pub mod geometry;
pub mod loads;
pub mod modal;
pub mod params;
pub mod system;
