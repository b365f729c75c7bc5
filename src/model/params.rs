//! Parameters of the drive train, their defaults (1.5 MW, `docs/model.md`) and validation.

use std::fmt;

/// Which model of the chain to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// Paper §4: two masses joined by the sun shaft (eqs. 16–19).
    TwoMass = 1,
    /// Paper §3: the full 8-DOF torsional chain (eqs. 3–7).
    Full = 2,
}

impl ModelKind {
    /// The model for an interface code (1 = two-mass, 2 = full).
    pub fn from_code(code: i32) -> Result<Self, ParameterError> {
        match code {
            1 => Ok(Self::TwoMass),
            2 => Ok(Self::Full),
            _ => Err(ParameterError::new(
                "model",
                code,
                "must be 1 (two-mass) or 2 (full)",
            )),
        }
    }
}

/// Which time integrator advances the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverKind {
    /// Exact discretisation by the matrix exponential (zero- or first-order hold).
    Exact = 1,
    /// Classical fourth-order Runge–Kutta with sub-steps inside its stability region (the paper's method).
    Rk4 = 2,
}

impl SolverKind {
    /// The solver for an interface code (1 = exact, 2 = RK4).
    pub fn from_code(code: i32) -> Result<Self, ParameterError> {
        match code {
            1 => Ok(Self::Exact),
            2 => Ok(Self::Rk4),
            _ => Err(ParameterError::new(
                "solver",
                code,
                "must be 1 (exact) or 2 (RK4)",
            )),
        }
    }
}

/// A parameter that failed validation: its name, its value and the bound it broke.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParameterError {
    /// Interface name of the parameter, e.g. `"J_rotor"`.
    pub name: &'static str,
    /// The rejected value, as text.
    pub value: String,
    /// The bound it broke, e.g. `"must be > 0"`.
    pub reason: String,
}

impl ParameterError {
    /// A validation error for parameter `name` holding `value`.
    pub fn new(name: &'static str, value: impl fmt::Display, reason: impl Into<String>) -> Self {
        Self {
            name,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {} {}", self.name, self.value, self.reason)
    }
}

impl std::error::Error for ParameterError {}

/// Geometry of the stepped hollow sun shaft (eq. 2): two segments of outer diameters `d1`, `d2`
/// and lengths `l1`, `l2` around one bore `d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunShaftGeometry {
    /// Shear modulus G [Pa].
    pub shear_modulus: f64,
    /// Bore (inner diameter) D [m].
    pub d: f64,
    /// Outer diameter of segment 1, D1 [m].
    pub d1: f64,
    /// Outer diameter of segment 2, D2 [m].
    pub d2: f64,
    /// Length of segment 1, l1 [m].
    pub l1: f64,
    /// Length of segment 2, l2 [m].
    pub l2: f64,
}

impl Default for SunShaftGeometry {
    /// The short stub of `docs/model.md` that reaches about 1e9 N·m/rad.
    fn default() -> Self {
        Self {
            shear_modulus: 80e9,
            d: 0.10,
            d1: 0.35,
            d2: 0.40,
            l1: 0.08,
            l2: 0.06,
        }
    }
}

