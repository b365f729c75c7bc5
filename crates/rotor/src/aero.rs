//! Blade-element (optionally blade-element-momentum) aerodynamic torque of a three-blade rotor.
//!
//! # Equations
//! Each blade is cut into `n_elements` span elements of equal width `dr` between the hub radius
//! and the tip; element `i` sits at its midpoint `r_i` (midpoint rule). With the axial and
//! tangential flow at the element
//!
//! ```text
//! v_axial = v (1 − a),    v_tan = ω r (1 + a'),    tan φ = v_axial / v_tan,
//! W² = v_axial² + v_tan²,   α = φ − θ(r) − pitch,
//! ```
//!
//! the element torque and thrust of the `B` blades are (eq. 9 of the paper, corrected: the paper
//! mixes the angles `γ`/`θ` and writes `v²` where the relative speed `W²` belongs)
//!
//! ```text
//! dQ = B · ½ ρ W² c(r) (C_L sin φ − C_D cos φ) r dr,
//! dT = B · ½ ρ W² c(r) (C_L cos φ + C_D sin φ) dr,
//! ```
//!
//! and `Q1 = Σ dQ`, `thrust = Σ dT`, `P_aero = Q1 ω`, `tsr = ω R / v`.
//!
//! # Induction: Ning's guaranteed-convergence BEM
//! Without induction `a = a' = 0` and `φ = atan2(v, ω r)`. With induction, each element is
//! solved as S. A. Ning, *A simple solution method for the blade element momentum equations with
//! guaranteed convergence*, Wind Energy 17 (2014) 1327–1345, the method of NREL's CCBlade: one
//! residual in the inflow angle φ alone,
//!
//! ```text
//! σ' = B c / (2π r),  c_n = C_L cos φ + C_D sin φ,  c_t = C_L sin φ − C_D cos φ,
//! κ = σ' c_n / (4 F sin² φ),   κ' = σ' c_t / (4 F sin φ cos φ),   λ_r = ω r / v,
//! φ > 0 (momentum / empirical region):  a = κ / (1 + κ) for κ ≤ 2/3, else Buhl's correction;
//!                                        R(φ) = sin φ / (1 − a) − cos φ (1 − κ') / λ_r
//! φ < 0 (propeller-brake region):       a = κ / (κ − 1);
//!                                        R(φ) = sin φ (1 − κ) − cos φ (1 − κ') / λ_r
//! a' = κ' / (1 − κ'),
//! ```
//!
//! with the Prandtl tip and (optional) hub loss `F = F_tip F_hub`,
//! `F_tip = (2/π) acos(exp(−B (R − r) / (2 r |sin φ|)))`,
//! `F_hub = (2/π) acos(exp(−B (r − R_hub) / (2 R_hub |sin φ|)))`. The root is bracketed as
//! Ning prescribes — first `[ε, π/2]`; if the residual has one sign there, the propeller-brake
//! interval `[−π/4, −ε]` when `R(−π/4) < 0 < R(−ε)`, otherwise `[π/2, π − ε]` — and found by
//! Brent's method ([`crate::brent`]) to `bem_tolerance` in φ; the element loads then use that φ
//! with `a`, `a'`, `C_L`, `C_D` at it. [`Rotor`] solves the elements from hub to tip and, inside
//! `[ε, π/2]`, first narrows the bracket with a guess extrapolated from the previous elements' φ
//! and a Newton step on the previous element's residual slope: this only saves evaluations
//! (about 6.5 per element instead of 10), the root is one of the bracket Ning's rule chose.
//! [`Rotor::loads_warm`] starts each element from its solution at the previous evaluation
//! instead (a co-simulation step: about 5.2; 2.2 while the pitch is held, when the bracket ends
//! and the start follow from the previous evaluation's at the same pitch). Every bracket endpoint evaluation and every Brent step
//! counts as one residual evaluation, capped at `bem_max_iterations` per element. When no
//! bracket holds a sign change (no BEM solution exists) or the cap is hit, the element reports
//! `converged = false` and uses the inflow without induction (no bracket) or the best estimate
//! (cap). At `v = 0` (no axial flow for momentum theory to act on) and `ω ≤ 0` (not a
//! windmill; CCBlade's non-rotating case) the element is evaluated without induction.
//!
//! What differs from CCBlade 4.2.9 (`wisdem.ccblade`), and why:
//! - the loss factors use `|sin φ|` as Ning's paper writes them; CCBlade's Fortran uses
//!   `sin φ`, which makes `F` NaN for φ < 0 so that with tip or hub loss on it never enters
//!   the propeller-brake interval and goes on to `[π/2, π − ε]`;
//! - the residual's second term is written `(cos φ − σ' c_t / (4 F sin φ)) / λ_r`, the same
//!   quantity as `cos φ (1 − κ') / λ_r` without the division by `cos φ`, which vanishes at π/2;
//! - where no bracket holds a root, CCBlade sets φ = 0 and zeroes the element's loads; here
//!   the element keeps its loads without induction and reports `converged = false`;
//! - CCBlade integrates the element loads with a trapezoid over `[R_hub, r_1 … r_n, R_tip]`
//!   that forces zero load at hub and tip; this model sums midpoint elements (see above);
//! - polars: CCBlade fits a smoothing bicubic spline to tabulated data; this model evaluates
//!   its analytic [`Polar`] exactly.
//! - inside `[ε, π/2]` the bracket is narrowed with the neighbouring elements' solutions before
//!   Brent's method (see above); where that bracket holds a single root it is the same root.
//!
//! # Blade geometry and polar (an approximation, not a real blade)
//! - Chord: linear taper `c(r) = chord_scale · (chord_root + (chord_tip − chord_root)(r − r_hub)
//!   / (R − r_hub))`, defaults 3.0 m at the hub radius to 1.0 m at the tip, the planform size of
//!   1.5 MW-class blades (maximum chord ≈ 3 m, 37–40 m long). `chord_scale` is the single
//!   parameter tuned so that the rotor delivers the gearbox's rated torque at the rated point
//!   (see [`RATED_WIND_SPEED`]).
//! - Twist: optimal for the design tip-speed ratio `λ_d` in Schmitz's sense,
//!   `θ(r) = (2/3) atan(R / (λ_d r)) − α_d`, so that at `λ = λ_d` and pitch 0 each element works
//!   near the design angle of attack `α_d`.
//! - Polar ([`Polar`]): a symmetric thin airfoil, `C_L = 2π α` and `C_D = C_D0 + k α²` for
//!   `|α| ≤ α_stall`; beyond `α_stall + STALL_BLEND` a flat plate, `C_L = sin 2α`,
//!   `C_D = C_D0 + 2 sin² α`; linear blending in between so that both coefficients are continuous.
//!
//! What it is not: no measured airfoil data (no camber, no Reynolds-number or thickness effects,
//! no stall delay, no hysteresis), no cylinder root, no dynamic inflow, yaw, shear, tower shadow,
//! no blade or tower flexibility. It reproduces the magnitude and the trends of a 1.5 MW-class
//! rotor (torque versus wind speed, rotor speed and pitch), not a specific turbine.
#![forbid(unsafe_code)]

use std::cell::Cell;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use crate::brent::{brent_with, Point, Tolerance};

/// Rated wind speed of the default rotor in m/s: with induction on, `omega` =
/// [`RATED_OMEGA`] and pitch 0, the default parameters give `Q1` within ±3 % of
/// [`RATED_TORQUE`].
pub const RATED_WIND_SPEED: f64 = 11.5;

/// Rated rotor speed in rad/s: 1800 rpm at the generator divided by the gearbox ratio
/// 96.59 (≈ 18.6 rpm), rounded to 1.95 rad/s.
pub const RATED_OMEGA: f64 = 1.95;

/// Rated aerodynamic torque in N·m that the default rotor is tuned to: the gearbox's rated
/// `Q1 = N · Q2` with `Q2 = 1.5 MW / (1800 rpm · 2π/60)` and `N = (1 + 111/23)(99/23)(104/27)`.
pub const RATED_TORQUE: f64 = 768.67e3;

/// Default `chord_scale`: tuned so that the default rotor meets [`RATED_TORQUE`] at
/// [`RATED_WIND_SPEED`] and [`RATED_OMEGA`] with induction on.
pub const DEFAULT_CHORD_SCALE: f64 = 0.88;

/// An invalid parameter or input: its name and why it is rejected.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueError {
    /// Name of the parameter or input, as in the FMU's variable table.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// Why, e.g. `"must be > 0 m"`.
    pub reason: String,
}

impl std::fmt::Display for ValueError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {} {}", self.name, self.value, self.reason)
    }
}

impl std::error::Error for ValueError {}

fn check(
    ok: bool,
    name: &'static str,
    value: f64,
    reason: impl Into<String>,
) -> Result<(), ValueError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ValueError {
            name,
            value,
            reason: reason.into(),
        })
    }
}

/// Lift and drag polar: thin airfoil up to stall, flat plate beyond (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polar {
    /// Zero-lift drag coefficient `C_D0`.
    pub cd0: f64,
    /// Induced-drag factor `k` of `C_D = C_D0 + k α²` (per rad²).
    pub k_drag: f64,
    /// Stall angle of attack in rad; `C_L = 2π α` holds up to it.
    pub alpha_stall: f64,
}

impl Polar {
    /// Width in rad (8°) of the blend from the attached-flow to the flat-plate coefficients.
    pub const STALL_BLEND: f64 = 8.0 * PI / 180.0;

