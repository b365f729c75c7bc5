//! The FMU glue of `Rotor.fmu`: the blade-element rotor as an `fmi_layer::Model`, which the
//! layer exports for FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange.
//!
//! [`table`] holds the variable table; [`RotorFmu`] implements [`fmi_layer::Model`] over
//! [`crate::aero`]. The outputs are algebraic in the inputs and evaluated lazily: setting an
//! input or parameter only drops the cached loads, and the first read of an output afterwards
//! solves the rotor once (the span geometry is cached too, until a parameter changes).
//!
//! With `warm_start` (default) each solve starts from the previous solve's inflow angles
//! ([`Rotor::loads_warm`]): the same bracket and root as a cold solve, to `bem_tolerance`, at
//! fewer residual evaluations. The warm start is part of the FMU state (serialized with it), so
//! a restored state replays bit for bit; `warm_start = false` makes every solve a cold one, a
//! pure function of parameters and inputs. `do_step` only advances the time.
#![forbid(unsafe_code)]

pub mod table;

use std::cell::{OnceCell, RefCell};

use fmi_layer::table::{DefaultExperiment, ModelInfo, Variable};
use fmi_layer::{Model, ModelError, ModelResult};

use crate::aero::{Inflow, Polar, Rotor, RotorLoads, RotorParameters, ValueError, WarmStart};
use fmi_layer::bytes::{Reader, Writer};
use table::Var;

/// Static description of `Rotor.fmu`.
pub static INFO: ModelInfo = ModelInfo {
    model_name: "Rotor",
    model_identifier: "Rotor",
    description: "Aerodynamic torque, power and thrust of a 77 m, 1.5 MW-class three-blade wind-turbine \
                  rotor by blade elements (eq. 9 of the paper, corrected), with optional BEM induction \
                  (Ning's guaranteed-convergence method, Buhl correction, Prandtl tip and hub loss). Inputs wind speed, rotor speed and pitch; outputs Q1 for \
                  Gearbox.fmu. Algebraic: no state.",
    author: "Gearbox developers",
    version: env!("CARGO_PKG_VERSION"),
    units: table::UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3 },
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    documentation_html: include_str!("documentation.html"),
    model_exchange: true,
    continuous_states: &[],
    provides_directional_derivative: false,
    linear: false,
};

/// Version of the serialized state layout of [`RotorFmu`] (2: `tip_loss`, `hub_loss`; 3:
/// `warm_start` and the warm start's inflow angles; 4: the warm start's residual evaluations at
/// the previous roots and their pitch).
pub const STATE_VERSION: u32 = 4;

/// The Rotor FMU instance: parameters, present inputs, and the loads they give (computed on
/// first read).
#[derive(Debug, Clone)]
pub struct RotorFmu {
    params: RotorParameters,
    inflow: Inflow,
    /// The span geometry of `params`, built on first use after a parameter change.
    rotor: OnceCell<Result<Rotor, ValueError>>,
    /// The loads at `inflow`, solved on first read after an input or parameter change.
    loads: OnceCell<Result<RotorLoads, ValueError>>,
    /// Start each solve from the previous one's inflow angles.
    warm_start: bool,
    /// The previous solve's inflow angles (empty: the next solve is cold).
    warm: RefCell<WarmStart>,
    time: f64,
    initialized: bool,
}

fn unknown(vr: u32, what: &str) -> ModelError {
    ModelError::error(format!(
        "value reference {vr} is not a {what} variable of Rotor"
    ))
}

fn value_error(e: ValueError) -> ModelError {
    ModelError::error(e.to_string())
}

impl RotorFmu {
    /// An instance with the given parameters and inflow (not yet initialized).
    pub fn with(params: RotorParameters, inflow: Inflow) -> Self {
        Self {
            params,
            inflow,
            rotor: OnceCell::new(),
            loads: OnceCell::new(),
            warm_start: true,
            warm: RefCell::new(WarmStart::new()),
            time: 0.0,
            initialized: false,
        }
    }

    /// The parameters in use.
    pub fn parameters(&self) -> &RotorParameters {
        &self.params
    }

    /// The present inputs.
    pub fn inflow(&self) -> &Inflow {
        &self.inflow
    }