/// Every parameter of the drive train, SI units; defaults are the 1.5 MW set of `docs/model.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    /// Model: two-mass or full chain.
    pub model: ModelKind,
    /// Time integrator.
    pub solver: SolverKind,
    /// Stiffness-proportional damping coefficient β [s], C = β K.
    pub beta: f64,
    /// Planet teeth z_p (Table 1, gear 2).
    pub z_planet: i32,
    /// Ring teeth z_r (Table 1, gear 2').
    pub z_ring: i32,
    /// Sun teeth z_s (Table 1, gear 3).
    pub z_sun: i32,
    /// Stage-2 wheel teeth z_4.
    pub z_4: i32,
    /// Stage-2 pinion teeth z_4'.
    pub z_4p: i32,
    /// Stage-3 wheel teeth z_5.
    pub z_5: i32,
    /// Stage-3 pinion teeth z_5'.
    pub z_5p: i32,
    /// Number of planets n.
    pub n_planets: i32,
    /// Module of the planetary stage [m].
    pub m_planetary: f64,
    /// Module of stage 2 [m].
    pub m_4: f64,
    /// Module of stage 3 [m].
    pub m_5: f64,
    /// Rotor (with hub and main shaft) inertia [kg·m²].
    pub j_rotor: f64,
    /// Planet-carrier inertia [kg·m²].
    pub j_carrier: f64,
    /// Inertia of one planet about its own axis [kg·m²].
    pub j_planet: f64,
    /// Sun-gear inertia [kg·m²].
    pub j_sun: f64,
    /// Stage-2 wheel (far end of the sun shaft) inertia [kg·m²].
    pub j_4: f64,
    /// Intermediate shaft (pinion 4' with wheel 5) inertia [kg·m²].
    pub j_int: f64,
    /// High-speed pinion 5' inertia [kg·m²].
    pub j_5p: f64,
    /// Generator rotor inertia [kg·m²].
    pub j_gen: f64,
    /// Mass of one planet [kg].
    pub m_planet: f64,
    /// Low-speed shaft stiffness [N·m/rad].
    pub k_lss: f64,
    /// Sun-shaft stiffness [N·m/rad] (used unless `sun_shaft_geometry` is set).
    pub k_s: f64,
    /// High-speed shaft / coupling stiffness [N·m/rad].
    pub k_hss: f64,
    /// Sun–planet mesh stiffness, per mesh [N/m].
    pub k_sp: f64,
    /// Ring–planet mesh stiffness, per mesh [N/m].
    pub k_rp: f64,
    /// Stage-2 mesh stiffness [N/m].
    pub k_4: f64,
    /// Stage-3 mesh stiffness [N/m].
    pub k_5: f64,
    /// When set, the sun-shaft stiffness follows from this geometry (eq. 2) instead of `k_s`.
    pub sun_shaft_geometry: Option<SunShaftGeometry>,
    /// Initial rotor speed [rad/s]; every shaft starts at its rigid kinematic speed.
    pub omega_rotor_start: f64,
    /// Start from the quasi-static deflection under the initial inputs.
    pub preload: bool,
}

impl Default for Parameters {
    fn default() -> Self {
        Self {
            model: ModelKind::Full,
            solver: SolverKind::Exact,
            beta: 0.0,
            z_planet: 43,
            z_ring: 111,
            z_sun: 23,
            z_4: 99,
            z_4p: 23,
            z_5: 104,
            z_5p: 27,
            n_planets: 3,
            m_planetary: 0.012,
            m_4: 0.010,
            m_5: 0.006,
            j_rotor: 2.95e6,
            j_carrier: 255.134,
            j_planet: 14.5177,
            j_sun: 1.31849,
            j_4: 185.076,
            j_int: 19.2558,
            j_5p: 0.326009,
            j_gen: 56.0,
            m_planet: 326.005,
            k_lss: 2.04666e9,
            k_s: 1.1e9,
            k_hss: 2.0e6,
            k_sp: 5.33529e9,
            k_rp: 5.33529e9,
            k_4: 4.44607e9,
            k_5: 2.84549e9,
            sun_shaft_geometry: None,
            omega_rotor_start: 0.0,
            preload: false,
        }
    }
}

fn positive(name: &'static str, value: f64, unit: &str) -> Result<(), ParameterError> {
    if !value.is_finite() {
        Err(ParameterError::new(name, value, "must be finite"))
    } else if value <= 0.0 {
        Err(ParameterError::new(
            name,
            value,
            format!("must be > 0 {unit}"),
        ))
    } else {
        Ok(())
    }
}