    /// `(C_L, C_D)` at angle of attack `alpha` (rad, any value; the flat plate is π-periodic).
    pub fn coefficients(&self, alpha: f64) -> (f64, f64) {
        self.coefficients_with(alpha, || libm::sincos(alpha))
    }

    /// [`Polar::coefficients`] with `(sin α, cos α)` supplied by `trig`, which is called only
    /// where the flat plate enters (beyond `alpha_stall`). The BEM solver passes them from
    /// `sin φ`, `cos φ` by angle difference, so that the polar costs no trigonometry of its own.
    pub fn coefficients_with(&self, alpha: f64, trig: impl FnOnce() -> (f64, f64)) -> (f64, f64) {
        let attached = |a: f64| (2.0 * PI * a, self.cd0 + self.k_drag * a * a);
        let flat = |(s, c): (f64, f64)| (2.0 * s * c, self.cd0 + 2.0 * s * s);
        let x = alpha.abs();
        if x <= self.alpha_stall {
            attached(alpha)
        } else if x >= self.alpha_stall + Self::STALL_BLEND {
            flat(trig())
        } else {
            let w = (x - self.alpha_stall) / Self::STALL_BLEND;
            let (cl_s, cd_s) = attached(self.alpha_stall.copysign(alpha));
            let (cl_f, cd_f) = flat(trig());
            ((1.0 - w) * cl_s + w * cl_f, (1.0 - w) * cd_s + w * cd_f)
        }
    }
}

impl Default for Polar {
    /// `C_D0 = 0.008`, `k = 0.5`/rad², stall at 12°: a lift slope and drag level typical of
    /// clean wind-turbine airfoil sections at rotor Reynolds numbers, without camber.
    fn default() -> Self {
        Self {
            cd0: 0.008,
            k_drag: 0.5,
            alpha_stall: 12.0 * PI / 180.0,
        }
    }
}

/// Parameters of the rotor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorParameters {
    /// Tip radius `R` in m.
    pub radius: f64,
    /// Hub radius in m (blade root); the span runs from here to `R`.
    pub hub_radius: f64,
    /// Number of blades `B`.
    pub blades: i32,
    /// Air density `ρ` in kg/m³.
    pub rho: f64,
    /// Number of span elements per blade.
    pub n_elements: i32,
    /// Chord at the hub radius before scaling, in m.
    pub chord_root: f64,
    /// Chord at the tip before scaling, in m.
    pub chord_tip: f64,
    /// Factor on the whole chord distribution (the tuned scale).
    pub chord_scale: f64,
    /// Design tip-speed ratio `λ_d` of the twist distribution.
    pub tsr_design: f64,
    /// Design angle of attack `α_d` of the twist distribution, in rad.
    pub alpha_design: f64,
    /// Airfoil polar.
    pub polar: Polar,
    /// Solve for the axial and tangential induction (BEM) instead of using the free stream.
    pub induction: bool,
    /// Prandtl's tip-loss factor in the BEM residual.
    pub tip_loss: bool,
    /// Prandtl's hub-loss factor in the BEM residual.
    pub hub_loss: bool,
    /// Tolerance of Brent's method on the inflow angle φ, in rad: each element's φ is
    /// bracketed to a width below it. Default 1e-6 rad: the loads move by at most
    /// `Σ |∂Q_i/∂φ| · bem_tolerance`, and `Σ |∂Q_i/∂φ| ≤ 2.1e7` N·m/rad on the operating range
    /// (v 4–25 m/s, ω 0.8–2.3 rad/s, pitch 0–25°), so the torque error is below 21 N·m, 1 % of
    /// the 0.5 % of rated torque the rotor is checked against CCBlade with (likewise below
    /// 1.8 N of thrust); `tests/aero.rs` checks the bound.
    pub bem_tolerance: f64,
    /// Cap on the BEM residual evaluations per element (bracketing and Brent steps).
    pub bem_max_iterations: i32,
}

impl Default for RotorParameters {
    /// A 77 m diameter, 1.5 MW-class three-blade rotor at sea-level standard air density.
    fn default() -> Self {
        Self {
            radius: 38.5,
            hub_radius: 1.5,
            blades: 3,
            rho: 1.225,
            n_elements: 40,
            chord_root: 3.0,
            chord_tip: 1.0,
            chord_scale: DEFAULT_CHORD_SCALE,
            tsr_design: 7.0,
            alpha_design: 6.0 * PI / 180.0,
            polar: Polar::default(),
            induction: true,
            tip_loss: true,
            hub_loss: false,
            bem_tolerance: 1e-6,
            bem_max_iterations: 500,
        }
    }
}

/// Operating point of the rotor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inflow {
    /// Free-stream wind speed `v` in m/s (≥ 0).
    pub v: f64,
    /// Rotor speed `ω` in rad/s.
    pub omega: f64,
    /// Collective blade pitch in rad (positive towards feather: lowers the angle of attack).
    pub pitch: f64,
}

impl Inflow {
    /// Check that every value is finite and `v ≥ 0`.
    pub fn validate(&self) -> Result<(), ValueError> {
        check(self.v >= 0.0, "v", self.v, "must be finite and >= 0 m/s")?;
        check(true, "omega", self.omega, "must be finite")?;
        check(true, "pitch", self.pitch, "must be finite")
    }
}

/// The solution at one span element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementSolution {
    /// Radius of the element midpoint in m.
    pub r: f64,
    /// Element width in m.
    pub dr: f64,
    /// Inflow angle `φ` in rad.
    pub phi: f64,
    /// Angle of attack `α` in rad.
    pub alpha: f64,
    /// Axial induction factor `a`.
    pub a: f64,
    /// Tangential induction factor `a'`.
    pub a_prime: f64,
    /// Squared relative speed `W²` in m²/s².
    pub w2: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Torque of this element over all blades, in N·m.
    pub torque: f64,
    /// Thrust of this element over all blades, in N.
    pub thrust: f64,
    /// BEM residual evaluations taken (bracketing and Brent steps; 0 without induction).
    pub iterations: u32,
    /// Whether a BEM solution was found to the tolerance (always true without induction).
    pub converged: bool,
}

/// Integrated rotor loads at one operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorLoads {
    /// Aerodynamic torque `Q1` in N·m, positive driving.
    pub torque: f64,
    /// Aerodynamic power `Q1 ω` in W.
    pub power: f64,
    /// Rotor thrust in N.
    pub thrust: f64,
    /// Tip-speed ratio `ω R / v` (0 when `v = 0`, where it is undefined).
    pub tsr: f64,
    /// Whether the BEM solution was found at every element.
    pub converged: bool,
    /// Largest number of BEM residual evaluations over the elements.
    pub iterations_max: u32,
    /// BEM residual evaluations summed over the elements.
    pub iterations_total: u32,
}

/// Torque of one blade element per eq. 9 (corrected):
/// `½ ρ W² c (C_L sin φ − C_D cos φ) r dr`.
#[allow(clippy::too_many_arguments)]
pub fn element_torque(
    rho: f64,
    w2: f64,
    chord: f64,
    cl: f64,
    cd: f64,
    phi: f64,
    r: f64,
    dr: f64,
) -> f64 {
    0.5 * rho * w2 * chord * tangential_coefficient(cl, cd, phi.sin_cos()) * r * dr
}

/// Thrust of one blade element (the normal force of eq. 9's element):
/// `½ ρ W² c (C_L cos φ + C_D sin φ) dr`.
pub fn element_thrust(rho: f64, w2: f64, chord: f64, cl: f64, cd: f64, phi: f64, dr: f64) -> f64 {
    0.5 * rho * w2 * chord * normal_coefficient(cl, cd, phi.sin_cos()) * dr
}

/// Prandtl's loss factor `(2/π) acos(exp(−f / |sin φ|))` for the exponent numerator `f`
/// (`B (R − r) / (2 r)` at the tip, `B (r − R_hub) / (2 R_hub)` at the hub) and `|sin φ|`.
///
/// `(2/π) acos(y) = 1 − (2/π) asin(y)` with `y = exp(−f / |sin φ|)`; for `y ≤ 2⁻⁷` (most of the
/// span) `asin y` is its Taylor series `y + y³/6 + 3y⁵/40 + 5y⁷/112`, whose remainder
/// (`35 y⁹/1152 < 2.5e-21`) is far below the rounding of `F ≈ 1`: exact to rounding, without
/// the division and polynomial of a library `acos`.
fn prandtl_factor(f: f64, abs_sin_phi: f64) -> f64 {
    if abs_sin_phi == 0.0 {
        return 1.0;
    }
    prandtl_from_exponential((-f / abs_sin_phi).exp())
}

/// [`prandtl_factor`] from its exponential `y = exp(−f / |sin φ|)`: `(2/π) acos(y)`.
#[inline(always)]
fn prandtl_from_exponential(y: f64) -> f64 {
    let y = y.clamp(0.0, 1.0);
    if y <= ASIN_SERIES_MAX {
        let y2 = y * y;
        let asin = y * (1.0 + y2 * (1.0 / 6.0 + y2 * (3.0 / 40.0 + y2 * (5.0 / 112.0))));
        1.0 - 2.0 / PI * asin
    } else {
        2.0 / PI * y.acos()
    }
}

/// Largest `y` for which [`prandtl_factor`] uses the series of `asin y` (2⁻⁷).
const ASIN_SERIES_MAX: f64 = 1.0 / 128.0;

/// Prandtl's tip-loss factor at radius `r` for inflow angle `phi`:
/// `(2/π) acos(exp(−B (R − r) / (2 r |sin φ|)))`.
pub fn prandtl_tip_loss(blades: f64, radius: f64, r: f64, phi: f64) -> f64 {
    prandtl_factor(blades * (radius - r) / (2.0 * r), phi.sin().abs())
}

