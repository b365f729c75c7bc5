//! Exact discretisation in modal coordinates: a step of any size for O(n) scalar functions.
//!
//! The chain `M q'' + β K q' + K q = Tᵀ B u` is classically damped (C = β K), so the
//! J-orthonormal eigenvectors of (K, M), `K φ_i = ω_i² M φ_i`, `φ_iᵀ M φ_j = δ_ij`, decouple it:
//! with `q = V η`, `η = Vᵀ M q`, every mode obeys
//!
//! ```text
//! η_i'' + 2 σ_i η_i' + ω_i² η_i = p_i · u(τ),   σ_i = β ω_i² / 2 = ζ_i ω_i,   p_i = φ_iᵀ Tᵀ B,
//! ```
//!
//! and over a step of length h with u(τ) = u₀ + u̇ τ its exact solution is
//!
//! ```text
//! [η, η'](h) = Φ_i(h) [η, η'](0) + γ₀_i(h) (p_i·u₀) + γ₁_i(h) (p_i·u̇),
//! ```
//!
//! with Φ_i = exp([[0, 1], [−ω², −2σ]] h) and γ₀, γ₁ its zero- and first-order-hold responses, all
//! in closed form ([`ModeStep::new`]). A new step size costs the scalar functions of n modes
//! (no matrix exponential); a step costs the products `W x` into the modes and `V η` back, on the
//! kernel [`Kernel`] selects.
//!
//! Rigid-relative coordinates are kept exactly: the rigid mode is `φ_0 = e_0 / √M_00` (K e_0 = 0
//! exactly), so `V_r0 = 0` for every deflection r ≥ 1, and the elastic rows of `W` have
//! `W_i0 = (M φ_i)_0 = 0` set exactly. The rotor angle θ_rotor is left out of the transform and
//! added back, `θ(h) = θ(0) + [V η(h)]_0`, so no deflection ever sees it and a run at
//! θ_rotor = 1e6 rad gives the outputs of a run at 0.
//!
//! The matrix exponential ([`super::exact`]) stays the reference the tests compare with, and the
//! method for a chain whose computed eigenbasis fails its check ([`ModalBasis::new`] returns
//! `None`: `VᵀMV ≠ I` or `VᵀKV` not diagonal to 1e-10, which only a mass matrix near the limit of
//! double precision produces).

// Index loops: the indices are those of the equations, and they fix the order of every sum.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};

use super::kernel::Kernel;
use super::trig::sin_cos;
use crate::model::system::StateSpace;

/// Largest deviation of `VᵀMV` from I and of `VᵀKV` from diag(ω²) (relative to ω_max²) the
/// modal basis accepts; beyond it the exact step uses the matrix exponential.
pub const BASIS_TOLERANCE: f64 = 1e-10;

/// Mode-to-state maps of one parameter set, computed once.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalBasis {
    /// Degrees of freedom n.
    n: usize,
    /// ω_i [rad/s], ascending, ω_0 = 0 the rigid-body mode.
    omega: Vec<f64>,
    /// σ_i = β ω_i² / 2 [1/s], the decay rate ζ_i ω_i.
    sigma: Vec<f64>,
    /// Each mode's constants.
    modes: Vec<Mode>,
    /// V (n × n, column-major): q = V η; column 0 is e_0/√M_00.
    v: Vec<f64>,
    /// W = Vᵀ M (n × n, column-major): η = W q; W_i0 = 0 exactly for i ≥ 1.
    w: Vec<f64>,
    /// Modal forces per unit input, p_i = (Vᵀ Tᵀ B)_i: column k (k = Q1, Q2) of n entries.
    p: Vec<f64>,
    /// The compiled copy of the loops that runs.
    kernel: Kernel,
}

/// The closed-form step of one mode for one step size h.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModeStep {
    /// Φ = exp([[0, 1], [−ω², −2σ]] h), row-major [Φ11, Φ12, Φ21, Φ22].
    pub phi: [f64; 4],
    /// Response [η, η'] at h from rest to a unit constant force (zero-order hold).
    pub hold0: [f64; 2],
    /// Response [η, η'] at h from rest to a unit ramp force τ (first-order hold).
    pub hold1: [f64; 2],
}