fn teeth(name: &'static str, value: i32) -> Result<(), ParameterError> {
    if value < 1 {
        Err(ParameterError::new(name, value, "must be >= 1 tooth"))
    } else {
        Ok(())
    }
}

impl Parameters {
    /// Check every parameter; the first violation is returned, naming the parameter and bound.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.validate_each()?;
        self.validate_together()
    }

    /// The bounds of each parameter on its own (finite, positive, at least one tooth, ...).
    pub fn validate_each(&self) -> Result<(), ParameterError> {
        if !self.beta.is_finite() {
            return Err(ParameterError::new("beta", self.beta, "must be finite"));
        }
        if self.beta < 0.0 {
            return Err(ParameterError::new("beta", self.beta, "must be >= 0 s"));
        }
        for (name, z) in [
            ("z_planet", self.z_planet),
            ("z_ring", self.z_ring),
            ("z_sun", self.z_sun),
            ("z_4", self.z_4),
            ("z_4p", self.z_4p),
            ("z_5", self.z_5),
            ("z_5p", self.z_5p),
        ] {
            teeth(name, z)?;
        }
        if self.n_planets < 1 {
            return Err(ParameterError::new(
                "n_planets",
                self.n_planets,
                "must be >= 1",
            ));
        }
        for (name, v, unit) in [
            ("m_planetary", self.m_planetary, "m"),
            ("m_4", self.m_4, "m"),
            ("m_5", self.m_5, "m"),
            ("J_rotor", self.j_rotor, "kg.m2"),
            ("J_carrier", self.j_carrier, "kg.m2"),
            ("J_planet", self.j_planet, "kg.m2"),
            ("J_sun", self.j_sun, "kg.m2"),
            ("J_4", self.j_4, "kg.m2"),
            ("J_int", self.j_int, "kg.m2"),
            ("J_5p", self.j_5p, "kg.m2"),
            ("J_gen", self.j_gen, "kg.m2"),
            ("m_planet", self.m_planet, "kg"),
            ("k_lss", self.k_lss, "N.m/rad"),
            ("k_s", self.k_s, "N.m/rad"),
            ("k_hss", self.k_hss, "N.m/rad"),
            ("k_sp", self.k_sp, "N/m"),
            ("k_rp", self.k_rp, "N/m"),
            ("k_4", self.k_4, "N/m"),
            ("k_5", self.k_5, "N/m"),
        ] {
            positive(name, v, unit)?;
        }
        if let Some(g) = &self.sun_shaft_geometry {
            positive("G", g.shear_modulus, "Pa")?;
            positive("l1", g.l1, "m")?;
            positive("l2", g.l2, "m")?;
            if !g.d.is_finite() {
                return Err(ParameterError::new("D", g.d, "must be finite"));
            }
            if g.d < 0.0 {
                return Err(ParameterError::new("D", g.d, "must be >= 0 m"));
            }
            positive("D1", g.d1, "m")?;
            positive("D2", g.d2, "m")?;
        }
        if !self.omega_rotor_start.is_finite() {
            return Err(ParameterError::new(
                "omega_rotor_start",
                self.omega_rotor_start,
                "must be finite",
            ));
        }
        Ok(())
    }

    /// The bounds that tie parameters together: z_ring > z_planet, and the sun shaft's outer
    /// diameters larger than its bore.
    pub fn validate_together(&self) -> Result<(), ParameterError> {
        if self.z_ring <= self.z_planet {
            return Err(ParameterError::new(
                "z_ring",
                self.z_ring,
                format!("must be > z_planet = {}", self.z_planet),
            ));
        }
        if let Some(g) = &self.sun_shaft_geometry {
            for (name, outer) in [("D1", g.d1), ("D2", g.d2)] {
                if outer <= g.d {
                    return Err(ParameterError::new(
                        name,
                        outer,
                        format!("must be > D = {} m", g.d),
                    ));
                }
            }
        }
        Ok(())
    }
}