/// Prandtl's hub-loss factor at radius `r` for inflow angle `phi`:
/// `(2/π) acos(exp(−B (r − R_hub) / (2 R_hub |sin φ|)))` (1 for `R_hub = 0`).
pub fn prandtl_hub_loss(blades: f64, hub_radius: f64, r: f64, phi: f64) -> f64 {
    if hub_radius <= 0.0 {
        return 1.0;
    }
    prandtl_factor(
        blades * (r - hub_radius) / (2.0 * hub_radius),
        phi.sin().abs(),
    )
}

/// Axial induction of the momentum/empirical region (φ > 0) from `κ = σ' c_n / (4 F sin² φ)`:
/// momentum theory `a = κ / (1 + κ)` up to `κ = 2/3` (a = 0.4), beyond it Buhl's empirical
/// correction of the Glauert thrust curve (Buhl 2005, NREL/TP-500-36834), written as in
/// CCBlade: `a = (g₁ − √g₂) / g₃` with `g₁ = 2Fκ − (10/9 − F)`, `g₂ = 2Fκ − F(4/3 − F)`,
/// `g₃ = 2Fκ − (25/9 − 2F)` (`a = 1 − 1/(2√g₂)` where `g₃` vanishes).
pub fn axial_induction_momentum(kappa: f64, loss: f64) -> f64 {
    if kappa <= 2.0 / 3.0 {
        kappa / (1.0 + kappa)
    } else {
        let fk = 2.0 * loss * kappa;
        let g1 = fk - (10.0 / 9.0 - loss);
        let g2 = fk - (4.0 / 3.0 - loss) * loss;
        let g3 = fk - (25.0 / 9.0 - 2.0 * loss);
        if g3.abs() < 1e-6 {
            1.0 - 0.5 / g2.sqrt()
        } else {
            (g1 - g2.sqrt()) / g3
        }
    }
}

/// `1 / (1 − a)` of the momentum/empirical region with `a` = [`axial_induction_momentum`],
/// without forming `a`: `1 + κ` for `κ ≤ 2/3` (as `a = κ / (1 + κ)`), and for Buhl's
/// correction `g₃ / (g₃ − g₁ + √g₂) = g₃ / (F − 5/3 + √g₂)` (`2√g₂` where `g₃` vanishes). The
/// same quantity as `1 / (1 − a)`, at one division instead of two in Buhl's region and none below.
pub fn momentum_factor(kappa: f64, loss: f64) -> f64 {
    if kappa <= 2.0 / 3.0 {
        1.0 + kappa
    } else {
        let fk = 2.0 * loss * kappa;
        let g2 = fk - (4.0 / 3.0 - loss) * loss;
        let g3 = fk - (25.0 / 9.0 - 2.0 * loss);
        if g3.abs() < 1e-6 {
            2.0 * g2.sqrt()
        } else {
            g3 / (loss - 5.0 / 3.0 + g2.sqrt())
        }
    }
}

/// Axial induction of the propeller-brake region (φ < 0): `a = κ / (κ − 1)` for `κ > 1`
/// (the residual there does not use it; 0 otherwise, as in CCBlade).
pub fn axial_induction_propeller_brake(kappa: f64) -> f64 {
    if kappa > 1.0 {
        kappa / (kappa - 1.0)
    } else {
        0.0
    }
}

/// Ning's BEM residual (Ning 2014, eq. 20 and its propeller-brake form) at inflow angle `phi`
/// given `sin φ`, `cos φ`, `κ`, `σ' c_t / (4 F sin φ)` (= `κ' cos φ`), `a` and `λ_r = ω r / v`:
/// `sin φ / (1 − a) − cos φ (1 − κ') / λ_r` for φ > 0,
/// `sin φ (1 − κ) − cos φ (1 − κ') / λ_r` for φ < 0.
pub fn ning_residual(
    phi: f64,
    (sin_phi, cos_phi): (f64, f64),
    kappa: f64,
    kappa_p_cos: f64,
    a: f64,
    lambda_r: f64,
) -> f64 {
    let tangential = (cos_phi - kappa_p_cos) / lambda_r;
    if phi > 0.0 {
        sin_phi / (1.0 - a) - tangential
    } else {
        sin_phi * (1.0 - kappa) - tangential
    }
}

/// Ning's residual as [`ning_residual`], from `κ`, `κ' cos φ`, the loss factor `F` and
/// `1/λ_r = v / (ω r)`, without forming `a`: `sin φ · m(κ, F) − (cos φ − κ' cos φ) / λ_r` for
/// φ > 0 with `m = 1 / (1 − a)` ([`momentum_factor`]), `sin φ (1 − κ) − (cos φ − κ' cos φ) / λ_r`
/// for φ < 0. The same quantity; below `κ = 2/3` it takes no division at all.
pub fn ning_residual_from_kappa(
    phi: f64,
    (sin_phi, cos_phi): (f64, f64),
    kappa: f64,
    kappa_p_cos: f64,
    loss: f64,
    inv_lambda_r: f64,
) -> f64 {
    let tangential = (cos_phi - kappa_p_cos) * inv_lambda_r;
    if phi > 0.0 {
        sin_phi * momentum_factor(kappa, loss) - tangential
    } else {
        sin_phi * (1.0 - kappa) - tangential
    }
}

/// Lower end `ε` of Ning's brackets in rad, away from φ = 0 where `κ` is singular (CCBlade's value).
pub const PHI_EPSILON: f64 = 1e-6;

/// Relative tolerance of Brent's method on φ (SciPy's `brentq` default, `4 ε`).
const PHI_RTOL: f64 = 4.0 * f64::EPSILON;

/// The ends of Ning's brackets: `ε`, `π/2`, `−π/4`, `−ε`, `π − ε`.
const BRACKET_ENDS: [f64; 5] = [
    PHI_EPSILON,
    FRAC_PI_2,
    -FRAC_PI_4,
    -PHI_EPSILON,
    PI - PHI_EPSILON,
];

/// Above this exponent `f / |sin φ|`, `exp(−x) < 5e-18` and Prandtl's factor is 1 to within
/// rounding (`acos` of it rounds to π/2): the `exp` and `acos` are skipped.
const LOSS_EXPONENT_NEGLIGIBLE: f64 = 40.0;

/// Relative lengthening of the Newton step from the neighbour's guess (see `Station::solve`).
const NEWTON_OVERSHOOT: f64 = 0.02;

/// Half-width of the warm-start pair around the Newton estimate, as a fraction of
/// `bem_tolerance`: a pair that brackets the root is then narrower than Brent's stopping rule
/// (half-width below `bem_tolerance / 2`), so no further evaluation is needed.
const WARM_PAIR_FRACTION: f64 = 0.45;

/// Longest Newton step (rad) from the previous solution that the warm start takes as a
/// co-simulation step (there |Δφ| per 10 ms step is below about 1e-3 rad); beyond it the element
/// is solved as cold.
const WARM_STEP_MAX: f64 = 0.01;

/// Pairs of points the warm start places before it leaves the element to Brent's method: the
/// first about the Newton estimate, each further one about a secant estimate from the points
/// the last pair left.
const WARM_ROUNDS: usize = 3;

/// Largest `|φ − φ₀|` (rad) for which `sin φ`, `cos φ` come from those at `φ₀` by angle addition
/// with the Taylor series of `sin δ`, `cos δ` ([`sincos_near`]).
const TRIG_SERIES_MAX: f64 = 1.0 / 32.0;

/// `(sin φ, cos φ)` from `(φ₀, sin φ₀, cos φ₀)` when `|δ| = |φ − φ₀| ≤ 1/32`: the angle-addition
/// identity `sin(φ₀ + δ) = sin φ₀ cos δ + cos φ₀ sin δ`, `cos(φ₀ + δ) = cos φ₀ cos δ − sin φ₀ sin δ`
/// with `sin δ = δ − δ³/6 + δ⁵/120 − δ⁷/5040` and `cos δ = 1 − δ²/2 + δ⁴/24 − δ⁶/720 + δ⁸/40320`,
/// whose remainders (`δ⁹/9!`, `δ¹⁰/10!`, below 1e-19 relative) are far below rounding: as exact as
/// a library `sincos`, at a dozen multiplications. `None` farther away.
fn sincos_near(phi: f64, (phi0, s0, c0): (f64, f64, f64)) -> Option<(f64, f64)> {
    let d = phi - phi0;
    if d.abs() > TRIG_SERIES_MAX {
        return None;
    }
    let d2 = d * d;
    let sin_d =
        d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
    let one_minus_cos_d = d2
        * 0.5
        * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
    Some((
        s0 - s0 * one_minus_cos_d + c0 * sin_d,
        c0 - c0 * one_minus_cos_d - s0 * sin_d,
    ))
}

/// Largest `|φ − φ₀|` (rad) for which the second point of the warm pair takes `sin φ`, `cos φ`
/// and the exponentials of Prandtl's factor from the first one by short series (2⁻¹⁶; the pair
/// is `0.9 bem_tolerance` apart, 9e-7 rad by default): [`Station::residual_beside`].
const PAIR_SERIES_MAX: f64 = 1.0 / 65536.0;

/// `sin φ`, `cos φ` and the loss factor at one bracket end, per station.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BracketEnd {
    phi: f64,
    sin: f64,
    cos: f64,
    loss: f64,
}