/// Below this |λ| h (ω h + 2 σ h) the hold terms are summed as a Taylor series instead of the
/// closed forms, whose `1 − Φ11` and `h − Φ12` cancel there.
const SERIES_BELOW: f64 = 0.5;
/// Taylor terms summed for |λ| h ≤ [`SERIES_BELOW`]: 0.5²⁰/20! < 1e-24.
const SERIES_TERMS: usize = 20;

impl ModeStep {
    /// The exact step of the mode `η'' + 2 σ η' + ω² η = f(τ)` over `h` [s], for ω ≥ 0 [rad/s]
    /// and σ ≥ 0 [1/s].
    ///
    /// With E = e^{−σh} c(h) and S = e^{−σh} s(h), where c, s are cos(νh), sin(νh)/ν
    /// (under-damped, ν² = ω² − σ² > 0), 1, h (critically damped) or cosh(μh), sinh(μh)/μ
    /// (over-damped, μ² = σ² − ω²):
    ///
    /// ```text
    /// Φ = [[E + σS, S], [−ω² S, E − σS]],
    /// γ₀ = [(1 − Φ11)/ω², S],   γ₁ = [(h − S − 2σ γ₀[0])/ω², γ₀[0]].
    /// ```
    ///
    /// Over-damped, e^{−σh} cosh and sinh are formed from the slow root λ_s = −ω²/(σ + μ)
    /// (no cancellation) and expm1(−2μh), so that neither overflows nor loses the slow decay,
    /// and the critically damped case is the limit μ → 0 of the same expressions. ω = 0 is the
    /// double integrator. Where the closed forms of γ₀[0], γ₁[0] cancel, they come instead
    /// - for |λ| h = (ω + 2σ) h ≤ 0.5, from the series of S(t) = Φ12(t), S'' + 2σS' + ω²S = 0,
    ///   S(0) = 0, S'(0) = 1, integrated once and twice;
    /// - for ζ ≥ 2, from the two real roots: γ₀[0] = h (φ₁(λ_s h) − φ₁(λ_f h))/(λ_s − λ_f),
    ///   γ₁[0] = h² (φ₂(λ_s h) − φ₂(λ_f h))/(λ_s − λ_f), with λ_f = −(σ + μ).
    pub fn new(omega: f64, sigma: f64, h: f64) -> Self {
        Mode::new(omega, sigma).step(h)
    }

    /// η'' = f: Φ = [[1, h], [0, 1]], γ₀ = [h²/2, h], γ₁ = [h³/6, h²/2].
    fn double_integrator(h: f64) -> Self {
        let h2 = h * h / 2.0;
        Self {
            phi: [1.0, h, 0.0, 1.0],
            hold0: [h2, h],
            hold1: [h2 * h / 3.0, h2],
        }
    }
}

/// One mode's constants, computed once per parameter set so that a new step size costs no
/// square root or division: see [`ModeStep::new`] for the forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    omega: f64,
    sigma: f64,
    w2: f64,
    inv_w2: f64,
    kind: Kind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// ω = 0: the double integrator.
    Rigid,
    /// σ = 0 < ω: sin and cos of the half angle carry 1 − cos without cancellation.
    Undamped { inv_omega: f64 },
    /// ν² = ω² − σ² > 0.
    Under { nu: f64, inv_nu: f64 },
    /// μ² = σ² − ω² ≥ 0, slow and fast roots; `split` for ζ ≥ [`SPLIT_ZETA`].
    Over {
        mu: f64,
        inv_2mu: f64,
        slow: f64,
        fast: f64,
        split: bool,
    },
}

impl Mode {
    /// The mode η'' + 2σ η' + ω² η = f with ω ≥ 0 [rad/s], σ ≥ 0 [1/s].
    pub fn new(omega: f64, sigma: f64) -> Self {
        let w2 = omega * omega;
        let d = (omega - sigma) * (omega + sigma);
        let kind = if omega == 0.0 {
            Kind::Rigid
        } else if sigma == 0.0 {
            Kind::Undamped {
                inv_omega: 1.0 / omega,
            }
        } else if d > 0.0 {
            let nu = d.sqrt();
            Kind::Under {
                nu,
                inv_nu: 1.0 / nu,
            }
        } else {
            let mu = (-d).sqrt();
            Kind::Over {
                mu,
                inv_2mu: if mu > 0.0 { 0.5 / mu } else { 0.0 },
                slow: -w2 / (sigma + mu),
                fast: -(sigma + mu),
                split: sigma >= SPLIT_ZETA * omega,
            }
        };
        Self {
            omega,
            sigma,
            w2,
            inv_w2: if omega == 0.0 { 0.0 } else { 1.0 / w2 },
            kind,
        }
    }

