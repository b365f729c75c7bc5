//! Blade-element (optionally blade-element-momentum) aerodynamic torque of a three-blade rotor.
//!
//! # Equations
//! Each blade is cut into `n_elements` span elements of equal width `dr` between the hub radius
//! and the tip; element `i` sits at its midpoint `r_i` (midpoint rule). With the axial and
//! tangential flow at the element
//!
//! ```text
//! v_axial = v (1 − a),    v_tan = ω r (1 + a'),    φ = atan2(v_axial, v_tan),
//! W² = v_axial² (1 + cot² φ) = v_axial² + v_tan²,   α = φ − θ(r) − pitch,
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
//! and `Q1 = Σ dQ`, `thrust = Σ dT`, `P_aero = Q1 ω`, `tsr = ω R / v`. `W²` is evaluated as the
//! sum of squares so that it stays finite when `v_axial = 0`.
//!
//! Without induction `a = a' = 0`. With induction, `a` and `a'` come from the classical BEM
//! fixed-point iteration per element (Hansen, *Aerodynamics of Wind Turbines*, ch. 6) with
//! Prandtl's tip loss `F = (2/π) acos(exp(−B (R − r) / (2 r |sin φ|)))`, Spera's high-induction
//! correction of the axial momentum balance above `a_c = 0.2`, and under-relaxation
//! [`RELAXATION`]. It stops when both `|Δa|` and `|Δa'|` fall below `bem_tolerance`, or after
//! `bem_max_iterations`; in the latter case the last iterate is used and the result reports
//! `converged = false`. At `v = 0` there is no axial flow for momentum theory to act on and the
//! element is evaluated without induction (reported as converged after 0 iterations).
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
//! tip/hub losses other than Prandtl's tip factor, no blade or tower flexibility. It reproduces
//! the magnitude and the trends of a 1.5 MW-class rotor (torque versus wind speed, rotor speed and
//! pitch), not a specific turbine.
#![forbid(unsafe_code)]

use std::f64::consts::PI;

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

/// Under-relaxation factor of the BEM iteration: `a ← a + RELAXATION (a_new − a)`.
pub const RELAXATION: f64 = 0.5;

/// Axial induction above which Spera's correction replaces the momentum balance.
pub const A_CRITICAL: f64 = 0.2;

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
        let attached = |a: f64| (2.0 * PI * a, self.cd0 + self.k_drag * a * a);
        let flat = |a: f64| ((2.0 * a).sin(), self.cd0 + 2.0 * a.sin().powi(2));
        let x = alpha.abs();
        if x <= self.alpha_stall {
            attached(alpha)
        } else if x >= self.alpha_stall + Self::STALL_BLEND {
            flat(alpha)
        } else {
            let w = (x - self.alpha_stall) / Self::STALL_BLEND;
            let (cl_s, cd_s) = attached(self.alpha_stall.copysign(alpha));
            let (cl_f, cd_f) = flat(alpha);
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
    /// Convergence tolerance of the BEM iteration on `a` and `a'`.
    pub bem_tolerance: f64,
    /// Iteration cap of the BEM iteration, per element.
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
            bem_tolerance: 1e-8,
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
    /// BEM iterations taken (0 without induction).
    pub iterations: u32,
    /// Whether the BEM iteration met the tolerance (always true without induction).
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
    /// Whether the BEM iteration converged at every element.
    pub converged: bool,
    /// Largest number of BEM iterations over the elements.
    pub iterations_max: u32,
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
    0.5 * rho * w2 * chord * (cl * phi.sin() - cd * phi.cos()) * r * dr
}