    /// The loads at the present inputs, or the parameter or input that prevents them; solved
    /// now unless already solved since the last change of an input or parameter.
    pub fn loads(&self) -> Result<&RotorLoads, &ValueError> {
        self.loads
            .get_or_init(|| {
                self.rotor
                    .get_or_init(|| Rotor::new(self.params))
                    .as_ref()
                    .map_err(Clone::clone)
                    .and_then(|rotor| {
                        if self.warm_start {
                            rotor.loads_warm(&self.inflow, &mut self.warm.borrow_mut())
                        } else {
                            rotor.loads(&self.inflow)
                        }
                    })
            })
            .as_ref()
    }

    /// Whether the loads at the present inputs have been solved already (the next read of an
    /// output costs no rotor evaluation).
    pub fn loads_cached(&self) -> bool {
        self.loads.get().is_some()
    }

    /// An input changed: the loads are solved again on the next read.
    fn inputs_changed(&mut self) {
        self.loads = OnceCell::new();
    }

    /// A parameter changed: the span geometry and the loads are rebuilt on the next read,
    /// and the next solve is cold.
    fn parameters_changed(&mut self) {
        self.rotor = OnceCell::new();
        self.loads = OnceCell::new();
        self.warm.get_mut().clear();
    }

    fn output(&self) -> ModelResult<&RotorLoads> {
        self.loads()
            .map_err(|e| ModelError::error(format!("outputs unavailable: {e}")))
    }

    /// The bounds of one parameter that do not depend on the others (those are checked when
    /// initialization ends, so that the order of setting does not matter).
    fn check_alone(name: &'static str, value: f64, positive: bool) -> ModelResult<()> {
        if positive && value <= 0.0 {
            return Err(ModelError::error(format!("{name} = {value} must be > 0")));
        }
        Ok(())
    }

    fn real_field(&mut self, var: Var) -> Option<(&'static str, bool, &mut f64)> {
        let p = &mut self.params;
        Some(match var {
            Var::Radius => ("R", true, &mut p.radius),
            Var::HubRadius => ("hub_radius", false, &mut p.hub_radius),
            Var::Rho => ("rho", true, &mut p.rho),
            Var::ChordRoot => ("chord_root", true, &mut p.chord_root),
            Var::ChordTip => ("chord_tip", true, &mut p.chord_tip),
            Var::ChordScale => ("chord_scale", true, &mut p.chord_scale),
            Var::TsrDesign => ("tsr_design", true, &mut p.tsr_design),
            Var::AlphaDesign => ("alpha_design", false, &mut p.alpha_design),
            Var::Cd0 => ("cd0", false, &mut p.polar.cd0),
            Var::KDrag => ("k_drag", false, &mut p.polar.k_drag),
            Var::AlphaStall => ("alpha_stall", true, &mut p.polar.alpha_stall),
            Var::BemTolerance => ("bem_tolerance", true, &mut p.bem_tolerance),
            _ => return None,
        })
    }
}

