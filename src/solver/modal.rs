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
//! (no matrix exponential), evaluated side by side: the undamped and under-damped forms are
//! written without a branch (sin/cos, e^x from [`super::trig`]'s branch-free versions, both
//! alternatives of a form computed and one selected), so one loop over the modes runs two or
//! four of them per instruction on the kernel [`Kernel`] selects and gives each mode the bits
//! it gets alone; the rigid, critically and over-damped modes follow one by one. A step costs
//! the products `W x` into the modes and `V η` back, on the same kernel.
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
use super::trig::{exp_branch_free, sin_cos, sin_cos_branch_free};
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
    /// The same constants side by side, for the branch-free forms over all modes at once.
    lanes: Lanes,
    /// The branch-free form the elastic modes take ([`Route::Undamped`] when every elastic mode
    /// is undamped, else [`Route::Damped`]); a mode whose own route differs at some h is stepped
    /// by its own route after the side-by-side pass.
    route: Route,
    /// V (n × n, column-major): q = V η; column 0 is e_0/√M_00.
    v: Vec<f64>,
    /// W = Vᵀ M (n × n, column-major): η = W q; W_i0 = 0 exactly for i ≥ 1.
    w: Vec<f64>,
    /// Modal forces per unit input, p_i = (Vᵀ Tᵀ B)_i: column k (k = Q1, Q2) of n entries.
    p: Vec<f64>,
    /// The compiled copy of the loops that runs.
    kernel: Kernel,
}

/// Mode constants as structure of arrays (n each; the series coefficients one row per term,
/// [`MAX_LANES`] wide, coefficient k of mode i at `[k][i]`, for n ≤ [`MAX_LANES`]).
#[derive(Debug, Clone, PartialEq)]
struct Lanes {
    omega: Vec<f64>,
    sigma: Vec<f64>,
    nu: Vec<f64>,
    inv_nu: Vec<f64>,
    w2: Vec<f64>,
    inv_w2: Vec<f64>,
    rate: Vec<f64>,
    series0: [[f64; MAX_LANES]; POLY_TERMS],
    series1: [[f64; MAX_LANES]; POLY_TERMS],
    /// Steps h [s] below this give mode i the branch-free form of the basis's route; −∞ for a
    /// mode of another route (the rigid mode; a critically or over-damped one).
    h_on_route: Vec<f64>,
    /// The smallest finite entry of `h_on_route` (−∞ if none): below it only the modes of
    /// another route need their own step.
    h_all_on_route: f64,
    /// The modes of another route.
    off_route: Vec<usize>,
}

impl Lanes {
    fn new(modes: &[Mode], route: Route) -> Self {
        let n = modes.len();
        let mut l = Lanes {
            omega: vec![],
            sigma: vec![],
            nu: vec![],
            inv_nu: vec![],
            w2: vec![],
            inv_w2: vec![],
            rate: vec![],
            series0: [[0.0; MAX_LANES]; POLY_TERMS],
            series1: [[0.0; MAX_LANES]; POLY_TERMS],
            h_on_route: vec![],
            h_all_on_route: f64::NEG_INFINITY,
            off_route: vec![],
        };
        for m in modes {
            let c = m.lane();
            l.omega.push(c.omega);
            l.sigma.push(c.sigma);
            l.nu.push(c.nu);
            l.inv_nu.push(c.inv_nu);
            l.w2.push(c.w2);
            l.inv_w2.push(c.inv_w2);
            l.rate.push(c.rate);
            l.h_on_route.push(if m.branch_free_route() == route {
                m.h_branch_free
            } else {
                f64::NEG_INFINITY
            });
        }
        l.h_all_on_route = l
            .h_on_route
            .iter()
            .copied()
            .filter(|h| h.is_finite())
            .fold(f64::INFINITY, f64::min);
        if l.h_all_on_route == f64::INFINITY {
            l.h_all_on_route = f64::NEG_INFINITY;
        }
        l.off_route = (0..n)
            .filter(|&i| l.h_on_route[i] == f64::NEG_INFINITY)
            .collect();
        for (i, m) in modes.iter().enumerate().take(MAX_LANES) {
            for k in 0..POLY_TERMS {
                l.series0[k][i] = m.series[0][k];
                l.series1[k][i] = m.series[1][k];
            }
        }
        l
    }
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
    /// double integrator. Undamped and under-damped modes take sin/cos of the half angle
    /// νh/2 (cos x = (c − s)(c + s), 1 − cos x = 2s²; see [`undamped_lane`], [`damped_lane`]).
    /// Where the closed forms of γ₀[0], γ₁[0] cancel, they come instead
    /// - for |λ| h = (ω + 2σ) h ≤ 0.5, from the series of S(t) = Φ12(t), S'' + 2σS' + ω²S = 0,
    ///   S(0) = 0, S'(0) = 1, integrated once and twice (under-damped: as polynomials in |λ| h
    ///   with per-mode coefficients, [`hold_series_coefficients`]);
    /// - for ζ ≥ 2, from the two real roots: γ₀[0] = h (φ₁(λ_s h) − φ₁(λ_f h))/(λ_s − λ_f),
    ///   γ₁[0] = h² (φ₂(λ_s h) − φ₂(λ_f h))/(λ_s − λ_f), with λ_f = −(σ + μ).
    pub fn new(omega: f64, sigma: f64, h: f64) -> Self {
        Mode::new(omega, sigma).step(h)
    }

