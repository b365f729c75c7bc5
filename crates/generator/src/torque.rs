//! Generator electromagnetic torque laws and the optional first-order torque lag.
//!
//! # Laws
//! - [`Mode::RatedTorque`] (eq. 8 of the paper with the exact constant): `T = 60000/(2π) · P / n`
//!   with `P` in kW and `n` in rpm, i.e. `T = P_rated / ω_rated` with
//!   `ω_rated = n_rated · 2π/60`: 7957.7 N·m for 1.5 MW at 1800 rpm, independent of the speed.
//!   (The paper rounds the constant to 9500; 60000/(2π) = 9549.3.)
//! - [`Mode::VariableSpeed`]: zero below the cut-in speed `omega_min`; `k_opt ω²` up to
//!   `ω_rated`; constant power `P_rated / ω` above it; everything capped at `Q2_max`. The default
//!   `k_opt = P_rated / ω_rated³` makes the law continuous at `ω_rated`.
//! - [`Mode::TorqueDemand`]: the torque a turbine controller demands (an input, e.g.
//!   `Controller.fmu`'s `Q_gen_demand`), unchanged: the controller owns the torque law and its
//!   limits, the generator only follows it through its lag.
//!
//! # Lag
//! With `tau > 0` the torque follows the law through `dQ2/dt = (Q2_law − Q2)/tau`, integrated
//! exactly over a step for the law value held at the start of the step:
//! `Q2(t + h) = Q2_law + (Q2(t) − Q2_law) e^{−h/tau}`.
//!
//! # Power
//! `P_el = efficiency · Q2 · ω`; the default efficiency 1 neglects every electrical loss.
#![forbid(unsafe_code)]

use std::f64::consts::PI;

/// Rated electrical power of the defaults, in W.
pub const P_RATED: f64 = 1.5e6;
/// Rated generator speed of the defaults, in rpm.
pub const N_RATED: f64 = 1800.0;
/// Rated generator speed of the defaults, in rad/s.
pub const OMEGA_RATED: f64 = N_RATED * 2.0 * PI / 60.0;
/// Rated torque of the defaults, `P_RATED / OMEGA_RATED`, in N·m.
pub const T_RATED: f64 = P_RATED / OMEGA_RATED;
/// Default `k_opt = P_rated / ω_rated³`, in N·m·s²/rad².
pub const K_OPT: f64 = P_RATED / (OMEGA_RATED * OMEGA_RATED * OMEGA_RATED);
/// Default torque cap, 1.2 times the rated torque, in N·m.
pub const Q2_MAX: f64 = 1.2 * T_RATED;

/// Eq. 8 of the paper with the exact constant: torque in N·m from power `p_kw` in kW and speed
/// `n_rpm` in rpm.
pub fn eq8_torque(p_kw: f64, n_rpm: f64) -> f64 {
    60000.0 / (2.0 * PI) * p_kw / n_rpm
}

/// The torque law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// 1: constant rated torque (eq. 8).
    RatedTorque = 1,
    /// 2: `k_opt ω²` below rated speed, constant power above, capped, zero below cut-in.
    VariableSpeed = 2,
    /// 3: follow an external torque demand (a controller's).
    TorqueDemand = 3,
}

impl Mode {
    /// The mode with FMI code `code` (1 or 2).
    pub fn from_code(code: i32) -> Result<Mode, ValueError> {
        match code {
            1 => Ok(Mode::RatedTorque),
            2 => Ok(Mode::VariableSpeed),
            3 => Ok(Mode::TorqueDemand),
            _ => Err(ValueError {
                name: "mode",
                value: f64::from(code),
                reason:
                    "must be 1 (rated torque, eq. 8), 2 (variable-speed law) or 3 (torque demand)"
                        .into(),
            }),
        }
    }
}

/// An invalid parameter or input: its name and why it is rejected.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueError {
    /// Name of the parameter or input, as in the FMU's variable table.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// Why, e.g. `"must be > 0 W"`.
    pub reason: String,
}

impl std::fmt::Display for ValueError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {} {}", self.name, self.value, self.reason)
    }
}

