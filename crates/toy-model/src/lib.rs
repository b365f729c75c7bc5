//! A mass on a spring, `m x'' + k x = F`, as a model for `fmi-layer`.
//!
//! It is the test model of `fmi-layer`: every kind of variable (Real,
//! Integer, Boolean; parameter, tunable parameter, calculated parameter, input, output) and
//! every optional capability (input derivatives, output derivatives, FMU state) appears once.
//! Each step is exact: with the force ramping as `F + dF·τ`, `x_p(τ) = (F + dF·τ)/k` is a
//! particular solution and the deviation from it rotates with `ω = sqrt(k/m)`.

#![warn(missing_docs)]

use fmi_layer::table::{
    Causality, DefaultExperiment, Kind, ModelInfo, UnitDefinition, Variability, Variable,
};
use fmi_layer::{Model, ModelError, ModelResult};

/// Value references of the oscillator.
pub mod vr {
    /// Mass (parameter).
    pub const M: u32 = 0;
    /// Spring stiffness (parameter).
    pub const K: u32 = 1;
    /// Initial position (parameter).
    pub const X0: u32 = 2;
    /// Initial velocity (parameter).
    pub const V0: u32 = 3;
    /// Force (input).
    pub const F: u32 = 4;
    /// Position (output).
    pub const X: u32 = 5;
    /// Velocity (output).
    pub const V: u32 = 6;
    /// Acceleration (output, depends directly on F).
    pub const A: u32 = 7;
    /// Natural frequency (calculated parameter).
    pub const F0: u32 = 8;
    /// Number of steps taken (Integer output).
    pub const STEPS: u32 = 9;
    /// Maximum step size (Integer tunable parameter, in ms).
    pub const MAX_STEP_MS: u32 = 10;
    /// Freeze the motion (Boolean tunable parameter).
    pub const FROZEN: u32 = 11;
}

const fn real(start: Option<f64>, unit: &'static str, min: Option<f64>, max: Option<f64>) -> Kind {
    Kind::Real {
        start,
        unit: Some(unit),
        min,
        max,
    }
}

const fn var(
    name: &'static str,
    value_reference: u32,
    kind: Kind,
    causality: Causality,
    variability: Variability,
    description: &'static str,
    depends_on: &'static [u32],
) -> Variable {
    Variable {
        name,
        value_reference,
        kind,
        causality,
        variability,
        initial: None,
        description,
        depends_on,
    }
}

static VARIABLES: [Variable; 12] = [
    var(
        "m",
        vr::M,
        real(Some(1.0), "kg", Some(1e-6), None),
        Causality::Parameter,
        Variability::Fixed,
        "Mass",
        &[],
    ),
    var(
        "k",
        vr::K,
        real(Some(4.0), "N/m", Some(1e-6), None),
        Causality::Parameter,
        Variability::Fixed,
        "Spring stiffness",
        &[],
    ),
    var(
        "x0",
        vr::X0,
        real(Some(1.0), "m", None, None),
        Causality::Parameter,
        Variability::Fixed,
        "Initial position",
        &[],
    ),
    var(
        "v0",
        vr::V0,
        real(Some(0.0), "m/s", None, None),
        Causality::Parameter,
        Variability::Fixed,
        "Initial velocity",
        &[],
    ),
    var(
        "F",
        vr::F,
        real(Some(0.0), "N", Some(-1e6), Some(1e6)),
        Causality::Input,
        Variability::Continuous,
        "Force on the mass",
        &[],
    ),
    var(
        "x",
        vr::X,
        real(None, "m", None, None),
        Causality::Output,
        Variability::Continuous,
        "Position",
        &[],
    ),
    var(
        "v",
        vr::V,
        real(None, "m/s", None, None),
        Causality::Output,
        Variability::Continuous,
        "Velocity",
        &[],
    ),
    var(
        "a",
        vr::A,
        real(None, "m/s2", None, None),
        Causality::Output,
        Variability::Continuous,
        "Acceleration (F - k x)/m",
        &[vr::F],
    ),
    var(
        "f0",
        vr::F0,
        real(None, "Hz", None, None),
        Causality::CalculatedParameter,
        Variability::Fixed,
        "Natural frequency sqrt(k/m)/(2 pi)",
        &[],
    ),
    var(
        "steps",
        vr::STEPS,
        Kind::Integer {
            start: None,
            min: Some(0),
            max: None,
        },
        Causality::Output,
        Variability::Discrete,
        "Number of steps taken",
        &[],
    ),
    var(
        "max_step_ms",
        vr::MAX_STEP_MS,
        Kind::Integer {
            start: Some(1000),
            min: Some(1),
            max: Some(100_000),
        },
        Causality::Parameter,
        Variability::Tunable,
        "Largest step accepted, in ms; larger steps are discarded",
        &[],
    ),
    var(
        "frozen",
        vr::FROZEN,
        Kind::Boolean { start: Some(false) },
        Causality::Parameter,
        Variability::Tunable,
        "Hold position and velocity",
        &[],
    ),
];