    /// The exact step over `h` [s] (see [`ModeStep::new`]).
    #[inline(always)]
    pub fn step(&self, h: f64) -> ModeStep {
        let (omega, sigma, w2, inv_w2) = (self.omega, self.sigma, self.w2, self.inv_w2);
        let (e, s) = match self.kind {
            Kind::Rigid => return ModeStep::double_integrator(h),
            Kind::Undamped { inv_omega } => return undamped(omega, inv_omega, inv_w2, h),
            Kind::Under { nu, inv_nu } => {
                let decay = if sigma == 0.0 {
                    1.0
                } else {
                    (-sigma * h).exp()
                };
                let (sn, cs) = sin_cos(nu * h);
                (decay * cs, decay * sn * inv_nu)
            }
            Kind::Over {
                mu, inv_2mu, slow, ..
            } => {
                // critically (μ = 0) or over-damped
                let es = (slow * h).exp();
                let q = if mu > 0.0 {
                    -(-2.0 * mu * h).exp_m1() * inv_2mu
                } else {
                    h
                };
                (es * (1.0 - mu * q), es * q)
            }
        };
        let mut phi = [e + sigma * s, s, -w2 * s, e - sigma * s];
        let (g0, g1) = match self.kind {
            _ if (omega + 2.0 * sigma) * h <= SERIES_BELOW => hold_series(omega, sigma, h),
            Kind::Over {
                inv_2mu,
                slow,
                fast,
                split: true,
                ..
            } => {
                // Heavily over-damped: two real modes. Φ11 and Φ22 from the roots (E ± σS
                // cancels to the slow root's λ_s/λ_f), each hold term from accurate φ-functions.
                let (es, ef) = ((slow * h).exp(), (fast * h).exp());
                phi[0] = (-fast * es + slow * ef) * inv_2mu;
                phi[3] = (slow * es - fast * ef) * inv_2mu;
                let g0 = h * (phi1(slow * h) - phi1(fast * h)) * inv_2mu;
                (g0, h * h * (phi2(slow * h) - phi2(fast * h)) * inv_2mu)
            }
            _ => {
                let g0 = (1.0 - phi[0]) * inv_w2;
                (g0, (h - s - 2.0 * sigma * g0) * inv_w2)
            }
        };
        ModeStep {
            phi,
            hold0: [g0, s],
            hold1: [g1, g0],
        }
    }
}

/// The undamped mode over h, x = ω h: with (s, c) = (sin, cos)(x/2), sin x = 2sc and
/// 1 − cos x = 2s², so Φ = [[cos x, sin(x)/ω], [−ω sin x, cos x]], γ₀ = [2s²/ω², sin(x)/ω],
/// γ₁ = [(x − sin x)/ω³, γ₀[0]], with x − sin x from its series below x = 0.5 (where it
/// cancels). No branch depends on the step but that one, and the only function is one sin_cos.
#[inline(always)]
fn undamped(omega: f64, inv_omega: f64, inv_w2: f64, h: f64) -> ModeStep {
    let x = omega * h;
    let (s, c) = sin_cos(0.5 * x);
    let sin_x = 2.0 * s * c;
    let one_minus_cos = 2.0 * s * s;
    let cos_x = 1.0 - one_minus_cos;
    let sv = sin_x * inv_omega;
    let g0 = one_minus_cos * inv_w2;
    let x_minus_sin = if x < 0.5 {
        // Σ_{k≥1} (−1)^{k+1} x^{2k+1}/(2k+1)!, nine terms: 0.25⁸ · 6/19! < 1e-21 of the first
        const C: [f64; 9] = [
            1.0 / 6.0,
            -1.0 / 120.0,
            1.0 / 5040.0,
            -1.0 / 362_880.0,
            1.0 / 39_916_800.0,
            -1.0 / 6_227_020_800.0,
            1.0 / 1_307_674_368_000.0,
            -1.0 / 355_687_428_096_000.0,
            1.0 / 121_645_100_408_832_000.0,
        ];
        let z = x * x;
        let mut p = C[8];
        for &ck in C[..8].iter().rev() {
            p = ck + z * p;
        }
        x * z * p
    } else {
        x - sin_x
    };
    let g1 = x_minus_sin * inv_omega * inv_w2;
    ModeStep {
        phi: [cos_x, sv, -omega * sin_x, cos_x],
        hold0: [g0, sv],
        hold1: [g1, g0],
    }
}