/// One span element with the quantities that depend on the parameters only.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Station {
    r: f64,
    dr: f64,
    chord: f64,
    twist: f64,
    sin_twist: f64,
    cos_twist: f64,
    /// Local solidity `σ' = B c / (2π r)`.
    solidity: f64,
    /// `B (R − r) / (2 r)`, or 0 without tip loss.
    tip: f64,
    /// `B (r − R_hub) / (2 R_hub)`, or 0 without hub loss.
    hub: f64,
    /// [`BRACKET_ENDS`] with their sines, cosines and loss factors.
    ends: [BracketEnd; 5],
}

/// What the residual of one element needs beside φ, fixed for one rotor evaluation: the angle
/// `β = θ + pitch` with `α = φ − β` and its sine and cosine (so that the polar's flat plate takes
/// `sin α`, `cos α` from `sin φ`, `cos φ` by angle difference), and `1/λ_r = v / (ω r)`.
#[derive(Debug, Clone, Copy)]
struct Operating {
    beta: f64,
    sin_beta: f64,
    cos_beta: f64,
    inv_lambda: f64,
}

/// What one residual evaluation leaves for the loads at the root.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Trial {
    sin: f64,
    cos: f64,
    /// `κ = σ' c_n / (4 F sin² φ)`.
    kappa: f64,
    /// `κ' cos φ = σ' c_t / (4 F sin φ)`.
    kappa_p_cos: f64,
    loss: f64,
    cl: f64,
    cd: f64,
}

/// Ning's residual at a fixed φ and pitch as a function of `1/λ_r = v / (ω r)`: `R = a − b / λ_r`
/// with `a = sin φ · m(κ, F)` (φ > 0; `sin φ (1 − κ)` for φ < 0) and `b = cos φ − κ' cos φ`, where
/// `κ`, `κ'`, `F` and the polar depend on φ and `β = θ + pitch` only. [`Affine::at`] performs the
/// operations of [`ning_residual_from_kappa`] in its order: the same value, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Affine {
    a: f64,
    b: f64,
}

impl Affine {
    /// The parts at `phi` of a trial evaluated there.
    #[inline(always)]
    fn of(phi: f64, t: &Trial) -> Self {
        Affine {
            a: if phi > 0.0 {
                t.sin * momentum_factor(t.kappa, t.loss)
            } else {
                t.sin * (1.0 - t.kappa)
            },
            b: t.cos - t.kappa_p_cos,
        }
    }

    /// `R` at `1/λ_r = inv_lambda`.
    #[inline(always)]
    fn at(self, inv_lambda: f64) -> f64 {
        self.a - self.b * inv_lambda
    }
}

/// An evaluated point of one element's residual that holds while the pitch does: its trial and
/// [`Affine`] parts, from which `R` at any `v`, `ω` follows in two operations.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AtPitch {
    trial: Trial,
    affine: Affine,
}

impl AtPitch {
    fn new(phi: f64, trial: Trial) -> Self {
        AtPitch {
            trial,
            affine: Affine::of(phi, &trial),
        }
    }
}

/// What the warm start keeps of one element at the pitch [`WarmStart`] holds: Ning's first
/// bracket ends and the previous root, evaluated at that pitch.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Fixed {
    /// The pitch these evaluations were made at (`f64::to_bits`).
    pitch: u64,
    ends: Option<[AtPitch; 2]>,
    /// The previous root's evaluation, and whether it is known to be this element's (false after
    /// a restore, until checked against a fresh evaluation).
    root: Option<(AtPitch, bool)>,
}

/// What a solution tells a later solve of a nearby element or operating point: its inflow angle
/// (rad) and the slope of its residual there (1/rad).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Hint {
    phi: f64,
    slope: f64,
}

impl Hint {
    /// A usable start inside Ning's first bracket `(ε, π/2)` with a finite, non-zero slope.
    fn usable(self) -> bool {
        self.phi > PHI_EPSILON
            && self.phi < FRAC_PI_2
            && self.slope.is_finite()
            && self.slope != 0.0
    }
}

/// The hints of the last three elements solved, hub to tip.
#[derive(Debug, Default, Clone, Copy)]
struct Hints {
    last: [Option<Hint>; 3],
}

impl Hints {
    fn push(&mut self, h: Option<Hint>) {
        self.last = [h, self.last[0], self.last[1]];
    }

    /// The next element's guess of φ and slope: φ extrapolated from the last three elements
    /// (quadratic; elements are equally spaced), two (linear) or one.
    fn extrapolated(&self) -> Option<Hint> {
        match self.last {
            [Some(a), Some(b), Some(c)] => Some(Hint {
                phi: 3.0 * a.phi - 3.0 * b.phi + c.phi,
                slope: a.slope,
            }),
            [Some(a), Some(b), None] => Some(Hint {
                phi: 2.0 * a.phi - b.phi,
                slope: a.slope,
            }),
            [last, _, _] => last,
        }
    }
}

/// The solution of a previous rotor evaluation, element by element (inflow angle and residual
/// slope where it lay in Ning's first bracket), to start the next evaluation from: in a
/// co-simulation each step evaluates an operating point close to the last one. See
/// [`Rotor::loads_warm`] for what it changes (the cost) and what it does not (the bracket, hence
/// which root).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WarmStart {
    hints: Vec<Option<Hint>>,
    /// The pitch (rad) of the last evaluation and the rotor the evaluations in `fixed` hold for.
    pitch: Option<f64>,
    params: Option<RotorParameters>,
    /// Per element, its evaluations at one pitch: from the second evaluation at the same pitch
    /// on (below rated, at fine pitch), the bracket ends and the start cost no evaluation.
    fixed: Vec<Fixed>,
}

impl WarmStart {
    /// An empty warm start: the next evaluation is a cold one.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forget the previous solution.
    pub fn clear(&mut self) {
        self.hints.clear();
        self.pitch = None;
        self.params = None;
        self.fixed.clear();
    }

    /// Whether a previous solution is held.
    pub fn is_empty(&self) -> bool {
        self.hints.is_empty()
    }

    /// Per element `Some((φ in rad, residual slope in 1/rad))`, hub to tip, or `None` where the
    /// element was not solved in Ning's first bracket (for serialization).
    pub fn to_values(&self) -> Vec<Option<(f64, f64)>> {
        self.hints
            .iter()
            .map(|h| h.map(|h| (h.phi, h.slope)))
            .collect()
    }

    /// The inverse of [`WarmStart::to_values`]. Any values are safe: an entry that is not a
    /// usable start (φ outside `(ε, π/2)`, a zero or non-finite slope) is ignored, and a list
    /// whose length is not the rotor's number of elements makes the next evaluation cold.
    pub fn from_values(values: &[Option<(f64, f64)>]) -> Self {
        Self {
            hints: values
                .iter()
                .map(|v| v.map(|(phi, slope)| Hint { phi, slope }))
                .collect(),
            pitch: None,
            params: None,
            fixed: Vec::new(),
        }
    }

    /// The pitch (rad) and, per element, the evaluation of the residual at the previous root
    /// at that pitch (`[sin φ, cos φ, κ, κ' cos φ, F, C_L, C_D]`), or `None` (for serialization:
    /// with [`WarmStart::with_roots`] a restored warm start continues bit for bit as the saved
    /// one).
    pub fn roots(&self) -> (Option<f64>, Vec<Option<[f64; 7]>>) {
        let bits = self.pitch.map(f64::to_bits);
        let roots = self
            .fixed
            .iter()
            .map(|f| {
                f.root.filter(|_| Some(f.pitch) == bits).map(|(r, _)| {
                    let t = r.trial;
                    [t.sin, t.cos, t.kappa, t.kappa_p_cos, t.loss, t.cl, t.cd]
                })
            })
            .collect();
        (self.pitch, roots)
    }

    /// This warm start with the evaluations of [`WarmStart::roots`]. Any values are safe: each
    /// is used only once a fresh evaluation at the same point agrees with it to 1e-12
    /// (otherwise the fresh one is), and a list whose length is not the number of hints is
    /// ignored.
    pub fn with_roots(mut self, pitch: Option<f64>, roots: &[Option<[f64; 7]>]) -> Self {
        if roots.len() != self.hints.len() || !pitch.is_some_and(f64::is_finite) {
            return self;
        }
        self.pitch = pitch;
        self.fixed = roots
            .iter()
            .zip(&self.hints)
            .map(|(r, h)| Fixed {
                pitch: pitch.map_or(0, f64::to_bits),
                ends: None,
                root: match (r, h) {
                    (Some(v), Some(h)) => {
                        let trial = Trial {
                            sin: v[0],
                            cos: v[1],
                            kappa: v[2],
                            kappa_p_cos: v[3],
                            loss: v[4],
                            cl: v[5],
                            cd: v[6],
                        };
                        Some((AtPitch::new(h.phi, trial), false))
                    }
                    _ => None,
                },
            })
            .collect();
        self
    }
}

impl Station {
    fn new(p: &RotorParameters, i: i32) -> Self {
        let r = p.element_radius(i);
        let b = f64::from(p.blades);
        let twist = p.twist(r);
        let (sin_twist, cos_twist) = libm::sincos(twist);
        let mut s = Station {
            r,
            dr: p.element_width(),
            chord: p.chord(r),
            twist,
            sin_twist,
            cos_twist,
            solidity: p.solidity(r),
            tip: if p.tip_loss {
                b * (p.radius - r) / (2.0 * r)
            } else {
                0.0
            },
            hub: if p.hub_loss && p.hub_radius > 0.0 {
                b * (r - p.hub_radius) / (2.0 * p.hub_radius)
            } else {
                0.0
            },
            ends: [BracketEnd {
                phi: 0.0,
                sin: 0.0,
                cos: 1.0,
                loss: 1.0,
            }; 5],
        };
        let mut ends = s.ends;
        for (end, phi) in ends.iter_mut().zip(BRACKET_ENDS) {
            let (sin, cos) = phi.sin_cos();
            *end = BracketEnd {
                phi,
                sin,
                cos,
                loss: s.loss(sin.abs()),
            };
        }
        s.ends = ends;
        s
    }