const fn unit(name: &'static str, kg: i32, m: i32, s: i32) -> UnitDefinition {
    UnitDefinition {
        name,
        kg,
        m,
        s,
        a: 0,
        k: 0,
        rad: 0,
        factor: 1.0,
    }
}

static UNITS: [UnitDefinition; 7] = [
    unit("kg", 1, 0, 0),
    unit("N/m", 1, 0, -2),
    unit("m", 0, 1, 0),
    unit("m/s", 0, 1, -1),
    unit("m/s2", 0, 1, -2),
    unit("N", 1, 1, -2),
    unit("Hz", 0, 0, -1),
];

static INFO: ModelInfo = ModelInfo {
    model_name: "Oscillator",
    model_identifier: "Oscillator",
    description: "A mass on a spring driven by a force, stepped exactly",
    author: "fmi-layer",
    version: "0.1.0",
    units: &UNITS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.01,
    },
    can_interpolate_inputs: true,
    max_output_derivative_order: 1,
    documentation_html:
        "<h2>Equations</h2><p>m x'' + k x = F; exact steps with the force held or ramped.</p>",
    continuous_states: &[],
    provides_directional_derivative: false,
    linear: true,
};

/// The oscillator's parameters, input and state.
#[derive(Debug, Clone, PartialEq)]
pub struct Oscillator {
    m: f64,
    k: f64,
    x0: f64,
    v0: f64,
    force: f64,
    force_rate: f64,
    x: f64,
    v: f64,
    steps: i32,
    max_step_ms: i32,
    frozen: bool,
}

impl Oscillator {
    /// The closed-form position at `t` for constant force `f` from `x0`, `v0` at 0.
    pub fn exact_position(m: f64, k: f64, x0: f64, v0: f64, f: f64, t: f64) -> f64 {
        let w = (k / m).sqrt();
        let xe = f / k;
        xe + (x0 - xe) * (w * t).cos() + v0 / w * (w * t).sin()
    }

    fn f0(&self) -> f64 {
        (self.k / self.m).sqrt() / (2.0 * std::f64::consts::PI)
    }
}

fn unknown(vr: u32) -> ModelError {
    ModelError::error(format!("unknown value reference {vr}"))
}

impl Model for Oscillator {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn new() -> Self {
        Oscillator {
            m: 1.0,
            k: 4.0,
            x0: 1.0,
            v0: 0.0,
            force: 0.0,
            force_rate: 0.0,
            x: 1.0,
            v: 0.0,
            steps: 0,
            max_step_ms: 1000,
            frozen: false,
        }
    }

