//! Classical fourth-order Runge–Kutta, the paper's integrator, with stable sub-steps.

use nalgebra::DVector;

use crate::model::system::StateSpace;

/// Largest |λ h| per sub-step: inside RK4's stability region in every direction of the left
/// half-plane (the region reaches 2.79 on the negative real axis and 2.83 on the imaginary axis).
pub const STABLE_LAMBDA_H: f64 = 2.5;

/// Spectral radius of A [1/s]: max |λ| over the modes of s² + β ω² s + ω² = 0.
pub fn spectral_radius(system: &StateSpace, beta: f64) -> f64 {
    system
        .natural_frequencies_hz
        .iter()
        .map(|f| {
            let w = 2.0 * std::f64::consts::PI * f;
            let zeta = 0.5 * beta * w;
            if zeta < 1.0 {
                w
            } else {
                w * (zeta + (zeta * zeta - 1.0).sqrt())
            }
        })
        .fold(0.0, f64::max)
}

/// Most RK4 sub-steps one communication step may take (a longer step is refused).
pub const MAX_SUBSTEPS: usize = 100_000;

/// Longest step [s] RK4 takes for spectral radius `rho` [1/s] within [`MAX_SUBSTEPS`].
pub fn max_step(rho: f64) -> f64 {
    MAX_SUBSTEPS as f64 * STABLE_LAMBDA_H / rho.max(1e-300)
}

/// Number of RK4 sub-steps for a step `h` so that |λ| h_sub ≤ [`STABLE_LAMBDA_H`].
pub fn substeps(rho: f64, h: f64) -> usize {
    let m = (rho * h / STABLE_LAMBDA_H).ceil();
    if m.is_finite() && m >= 1.0 {
        m as usize
    } else {
        1
    }
}

/// Advance `x` by `h` with `substeps` RK4 steps, for inputs u(τ) = u + u̇ τ.
pub fn step(
    system: &StateSpace,
    x: &mut DVector<f64>,
    u: &[f64; 2],
    du: &[f64; 2],
    h: f64,
    substeps: usize,
) {
    let hs = h / substeps as f64;
    let input = |tau: f64| [u[0] + du[0] * tau, u[1] + du[1] * tau];
    for i in 0..substeps {
        let t0 = i as f64 * hs;
        let k1 = system.derivative(x, &input(t0));
        let k2 = system.derivative(&(&*x + &k1 * (hs / 2.0)), &input(t0 + hs / 2.0));
        let k3 = system.derivative(&(&*x + &k2 * (hs / 2.0)), &input(t0 + hs / 2.0));
        let k4 = system.derivative(&(&*x + &k3 * hs), &input(t0 + hs));
        *x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (hs / 6.0);
    }
}