impl std::error::Error for ValueError {}

fn check(ok: bool, name: &'static str, value: f64, reason: &str) -> Result<(), ValueError> {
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

/// Parameters of the generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorParameters {
    /// The torque law.
    pub mode: Mode,
    /// Rated electrical power in W.
    pub p_rated: f64,
    /// Rated speed in rpm.
    pub n_rated: f64,
    /// Gain of the `k_opt ω²` law in N·m·s²/rad².
    pub k_opt: f64,
    /// Torque cap of the variable-speed law in N·m.
    pub q2_max: f64,
    /// Cut-in speed of the variable-speed law in rad/s: zero torque below it.
    pub omega_min: f64,
    /// Time constant of the torque lag in s (0: none).
    pub tau: f64,
    /// Electrical efficiency, `P_el = efficiency · Q2 · ω`.
    pub efficiency: f64,
}

impl Default for GeneratorParameters {
    /// 1.5 MW at 1800 rpm, rated-torque mode, no lag, no losses.
    fn default() -> Self {
        Self {
            mode: Mode::RatedTorque,
            p_rated: P_RATED,
            n_rated: N_RATED,
            k_opt: K_OPT,
            q2_max: Q2_MAX,
            omega_min: 0.0,
            tau: 0.0,
            efficiency: 1.0,
        }
    }
}

impl GeneratorParameters {
    /// Check every parameter.
    pub fn validate(&self) -> Result<(), ValueError> {
        check(self.p_rated > 0.0, "P_rated", self.p_rated, "must be > 0 W")?;
        check(
            self.n_rated > 0.0,
            "n_rated",
            self.n_rated,
            "must be > 0 rpm",
        )?;
        check(
            self.k_opt >= 0.0,
            "k_opt",
            self.k_opt,
            "must be >= 0 N.m.s2/rad2",
        )?;
        check(
            self.q2_max >= 0.0,
            "Q2_max",
            self.q2_max,
            "must be >= 0 N.m",
        )?;
        check(
            self.omega_min >= 0.0,
            "omega_min",
            self.omega_min,
            "must be >= 0 rad/s",
        )?;
        check(self.tau >= 0.0, "tau", self.tau, "must be >= 0 s")?;
        check(
            self.efficiency > 0.0 && self.efficiency <= 1.0,
            "efficiency",
            self.efficiency,
            "must be in (0, 1]",
        )
    }

    /// Rated speed in rad/s.
    pub fn omega_rated(&self) -> f64 {
        self.n_rated * 2.0 * PI / 60.0
    }

    /// Rated torque `P_rated / ω_rated` in N·m (eq. 8).
    pub fn rated_torque(&self) -> f64 {
        eq8_torque(self.p_rated / 1000.0, self.n_rated)
    }

    /// The torque the law demands at generator speed `omega` (rad/s), in N·m. In
    /// [`Mode::TorqueDemand`] the torque is the external demand, see [`GeneratorParameters::target`];
    /// this law then gives the rated torque.
    pub fn law(&self, omega: f64) -> f64 {
        match self.mode {
            Mode::RatedTorque | Mode::TorqueDemand => self.rated_torque(),
            Mode::VariableSpeed => {
                let w_r = self.omega_rated();
                let q = if omega < self.omega_min {
                    0.0
                } else if omega <= w_r {
                    self.k_opt * omega * omega
                } else {
                    self.p_rated / omega
                };
                q.min(self.q2_max)
            }
        }
    }

    /// Slope `dQ2_law/dω` of the law at `omega`, in N·m·s/rad (the one-sided slope from above
    /// at the breakpoints).
    pub fn law_slope(&self, omega: f64) -> f64 {
        match self.mode {
            Mode::RatedTorque | Mode::TorqueDemand => 0.0,
            Mode::VariableSpeed => {
                let w_r = self.omega_rated();
                if omega < self.omega_min || self.law(omega) >= self.q2_max {
                    0.0
                } else if omega < w_r {
                    2.0 * self.k_opt * omega
                } else {
                    -self.p_rated / (omega * omega)
                }
            }
        }
    }
}

