//! Time integration of the linear chain.
//!
//! - [`exact`]: the matrix exponential of the augmented system, exact for inputs held over a step
//!   (zero-order hold) or ramping with given slopes (first-order hold), at any step size;
//! - [`rk4`]: classical Runge–Kutta (the paper's method) with sub-steps inside its stability region.

pub mod exact;
pub mod rk4;