    /// From the eight terms in the order Φ11, Φ12, Φ21, Φ22, γ₀η, γ₀η', γ₁η, γ₁η'.
    #[inline(always)]
    fn from_terms(t: [f64; 8]) -> Self {
        Self {
            phi: [t[0], t[1], t[2], t[3]],
            hold0: [t[4], t[5]],
            hold1: [t[6], t[7]],
        }
    }

    /// η'' = f: Φ = [[1, h], [0, 1]], γ₀ = [h²/2, h], γ₁ = [h³/6, h²/2].
    #[inline(always)]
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
    /// Under-damped: |λ| = ω + 2σ [1/s] and the hold terms' series coefficients in u = |λ| h
    /// (see [`hold_series_coefficients`]); zero otherwise.
    rate: f64,
    series: [[f64; POLY_TERMS]; 2],
    /// Steps h [s] below this take the branch-free forms (half angle ν h/2 below
    /// [`BRANCH_FREE_BELOW`]); −∞ for the modes they do not cover.
    h_branch_free: f64,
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
        let (rate, series) = match kind {
            Kind::Under { .. } => (omega + 2.0 * sigma, hold_series_coefficients(omega, sigma)),
            _ => (0.0, [[0.0; POLY_TERMS]; 2]),
        };
        let h_branch_free = match kind {
            Kind::Undamped { .. } => BRANCH_FREE_BELOW / (0.5 * omega),
            Kind::Under { nu, .. } => BRANCH_FREE_BELOW / (0.5 * nu),
            _ => f64::NEG_INFINITY,
        };
        Self {
            omega,
            sigma,
            w2,
            inv_w2: if omega == 0.0 { 0.0 } else { 1.0 / w2 },
            kind,
            rate,
            series,
            h_branch_free,
        }
    }

    /// Which evaluation a step of `h` [s] takes: the branch-free forms (the same arithmetic
    /// whether one mode is stepped or all of them side by side) for an undamped or under-damped
    /// mode whose half angle is within the branch-free reduction's range, else the scalar forms.
    #[inline(always)]
    fn route(&self, h: f64) -> Route {
        if h < self.h_branch_free {
            self.branch_free_route()
        } else {
            Route::Scalar
        }
    }

    /// The branch-free form of this kind of mode ([`Route::Scalar`] if none).
    fn branch_free_route(&self) -> Route {
        match self.kind {
            Kind::Undamped { .. } => Route::Undamped,
            Kind::Under { .. } => Route::Damped,
            _ => Route::Scalar,
        }
    }

    /// The constants [`undamped_lane`] and [`damped_lane`] read.
    fn lane(&self) -> Lane {
        let (nu, inv_nu) = match self.kind {
            Kind::Undamped { inv_omega } => (self.omega, inv_omega),
            Kind::Under { nu, inv_nu } => (nu, inv_nu),
            _ => (0.0, 0.0),
        };
        Lane {
            omega: self.omega,
            sigma: self.sigma,
            nu,
            inv_nu,
            w2: self.w2,
            inv_w2: self.inv_w2,
            rate: self.rate,
        }
    }

    /// The exact step over `h` [s] (see [`ModeStep::new`]).
    #[inline(always)]
    pub fn step(&self, h: f64) -> ModeStep {
        match self.route(h) {
            Route::Undamped => ModeStep::from_terms(undamped_lane(&self.lane(), h)),
            Route::Damped => ModeStep::from_terms(damped_lane(
                &self.lane(),
                h,
                |k| self.series[0][k],
                |k| self.series[1][k],
            )),
            Route::Scalar => self.step_scalar(h),
        }
    }

    /// The step by the scalar forms, for the cases the branch-free ones do not cover: the
    /// rigid mode, critically and over-damped modes, half angles beyond 1.6e6 rad.
    fn step_scalar(&self, h: f64) -> ModeStep {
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

/// How a mode's step of a given h is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Route {
    /// [`undamped_lane`].
    Undamped,
    /// [`damped_lane`].
    Damped,
    /// [`Mode::step_scalar`].
    Scalar,
}