/// From this damping ratio ζ on, an over-damped mode's hold terms are formed from its two real
/// roots λ_s, λ_f (λ_f/λ_s ≥ 13.9, so the difference of their φ-functions does not cancel); below
/// it the closed form `1 − Φ11` loses at most a few digits for |λ| h > [`SERIES_BELOW`].
const SPLIT_ZETA: f64 = 2.0;

/// φ₁(x) = (eˣ − 1)/x, φ₁(0) = 1.
fn phi1(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        x.exp_m1() / x
    }
}

/// φ₂(x) = (eˣ − 1 − x)/x², φ₂(0) = 1/2: the series Σ x^k/(k+2)! for |x| < 1, where the closed
/// form cancels.
fn phi2(x: f64) -> f64 {
    if x.abs() < 1.0 {
        let mut term = 0.5;
        let mut sum = 0.0;
        for k in 0..SERIES_TERMS {
            sum += term;
            term *= x / (k as f64 + 3.0);
        }
        sum
    } else {
        (x.exp_m1() - x) / (x * x)
    }
}

/// ∫₀ʰ S and ∫₀ʰ∫₀ᵗ S of S(t) = Σ s_k t^k/k!, s_1 = 1, s_{k+2} = −2σ s_{k+1} − ω² s_k, from the
/// terms t_k = s_k h^k / k!: γ₀[0] = Σ t_k h/(k+1), γ₁[0] = Σ t_k h²/((k+1)(k+2)).
fn hold_series(omega: f64, sigma: f64, h: f64) -> (f64, f64) {
    // 1/(k+1), 1/((k+1)(k+2)), 1/(k(k+1)) for k = 1 … SERIES_TERMS: no division in the loop.
    const R1: [f64; SERIES_TERMS] = reciprocals(1, 0);
    const R2: [f64; SERIES_TERMS] = reciprocals(1, 2);
    const R0: [f64; SERIES_TERMS] = reciprocals(0, 1);
    let a = 2.0 * sigma * h;
    let b = omega * omega * h * h;
    let (mut t_prev, mut t) = (0.0, h); // t_0, t_1
    let (mut g0, mut g1) = (0.0, 0.0);
    for k in 0..SERIES_TERMS {
        g0 += t * R1[k];
        g1 += t * R2[k];
        // t_{k+1} = −a t_k/(k+1) − b t_{k−1}/(k (k+1)), k counted from 1
        let next = -a * t * R1[k] - b * t_prev * R0[k];
        t_prev = t;
        t = next;
        // |λ| h ≤ 0.5: once two successive terms are below 1e-18 of h, the rest is too.
        if t.abs() <= 1e-18 * h && t_prev.abs() <= 1e-18 * h {
            break;
        }
    }
    (g0 * h, g1 * h * h)
}

/// 1/((k + i)(k + j)) for k = 1 … SERIES_TERMS (a factor k + 0 of j = 0 counts as k).
const fn reciprocals(i: usize, j: usize) -> [f64; SERIES_TERMS] {
    let mut r = [0.0; SERIES_TERMS];
    let mut k = 0;
    while k < SERIES_TERMS {
        let a = (k + 1 + i) as f64;
        let b = if j == 0 { 1.0 } else { (k + 1 + j) as f64 };
        r[k] = 1.0 / (a * b);
        k += 1;
    }
    r
}