impl Model for RotorFmu {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable] {
        table::VARIABLES
    }

    fn new() -> Self {
        Self::with(
            RotorParameters::default(),
            Inflow {
                v: crate::aero::RATED_WIND_SPEED,
                omega: crate::aero::RATED_OMEGA,
                pitch: 0.0,
            },
        )
    }

    fn get_real(&self, vr: u32) -> ModelResult<f64> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        let p = &self.params;
        Ok(match var {
            Var::V => self.inflow.v,
            Var::Omega => self.inflow.omega,
            Var::Pitch => self.inflow.pitch,
            Var::Q1 => self.output()?.torque,
            Var::PAero => self.output()?.power,
            Var::Thrust => self.output()?.thrust,
            Var::Tsr => self.output()?.tsr,
            Var::Radius => p.radius,
            Var::HubRadius => p.hub_radius,
            Var::Rho => p.rho,
            Var::ChordRoot => p.chord_root,
            Var::ChordTip => p.chord_tip,
            Var::ChordScale => p.chord_scale,
            Var::TsrDesign => p.tsr_design,
            Var::AlphaDesign => p.alpha_design,
            Var::Cd0 => p.polar.cd0,
            Var::KDrag => p.polar.k_drag,
            Var::AlphaStall => p.polar.alpha_stall,
            Var::BemTolerance => p.bem_tolerance,
            Var::Area => std::f64::consts::PI * p.radius * p.radius,
            _ => return Err(unknown(vr, "Real")),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        let mut inflow = self.inflow;
        match var {
            Var::V => inflow.v = value,
            Var::Omega => inflow.omega = value,
            Var::Pitch => inflow.pitch = value,
            _ => {
                let (name, positive, field) = self
                    .real_field(var)
                    .ok_or_else(|| unknown(vr, "settable Real"))?;
                Self::check_alone(name, value, positive)?;
                *field = value;
                self.parameters_changed();
                return Ok(());
            }
        }
        inflow.validate().map_err(value_error)?;
        self.inflow = inflow;
        self.inputs_changed();
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> ModelResult<i32> {
        Ok(
            match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Integer"))? {
                Var::Blades => self.params.blades,
                Var::NElements => self.params.n_elements,
                Var::BemMaxIterations => self.params.bem_max_iterations,
                Var::BemIterationsMax => {
                    i32::try_from(self.output()?.iterations_max).unwrap_or(i32::MAX)
                }
                Var::BemEvaluations => {
                    i32::try_from(self.output()?.iterations_total).unwrap_or(i32::MAX)
                }
                _ => return Err(unknown(vr, "Integer")),
            },
        )
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        let (name, field) = match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Integer"))? {
            Var::Blades => ("B", &mut self.params.blades),
            Var::NElements => ("n_elements", &mut self.params.n_elements),
            Var::BemMaxIterations => ("bem_max_iterations", &mut self.params.bem_max_iterations),
            _ => return Err(unknown(vr, "settable Integer")),
        };
        if value < 1 {
            return Err(ModelError::error(format!("{name} = {value} must be >= 1")));
        }
        *field = value;
        self.parameters_changed();
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> ModelResult<bool> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Boolean"))? {
            Var::Induction => Ok(self.params.induction),
            Var::TipLoss => Ok(self.params.tip_loss),
            Var::HubLoss => Ok(self.params.hub_loss),
            Var::WarmStart => Ok(self.warm_start),
            Var::BemConverged => Ok(self.output()?.converged),
            _ => Err(unknown(vr, "Boolean")),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Boolean"))? {
            Var::Induction => self.params.induction = value,
            Var::TipLoss => self.params.tip_loss = value,
            Var::HubLoss => self.params.hub_loss = value,
            Var::WarmStart => self.warm_start = value,
            _ => return Err(unknown(vr, "settable Boolean")),
        }
        self.parameters_changed();
        Ok(())
    }

    fn initialize(&mut self, start_time: f64) -> ModelResult<()> {
        self.params.validate().map_err(value_error)?;
        self.inflow.validate().map_err(value_error)?;
        self.time = start_time;
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> ModelResult<()> {
        if !self.initialized {
            return Err(ModelError::error("the model is not initialized"));
        }
        self.time = t + h;
        Ok(())
    }

    fn serialize(&self) -> Vec<u8> {
        let p = &self.params;
        let mut w = Writer(Vec::with_capacity(160));
        w.u32(STATE_VERSION);
        for x in [
            p.radius,
            p.hub_radius,
            p.rho,
            p.chord_root,
            p.chord_tip,
            p.chord_scale,
            p.tsr_design,
            p.alpha_design,
            p.polar.cd0,
            p.polar.k_drag,
            p.polar.alpha_stall,
            p.bem_tolerance,
        ] {
            w.f64(x);
        }
        w.i32(p.blades);
        w.i32(p.n_elements);
        w.i32(p.bem_max_iterations);
        w.bool(p.induction);
        w.bool(p.tip_loss);
        w.bool(p.hub_loss);
        w.f64(self.inflow.v);
        w.f64(self.inflow.omega);
        w.f64(self.inflow.pitch);
        w.bool(self.initialized);
        w.f64(self.time);
        w.bool(self.warm_start);
        let warm = self.warm.borrow().to_values();
        w.u32(u32::try_from(warm.len()).unwrap_or(u32::MAX));
        for h in warm {
            w.bool(h.is_some());
            if let Some((phi, slope)) = h {
                w.f64(phi);
                w.f64(slope);
            }
        }
        // The residual at each previous root at the last pitch (the next solve at the same
        // pitch starts from it).
        let (pitch, roots) = self.warm.borrow().roots();
        w.bool(pitch.is_some());
        w.f64(pitch.unwrap_or(0.0));
        w.u32(u32::try_from(roots.len()).unwrap_or(u32::MAX));
        for r in roots {
            w.bool(r.is_some());
            for x in r.unwrap_or_default() {
                w.f64(x);
            }
        }
        // The loads solved at the present inputs, if any (with the warm start they depend on
        // which solve came before, so a restored state carries them rather than solving again).
        match self.loads.get() {
            Some(Ok(l)) => {
                w.bool(true);
                for x in [l.torque, l.power, l.thrust, l.tsr] {
                    w.f64(x);
                }
                w.bool(l.converged);
                w.u32(l.iterations_max);
                w.u32(l.iterations_total);
            }
            _ => w.bool(false),
        }
        w.0
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        decode(bytes).map_err(|e| ModelError::error(format!("Rotor FMU state: {e}")))
    }
}