/// Half angles ν h / 2 [rad] below which the branch-free forms apply: 1.6e6, 3 % inside the
/// range of [`sin_cos_branch_free`] (2²⁰ π/2 = 1 647 099.3), so that the rounding of the
/// threshold h never takes a step beyond it.
const BRANCH_FREE_BELOW: f64 = 1.6e6;

/// The constants of one mode the branch-free forms read (ν = ω, 1/ν = 1/ω undamped).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lane {
    omega: f64,
    sigma: f64,
    nu: f64,
    inv_nu: f64,
    w2: f64,
    inv_w2: f64,
    rate: f64,
}

/// The most modes the side-by-side coefficients serve (the full model's 8).
const MAX_LANES: usize = 8;

/// Taylor terms of the hold series in u = |λ| h ≤ 0.5 (k = 1 … 15): the first left out is below
/// 16 · 0.5¹⁵/17! < 2e-18 of the first kept.
const POLY_TERMS: usize = 15;

/// The hold terms' series in u = |λ| h, |λ| = ω + 2σ: with S(t) = Σ_k s_k t^k/k! (s_1 = 1,
/// s_{k+2} = −2σ s_{k+1} − ω² s_k) and r_k = s_k/|λ|^{k−1} (r_1 = 1, r_2 = −a,
/// r_{k+2} = −a r_{k+1} − b r_k, a = 2σ/|λ|, b = ω²/|λ|², |r_k| ≤ k),
///
/// ```text
/// γ₀[0] = ∫₀ʰ S = h² Σ_k r_k u^{k−1}/(k+1)!,   γ₁[0] = ∫₀ʰ∫₀ᵗ S = h³ Σ_k r_k u^{k−1}/(k+2)!,
/// ```
///
/// coefficients [r_k/(k+1)!, r_k/(k+2)!] for k = 1 … [`POLY_TERMS`], computed once per mode, so a
/// step evaluates two polynomials (the sums [`hold_series`] forms term by term).
fn hold_series_coefficients(omega: f64, sigma: f64) -> [[f64; POLY_TERMS]; 2] {
    let rate = omega + 2.0 * sigma;
    let a = 2.0 * sigma / rate;
    let b = (omega / rate) * (omega / rate);
    let mut out = [[0.0; POLY_TERMS]; 2];
    let (mut r_prev, mut r) = (0.0, 1.0); // r_0, r_1
    let mut fact = 2.0; // (k + 1)! for k = 1
    for k in 0..POLY_TERMS {
        let kk = (k + 1) as f64;
        out[0][k] = r / fact;
        out[1][k] = r / (fact * (kk + 2.0));
        fact *= kk + 2.0;
        let next = -a * r - b * r_prev;
        r_prev = r;
        r = next;
    }
    out
}

/// Φ, γ₀, γ₁ of an undamped mode (σ = 0 < ω) over h, without a branch: x = ω h and, with
/// (s, c) = (sin, cos)(x/2), sin x = 2sc, cos x = (c − s)(c + s) and 1 − cos x = 2s² (no
/// cancellation anywhere), Φ = [[cos x, sin(x)/ω], [−ω sin x, cos x]], γ₀ = [2s²/ω², sin(x)/ω],
/// γ₁ = [(x − sin x)/ω³, γ₀[0]], x − sin x from its series for x < 0.5 (where it cancels).
/// The terms in [`ModeStep::from_terms`] order.
#[inline(always)]
fn undamped_lane(c: &Lane, h: f64) -> [f64; 8] {
    // Σ_{k≥1} (−1)^{k+1} x^{2k+1}/(2k+1)!, seven terms for x < 0.5: the first left out is
    // 0.25⁷ · 3!/17! < 2e-18 of the first
    const C: [f64; 7] = [
        1.0 / 6.0,
        -1.0 / 120.0,
        1.0 / 5040.0,
        -1.0 / 362_880.0,
        1.0 / 39_916_800.0,
        -1.0 / 6_227_020_800.0,
        1.0 / 1_307_674_368_000.0,
    ];
    let x = c.omega * h;
    let (sn, cs) = sin_cos_branch_free(0.5 * x);
    let sin_x = 2.0 * sn * cs;
    let cos_x = (cs - sn) * (cs + sn);
    let sv = sin_x * c.inv_nu;
    let g0 = 2.0 * sn * sn * c.inv_w2;
    let z = x * x;
    let mut p = C[6];
    for &ck in C[..6].iter().rev() {
        p = ck + z * p;
    }
    let series = x * z * p;
    let x_minus_sin = if x < 0.5 { series } else { x - sin_x };
    let g1 = x_minus_sin * c.inv_nu * c.inv_w2;
    [cos_x, sv, -c.omega * sin_x, cos_x, g0, sv, g1, g0]
}