impl ModalBasis {
    /// The modal basis of `system` with damping C = β K (`beta` [s]), on `kernel`; `None` when
    /// the computed eigenbasis fails its check (see [`BASIS_TOLERANCE`]).
    ///
    /// The elastic modes come from the symmetric definite problem `K_rr ψ = ω² S ψ` with the
    /// Schur complement `S = M_rr − M_r0 M_0r / M_00` (as [`crate::model::modal`] solves it),
    /// `S = L Lᵀ`, ψ = L⁻ᵀ y for the orthonormal eigenvectors y of `L⁻¹ K_rr L⁻ᵀ`, completed by
    /// φ_0 = −M_0r ψ / M_00 so that (M φ)_0 = 0; then φᵀ M φ = ψᵀ S ψ = 1.
    pub fn new(system: &StateSpace, beta: f64, kernel: Kernel) -> Option<Self> {
        let n = system.dof;
        let mass = &system.mass;
        let stiffness = &system.stiffness;
        let m00 = mass[(0, 0)];
        if m00.is_nan() || m00 <= 0.0 {
            return None;
        }
        let mut vm = DMatrix::zeros(n, n);
        vm[(0, 0)] = 1.0 / m00.sqrt();
        let mut omega2 = vec![0.0; n];
        if n > 1 {
            let m = n - 1;
            let m_rr = mass.view((1, 1), (m, m));
            let m_r0 = mass.view((1, 0), (m, 1));
            let schur = m_rr - m_r0 * m_r0.transpose() / m00;
            let l = schur.cholesky()?.l();
            let l_inv = l.try_inverse()?;
            let k_rr = stiffness.view((1, 1), (m, m));
            let sym = &l_inv * k_rr * l_inv.transpose();
            let sym = (&sym + sym.transpose()) * 0.5;
            let eig = sym.symmetric_eigen();
            let mut order: Vec<usize> = (0..m).collect();
            order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
            let psi = l_inv.transpose() * &eig.eigenvectors;
            for (col, &k) in order.iter().enumerate() {
                let i = col + 1;
                omega2[i] = eig.eigenvalues[k].max(0.0);
                let psi_k = psi.column(k);
                vm.view_mut((1, i), (m, 1)).copy_from(&psi_k);
                vm[(0, i)] = -(m_r0.transpose() * psi_k)[(0, 0)] / m00;
            }
        }
        let mut wm = vm.transpose() * mass;
        for i in 1..n {
            wm[(i, 0)] = 0.0;
        }
        let pm = vm.transpose() * &system.input_map;
        let omega: Vec<f64> = omega2.iter().map(|w2| w2.sqrt()).collect();
        let sigma: Vec<f64> = omega2.iter().map(|w2| 0.5 * beta * w2).collect();

        // The check: J-orthonormal and K-diagonal to BASIS_TOLERANCE.
        let w_max2 = omega2
            .iter()
            .copied()
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let vmv = vm.transpose() * mass * &vm;
        let vkv = vm.transpose() * stiffness * &vm;
        let ok = (0..n).all(|i| {
            (0..n).all(|j| {
                let id = if i == j { 1.0 } else { 0.0 };
                let kd = if i == j { omega2[i] } else { 0.0 };
                (vmv[(i, j)] - id).abs() <= BASIS_TOLERANCE
                    && (vkv[(i, j)] - kd).abs() <= BASIS_TOLERANCE * w_max2
            })
        });
        let finite = [&vm, &wm, &pm]
            .iter()
            .all(|m| m.iter().all(|x| x.is_finite()))
            && sigma.iter().all(|s| s.is_finite());
        if !(ok && finite) {
            return None;
        }
        let modes = omega
            .iter()
            .zip(&sigma)
            .map(|(&w, &s)| Mode::new(w, s))
            .collect();
        Some(Self {
            n,
            omega,
            sigma,
            modes,
            v: vm.as_slice().to_vec(),
            w: wm.as_slice().to_vec(),
            p: pm.as_slice().to_vec(),
            kernel,
        })
    }

    /// Degrees of freedom n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Modal angular frequencies ω_i [rad/s], ascending, the rigid-body 0 first.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// Modal decay rates σ_i = β ω_i²/2 [1/s].
    pub fn sigma(&self) -> &[f64] {
        &self.sigma
    }

    /// The kernel the steps run on.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Run the steps on `kernel` from now on (results are bit-identical on every kernel).
    pub fn set_kernel(&mut self, kernel: Kernel) {
        self.kernel = kernel;
    }