fn decode(bytes: &[u8]) -> Result<RotorFmu, String> {
    let mut r = Reader::new(bytes);
    let version = r.u32("layout version")?;
    if version != STATE_VERSION {
        return Err(format!("layout version {version} is not {STATE_VERSION}"));
    }
    let mut p = RotorParameters {
        radius: r.f64("R")?,
        hub_radius: r.f64("hub_radius")?,
        rho: r.f64("rho")?,
        chord_root: r.f64("chord_root")?,
        chord_tip: r.f64("chord_tip")?,
        chord_scale: r.f64("chord_scale")?,
        tsr_design: r.f64("tsr_design")?,
        alpha_design: r.f64("alpha_design")?,
        polar: Polar {
            cd0: r.f64("cd0")?,
            k_drag: r.f64("k_drag")?,
            alpha_stall: r.f64("alpha_stall")?,
        },
        bem_tolerance: r.f64("bem_tolerance")?,
        ..RotorParameters::default()
    };
    p.blades = r.i32("B")?;
    p.n_elements = r.i32("n_elements")?;
    p.bem_max_iterations = r.i32("bem_max_iterations")?;
    p.induction = r.bool("induction")?;
    p.tip_loss = r.bool("tip_loss")?;
    p.hub_loss = r.bool("hub_loss")?;
    let inflow = Inflow {
        v: r.f64("v")?,
        omega: r.f64("omega")?,
        pitch: r.f64("pitch")?,
    };
    let initialized = r.bool("initialized")?;
    let time = r.f64("time")?;
    let warm_start = r.bool("warm_start")?;
    let n = r.u32("warm start length")?;
    if n != 0 && i64::from(n) != i64::from(p.n_elements) {
        return Err(format!(
            "warm start length {n} is neither 0 nor n_elements = {}",
            p.n_elements
        ));
    }
    let mut warm = Vec::new();
    for _ in 0..n {
        warm.push(if r.bool("warm start entry")? {
            Some((r.f64("warm start phi")?, r.f64("warm start slope")?))
        } else {
            None
        });
    }
    let has_pitch = r.bool("warm start pitch given")?;
    let pitch = Some(r.f64("warm start pitch")?).filter(|_| has_pitch);
    let m_roots = r.u32("warm start roots length")?;
    if m_roots != 0 && m_roots != n {
        return Err(format!(
            "warm start roots length {m_roots} is neither 0 nor the warm start length {n}"
        ));
    }
    let mut roots = Vec::new();
    for _ in 0..m_roots {
        let given = r.bool("warm start root entry")?;
        let mut v = [0.0; 7];
        for x in &mut v {
            *x = r.f64("warm start root value")?;
        }
        roots.push(given.then_some(v));
    }
    let cached = if r.bool("loads cached")? {
        Some(RotorLoads {
            torque: r.f64("Q1")?,
            power: r.f64("P_aero")?,
            thrust: r.f64("thrust")?,
            tsr: r.f64("tsr")?,
            converged: r.bool("bem_converged")?,
            iterations_max: r.u32("bem_iterations_max")?,
            iterations_total: r.u32("bem_evaluations")?,
        })
    } else {
        None
    };
    r.finish()?;
    inflow.validate().map_err(|e| e.to_string())?;
    if initialized {
        p.validate().map_err(|e| e.to_string())?;
    }
    let mut m = RotorFmu::with(p, inflow);
    m.warm_start = warm_start;
    m.warm = RefCell::new(WarmStart::from_values(&warm).with_roots(pitch, &roots));
    if let Some(l) = cached {
        // Solved from a warm start before the state was saved: kept as solved, as a fresh
        // solve would start from the warm start it left and differ in the last bits.
        let _ = m.loads.set(Ok(l));
    }
    m.initialized = initialized;
    m.time = time;
    Ok(m)
}