    /// The constants of this element at `inflow` (`v > 0`, `ω > 0`) given `(sin, cos)` of the
    /// pitch: `β = θ + pitch` with `sin β`, `cos β` by angle addition, and `1/λ_r`.
    fn operating(&self, inflow: &Inflow, (sp, cp): (f64, f64)) -> Operating {
        Operating {
            beta: self.twist + inflow.pitch,
            sin_beta: self.sin_twist * cp + self.cos_twist * sp,
            cos_beta: self.cos_twist * cp - self.sin_twist * sp,
            inv_lambda: inflow.v / (inflow.omega * self.r),
        }
    }

    /// Prandtl's `F = F_tip F_hub` at `|sin φ|`.
    #[inline(always)]
    fn loss(&self, abs_sin: f64) -> f64 {
        let factor = |f: f64| {
            if f > 0.0 && f < LOSS_EXPONENT_NEGLIGIBLE * abs_sin {
                prandtl_factor(f, abs_sin)
            } else {
                1.0
            }
        };
        factor(self.tip) * factor(self.hub)
    }

    /// Ning's residual at `phi` given its sine, cosine and loss factor (module docs).
    #[inline(always)]
    fn residual_at(
        &self,
        polar: &Polar,
        op: &Operating,
        phi: f64,
        (s, c): (f64, f64),
        loss: f64,
    ) -> (f64, Trial) {
        // sin α, cos α of α = φ − β by angle difference, only where the flat plate needs them.
        let (cl, cd) = polar.coefficients_with(phi - op.beta, || {
            (
                s * op.cos_beta - c * op.sin_beta,
                c * op.cos_beta + s * op.sin_beta,
            )
        });
        let cn = normal_coefficient(cl, cd, (s, c));
        let ct = tangential_coefficient(cl, cd, (s, c));
        // One division: σ' / (4 F sin² φ) gives both κ and κ' cos φ.
        let u = self.solidity / (4.0 * loss * s * s);
        let kappa = u * cn;
        let kappa_p_cos = u * ct * s;
        let f = ning_residual_from_kappa(phi, (s, c), kappa, kappa_p_cos, loss, op.inv_lambda);
        (
            f,
            Trial {
                sin: s,
                cos: c,
                kappa,
                kappa_p_cos,
                loss,
                cl,
                cd,
            },
        )
    }

    /// Ning's residual at any `phi`; its sine and cosine from `anchor` (the last point whose
    /// trigonometry was computed directly) when it is near ([`sincos_near`]), directly
    /// otherwise, which then becomes the anchor.
    #[inline(always)]
    fn residual(
        &self,
        polar: &Polar,
        op: &Operating,
        phi: f64,
        anchor: &Cell<Option<(f64, f64, f64)>>,
    ) -> (f64, Trial) {
        let sc = match anchor.get().and_then(|a| sincos_near(phi, a)) {
            Some(sc) => sc,
            None => {
                let (s, c) = libm::sincos(phi);
                anchor.set(Some((phi, s, c)));
                (s, c)
            }
        };
        let loss = self.loss(sc.0.abs());
        self.residual_at(polar, op, phi, sc, loss)
    }

    /// [`Station::residual`] that also returns `exp(−f / |sin φ|)` of the tip and hub factors
    /// where they enter (0 where they do not), for [`Station::residual_beside`]. The same
    /// operations as [`Station::residual`], so the same values.
    #[inline(always)]
    fn residual_with_exponentials(
        &self,
        polar: &Polar,
        op: &Operating,
        phi: f64,
        anchor: &Cell<Option<(f64, f64, f64)>>,
    ) -> (f64, Trial, [f64; 2]) {
        let sc = match anchor.get().and_then(|a| sincos_near(phi, a)) {
            Some(sc) => sc,
            None => {
                let (s, c) = libm::sincos(phi);
                anchor.set(Some((phi, s, c)));
                (s, c)
            }
        };
        let abs_sin = sc.0.abs();
        let mut ys = [0.0; 2];
        let mut loss = [1.0; 2];
        for (k, f) in [self.tip, self.hub].into_iter().enumerate() {
            if f > 0.0 && f < LOSS_EXPONENT_NEGLIGIBLE * abs_sin {
                ys[k] = (-f / abs_sin).exp();
                loss[k] = prandtl_from_exponential(ys[k]);
            }
        }
        let (fx, t) = self.residual_at(polar, op, phi, sc, loss[0] * loss[1]);
        (fx, t, ys)
    }

    /// Ning's residual at `phi` next to a point `phi0` evaluated just before (its trial `t0`
    /// and exponentials `ys0` from [`Station::residual_with_exponentials`]), for the second
    /// point of the warm pair: with `δ = φ − φ₀`, `|δ| ≤ 2⁻¹⁶`, `sin φ`, `cos φ` by angle
    /// addition with `sin δ = δ − δ³/6`, `1 − cos δ = δ²/2` (remainders `δ⁵/120`, `δ⁴/24`, below
    /// 2e-21), and each `exp(−f/|sin φ|) = exp(−f/|sin φ₀|) · exp(τ)`, `τ = f (|sin φ| − |sin φ₀|)
    /// / (|sin φ| |sin φ₀|)`, with `exp τ = 1 + τ + τ²/2 + τ³/6` where `|τ| ≤ 2⁻¹⁶` (remainder
    /// below 2.2e-21 relative), the library `exp` otherwise. The same quantity as
    /// [`Station::residual`] to rounding, without its `exp` and angle-addition series.
    /// `None` when `|δ| > 2⁻¹⁶`.
    #[inline(always)]
    fn residual_beside(
        &self,
        polar: &Polar,
        op: &Operating,
        phi: f64,
        (phi0, t0, ys0): (f64, &Trial, [f64; 2]),
    ) -> Option<(f64, Trial)> {
        let d = phi - phi0;
        if d.abs() > PAIR_SERIES_MAX {
            return None;
        }
        let sin_d = d * (1.0 - d * d * (1.0 / 6.0));
        let one_minus_cos_d = 0.5 * d * d;
        let s = t0.sin - t0.sin * one_minus_cos_d + t0.cos * sin_d;
        let c = t0.cos - t0.cos * one_minus_cos_d - t0.sin * sin_d;
        let (abs_sin, abs_sin0) = (s.abs(), t0.sin.abs());
        let mut loss = [1.0; 2];
        for (k, f) in [self.tip, self.hub].into_iter().enumerate() {
            if f > 0.0 && f < LOSS_EXPONENT_NEGLIGIBLE * abs_sin {
                let tau = f * (abs_sin - abs_sin0) / (abs_sin * abs_sin0);
                let y = if ys0[k] > 0.0 && tau.abs() <= PAIR_SERIES_MAX {
                    ys0[k] * (1.0 + tau * (1.0 + tau * 0.5 * (1.0 + tau * (1.0 / 3.0))))
                } else {
                    (-f / abs_sin).exp()
                };
                loss[k] = prandtl_from_exponential(y);
            }
        }
        Some(self.residual_at(polar, op, phi, (s, c), loss[0] * loss[1]))
    }

    /// Loads at inflow angle `phi` with sine and cosine `(s, c)`, induction `a`, `a'` and
    /// coefficients `cl`, `cd`.
    #[allow(clippy::too_many_arguments)]
    fn loads(
        &self,
        rho: f64,
        blades: f64,
        inflow: &Inflow,
        (phi, s, c): (f64, f64, f64),
        alpha: f64,
        (a, a_prime): (f64, f64),
        (cl, cd): (f64, f64),
    ) -> ElementSolution {
        let v_axial = inflow.v * (1.0 - a);
        let v_tan = inflow.omega * self.r * (1.0 + a_prime);
        // CCBlade's guard: where one factor is far off (near φ = 0 or π/2), W from the other.
        let w2 = if a.abs() > 10.0 {
            (v_tan / c).powi(2)
        } else if a_prime.abs() > 10.0 {
            (v_axial / s).powi(2)
        } else {
            v_axial * v_axial + v_tan * v_tan
        };
        let dynamic = blades * 0.5 * rho * w2 * self.chord;
        ElementSolution {
            r: self.r,
            dr: self.dr,
            phi,
            alpha,
            a,
            a_prime,
            w2,
            cl,
            cd,
            torque: dynamic * tangential_coefficient(cl, cd, (s, c)) * self.r * self.dr,
            thrust: dynamic * normal_coefficient(cl, cd, (s, c)) * self.dr,
            iterations: 0,
            converged: true,
        }
    }

    /// The element without induction: `φ = atan2(v, ω r)`.
    fn free_stream(&self, p: &RotorParameters, inflow: &Inflow) -> ElementSolution {
        let phi = inflow.v.atan2(inflow.omega * self.r);
        let (s, c) = phi.sin_cos();
        let alpha = phi - self.twist - inflow.pitch;
        let coefficients = p.polar.coefficients(alpha);
        self.loads(
            p.rho,
            f64::from(p.blades),
            inflow,
            (phi, s, c),
            alpha,
            (0.0, 0.0),
            coefficients,
        )
    }