    /// The closed-form coefficients of every mode for step `h` [s].
    pub fn discretise(&self, h: f64) -> ModalStep {
        let mut coef = vec![0.0; 8 * self.n];
        self.discretise_into(h, &mut coef);
        ModalStep { h, coef }
    }

    /// Fill `coef` (8n entries, structure of arrays: Φ11, Φ12, Φ21, Φ22, γ₀η, γ₀η', γ₁η, γ₁η',
    /// n each) for step `h`.
    fn discretise_into(&self, h: f64, coef: &mut [f64]) {
        let n = self.n;
        let mut cols = coef[..8 * n].chunks_exact_mut(n);
        let mut next = || cols.next().expect("8 columns of n");
        let (c11, c12, c21, c22) = (next(), next(), next(), next());
        let (g0q, g0v, g1q, g1v) = (next(), next(), next(), next());
        for (i, mode) in self.modes.iter().enumerate().take(n) {
            let m = mode.step(h);
            (c11[i], c12[i], c21[i], c22[i]) = (m.phi[0], m.phi[1], m.phi[2], m.phi[3]);
            (g0q[i], g0v[i], g1q[i], g1v[i]) = (m.hold0[0], m.hold0[1], m.hold1[0], m.hold1[1]);
        }
    }

    /// One step: `out` = x(h) for `z` = [x, u, u̇] (x = [q, q'], 2n + 4 entries), `out` 2n.
    pub fn apply(&self, step: &ModalStep, z: &[f64], out: &mut [f64]) {
        debug_assert_eq!(step.coef.len(), 8 * self.n);
        match self.n {
            8 => self
                .kernel
                .run(|| apply_fixed::<8>(self, &step.coef, z, out)),
            2 => self
                .kernel
                .run(|| apply_fixed::<2>(self, &step.coef, z, out)),
            _ => apply_any(self, &step.coef, z, out),
        }
    }
}

/// The closed-form coefficients of every mode for one step size.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalStep {
    /// Step size h [s].
    pub h: f64,
    /// Structure of arrays, n each: Φ11, Φ12, Φ21, Φ22, γ₀η, γ₀η', γ₁η, γ₁η'.
    coef: Vec<f64>,
}

impl ModalStep {
    /// Mode `i`'s step.
    pub fn mode(&self, i: usize) -> ModeStep {
        let n = self.coef.len() / 8;
        let c = |k: usize| self.coef[k * n + i];
        ModeStep {
            phi: [c(0), c(1), c(2), c(3)],
            hold0: [c(4), c(5)],
            hold1: [c(6), c(7)],
        }
    }
}

/// The step for n = N degrees of freedom, loops of fixed length. The order of every sum is the
/// one written here, whatever the kernel: into the modes a_i = Σ_{j≥1} W_ij q_j and
/// b_i = Σ_j W_ij q'_j in j order, each mode in closed form, and back q = V a', q' = V b' in j
/// order, then θ_rotor added to q_0.
#[inline(always)]
fn apply_fixed<const N: usize>(basis: &ModalBasis, coef: &[f64], z: &[f64], out: &mut [f64]) {
    let w = &basis.w[..N * N];
    let v = &basis.v[..N * N];
    let p = &basis.p[..2 * N];
    let coef = &coef[..8 * N];
    let z = &z[..2 * N + 4];
    let out = &mut out[..2 * N];
    let col = |m: &[f64], j: usize| -> [f64; N] { m[j * N..(j + 1) * N].try_into().unwrap() };
    let (u0, u1, du0, du1) = (z[2 * N], z[2 * N + 1], z[2 * N + 2], z[2 * N + 3]);

    let mut a = [0.0; N];
    let mut b = [0.0; N];
    for j in 1..N {
        let wj = col(w, j);
        for i in 0..N {
            a[i] += wj[i] * z[j];
        }
    }
    for j in 0..N {
        let wj = col(w, j);
        for i in 0..N {
            b[i] += wj[i] * z[N + j];
        }
    }
    let (p0, p1) = (col(p, 0), col(p, 1));
    let [c11, c12, c21, c22, g0q, g0v, g1q, g1v] = std::array::from_fn(|k| col(coef, k));
    let mut a2 = [0.0; N];
    let mut b2 = [0.0; N];
    for i in 0..N {
        let f0 = p0[i] * u0 + p1[i] * u1;
        let f1 = p0[i] * du0 + p1[i] * du1;
        a2[i] = c11[i] * a[i] + c12[i] * b[i] + g0q[i] * f0 + g1q[i] * f1;
        b2[i] = c21[i] * a[i] + c22[i] * b[i] + g0v[i] * f0 + g1v[i] * f1;
    }
    let mut q = [0.0; N];
    let mut qd = [0.0; N];
    for j in 0..N {
        let vj = col(v, j);
        for i in 0..N {
            q[i] += vj[i] * a2[j];
            qd[i] += vj[i] * b2[j];
        }
    }
    q[0] += z[0];
    out[..N].copy_from_slice(&q);
    out[N..].copy_from_slice(&qd);
}

