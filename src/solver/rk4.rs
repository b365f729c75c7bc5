//! Classical fourth-order Runge–Kutta, the paper's integrator, with stable sub-steps.

use nalgebra::DVector;

use super::kernel::Kernel;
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
/// scratch arrays, not per-sub-step allocations (a long step takes up to [`MAX_SUBSTEPS`]), on
/// the widest [`Kernel`] (bit-identical on each).
pub fn step(
    system: &StateSpace,
    x: &mut DVector<f64>,
    u: &[f64; 2],
    du: &[f64; 2],
    h: f64,
    substeps: usize,
) {
    let (a, b, x) = (system.a.as_slice(), system.b.as_slice(), x.as_mut_slice());
    let kernel = Kernel::detect();
    match x.len() {
        16 => kernel.run(|| step_fixed::<16>(a, b, x, u, du, h, substeps)),
        4 => kernel.run(|| step_fixed::<4>(a, b, x, u, du, h, substeps)),
        _ => step_any(system, x, u, du, h, substeps),
    }
}

/// The same for any number of states (no model of this crate has another).
fn step_any(system: &StateSpace, x: &mut [f64], u: &[f64; 2], du: &[f64; 2], h: f64, m: usize) {
    let hs = h / m as f64;
    let input = |tau: f64| [u[0] + du[0] * tau, u[1] + du[1] * tau];
    for i in 0..m {
        let t0 = i as f64 * hs;
        let xv = DVector::from_column_slice(x);
        let k1 = system.derivative(&xv, &input(t0));
        let k2 = system.derivative(&(&xv + &k1 * (hs / 2.0)), &input(t0 + hs / 2.0));
        let k3 = system.derivative(&(&xv + &k2 * (hs / 2.0)), &input(t0 + hs / 2.0));
        let k4 = system.derivative(&(&xv + &k3 * hs), &input(t0 + hs));
        let dx = (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (hs / 6.0);
        for (xj, d) in x.iter_mut().zip(dx.iter()) {
            *xj += d;
        }
    }
}

/// The sub-steps for N states, loops of fixed length.
#[inline(always)]
fn step_fixed<const N: usize>(
    a: &[f64],
    b: &[f64],
    x: &mut [f64],
    u: &[f64; 2],
    du: &[f64; 2],
    h: f64,
    substeps: usize,
) {
    let hs = h / substeps as f64;
    let input = |tau: f64| [u[0] + du[0] * tau, u[1] + du[1] * tau];
    let x: &mut [f64; N] = x.try_into().expect("N states");
    let a: &[f64] = &a[..N * N];
    let b: &[f64] = &b[..2 * N];
    let derivative = |y: &[f64; N], u: [f64; 2]| -> [f64; N] {
        // out = A y + B u for column-major A and B, summed in column order
        let mut out = [0.0; N];
        for (col, &yj) in a.chunks_exact(N).zip(y) {
            for (o, &aij) in out.iter_mut().zip(col) {
                *o += aij * yj;
            }
        }
        for (col, &uk) in b.chunks_exact(N).zip(&u) {
            for (o, &bik) in out.iter_mut().zip(col) {
                *o += bik * uk;
            }
        }
        out
    };
    let axpy = |x: &[f64; N], k: &[f64; N], c: f64| -> [f64; N] {
        std::array::from_fn(|j| x[j] + k[j] * c)
    };
    for i in 0..substeps {
        let t0 = i as f64 * hs;
        let k1 = derivative(x, input(t0));
        let k2 = derivative(&axpy(x, &k1, hs / 2.0), input(t0 + hs / 2.0));
        let k3 = derivative(&axpy(x, &k2, hs / 2.0), input(t0 + hs / 2.0));
        let k4 = derivative(&axpy(x, &k3, hs), input(t0 + hs));
        for j in 0..N {
            x[j] += (k1[j] + k2[j] * 2.0 + k3[j] * 2.0 + k4[j]) * (hs / 6.0);
        }
    }
}