    /// The loads at a trial point of the residual (its φ and what the evaluation left).
    fn loads_at_trial(
        &self,
        p: &RotorParameters,
        op: &Operating,
        inflow: &Inflow,
        phi: f64,
        t: &Trial,
    ) -> ElementSolution {
        let a = if phi > 0.0 {
            axial_induction_momentum(t.kappa, t.loss)
        } else {
            axial_induction_propeller_brake(t.kappa)
        };
        let kappa_p = t.kappa_p_cos / t.cos;
        let a_prime = kappa_p / (1.0 - kappa_p);
        self.loads(
            p.rho,
            f64::from(p.blades),
            inflow,
            (phi, t.sin, t.cos),
            phi - op.beta,
            (a, a_prime),
            (t.cl, t.cd),
        )
    }

    /// The element's loads at a given inflow angle `phi` (rad), with the induction, polar and
    /// loss that Ning's residual takes there (whether or not `phi` is its root).
    fn loads_at_phi(&self, p: &RotorParameters, inflow: &Inflow, phi: f64) -> ElementSolution {
        let op = self.operating(inflow, libm::sincos(inflow.pitch));
        let (s, c) = libm::sincos(phi);
        let (_, t) = self.residual_at(&p.polar, &op, phi, (s, c), self.loss(s.abs()));
        self.loads_at_trial(p, &op, inflow, phi, &t)
    }

    /// The solution at the root estimate `root`, with the other end `other` of its final
    /// bracket (for the residual slope the next solve starts with), the evaluations taken and
    /// whether the stopping rule was met.
    fn finish(
        &self,
        p: &RotorParameters,
        op: &Operating,
        inflow: &Inflow,
        root: &Point<Trial>,
        other: (f64, f64),
        (evaluations, converged): (u32, bool),
    ) -> (ElementSolution, Option<Hint>) {
        let mut e = self.loads_at_trial(p, op, inflow, root.x, &root.data);
        e.iterations = evaluations;
        e.converged = converged;
        let slope = (root.fx - other.1) / (root.x - other.0);
        let hint = Some(Hint { phi: root.x, slope }).filter(|h| h.usable());
        (e, hint)
    }

    /// Solve the element at `inflow` (module docs: Ning's bracket, Brent's method). Inside
    /// Ning's first bracket the search starts from `warm` (this element's solution at the
    /// previous evaluation) when usable, else from `hints` (extrapolated from the neighbouring
    /// elements). Returns the hint for the next element and the next evaluation.
    fn solve<const KEEP: bool>(
        &self,
        p: &RotorParameters,
        op: &Operating,
        inflow: &Inflow,
        hints: &Hints,
        warm: Option<Hint>,
        fixed: Option<&mut Fixed>,
    ) -> (ElementSolution, Option<Hint>) {
        if !(p.induction && inflow.v > 0.0 && inflow.omega > 0.0) {
            return (self.free_stream(p, inflow), None);
        }
        // Compiled twice: without the kept evaluations (the pitch moved) as if they did not exist.
        let mut fixed = if KEEP { fixed } else { None };
        let polar = &p.polar;
        let anchor = Cell::new(None);
        let eval = |phi: f64| self.residual(polar, op, phi, &anchor);
        let point = |phi: f64| {
            let (fx, data) = eval(phi);
            Point { x: phi, fx, data }
        };
        let end = |k: usize| {
            let e = &self.ends[k];
            let (fx, data) = self.residual_at(polar, op, e.phi, (e.sin, e.cos), e.loss);
            Point { x: e.phi, fx, data }
        };
        let cap = u32::try_from(p.bem_max_iterations).unwrap_or(1).max(1);
        // The bracket ends at this pitch, from the warm start's evaluations when it holds them.
        let at = |x: f64, e: &AtPitch| Point {
            x,
            fx: e.affine.at(op.inv_lambda),
            data: e.trial,
        };
        let mut evaluations = 0;
        let (lo, hi) = match fixed.as_deref().and_then(|f| f.ends) {
            Some([l, h]) => (at(self.ends[0].phi, &l), at(self.ends[1].phi, &h)),
            None => {
                evaluations += 2;
                let (lo, hi) = (end(0), end(1));
                if let Some(f) = fixed.as_deref_mut() {
                    f.ends = Some([AtPitch::new(lo.x, lo.data), AtPitch::new(hi.x, hi.data)]);
                }
                (lo, hi)
            }
        };
        let tol = Tolerance {
            xtol: p.bem_tolerance,
            rtol: PHI_RTOL,
        };
        let (x0, x1) = if lo.fx * hi.fx <= 0.0 {
            // The momentum/empirical region [ε, π/2]. Any sign change inside it is a root of
            // Ning's first bracket: narrow it with a start (the warm start or the neighbours'
            // solution) and a Newton step from it before Brent's method. Each point evaluated
            // replaces the bracket end of its sign, so the bracket stays inside [ε, π/2].
            let mut bracket = (lo, hi);
            let narrow = |(x0, x1): &mut (Point<Trial>, Point<Trial>), g: Point<Trial>| {
                if (g.fx < 0.0) == (x0.fx < 0.0) {
                    *x0 = g;
                } else {
                    *x1 = g;
                }
            };
            let inside = |x: f64, (x0, x1): &(Point<Trial>, Point<Trial>)| {
                x > x0.x.min(x1.x) && x < x0.x.max(x1.x)
            };
            let mut warm_used = false;
            if let (Some(w), true) = (warm.filter(|w| w.usable()), lo.fx * hi.fx < 0.0) {
                if evaluations + 2 <= cap {
                    // At the previous root: from the warm start's evaluation there while the
                    // pitch is the same (a restored one once a fresh evaluation confirms it).
                    let root = fixed.as_deref_mut().and_then(|f| f.root.as_mut());
                    let g = match root {
                        Some((r, true)) => at(w.phi, r),
                        Some((r, checked)) => {
                            let fresh = point(w.phi);
                            evaluations += 1;
                            if agrees(&fresh.data, &r.trial) {
                                *checked = true;
                                anchor.set(None);
                                at(w.phi, r)
                            } else {
                                fresh
                            }
                        }
                        None => {
                            evaluations += 1;
                            point(w.phi)
                        }
                    };
                    let step = -g.fx / w.slope;
                    // Only a step of a co-simulation: a longer Newton step means the operating
                    // point jumped, where the previous root says little and could lead to
                    // another root than a cold solve picks (several roots in one bracket occur
                    // at the hub element with hub loss); then the cold path below is taken, with
                    // this evaluation counted and not used.
                    if g.fx == 0.0 || step.abs() <= WARM_STEP_MAX {
                        warm_used = true;
                        narrow(&mut bracket, g);
                    }
                    if warm_used && g.fx != 0.0 {
                        // The Newton estimate is usually within bem_tolerance of the root; a
                        // pair of points ±0.45 bem_tolerance about it then brackets the root
                        // within Brent's stopping rule. The far one first (beyond the estimate,
                        // seen from the last point): when the estimate fell short, it is the
                        // one that narrows. A pair that misses gives a secant estimate from the
                        // points at hand, for up to WARM_ROUNDS pairs in all; every point lies
                        // inside the bracket, which each one narrows.
                        let d = WARM_PAIR_FRACTION * p.bem_tolerance;
                        let mut from = g;
                        let mut estimate = w.phi + step;
                        let mut toward = step;
                        for _ in 0..WARM_ROUNDS {
                            let far = estimate + d.copysign(toward);
                            if !(inside(far, &bracket) && evaluations < cap) {
                                break;
                            }
                            let (fx, data, ys) =
                                self.residual_with_exponentials(polar, op, far, &anchor);
                            let pf = Point { x: far, fx, data };
                            narrow(&mut bracket, pf);
                            evaluations += 1;
                            if (pf.fx < 0.0) == (from.fx < 0.0) {
                                // Short: the root lies beyond `far`; the secant through the
                                // last point and `far` extrapolates to it.
                                estimate = far - pf.fx * (far - from.x) / (pf.fx - from.fx);
                                toward = estimate - far;
                                from = pf;
                                continue;
                            }
                            let near = estimate - d.copysign(toward);
                            if !(inside(near, &bracket) && evaluations < cap) {
                                break;
                            }
                            let pn =
                                match self.residual_beside(polar, op, near, (far, &pf.data, ys)) {
                                    Some((fx, data)) => Point { x: near, fx, data },
                                    None => point(near),
                                };
                            evaluations += 1;
                            narrow(&mut bracket, pn);
                            if (pn.fx < 0.0) == (from.fx < 0.0) {
                                // [near, far] brackets the root and is 0.9 bem_tolerance
                                // wide: Brent's method would stop here at once and return
                                // the end with the smaller |R|; so does this.
                                let (r, o) = if pn.fx.abs() < pf.fx.abs() {
                                    (pn, pf)
                                } else {
                                    (pf, pn)
                                };
                                let out = self.finish(
                                    p,
                                    op,
                                    inflow,
                                    &r,
                                    (o.x, o.fx),
                                    (evaluations, true),
                                );
                                keep_root(fixed, &out.1, &r);
                                return out;
                            }
                            // Past: the root lies between the last point and `near`; the
                            // secant between them interpolates it.
                            estimate = near - pn.fx * (near - from.x) / (pn.fx - from.fx);
                            toward = estimate - near;
                            from = pn;
                        }
                    }
                }
            }
            // The neighbours' extrapolation only where it is used (not after a warm start).
            let cold_hint = (!warm_used)
                .then(|| hints.extrapolated())
                .flatten()
                .filter(|h| h.phi > PHI_EPSILON && h.phi < FRAC_PI_2);
            if let (false, Some(h), true) = (warm_used, cold_hint, lo.fx * hi.fx < 0.0) {
                if evaluations + 2 <= cap {
                    let g = point(h.phi);
                    narrow(&mut bracket, g);
                    evaluations += 1;
                    if g.fx != 0.0 {
                        // A Newton step with the neighbour's slope, lengthened a little so that
                        // it usually lands just past the root: the bracket is then a few per
                        // cent of the step wide and Brent's method needs about two more
                        // evaluations.
                        let step = -g.fx / h.slope;
                        let next = h.phi
                            + step * (1.0 + NEWTON_OVERSHOOT)
                            + (2.0 * p.bem_tolerance).copysign(step);
                        if inside(next, &bracket) {
                            narrow(&mut bracket, point(next));
                            evaluations += 1;
                        }
                    }
                }
            }
            bracket
        } else {
            evaluations += 2;
            let brake_lo = end(2);
            let brake_hi = end(3);
            if brake_lo.fx < 0.0 && brake_hi.fx > 0.0 {
                (brake_lo, brake_hi)
            } else {
                evaluations += 1;
                (hi, end(4))
            }
        };
        match brent_with(eval, x0, x1, tol, cap.saturating_sub(evaluations)) {
            Ok(root) => {
                let r = Point {
                    x: root.x,
                    fx: root.fx,
                    data: root.data,
                };
                let out = self.finish(
                    p,
                    op,
                    inflow,
                    &r,
                    root.other,
                    (
                        evaluations + root.evaluations,
                        root.converged && evaluations <= cap,
                    ),
                );
                keep_root(fixed, &out.1, &r);
                out
            }
            Err(_) => {
                // No bracket holds a sign change: no BEM solution exists at this element.
                let mut e = self.free_stream(p, inflow);
                e.iterations = evaluations;
                e.converged = false;
                (e, None)
            }
        }
    }
}

