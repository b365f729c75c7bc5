//! The FMU glue of `Generator.fmu`: the generator torque law as an `fmi_layer::Model`, which
//! the layer exports for FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange.
//!
//! [`table`] holds the variable table; [`GeneratorFmu`] implements [`fmi_layer::Model`] over
//! [`crate::torque`]. Without lag the outputs are algebraic in `omega_gen`; with `tau > 0` the
//! torque is the lag state, set to the law's value at the input present when initialization ends
//! and advanced exactly by each `do_step`.
#![forbid(unsafe_code)]

pub mod table;

use fmi_layer::table::{ContinuousState, DefaultExperiment, ModelInfo, Variable};
use fmi_layer::{Model, ModelError, ModelResult};

use crate::torque::{Generator, GeneratorParameters, Mode, ValueError};
use fmi_layer::bytes::{Reader, Writer};
use table::Var;

/// Static description of `Generator.fmu`.
pub static INFO: ModelInfo = ModelInfo {
    model_name: "Generator",
    model_identifier: "Generator",
    description: "Electromagnetic torque Q2 and electrical power of a 1.5 MW, 1800 rpm wind-turbine \
                  generator: the rated torque of eq. 8 of the paper, or the variable-speed law \
                  k_opt omega^2 / constant power with a torque cap and cut-in speed, with an optional \
                  first-order torque lag. Input omega_gen from Gearbox.fmu, output Q2 for it.",
    author: "Gearbox developers",
    version: env!("CARGO_PKG_VERSION"),
    units: table::UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3 },
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    documentation_html: include_str!("documentation.html"),
    model_exchange: true,
    continuous_states: &[ContinuousState {
        state: Var::QLag as u32,
        derivative: Var::DQLag as u32,
        nominal: 1e4,
    }],
    provides_directional_derivative: false,
    linear: false,
};

/// Version of the serialized state layout of [`GeneratorFmu`].
pub const STATE_VERSION: u32 = 2;

/// The Generator FMU instance: parameters, present input and, from initialization on, the
/// running [`Generator`].
#[derive(Debug, Clone)]
pub struct GeneratorFmu {
    params: GeneratorParameters,
    omega_gen: f64,
    q2_demand: f64,
    sim: Option<Generator>,
    time: f64,
}

fn unknown(vr: u32, what: &str) -> ModelError {
    ModelError::error(format!(
        "value reference {vr} is not a {what} variable of Generator"
    ))
}

fn value_error(e: ValueError) -> ModelError {
    ModelError::error(e.to_string())
}

impl GeneratorFmu {
    /// The parameters in use.
    pub fn parameters(&self) -> &GeneratorParameters {
        &self.params
    }

    /// The running generator, once initialized.
    pub fn generator(&self) -> Option<&Generator> {
        self.sim.as_ref()
    }

    /// The generator now, or the one initialization would start (for values read in
    /// initialization mode).
    fn current(&self) -> ModelResult<Generator> {
        match self.sim {
            Some(g) => Ok(g),
            None => Generator::with_demand(self.params, self.omega_gen, self.q2_demand)
                .map_err(value_error),
        }
    }

    fn real_field(&mut self, var: Var) -> Option<(&'static str, &mut f64)> {
        let p = &mut self.params;
        Some(match var {
            Var::PRated => ("P_rated", &mut p.p_rated),
            Var::NRated => ("n_rated", &mut p.n_rated),
            Var::KOpt => ("k_opt", &mut p.k_opt),
            Var::Q2Max => ("Q2_max", &mut p.q2_max),
            Var::OmegaMin => ("omega_min", &mut p.omega_min),
            Var::Tau => ("tau", &mut p.tau),
            Var::Efficiency => ("efficiency", &mut p.efficiency),
            _ => return None,
        })
    }
}

