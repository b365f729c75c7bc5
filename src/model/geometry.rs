//! Gear geometry, stage ratios and shaft stiffness (paper eqs. 1–2 and 10–14), computed from
//! [`Parameters`]: this module reads the parameters, the parameters know nothing of it.

use super::params::{Parameters, SunShaftGeometry};

/// Pressure angle α of every mesh [rad] (20°).
pub const PRESSURE_ANGLE: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// Pitch radius r = m z / 2 [m] of a gear of module `module` [m] and `teeth` teeth.
pub fn pitch_radius(module: f64, teeth: i32) -> f64 {
    module * f64::from(teeth) / 2.0
}

/// Base radius r_b = m z cos α / 2 [m]: the lever arm of a mesh force along the line of action.
pub fn base_radius(module: f64, teeth: i32) -> f64 {
    pitch_radius(module, teeth) * PRESSURE_ANGLE.cos()
}

/// Rigid kinematic ratios of the three stages (eqs. 10–11), each positive in the direction of
/// rotation of its output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ratios {
    /// Planetary stage, carrier → sun with the ring fixed: i_p = 1 + z_r/z_s (eq. 10).
    pub i_p: f64,
    /// Stage 2, wheel 4 → pinion 4': i_2 = z_4/z_4' (eq. 11, magnitude).
    pub i_2: f64,
    /// Stage 3, wheel 5 → pinion 5': i_3 = z_5/z_5' (eq. 11, magnitude).
    pub i_3: f64,
    /// Total ratio N = i_p i_2 i_3, rotor → generator.
    pub n: f64,
    /// Planet spin per unit carrier angle, 1 − z_r/z_p (absolute planet rotation, ring fixed).
    pub planet_spin: f64,
}

impl Ratios {
    /// Stage ratios from tooth numbers (eqs. 10–11). The paper's minus signs of eq. 11 encode the
    /// reversal of direction across a parallel mesh; here every shaft angle is positive in its own
    /// direction of rotation, so the ratios are magnitudes.
    pub fn from_parameters(p: &Parameters) -> Self {
        let i_p = 1.0 + f64::from(p.z_ring) / f64::from(p.z_sun);
        let i_2 = f64::from(p.z_4) / f64::from(p.z_4p);
        let i_3 = f64::from(p.z_5) / f64::from(p.z_5p);
        Self {
            i_p,
            i_2,
            i_3,
            n: i_p * i_2 * i_3,
            planet_spin: 1.0 - f64::from(p.z_ring) / f64::from(p.z_planet),
        }
    }
}

/// One hollow cylindrical segment of a shaft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HollowSegment {
    /// Outer diameter [m].
    pub outer_diameter: f64,
    /// Inner diameter (bore) [m].
    pub inner_diameter: f64,
    /// Length [m].
    pub length: f64,
}

/// Torsional stiffness of one hollow segment, k = G π (D_o⁴ − D_i⁴) / (32 l) [N·m/rad].
pub fn hollow_segment_stiffness(shear_modulus: f64, segment: &HollowSegment) -> f64 {
    let polar = std::f64::consts::PI / 32.0
        * (segment.outer_diameter.powi(4) - segment.inner_diameter.powi(4));
    shear_modulus * polar / segment.length
}

/// Eq. 1: stiffness of segments in series, 1/k = Σ 1/k_i [N·m/rad]. An empty list is rigid (∞).
pub fn series_stiffness(stiffnesses: impl IntoIterator<Item = f64>) -> f64 {
    1.0 / stiffnesses.into_iter().map(|k| 1.0 / k).sum::<f64>()
}

/// Eq. 1 applied to a stepped hollow shaft of any number of segments [N·m/rad].
pub fn stepped_shaft_stiffness(shear_modulus: f64, segments: &[HollowSegment]) -> f64 {
    series_stiffness(
        segments
            .iter()
            .map(|s| hollow_segment_stiffness(shear_modulus, s)),
    )
}

/// Eq. 2: the two-segment sun shaft,
/// k_s = π G/32 · (D1⁴ − D⁴)(D2⁴ − D⁴) / (l2 (D1⁴ − D⁴) + l1 (D2⁴ − D⁴)) [N·m/rad].
pub fn sun_shaft_stiffness(g: &SunShaftGeometry) -> f64 {
    let a1 = g.d1.powi(4) - g.d.powi(4);
    let a2 = g.d2.powi(4) - g.d.powi(4);
    std::f64::consts::PI * g.shear_modulus / 32.0 * a1 * a2 / (g.l2 * a1 + g.l1 * a2)
}

impl Parameters {
    /// The sun-shaft stiffness in use [N·m/rad]: from the geometry (eq. 2) when set, else `k_s`.
    pub fn sun_shaft_stiffness(&self) -> f64 {
        match &self.sun_shaft_geometry {
            Some(g) => sun_shaft_stiffness(g),
            None => self.k_s,
        }
    }
}
