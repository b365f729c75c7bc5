//! Exact discretisation by the matrix exponential of the augmented system.
//!
//! For x' = A x + B u with u(τ) = u₀ + u̇ τ over a step of length h,
//! exp([[A, B, 0], [0, 0, I], [0, 0, 0]] h) = [[Φ, Γ₀, Γ₁], [0, I, hI], [0, 0, I]] and
//! x(h) = Φ x₀ + Γ₀ u₀ + Γ₁ u̇ exactly (u̇ = 0 is the zero-order hold).
//!
//! Positions and velocities differ in scale by the highest natural frequency, which makes A badly
//! balanced; the exponential is taken of the similar matrix S A S⁻¹ with S = diag(σ I, I), σ a
//! power of two near ω_max, so the scaling itself is exact in floating point.

use nalgebra::{DMatrix, DVector};

use crate::model::system::StateSpace;

/// Φ, Γ₀ and Γ₁ of one step size, stored side by side as G = [Φ | Γ₀ | Γ₁].
#[derive(Debug, Clone, PartialEq)]
pub struct Discretisation {
    /// Step size h [s].
    pub h: f64,
    /// G = [Φ | Γ₀ | Γ₁], 2n × (2n + 4).
    pub g: DMatrix<f64>,
}

/// Largest 1-norm of the scaled augmented matrix over one step, ‖S A S⁻¹‖₁ h (for an undamped
/// chain about ω_max h, some 1.6e8 periods of the fastest mode). Beyond it the exponential would
/// need more than ~30 squarings and accuracy is lost; heavy damping (β ω² large) reaches it first.
pub const MAX_NORM: f64 = 1e9;

/// The power of two σ near ω_max by which positions are scaled.
fn position_scale(system: &StateSpace) -> f64 {
    2f64.powi(system.omega_max().max(1.0).log2().round() as i32)
}

/// Longest step [s] the exact method takes for `system`: [`MAX_NORM`] over the 1-norm of the
/// scaled system matrix. Computed once per model, not per step.
pub fn max_step(system: &StateSpace) -> f64 {
    let nx = system.states();
    let n = system.dof;
    let sigma = position_scale(system);
    let scale = |i: usize| if i < n { sigma } else { 1.0 };
    let norm = (0..nx)
        .map(|j| {
            (0..nx)
                .map(|i| (system.a[(i, j)] * scale(i) / scale(j)).abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    if norm.is_finite() && norm > 0.0 {
        MAX_NORM / norm
    } else if norm == 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

impl Discretisation {
    /// Discretise `system` for step `h` (finite, > 0, at most [`max_step`]).
    pub fn new(system: &StateSpace, h: f64) -> Self {
        let nx = system.states();
        let n = system.dof;
        let nu = 2;
        let size = nx + 2 * nu;
        let sigma = position_scale(system);
        let scale = |i: usize| if i < n { sigma } else { 1.0 };
        let mut z = DMatrix::zeros(size, size);
        for i in 0..nx {
            for j in 0..nx {
                z[(i, j)] = system.a[(i, j)] * scale(i) / scale(j) * h;
            }
            for k in 0..nu {
                z[(i, nx + k)] = system.b[(i, k)] * scale(i) * h;
            }
        }
        for k in 0..nu {
            z[(nx + k, nx + nu + k)] = h;
        }
        let e = z.exp();
        let mut g = DMatrix::zeros(nx, nx + 2 * nu);
        for i in 0..nx {
            for j in 0..nx {
                g[(i, j)] = e[(i, j)] * scale(j) / scale(i);
            }
            for k in 0..2 * nu {
                g[(i, nx + k)] = e[(i, nx + k)] / scale(i);
            }
        }
        // A e₀ = 0 exactly (the rotor angle does not load any spring), so Φ e₀ = e₀ exactly.
        g.column_mut(0).fill(0.0);
        g[(0, 0)] = 1.0;
        Self { h, g }
    }

    /// x ← Φ x + Γ₀ u + Γ₁ u̇, with `z` = [x, u, u̇] and `out` receiving the new x.
    pub fn apply(&self, z: &DVector<f64>, out: &mut DVector<f64>) {
        let (g, z, out) = (self.g.as_slice(), z.as_slice(), out.as_mut_slice());
        // The two model sizes get loops of fixed length, which the compiler unrolls and vectorises.
        match out.len() {
            16 => apply_fixed::<16>(g, z, out),
            4 => apply_fixed::<4>(g, z, out),
            _ => apply_any(g, z, out),
        }
    }
}

/// out = G z for column-major G with R rows (R = out.len()).
fn apply_fixed<const R: usize>(g: &[f64], z: &[f64], out: &mut [f64]) {
    let mut acc = [0.0; R];
    for (col, &zj) in g.chunks_exact(R).zip(z) {
        for (a, &gij) in acc.iter_mut().zip(col) {
            *a += gij * zj;
        }
    }
    out.copy_from_slice(&acc);
}

/// out = G z for column-major G of any height.
fn apply_any(g: &[f64], z: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for (col, &zj) in g.chunks_exact(out.len()).zip(z) {
        for (o, &gij) in out.iter_mut().zip(col) {
            *o += gij * zj;
        }
    }
}

/// The discretisations of the few step sizes in use, most recent first, so that a repeated step
/// size costs one matrix–vector product.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiscretisationCache {
    entries: Vec<Discretisation>,
}

/// Step sizes kept in a [`DiscretisationCache`].
pub const CACHE_CAPACITY: usize = 4;

impl DiscretisationCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self {
            entries: Vec::with_capacity(CACHE_CAPACITY),
        }
    }

    /// The discretisation for step `h`, computed on first use.
    pub fn get(&mut self, system: &StateSpace, h: f64) -> &Discretisation {
        if let Some(pos) = self
            .entries
            .iter()
            .position(|d| d.h.to_bits() == h.to_bits())
        {
            if pos != 0 {
                let d = self.entries.remove(pos);
                self.entries.insert(0, d);
            }
        } else {
            if self.entries.len() == CACHE_CAPACITY {
                self.entries.pop();
            }
            self.entries.insert(0, Discretisation::new(system, h));
        }
        &self.entries[0]
    }

    /// Forget every cached step size.
    pub fn clear(&mut self) {
        self.entries.clear();
    }

    /// Number of cached step sizes.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing is cached.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