impl Model for GeneratorFmu {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable] {
        table::VARIABLES
    }

    fn new() -> Self {
        Self {
            params: GeneratorParameters::default(),
            omega_gen: crate::torque::OMEGA_RATED,
            q2_demand: crate::torque::T_RATED,
            sim: None,
            time: 0.0,
        }
    }

    fn get_real(&self, vr: u32) -> ModelResult<f64> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        let p = &self.params;
        Ok(match var {
            Var::OmegaGen => self.omega_gen,
            Var::Q2Demand => self.q2_demand,
            Var::Q2 => self.current()?.torque(self.omega_gen),
            Var::PEl => self.current()?.power(self.omega_gen),
            Var::QLag => self.current()?.lag_state(),
            Var::DQLag => self.current()?.lag_rate(self.omega_gen),
            Var::PRated => p.p_rated,
            Var::NRated => p.n_rated,
            Var::KOpt => p.k_opt,
            Var::Q2Max => p.q2_max,
            Var::OmegaMin => p.omega_min,
            Var::Tau => p.tau,
            Var::Efficiency => p.efficiency,
            Var::TRated => p.rated_torque(),
            Var::OmegaRated => p.omega_rated(),
            _ => return Err(unknown(vr, "Real")),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        if !value.is_finite() {
            return Err(ModelError::error(format!(
                "value reference {vr}: {value} must be finite"
            )));
        }
        if var == Var::OmegaGen {
            self.omega_gen = value;
            return Ok(());
        }
        if var == Var::Q2Demand {
            self.q2_demand = value;
            if let Some(g) = self.sim.as_mut() {
                g.set_demand(value);
            }
            return Ok(());
        }
        let (name, field) = self
            .real_field(var)
            .ok_or_else(|| unknown(vr, "settable Real"))?;
        let old = *field;
        *field = value;
        if let Err(e) = self.params.validate() {
            if e.name == name {
                // Restore the previous value: a rejected call leaves the instance unchanged.
                if let Some((_, field)) = self.real_field(var) {
                    *field = old;
                }
                return Err(value_error(e));
            }
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> ModelResult<i32> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Integer"))? {
            Var::Mode => Ok(self.params.mode as i32),
            _ => Err(unknown(vr, "Integer")),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Integer"))? {
            Var::Mode => self.params.mode = Mode::from_code(value).map_err(value_error)?,
            _ => return Err(unknown(vr, "settable Integer")),
        }
        Ok(())
    }

    fn initialize(&mut self, start_time: f64) -> ModelResult<()> {
        self.sim = Some(
            Generator::with_demand(self.params, self.omega_gen, self.q2_demand)
                .map_err(value_error)?,
        );
        self.time = start_time;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> ModelResult<()> {
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| ModelError::error("the model is not initialized"))?;
        sim.step(self.omega_gen, h);
        self.time = t + h;
        Ok(())
    }

    fn get_continuous_states(&self, x: &mut [f64]) -> ModelResult<()> {
        x[0] = self.current()?.lag_state();
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()> {
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| ModelError::error("the model is not initialized"))?;
        sim.set_lag_state(x[0]);
        Ok(())
    }

    fn get_derivatives(&self, dx: &mut [f64]) -> ModelResult<()> {
        dx[0] = self.current()?.lag_rate(self.omega_gen);
        Ok(())
    }

    fn set_time(&mut self, t: f64) -> ModelResult<()> {
        self.time = t;
        Ok(())
    }

    fn serialize(&self) -> Vec<u8> {
        let p = &self.params;
        let mut w = Writer(Vec::with_capacity(96));
        w.u32(STATE_VERSION);
        w.i32(p.mode as i32);
        for x in [
            p.p_rated,
            p.n_rated,
            p.k_opt,
            p.q2_max,
            p.omega_min,
            p.tau,
            p.efficiency,
        ] {
            w.f64(x);
        }
        w.f64(self.omega_gen);
        w.f64(self.q2_demand);
        w.f64(self.time);
        match &self.sim {
            None => w.bool(false),
            Some(g) => {
                w.bool(true);
                w.f64(g.lag_state());
            }
        }
        w.0
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        decode(bytes).map_err(|e| ModelError::error(format!("Generator FMU state: {e}")))
    }
}

fn decode(bytes: &[u8]) -> Result<GeneratorFmu, String> {
    let mut r = Reader::new(bytes);
    let version = r.u32("layout version")?;
    if version != STATE_VERSION {
        return Err(format!("layout version {version} is not {STATE_VERSION}"));
    }
    let mode = Mode::from_code(r.i32("mode")?).map_err(|e| e.to_string())?;
    let params = GeneratorParameters {
        mode,
        p_rated: r.f64("P_rated")?,
        n_rated: r.f64("n_rated")?,
        k_opt: r.f64("k_opt")?,
        q2_max: r.f64("Q2_max")?,
        omega_min: r.f64("omega_min")?,
        tau: r.f64("tau")?,
        efficiency: r.f64("efficiency")?,
    };
    let omega_gen = r.f64("omega_gen")?;
    let q2_demand = r.f64("Q2_demand")?;
    let time = r.f64("time")?;
    let sim = if r.bool("initialized")? {
        Some(r.f64("Q2 lag state")?)
    } else {
        None
    };
    r.finish()?;
    params.validate().map_err(|e| e.to_string())?;
    let sim = match sim {
        Some(q) => Some(Generator::with_state(params, q, q2_demand).map_err(|e| e.to_string())?),
        None => None,
    };
    Ok(GeneratorFmu {
        params,
        omega_gen,
        q2_demand,
        sim,
        time,
    })
}