/// Φ, γ₀, γ₁ of an under-damped mode (0 < σ < ω) over h, without a branch: x = ν h, the half
/// angle's (s, c) as in [`undamped_lane`], E = e^{−σh} cos x, S = e^{−σh} sin(x)/ν,
/// Φ = [[E + σS, S], [−ω² S, E − σS]], and the hold terms from the closed forms
/// γ₀[0] = (1 − Φ11)/ω², γ₁[0] = (h − S − 2σ γ₀[0])/ω² or, for u = (ω + 2σ) h ≤ 0.5, where those
/// cancel, from the series of [`hold_series_coefficients`] (`a(k)`, `b(k)`: its two rows). Both
/// are formed and one chosen, so that every mode runs the same instructions.
#[inline(always)]
fn damped_lane(c: &Lane, h: f64, a: impl Fn(usize) -> f64, b: impl Fn(usize) -> f64) -> [f64; 8] {
    let x = c.nu * h;
    let (sn, cs) = sin_cos_branch_free(0.5 * x);
    let decay = exp_branch_free(-c.sigma * h);
    let sin_x = 2.0 * sn * cs;
    let cos_x = (cs - sn) * (cs + sn);
    let e = decay * cos_x;
    let s = decay * sin_x * c.inv_nu;
    let phi11 = e + c.sigma * s;
    let phi22 = e - c.sigma * s;
    let u = c.rate * h;
    let (mut p0, mut p1) = (a(POLY_TERMS - 1), b(POLY_TERMS - 1));
    for k in (0..POLY_TERMS - 1).rev() {
        p0 = a(k) + u * p0;
        p1 = b(k) + u * p1;
    }
    let hh = h * h;
    let g0_closed = (1.0 - phi11) * c.inv_w2;
    let g1_closed = (h - s - 2.0 * c.sigma * g0_closed) * c.inv_w2;
    let series = u <= SERIES_BELOW;
    let g0 = if series { hh * p0 } else { g0_closed };
    let g1 = if series { hh * h * p1 } else { g1_closed };
    [phi11, s, -c.w2 * s, phi22, g0, s, g1, g0]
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
        let modes: Vec<Mode> = omega
            .iter()
            .zip(&sigma)
            .map(|(&w, &s)| Mode::new(w, s))
            .collect();
        let all_undamped = modes[1..]
            .iter()
            .all(|m| matches!(m.kind, Kind::Undamped { .. }));
        let route = if all_undamped {
            Route::Undamped
        } else {
            Route::Damped
        };
        Some(Self {
            n,
            omega,
            sigma,
            lanes: Lanes::new(&modes, route),
            route,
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
    /// n each) for step `h`, on the basis's kernel.
    fn discretise_into(&self, h: f64, coef: &mut [f64]) {
        match self.n {
            8 => self.kernel.run(|| discretise_fixed::<8>(self, h, coef)),
            2 => self.kernel.run(|| discretise_fixed::<2>(self, h, coef)),
            _ => discretise_any(self, h, coef),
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

/// The coefficients of all N modes for step `h`: the branch-free form of the basis's route for
/// every mode side by side (one loop of fixed length, which the compiler runs two or four modes
/// per instruction), then each mode whose own route differs at this h (the rigid mode, a
/// critically or over-damped one, a huge angle) overwritten by [`Mode::step`]. Every mode gets
/// the bits [`Mode::step`] gives it alone.
#[inline(always)]
fn discretise_fixed<const N: usize>(basis: &ModalBasis, h: f64, coef: &mut [f64]) {
    let l = &basis.lanes;
    let arr = |v: &[f64]| -> [f64; N] { v[..N].try_into().expect("N modes") };
    let (omega, sigma, nu, inv_nu) = (arr(&l.omega), arr(&l.sigma), arr(&l.nu), arr(&l.inv_nu));
    let (w2, inv_w2, rate) = (arr(&l.w2), arr(&l.inv_w2), arr(&l.rate));
    let lane = |i: usize| Lane {
        omega: omega[i],
        sigma: sigma[i],
        nu: nu[i],
        inv_nu: inv_nu[i],
        w2: w2[i],
        inv_w2: inv_w2[i],
        rate: rate[i],
    };
    let mut cols = coef[..8 * N]
        .chunks_exact_mut(N)
        .map(|c| -> &mut [f64; N] { c.try_into().expect("8 columns of N") });
    let mut terms: [&mut [f64; N]; 8] = std::array::from_fn(|_| cols.next().expect("8 columns"));
    match basis.route {
        Route::Undamped => {
            for i in 0..N {
                let t = undamped_lane(&lane(i), h);
                for k in 0..8 {
                    terms[k][i] = t[k];
                }
            }
        }
        _ => {
            // Written to a local table first (which nothing can alias, so that this longer loop
            // vectorises too), then copied.
            let (s0, s1) = (&l.series0, &l.series1);
            let mut local = [[0.0; N]; 8];
            for i in 0..N {
                let t = damped_lane(&lane(i), h, |k| s0[k][i], |k| s1[k][i]);
                for k in 0..8 {
                    local[k][i] = t[k];
                }
            }
            for (col, t) in terms.iter_mut().zip(&local) {
                **col = *t;
            }
        }
    }
    if h < l.h_all_on_route {
        for &i in &l.off_route {
            own_step(basis, h, i, &mut terms);
        }
    } else {
        let h_on_route = arr(&l.h_on_route);
        for i in 0..N {
            // (NaN h is on no route)
            let on_route = h < h_on_route[i];
            if !on_route {
                own_step(basis, h, i, &mut terms);
            }
        }
    }
}

/// Mode i's coefficients by [`Mode::step`] into the columns `terms`.
#[inline(always)]
fn own_step<const N: usize>(basis: &ModalBasis, h: f64, i: usize, terms: &mut [&mut [f64; N]; 8]) {
    let mode = &basis.modes[i];
    let m = match mode.kind {
        // what `Mode::step` gives the rigid mode, without the dispatch
        Kind::Rigid => ModeStep::double_integrator(h),
        _ => mode.step(h),
    };
    let t = [
        m.phi[0], m.phi[1], m.phi[2], m.phi[3], m.hold0[0], m.hold0[1], m.hold1[0], m.hold1[1],
    ];
    for k in 0..8 {
        terms[k][i] = t[k];
    }
}

/// The same for any n, mode by mode.
fn discretise_any(basis: &ModalBasis, h: f64, coef: &mut [f64]) {
    for (i, mode) in basis.modes.iter().enumerate() {
        write_mode(coef, basis.n, i, &mode.step(h));
    }
}

/// Store mode `i`'s step into the structure of arrays `coef` of `n` modes.
#[inline(always)]
fn write_mode(coef: &mut [f64], n: usize, i: usize, m: &ModeStep) {
    let t = [
        m.phi[0], m.phi[1], m.phi[2], m.phi[3], m.hold0[0], m.hold0[1], m.hold1[0], m.hold1[1],
    ];
    for k in 0..8 {
        coef[k * n + i] = t[k];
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

/// The modal coefficients of the few step sizes in use: a repeated step size costs only the
/// products, a new one n modes' scalar functions more. The entries form a ring: a lookup tries
/// the entry used last, then the others; a new step size replaces the oldest entry computed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModalCache {
    entries: Vec<ModalStep>,
    /// The entry returned last.
    last: usize,
    /// The entry the next new step size replaces, once the cache is full.
    next: usize,
}

/// Step sizes kept in a [`ModalCache`].
pub const CACHE_CAPACITY: usize = 4;

impl ModalCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self {
            entries: Vec::with_capacity(CACHE_CAPACITY),
            last: 0,
            next: 0,
        }
    }

    /// The coefficients for step `h`, computed on first use (reusing the storage of the entry
    /// it replaces, so a new step size does not allocate once the cache is full).
    pub fn get(&mut self, basis: &ModalBasis, h: f64) -> &ModalStep {
        let bits = h.to_bits();
        let found = match self.entries.get(self.last) {
            Some(e) if e.h.to_bits() == bits => Some(self.last),
            _ => self.entries.iter().position(|e| e.h.to_bits() == bits),
        };
        self.last = match found {
            Some(pos) => pos,
            None if self.entries.len() < CACHE_CAPACITY => {
                self.entries.push(basis.discretise(h));
                self.entries.len() - 1
            }
            None => {
                let pos = self.next;
                self.next = (pos + 1) % CACHE_CAPACITY;
                let entry = &mut self.entries[pos];
                entry.h = h;
                basis.discretise_into(h, &mut entry.coef);
                pos
            }
        };
        &self.entries[self.last]
    }

    /// Forget every cached step size.
    pub fn clear(&mut self) {
        self.entries.clear();
        self.last = 0;
        self.next = 0;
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