/// Keep the root's evaluation in the warm start when its hint is kept (the next solve starts
/// there), forget it otherwise.
fn keep_root(fixed: Option<&mut Fixed>, hint: &Option<Hint>, root: &Point<Trial>) {
    if let Some(f) = fixed {
        f.root = hint.map(|_| (AtPitch::new(root.x, root.data), true));
    }
}

/// Whether two evaluations at the same point agree to 1e-12 relative in every quantity (a
/// restored warm start's against a fresh one: they differ by rounding only).
fn agrees(a: &Trial, b: &Trial) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1e-300);
    close(a.sin, b.sin)
        && close(a.cos, b.cos)
        && close(a.kappa, b.kappa)
        && close(a.kappa_p_cos, b.kappa_p_cos)
        && close(a.loss, b.loss)
        && close(a.cl, b.cl)
        && close(a.cd, b.cd)
}

/// Tangential force coefficient `c_t = C_L sin φ − C_D cos φ` (drives the rotor).
fn tangential_coefficient(cl: f64, cd: f64, (s, c): (f64, f64)) -> f64 {
    cl * s - cd * c
}

/// Normal force coefficient `c_n = C_L cos φ + C_D sin φ` (along the shaft).
fn normal_coefficient(cl: f64, cd: f64, (s, c): (f64, f64)) -> f64 {
    cl * c + cd * s
}

impl RotorParameters {
    /// Check every parameter on its own and against the others.
    pub fn validate(&self) -> Result<(), ValueError> {
        check(self.radius > 0.0, "radius", self.radius, "must be > 0 m")?;
        check(
            self.hub_radius >= 0.0,
            "hub_radius",
            self.hub_radius,
            "must be >= 0 m",
        )?;
        check(
            self.hub_radius < self.radius,
            "hub_radius",
            self.hub_radius,
            format!("must be < radius = {} m", self.radius),
        )?;
        check(
            self.blades >= 1,
            "B",
            f64::from(self.blades),
            "must be >= 1",
        )?;
        check(self.rho > 0.0, "rho", self.rho, "must be > 0 kg/m3")?;
        check(
            (1..=100_000).contains(&self.n_elements),
            "n_elements",
            f64::from(self.n_elements),
            "must be in 1..=100000",
        )?;
        check(
            self.chord_root > 0.0,
            "chord_root",
            self.chord_root,
            "must be > 0 m",
        )?;
        check(
            self.chord_tip > 0.0,
            "chord_tip",
            self.chord_tip,
            "must be > 0 m",
        )?;
        check(
            self.chord_scale > 0.0,
            "chord_scale",
            self.chord_scale,
            "must be > 0",
        )?;
        check(
            self.tsr_design > 0.0,
            "tsr_design",
            self.tsr_design,
            "must be > 0",
        )?;
        let p = &self.polar;
        check(p.cd0 >= 0.0, "cd0", p.cd0, "must be >= 0")?;
        check(p.k_drag >= 0.0, "k_drag", p.k_drag, "must be >= 0 1/rad2")?;
        check(
            p.alpha_stall > 0.0 && p.alpha_stall <= PI / 4.0,
            "alpha_stall",
            p.alpha_stall,
            "must be in (0, pi/4] rad",
        )?;
        check(
            self.alpha_design.abs() < p.alpha_stall,
            "alpha_design",
            self.alpha_design,
            format!(
                "must be below the stall angle alpha_stall = {} rad in magnitude",
                p.alpha_stall
            ),
        )?;
        check(
            self.bem_tolerance > 0.0,
            "bem_tolerance",
            self.bem_tolerance,
            "must be > 0 rad",
        )?;
        check(
            self.bem_max_iterations >= 1,
            "bem_max_iterations",
            f64::from(self.bem_max_iterations),
            "must be >= 1",
        )
    }

    /// Chord `c(r)` in m (linear taper times `chord_scale`).
    pub fn chord(&self, r: f64) -> f64 {
        let x = (r - self.hub_radius) / (self.radius - self.hub_radius);
        self.chord_scale * (self.chord_root + (self.chord_tip - self.chord_root) * x)
    }

    /// Twist `θ(r)` in rad: Schmitz's optimal inflow angle at `λ_d` minus `α_d`.
    pub fn twist(&self, r: f64) -> f64 {
        2.0 / 3.0 * (self.radius / (self.tsr_design * r)).atan() - self.alpha_design
    }

    /// Local solidity `B c(r) / (2π r)`.
    pub fn solidity(&self, r: f64) -> f64 {
        f64::from(self.blades) * self.chord(r) / (2.0 * PI * r)
    }

    /// Element width `dr` in m.
    pub fn element_width(&self) -> f64 {
        (self.radius - self.hub_radius) / f64::from(self.n_elements)
    }

    /// Midpoint radius of element `i` (0-based) in m.
    pub fn element_radius(&self, i: i32) -> f64 {
        self.hub_radius + (f64::from(i) + 0.5) * self.element_width()
    }

    /// Solve element `i` at `inflow`. The parameters and the inflow must be valid.
    /// On its own, without the neighbour's hint that [`Rotor`] uses: the same solution to
    /// within `bem_tolerance` in φ.
    pub fn solve_element(&self, i: i32, inflow: &Inflow) -> ElementSolution {
        let s = Station::new(self, i);
        let op = s.operating(inflow, libm::sincos(inflow.pitch));
        s.solve::<false>(self, &op, inflow, &Hints::default(), None, None)
            .0
    }

    /// Every element's solution at `inflow`.
    pub fn elements(&self, inflow: &Inflow) -> Result<Vec<ElementSolution>, ValueError> {
        Rotor::new(*self)?.elements(inflow)
    }

    /// Integrated loads at `inflow`; `Err` names an invalid parameter or input. Builds a
    /// [`Rotor`] each call; keep one to evaluate many operating points.
    pub fn loads(&self, inflow: &Inflow) -> Result<RotorLoads, ValueError> {
        Rotor::new(*self)?.loads(inflow)
    }
}

/// A rotor ready to evaluate: validated parameters and the span elements' geometry
/// (radius, chord, twist, solidity, loss exponents) computed once.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotor {
    params: RotorParameters,
    stations: Vec<Station>,
}

impl Rotor {
    /// Validate `params` and lay out the span elements.
    pub fn new(params: RotorParameters) -> Result<Self, ValueError> {
        params.validate()?;
        Ok(Self {
            stations: (0..params.n_elements)
                .map(|i| Station::new(&params, i))
                .collect(),
            params,
        })
    }

    /// The parameters.
    pub fn parameters(&self) -> &RotorParameters {
        &self.params
    }

    /// Every element's solution at `inflow`; `Err` names an invalid input.
    pub fn elements(&self, inflow: &Inflow) -> Result<Vec<ElementSolution>, ValueError> {
        let mut out = Vec::with_capacity(self.stations.len());
        self.solve_span(inflow, None, |e| out.push(*e))?;
        Ok(out)
    }

    /// [`Rotor::elements`] started from `warm` (see [`Rotor::loads_warm`]), which is then
    /// updated with this solution.
    pub fn elements_warm(
        &self,
        inflow: &Inflow,
        warm: &mut WarmStart,
    ) -> Result<Vec<ElementSolution>, ValueError> {
        let mut out = Vec::with_capacity(self.stations.len());
        self.solve_span(inflow, Some(warm), |e| out.push(*e))?;
        Ok(out)
    }

    /// Element `i`'s loads at a given inflow angle `phi` (rad), with the induction, polar and
    /// loss factor that Ning's residual takes there, whether or not `phi` is its root: how an
    /// error in φ moves the loads. `None` for an `i` outside the span.
    pub fn element_at_phi(&self, i: usize, inflow: &Inflow, phi: f64) -> Option<ElementSolution> {
        Some(
            self.stations
                .get(i)?
                .loads_at_phi(&self.params, inflow, phi),
        )
    }