/// The same step for any n (no model of this crate uses it; kept for completeness).
fn apply_any(basis: &ModalBasis, coef: &[f64], z: &[f64], out: &mut [f64]) {
    let n = basis.n;
    let c = |k: usize, i: usize| coef[k * n + i];
    let (u0, u1, du0, du1) = (z[2 * n], z[2 * n + 1], z[2 * n + 2], z[2 * n + 3]);
    let mut a = vec![0.0; n];
    let mut b = vec![0.0; n];
    for j in 1..n {
        for i in 0..n {
            a[i] += basis.w[j * n + i] * z[j];
        }
    }
    for j in 0..n {
        for i in 0..n {
            b[i] += basis.w[j * n + i] * z[n + j];
        }
    }
    let mut a2 = vec![0.0; n];
    let mut b2 = vec![0.0; n];
    for i in 0..n {
        let f0 = basis.p[i] * u0 + basis.p[n + i] * u1;
        let f1 = basis.p[i] * du0 + basis.p[n + i] * du1;
        a2[i] = c(0, i) * a[i] + c(1, i) * b[i] + c(4, i) * f0 + c(6, i) * f1;
        b2[i] = c(2, i) * a[i] + c(3, i) * b[i] + c(5, i) * f0 + c(7, i) * f1;
    }
    out.fill(0.0);
    for j in 0..n {
        for i in 0..n {
            out[i] += basis.v[j * n + i] * a2[j];
            out[n + i] += basis.v[j * n + i] * b2[j];
        }
    }
    out[0] += z[0];
}

/// The modal coefficients of the few step sizes in use, most recent first: a repeated step
/// size costs only the products, a new one n modes' scalar functions more.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModalCache {
    entries: Vec<ModalStep>,
}

/// Step sizes kept in a [`ModalCache`].
pub const CACHE_CAPACITY: usize = 4;

impl ModalCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self {
            entries: Vec::with_capacity(CACHE_CAPACITY),
        }
    }

    /// The coefficients for step `h`, computed on first use (reusing the storage of the entry
    /// it evicts, so a new step size does not allocate once the cache is full).
    pub fn get(&mut self, basis: &ModalBasis, h: f64) -> &ModalStep {
        if let Some(pos) = self
            .entries
            .iter()
            .position(|d| d.h.to_bits() == h.to_bits())
        {
            if pos != 0 {
                self.entries[..=pos].rotate_right(1);
            }
        } else {
            if self.entries.len() == CACHE_CAPACITY {
                self.entries.rotate_right(1);
                let entry = &mut self.entries[0];
                entry.h = h;
                basis.discretise_into(h, &mut entry.coef);
            } else {
                self.entries.insert(0, basis.discretise(h));
            }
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

/// x(h) by the modal step for state `x`, inputs `u`, slopes `du`: a convenience for tests and
/// tools (the running simulation uses a [`ModalCache`]).
pub fn step(
    basis: &ModalBasis,
    x: &DVector<f64>,
    u: [f64; 2],
    du: [f64; 2],
    h: f64,
) -> DVector<f64> {
    let nx = 2 * basis.n;
    let mut z = Vec::with_capacity(nx + 4);
    z.extend_from_slice(x.as_slice());
    z.extend_from_slice(&[u[0], u[1], du[0], du[1]]);
    let mut out = DVector::zeros(nx);
    basis.apply(&basis.discretise(h), &z, out.as_mut_slice());
    out
}