impl GeneratorParameters {
    /// The torque the generator moves to at speed `omega` (rad/s) under the external demand
    /// `demand` (N·m): the demand in [`Mode::TorqueDemand`], the law otherwise.
    pub fn target(&self, omega: f64, demand: f64) -> f64 {
        match self.mode {
            Mode::TorqueDemand => demand,
            _ => self.law(omega),
        }
    }
}

/// The exact solution of `dq/dt = (q_law − q)/tau` after `h` seconds from `q`, with `q_law`
/// held; `tau = 0` returns `q_law`.
pub fn lag_step(q: f64, q_law: f64, tau: f64, h: f64) -> f64 {
    if tau > 0.0 {
        q_law + (q - q_law) * (-h / tau).exp()
    } else {
        q_law
    }
}

/// A generator: parameters, the external torque demand and the lagged torque state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Generator {
    params: GeneratorParameters,
    q: f64,
    demand: f64,
}

impl Generator {
    /// A generator whose lag starts in equilibrium with the law at speed `omega` (the demand,
    /// used in [`Mode::TorqueDemand`], is the rated torque).
    pub fn new(params: GeneratorParameters, omega: f64) -> Result<Self, ValueError> {
        Self::with_demand(params, omega, params.rated_torque())
    }

    /// A generator under the torque demand `demand` (N·m) whose lag starts in equilibrium with
    /// its target at speed `omega`.
    pub fn with_demand(
        params: GeneratorParameters,
        omega: f64,
        demand: f64,
    ) -> Result<Self, ValueError> {
        params.validate()?;
        check(true, "omega_gen", omega, "must be finite")?;
        check(true, "Q2_demand", demand, "must be finite")?;
        Ok(Self {
            params,
            q: params.target(omega, demand),
            demand,
        })
    }

    /// A generator with the lag state `q` (N·m) and the demand `demand` (N·m).
    pub fn with_state(
        params: GeneratorParameters,
        q: f64,
        demand: f64,
    ) -> Result<Self, ValueError> {
        params.validate()?;
        check(true, "Q2", q, "must be finite")?;
        check(true, "Q2_demand", demand, "must be finite")?;
        Ok(Self { params, q, demand })
    }

    /// Set the external torque demand in N·m (used in [`Mode::TorqueDemand`]).
    pub fn set_demand(&mut self, demand: f64) {
        self.demand = demand;
    }

    /// The external torque demand in N·m.
    pub fn demand(&self) -> f64 {
        self.demand
    }

    /// The parameters.
    pub fn parameters(&self) -> &GeneratorParameters {
        &self.params
    }

    /// The lag state in N·m (the law's value last reached, without lag).
    pub fn lag_state(&self) -> f64 {
        self.q
    }

    /// Electromagnetic torque `Q2` in N·m at generator speed `omega`: the target (law or
    /// demand) directly without lag, the lag state with it.
    pub fn torque(&self, omega: f64) -> f64 {
        if self.params.tau > 0.0 {
            self.q
        } else {
            self.params.target(omega, self.demand)
        }
    }

    /// Electrical power `P_el = efficiency · Q2 · ω` in W.
    pub fn power(&self, omega: f64) -> f64 {
        self.params.efficiency * self.torque(omega) * omega
    }

    /// Time derivative of the lag state, `(target − q)/tau` in N·m/s (the lag equation solved by
    /// [`lag_step`]); 0 without lag, where the torque is algebraic.
    pub fn lag_rate(&self, omega: f64) -> f64 {
        if self.params.tau > 0.0 {
            (self.params.target(omega, self.demand) - self.q) / self.params.tau
        } else {
            0.0
        }
    }

    /// Replace the lag state (N·m), as an importer integrating it in Model Exchange does.
    pub fn set_lag_state(&mut self, q: f64) {
        self.q = q;
    }

    /// Advance `h` seconds with the speed `omega` and the demand held (the target evaluated at
    /// the step start).
    pub fn step(&mut self, omega: f64, h: f64) {
        let target = self.params.target(omega, self.demand);
        self.q = lag_step(self.q, target, self.params.tau, h);
    }
}