/// Prandtl's tip-loss factor at radius `r` for inflow angle `phi`.
pub fn prandtl_tip_loss(blades: f64, radius: f64, r: f64, phi: f64) -> f64 {
    let s = phi.sin().abs();
    if s == 0.0 {
        return 1.0;
    }
    let f = (-blades * (radius - r) / (2.0 * r * s)).exp();
    2.0 / PI * f.clamp(0.0, 1.0).acos()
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
            "must be > 0",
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
    pub fn solve_element(&self, i: i32, inflow: &Inflow) -> ElementSolution {
        let r = self.element_radius(i);
        let dr = self.element_width();
        let (a, a_prime, iterations, converged) = if self.induction && inflow.v > 0.0 {
            self.induction_factors(r, inflow)
        } else {
            (0.0, 0.0, 0, true)
        };
        let mut e = self.element_loads(r, dr, inflow, a, a_prime);
        e.iterations = iterations;
        e.converged = converged;
        e
    }

    /// Loads at radius `r` for given induction factors.
    fn element_loads(
        &self,
        r: f64,
        dr: f64,
        inflow: &Inflow,
        a: f64,
        a_prime: f64,
    ) -> ElementSolution {
        let v_axial = inflow.v * (1.0 - a);
        let v_tan = inflow.omega * r * (1.0 + a_prime);
        let phi = v_axial.atan2(v_tan);
        let w2 = v_axial * v_axial + v_tan * v_tan;
        let alpha = phi - self.twist(r) - inflow.pitch;
        let (cl, cd) = self.polar.coefficients(alpha);
        let chord = self.chord(r);
        let b = f64::from(self.blades);
        let torque = b * element_torque(self.rho, w2, chord, cl, cd, phi, r, dr);
        let thrust = b * 0.5 * self.rho * w2 * chord * (cl * phi.cos() + cd * phi.sin()) * dr;
        ElementSolution {
            r,
            dr,
            phi,
            alpha,
            a,
            a_prime,
            w2,
            cl,
            cd,
            torque,
            thrust,
            iterations: 0,
            converged: true,
        }
    }

    /// The BEM fixed-point iteration at radius `r`: `(a, a', iterations, converged)`.
    fn induction_factors(&self, r: f64, inflow: &Inflow) -> (f64, f64, u32, bool) {
        let sigma = self.solidity(r);
        let b = f64::from(self.blades);
        let theta = self.twist(r) + inflow.pitch;
        let (mut a, mut ap) = (0.0_f64, 0.0_f64);
        let max = u32::try_from(self.bem_max_iterations).unwrap_or(1).max(1);
        for it in 1..=max {
            let v_axial = inflow.v * (1.0 - a);
            let v_tan = inflow.omega * r * (1.0 + ap);
            let phi = v_axial.atan2(v_tan);
            let (cl, cd) = self.polar.coefficients(phi - theta);
            let (s, c) = phi.sin_cos();
            let cn = cl * c + cd * s;
            let ct = cl * s - cd * c;
            let f = prandtl_tip_loss(b, self.radius, r, phi);
            let a_momentum = sigma * cn / (4.0 * f * s * s + sigma * cn);
            let a_new = if a_momentum > A_CRITICAL && cn > 0.0 {
                let k = 4.0 * f * s * s / (sigma * cn);
                let kk = k * (1.0 - 2.0 * A_CRITICAL);
                0.5 * (2.0 + kk
                    - ((kk + 2.0).powi(2) + 4.0 * (k * A_CRITICAL * A_CRITICAL - 1.0)).sqrt())
            } else {
                a_momentum
            };
            let ap_new = if v_tan == 0.0 {
                0.0
            } else {
                sigma * ct / (4.0 * f * s * c - sigma * ct)
            };
            if !(a_new.is_finite() && ap_new.is_finite()) {
                return (a, ap, it, false);
            }
            let done =
                (a_new - a).abs() < self.bem_tolerance && (ap_new - ap).abs() < self.bem_tolerance;
            a += RELAXATION * (a_new - a);
            ap += RELAXATION * (ap_new - ap);
            if done {
                return (a, ap, it, true);
            }
        }
        (a, ap, max, false)
    }

    /// Every element's solution at `inflow`.
    pub fn elements(&self, inflow: &Inflow) -> Result<Vec<ElementSolution>, ValueError> {
        self.validate()?;
        inflow.validate()?;
        Ok((0..self.n_elements)
            .map(|i| self.solve_element(i, inflow))
            .collect())
    }

    /// Integrated loads at `inflow`; `Err` names an invalid parameter or input.
    pub fn loads(&self, inflow: &Inflow) -> Result<RotorLoads, ValueError> {
        self.validate()?;
        inflow.validate()?;
        let mut out = RotorLoads {
            torque: 0.0,
            power: 0.0,
            thrust: 0.0,
            tsr: if inflow.v > 0.0 {
                inflow.omega * self.radius / inflow.v
            } else {
                0.0
            },
            converged: true,
            iterations_max: 0,
        };
        for i in 0..self.n_elements {
            let e = self.solve_element(i, inflow);
            out.torque += e.torque;
            out.thrust += e.thrust;
            out.converged &= e.converged;
            out.iterations_max = out.iterations_max.max(e.iterations);
        }
        out.power = out.torque * inflow.omega;
        Ok(out)
    }
}
