//! Time integration of the linear chain.
//!
//! - [`modal`]: the exact method's discretisation: the closed-form step of every mode of the
//!   classically damped chain, for inputs held over a step (zero-order hold) or ramping with given
//!   slopes (first-order hold), at any step size, a new one for n modes' scalar functions;
//! - [`exact`]: the matrix exponential of the augmented system, the same exact step by another
//!   route: the reference the tests compare with, and the fallback where the modal basis fails
//!   its check;
//! - [`kernel`]: the run-time choice of the compiled loops (portable or AVX2, bit-identical);
//! - [`trig`]: sin and cos in plain arithmetic for the modal coefficients;
//! - [`rk4`]: classical Runge–Kutta (the paper's method) with sub-steps inside its stability region.

pub mod exact;
pub mod kernel;
pub mod modal;
pub mod rk4;
pub mod trig;