    fn get_real(&self, vr: u32) -> ModelResult<f64> {
        Ok(match vr {
            vr::M => self.m,
            vr::K => self.k,
            vr::X0 => self.x0,
            vr::V0 => self.v0,
            vr::F => self.force,
            vr::X => self.x,
            vr::V => self.v,
            vr::A => (self.force - self.k * self.x) / self.m,
            vr::F0 => self.f0(),
            _ => return Err(unknown(vr)),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        match vr {
            vr::M => self.m = value,
            vr::K => self.k = value,
            vr::X0 => {
                self.x0 = value;
                self.x = value;
            }
            vr::V0 => {
                self.v0 = value;
                self.v = value;
            }
            vr::F => self.force = value,
            _ => return Err(unknown(vr)),
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> ModelResult<i32> {
        match vr {
            vr::STEPS => Ok(self.steps),
            vr::MAX_STEP_MS => Ok(self.max_step_ms),
            _ => Err(unknown(vr)),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        match vr {
            vr::MAX_STEP_MS => {
                self.max_step_ms = value;
                Ok(())
            }
            _ => Err(unknown(vr)),
        }
    }

    fn get_boolean(&self, vr: u32) -> ModelResult<bool> {
        match vr {
            vr::FROZEN => Ok(self.frozen),
            _ => Err(unknown(vr)),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        match vr {
            vr::FROZEN => {
                self.frozen = value;
                Ok(())
            }
            _ => Err(unknown(vr)),
        }
    }

    fn initialize(&mut self, _start_time: f64) -> ModelResult<()> {
        if self.m * self.k > 1e12 {
            return Err(ModelError::error(format!(
                "m·k = {} is too stiff",
                self.m * self.k
            )));
        }
        self.x = self.x0;
        self.v = self.v0;
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> ModelResult<()> {
        if h * 1000.0 > f64::from(self.max_step_ms) {
            return Err(ModelError::discard(format!(
                "step {h} s is larger than max_step_ms = {} ms",
                self.max_step_ms
            )));
        }
        if !self.frozen {
            let w = (self.k / self.m).sqrt();
            let (s, c) = (w * h).sin_cos();
            let y = self.x - self.force / self.k;
            let yd = self.v - self.force_rate / self.k;
            let y1 = y * c + yd / w * s;
            let yd1 = -y * w * s + yd * c;
            self.x = (self.force + self.force_rate * h) / self.k + y1;
            self.v = self.force_rate / self.k + yd1;
        }
        self.force += self.force_rate * h;
        self.steps = self.steps.saturating_add(1);
        Ok(())
    }

    fn set_input_derivative(&mut self, vr: u32, _order: i32, value: f64) -> ModelResult<()> {
        match vr {
            vr::F => {
                self.force_rate = value;
                Ok(())
            }
            _ => Err(unknown(vr)),
        }
    }

    fn output_derivative(&self, vr: u32, _order: i32) -> ModelResult<f64> {
        match vr {
            vr::X => Ok(self.v),
            vr::V => Ok((self.force - self.k * self.x) / self.m),
            vr::A => Ok((self.force_rate - self.k * self.v) / self.m),
            _ => Err(unknown(vr)),
        }
    }

    fn serialize(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(8 * 8 + 9);
        for x in [
            self.m,
            self.k,
            self.x0,
            self.v0,
            self.force,
            self.force_rate,
            self.x,
            self.v,
        ] {
            out.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        out.extend_from_slice(&self.steps.to_le_bytes());
        out.extend_from_slice(&self.max_step_ms.to_le_bytes());
        out.push(u8::from(self.frozen));
        out
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        if bytes.len() != 8 * 8 + 9 {
            return Err(ModelError::error(format!(
                "expected {} bytes, got {}",
                8 * 8 + 9,
                bytes.len()
            )));
        }
        let f = |i: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[8 * i..8 * i + 8]);
            f64::from_bits(u64::from_le_bytes(b))
        };
        let int = |o: usize| {
            let mut b = [0u8; 4];
            b.copy_from_slice(&bytes[o..o + 4]);
            i32::from_le_bytes(b)
        };
        let frozen = match bytes[72] {
            0 => false,
            1 => true,
            b => return Err(ModelError::error(format!("invalid Boolean byte {b}"))),
        };
        Ok(Oscillator {
            m: f(0),
            k: f(1),
            x0: f(2),
            v0: f(3),
            force: f(4),
            force_rate: f(5),
            x: f(6),
            v: f(7),
            steps: int(64),
            max_step_ms: int(68),
            frozen,
        })
    }
}