    /// Integrated loads at `inflow`; `Err` names an invalid input. A cold evaluation: a pure
    /// function of the parameters and `inflow`.
    pub fn loads(&self, inflow: &Inflow) -> Result<RotorLoads, ValueError> {
        self.integrate(inflow, None)
    }

    /// Integrated loads at `inflow`, each element started from its solution in `warm` (a
    /// previous evaluation, usually the last co-simulation step's), and `warm` updated with
    /// this one.
    ///
    /// What it changes: inside Ning's first bracket `[ε, π/2]` the first point evaluated is
    /// the previous φ, then a pair `±0.45 bem_tolerance` about the Newton estimate from it with
    /// the previous residual slope; when the operating point moved little the pair brackets the
    /// root within the tolerance and the element costs 5 residual evaluations (2 of them the
    /// bracket ends, which are cheap); a pair that misses gives a secant estimate from the points
    /// at hand for the next pair (up to 3 pairs), then Brent's method goes on from the narrowed
    /// bracket. A Newton step longer than 0.01 rad (the operating point jumped) is not taken:
    /// that element is solved cold, one evaluation dearer. While the pitch is held (from the
    /// second evaluation at the same pitch on), the bracket ends and the previous root are not
    /// evaluated again: at a fixed φ and pitch the residual is `a − b v / (ω r)` with `a`, `b`
    /// kept from the previous evaluation, which gives the same value bit for bit, so the element
    /// costs 2 evaluations.
    /// What it does not change: the bracket ends are evaluated and Ning's rule picks the
    /// bracket exactly as in a cold evaluation, and every point only replaces the end of its
    /// sign, so the result is within `bem_tolerance` of a root in the bracket Ning's rule picks
    /// (where that bracket holds one root, the root a cold evaluation and CCBlade find; where it
    /// holds several, seen at the hub element with `hub_loss`, the one continuous with the
    /// previous solution). Where the root is the same, a cold and a warm evaluation of the same
    /// inputs differ in φ by less than `bem_tolerance` and in the loads by at most
    /// `Σ |∂Q_i/∂φ| · bem_tolerance` (see `bem_tolerance`, `docs/rotor.md`).
    pub fn loads_warm(
        &self,
        inflow: &Inflow,
        warm: &mut WarmStart,
    ) -> Result<RotorLoads, ValueError> {
        self.integrate(inflow, Some(warm))
    }

    fn integrate(
        &self,
        inflow: &Inflow,
        warm: Option<&mut WarmStart>,
    ) -> Result<RotorLoads, ValueError> {
        let mut out = RotorLoads {
            torque: 0.0,
            power: 0.0,
            thrust: 0.0,
            tsr: if inflow.v > 0.0 {
                inflow.omega * self.params.radius / inflow.v
            } else {
                0.0
            },
            converged: true,
            iterations_max: 0,
            iterations_total: 0,
        };
        self.solve_span(inflow, warm, |e| {
            out.torque += e.torque;
            out.thrust += e.thrust;
            out.converged &= e.converged;
            out.iterations_max = out.iterations_max.max(e.iterations);
            out.iterations_total += e.iterations;
        })?;
        out.power = out.torque * inflow.omega;
        Ok(out)
    }

    /// Solve the elements hub to tip, each with the neighbours' hint and its warm start.
    fn solve_span(
        &self,
        inflow: &Inflow,
        mut warm: Option<&mut WarmStart>,
        mut each: impl FnMut(&ElementSolution),
    ) -> Result<(), ValueError> {
        inflow.validate()?;
        let n = self.stations.len();
        if let Some(w) = warm.as_deref_mut() {
            if w.hints.len() != n {
                w.hints = vec![None; n];
            }
            // Evaluations hold for one rotor (a restored warm start names none: its evaluations
            // are checked before use) and are kept from the second evaluation at a pitch on.
            if w.fixed.len() != n || w.params.is_some_and(|q| q != self.params) {
                w.fixed = vec![Fixed::default(); n];
            }
            w.params = Some(self.params);
        }
        let bits = inflow.pitch.to_bits();
        // Whether the pitch is the previous evaluation's (the warm start then records this one).
        let keep = warm
            .as_deref_mut()
            .is_some_and(|w| w.pitch.replace(inflow.pitch).map(f64::to_bits) == Some(bits));
        let pitch_trig = libm::sincos(inflow.pitch);
        let mut hints = Hints::default();
        for (i, s) in self.stations.iter().enumerate() {
            let op = if inflow.v > 0.0 && inflow.omega > 0.0 {
                s.operating(inflow, pitch_trig)
            } else {
                Operating {
                    beta: s.twist + inflow.pitch,
                    sin_beta: 0.0,
                    cos_beta: 1.0,
                    inv_lambda: 0.0,
                }
            };
            let (e, next) = match warm.as_deref_mut() {
                Some(w) if keep => {
                    let f = &mut w.fixed[i];
                    if f.pitch != bits {
                        *f = Fixed {
                            pitch: bits,
                            ..Fixed::default()
                        };
                    }
                    let (e, next) =
                        s.solve::<true>(&self.params, &op, inflow, &hints, w.hints[i], Some(f));
                    w.hints[i] = next;
                    (e, next)
                }
                Some(w) => {
                    let (e, next) =
                        s.solve::<false>(&self.params, &op, inflow, &hints, w.hints[i], None);
                    w.hints[i] = next;
                    (e, next)
                }
                None => s.solve::<false>(&self.params, &op, inflow, &hints, None, None),
            };
            hints.push(next);
            each(&e);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_trigonometry_is_as_exact_as_the_library() {
        for k in 0..=4000 {
            let phi0 = -1.0 + 4.0 * f64::from(k) / 4000.0;
            let (s0, c0) = libm::sincos(phi0);
            for j in -20..=20 {
                let phi = phi0 + 0.999 * TRIG_SERIES_MAX * f64::from(j) / 20.0;
                let (s, c) = sincos_near(phi, (phi0, s0, c0)).unwrap();
                let (se, ce) = libm::sincos(phi);
                assert!(
                    (s - se).abs() <= 3.0 * f64::EPSILON,
                    "{phi0} + {j}: {s} vs {se}"
                );
                assert!(
                    (c - ce).abs() <= 3.0 * f64::EPSILON,
                    "{phi0} + {j}: {c} vs {ce}"
                );
            }
        }
        assert!(sincos_near(0.5 + 1.01 * TRIG_SERIES_MAX, (0.5, 0.0, 1.0)).is_none());
    }

    /// The warm pair's second point (`Station::residual_beside`: short series from the first
    /// point) against the same residual with the library's `sincos` and `exp` (`Station::loss`),
    /// over the span with tip and hub loss, φ across Ning's first bracket and `δ` up to 2⁻¹⁶.
    #[test]
    fn pair_series_residual_is_the_library_residual_to_rounding() {
        let p = RotorParameters {
            hub_loss: true,
            n_elements: 20,
            ..Default::default()
        };
        let polar = p.polar;
        let inflow = Inflow {
            v: 11.5,
            omega: 1.95,
            pitch: 0.05,
        };
        let mut compared_loss = 0;
        for i in 0..p.n_elements {
            let st = Station::new(&p, i);
            let op = st.operating(&inflow, libm::sincos(inflow.pitch));
            for k in 1..200 {
                let phi0 = 0.005 + 1.5 * f64::from(k) / 200.0;
                let anchor = Cell::new(None);
                let (_, t0, ys0) = st.residual_with_exponentials(&polar, &op, phi0, &anchor);
                for d in [-1.0, -0.3, -9e-7 * 65536.0, 0.02, 0.6, 1.0] {
                    let phi = phi0 + d * PAIR_SERIES_MAX;
                    let (f, t) = st
                        .residual_beside(&polar, &op, phi, (phi0, &t0, ys0))
                        .expect("within the series' range");
                    let (se, ce) = libm::sincos(phi);
                    let loss = st.loss(se.abs());
                    let (fe, _) = st.residual_at(&polar, &op, phi, (se, ce), loss);
                    let at = format!("element {i}, φ₀ = {phi0}, δ = {}", phi - phi0);
                    assert!((t.sin - se).abs() <= 2.0 * f64::EPSILON, "sin at {at}");
                    assert!((t.cos - ce).abs() <= 2.0 * f64::EPSILON, "cos at {at}");
                    // Rounding of y = exp(−f/|sin φ|) (a few ulp, either way) moves
                    // F = (2/π) acos(y) by (2/π) y / √(1 − y²) per unit of relative error.
                    let conditioning: f64 = ys0
                        .iter()
                        .map(|&y| 2.0 / PI * y / (1.0 - y * y).sqrt())
                        .sum();
                    assert!(
                        (t.loss - loss).abs() <= 8.0 * f64::EPSILON * (loss + conditioning),
                        "F at {at}: {} vs {loss}",
                        t.loss
                    );
                    assert!(
                        (f - fe).abs() <= 1e-12 * (1.0 + fe.abs()),
                        "residual at {at}: {f} vs {fe}"
                    );
                    compared_loss += usize::from(loss < 1.0 - 1e-9);
                }
            }
        }
        // The loss factors were really exercised (tip and hub elements, F < 1).
        assert!(compared_loss > 1000, "{compared_loss}");
        let st = Station::new(&p, 0);
        let op = st.operating(&inflow, (0.0, 1.0));
        let (_, t0, ys0) = st.residual_with_exponentials(&polar, &op, 0.5, &Cell::new(None));
        assert!(st
            .residual_beside(&polar, &op, 0.5 + 1.01 * PAIR_SERIES_MAX, (0.5, &t0, ys0))
            .is_none());
    }
}
