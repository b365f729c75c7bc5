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

/// Advance `x` by `h` with `substeps` RK4 steps, for inputs u(τ) = u + u̇ τ. The stages work in
/// four scratch vectors allocated once per call, not per sub-step (a long step takes up to
/// [`MAX_SUBSTEPS`]).
pub fn step(
    system: &StateSpace,
    x: &mut DVector<f64>,
    u: &[f64; 2],
    du: &[f64; 2],
    h: f64,
    substeps: usize,
) {
    let nx = x.len();
    let hs = h / substeps as f64;
    let input = |tau: f64| [u[0] + du[0] * tau, u[1] + du[1] * tau];
    let (a, b) = (system.a.as_slice(), system.b.as_slice());
    let x = x.as_mut_slice();
    let mut k = [vec![0.0; nx], vec![0.0; nx], vec![0.0; nx], vec![0.0; nx]];
    let mut y = vec![0.0; nx];
    for i in 0..substeps {
        let t0 = i as f64 * hs;
        derivative(a, b, x, &input(t0), &mut k[0]);
        for (yj, (xj, kj)) in y.iter_mut().zip(x.iter().zip(&k[0])) {
            *yj = xj + kj * (hs / 2.0);
        }
        derivative(a, b, &y, &input(t0 + hs / 2.0), &mut k[1]);
        for (yj, (xj, kj)) in y.iter_mut().zip(x.iter().zip(&k[1])) {
            *yj = xj + kj * (hs / 2.0);
        }
        derivative(a, b, &y, &input(t0 + hs / 2.0), &mut k[2]);
        for (yj, (xj, kj)) in y.iter_mut().zip(x.iter().zip(&k[2])) {
            *yj = xj + kj * hs;
        }
        derivative(a, b, &y, &input(t0 + hs), &mut k[3]);
        for j in 0..nx {
            x[j] += (k[0][j] + k[1][j] * 2.0 + k[2][j] * 2.0 + k[3][j]) * (hs / 6.0);
        }
    }
}

/// out = A y + B u for column-major A (nx × nx) and B (nx × 2), summed in column order.
fn derivative(a: &[f64], b: &[f64], y: &[f64], u: &[f64; 2], out: &mut [f64]) {
    let nx = y.len();
    out.fill(0.0);
    for (col, &yj) in a.chunks_exact(nx).zip(y) {
        for (o, &aij) in out.iter_mut().zip(col) {
            *o += aij * yj;
        }
    }
    for (col, &uk) in b.chunks_exact(nx).zip(u) {
        for (o, &bik) in out.iter_mut().zip(col) {
            *o += bik * uk;
        }
    }
}
