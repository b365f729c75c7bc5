//! The FMU glue of `Gearbox.fmu`: the drive train as an `fmi_layer::Model`, which the layer
//! exports for FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange.
//!
//! [`table`] holds the variable table; [`GearboxFmu`] implements [`fmi_layer::Model`] over
//! [`crate::Drivetrain`]; the generic FMI layer (`fmi-layer`) owns the C ABI, the state machine
//! and every check that follows from the table.

pub mod serial;
pub mod table;

use fmi_layer::table::{ContinuousState, DefaultExperiment, ModelInfo, Variable};
use fmi_layer::{Model, ModelError, ModelResult};

use crate::model::params::{ModelKind, ParameterError, Parameters, SolverKind, SunShaftGeometry};
use crate::model::system::{Output, N_OUTPUTS};
use crate::Drivetrain;
use table::Var;

/// Static description of `Gearbox.fmu`.
pub static INFO: ModelInfo = ModelInfo {
    model_name: "Gearbox",
    model_identifier: "Gearbox",
    description: "Torsional dynamics of a 1.5 MW wind-turbine drive train with a flexible sun-gear \
                  shaft: one planetary and two parallel stages, full 8-DOF chain or two-mass model, \
                  exact (matrix-exponential) or RK4 integration. Inputs Q1 (rotor torque) and Q2 \
                  (generator torque); outputs the dynamic transmission error, sun-shaft torque and \
                  acceleration, and the shaft speeds.",
    author: "Gearbox developers",
    version: env!("CARGO_PKG_VERSION"),
    units: table::UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3 },
    can_interpolate_inputs: true,
    max_output_derivative_order: 1,
    documentation_html: include_str!("documentation.html"),
    model_exchange: true,
    continuous_states: &CONTINUOUS_STATES,
    provides_directional_derivative: true,
    linear: true,
};

/// Number of Model Exchange states: those of the full 8-DOF chain. The two-mass model uses the
/// subset [`fmi_index`] maps, so that an importer always sees 16 states whatever `model` is.
pub const N_STATES: usize = 16;
/// Degrees of freedom of the full chain, the first half of [`N_STATES`].
const FULL_DOF: usize = N_STATES / 2;

/// Nominal magnitudes for a variable-step solver: the rotor angle and speed ~1, the
/// deflections ~1e-4 rad, their rates ~1e-2 rad/s.
const fn nominal(k: usize) -> f64 {
    match k {
        0 | FULL_DOF => 1.0,
        1..FULL_DOF => 1e-4,
        _ => 1e-2,
    }
}

const fn state(k: usize) -> ContinuousState {
    ContinuousState {
        state: Var::X1 as u32 + k as u32,
        derivative: Var::DX1 as u32 + k as u32,
        nominal: nominal(k),
    }
}

/// The states x[1..16] with their derivatives der(x[k]).
static CONTINUOUS_STATES: [ContinuousState; N_STATES] = {
    let mut all = [state(0); N_STATES];
    let mut k = 1;
    while k < N_STATES {
        all[k] = state(k);
        k += 1;
    }
    all
};

/// Index in the model's state vector (2n entries, n degrees of freedom) of Model Exchange state
/// `k` (0-based, x[k+1]): positions x[1..n] and speeds x[9..8+n]; `None` for the states the
/// two-mass model does not use (they stay 0 with derivative 0).
pub fn fmi_index(k: usize, dof: usize) -> Option<usize> {
    if k < FULL_DOF {
        (k < dof).then_some(k)
    } else {
        let j = k - FULL_DOF;
        (j < dof).then_some(dof + j)
    }
}

/// The Model Exchange state `k` a value reference names, and whether it is its derivative.
fn state_of(var: Var) -> Option<(usize, bool)> {
    let vr = var as u32;
    let (x0, dx0, n) = (Var::X1 as u32, Var::DX1 as u32, N_STATES as u32);
    if (x0..x0 + n).contains(&vr) {
        Some(((vr - x0) as usize, false))
    } else if (dx0..dx0 + n).contains(&vr) {
        Some(((vr - dx0) as usize, true))
    } else {
        None
    }
}

/// The Gearbox FMU instance: the parameters and inputs set so far and, from initialization on,
/// the running [`Drivetrain`].
#[derive(Debug, Clone)]
pub struct GearboxFmu {
    pub(crate) params: Parameters,
    pub(crate) k_s_from_geometry: bool,
    pub(crate) geometry: SunShaftGeometry,
    pub(crate) inputs: [f64; 2],
    pub(crate) slopes: [f64; 2],
    pub(crate) sim: Option<Drivetrain>,
}

/// The model output a variable is, if it is one.
fn output_of(var: Var) -> Option<Output> {
    Some(match var {
        Var::Delta => Output::Delta,
        Var::DeltaSync => Output::DeltaSync,
        Var::DeltaVib => Output::DeltaVib,
        Var::M => Output::M,
        Var::AlphaSun => Output::AlphaSun,
        Var::OmegaRotor => Output::OmegaRotor,
        Var::OmegaGen => Output::OmegaGen,
        _ => return None,
    })
}

/// Slots of the communication step's variables ([`Model::real_slot`]): the inputs Q1, Q2 at
/// 0 and 1, then the outputs in [`Output`] order from [`OUTPUT_SLOT`] on.
const OUTPUT_SLOT: u16 = 2;

/// The slot of a variable, if it is an input or an output.
fn slot_of(var: Var) -> Option<u16> {
    match var {
        Var::Q1 => Some(0),
        Var::Q2 => Some(1),
        _ => output_of(var).map(|o| OUTPUT_SLOT + o as u16),
    }
}

fn param_error(e: ParameterError) -> ModelError {
    ModelError::error(e.to_string())
}

fn sim_error(e: crate::Error) -> ModelError {
    ModelError::error(e.to_string())
}

#[cold]
fn not_an_input_slot(slot: u16) -> ModelError {
    ModelError::error(format!(
        "slot {slot} is not an input of Gearbox (Q1 is slot 0, Q2 slot 1)"
    ))
}

#[cold]
fn unknown_slot(slot: u16) -> ModelError {
    ModelError::error(format!("slot {slot} is not a variable of Gearbox"))
}

fn unknown_vr(vr: u32) -> ModelError {
    ModelError::error(format!("value reference {vr} is not a variable of Gearbox"))
}

fn unknown(vr: u32, what: &str) -> ModelError {
    ModelError::error(format!(
        "value reference {vr} is not a {what} variable of Gearbox"
    ))
}

impl GearboxFmu {
    /// State `k` (or its derivative) of the model now, 0 for a state the model does not use.
    fn state_value(&self, k: usize, derivative: bool) -> ModelResult<f64> {
        let sim = self.current()?;
        let Some(i) = fmi_index(k, sim.system().dof) else {
            return Ok(0.0);
        };
        Ok(if derivative {
            sim.system().derivative(&sim.state(), &sim.inputs())[i]
        } else {
            sim.state()[i]
        })
    }

    /// The parameters as they will be (or were) used, with the geometry switch applied.
    pub fn parameters(&self) -> Parameters {
        Parameters {
            sun_shaft_geometry: self.k_s_from_geometry.then_some(self.geometry),
            ..self.params
        }
    }

    /// The running simulation, once initialized.
    pub fn drivetrain(&self) -> Option<&Drivetrain> {
        self.sim.as_ref()
    }

    /// The simulation now, or the one initialization would start (for values read in
    /// initialization mode).
    fn current(&self) -> ModelResult<std::borrow::Cow<'_, Drivetrain>> {
        match &self.sim {
            Some(sim) => Ok(std::borrow::Cow::Borrowed(sim)),
            None => {
                let mut sim =
                    Drivetrain::with_inputs(self.parameters(), self.inputs).map_err(sim_error)?;
                sim.set_input_slopes(self.slopes[0], self.slopes[1])
                    .map_err(sim_error)?;
                Ok(std::borrow::Cow::Owned(sim))
            }
        }
    }

    /// Check one new parameter value against the bounds it has on its own. Bounds that tie
    /// parameters together (z_ring > z_planet, D1 > D) are checked when initialization ends, so
    /// the order in which an importer sets parameters does not matter.
    fn check_alone(&self, apply: impl FnOnce(&mut GearboxFmu)) -> ModelResult<()> {
        let mut probe = self.clone();
        probe.sim = None;
        probe.k_s_from_geometry = true;
        apply(&mut probe);
        probe.parameters().validate_each().map_err(param_error)
    }

    fn set_real_param(&mut self, var: Var, value: f64) -> ModelResult<()> {
        let field: fn(&mut GearboxFmu) -> &mut f64 = match var {
            Var::Beta => |m| &mut m.params.beta,
            Var::MPlanetary => |m| &mut m.params.m_planetary,
            Var::M4 => |m| &mut m.params.m_4,
            Var::M5 => |m| &mut m.params.m_5,
            Var::JRotor => |m| &mut m.params.j_rotor,
            Var::JCarrier => |m| &mut m.params.j_carrier,
            Var::JPlanet => |m| &mut m.params.j_planet,
            Var::JSun => |m| &mut m.params.j_sun,
            Var::J4 => |m| &mut m.params.j_4,
            Var::JInt => |m| &mut m.params.j_int,
            Var::J5p => |m| &mut m.params.j_5p,
            Var::JGen => |m| &mut m.params.j_gen,
            Var::MPlanet => |m| &mut m.params.m_planet,
            Var::KLss => |m| &mut m.params.k_lss,
            Var::KS => |m| &mut m.params.k_s,
            Var::KHss => |m| &mut m.params.k_hss,
            Var::KSp => |m| &mut m.params.k_sp,
            Var::KRp => |m| &mut m.params.k_rp,
            Var::K4 => |m| &mut m.params.k_4,
            Var::K5 => |m| &mut m.params.k_5,
            Var::OmegaRotorStart => |m| &mut m.params.omega_rotor_start,
            Var::G => |m| &mut m.geometry.shear_modulus,
            Var::D => |m| &mut m.geometry.d,
            Var::D1 => |m| &mut m.geometry.d1,
            Var::D2 => |m| &mut m.geometry.d2,
            Var::L1 => |m| &mut m.geometry.l1,
            Var::L2 => |m| &mut m.geometry.l2,
            _ => {
                return Err(ModelError::error(format!(
                    "{var:?} is not a settable Real parameter"
                )))
            }
        };
        self.check_alone(|m| *field(m) = value)?;
        *field(self) = value;
        Ok(())
    }

    fn set_integer_param(&mut self, var: Var, value: i32) -> ModelResult<()> {
        match var {
            Var::Model => self.params.model = ModelKind::from_code(value).map_err(param_error)?,
            Var::Solver => {
                self.params.solver = SolverKind::from_code(value).map_err(param_error)?
            }
            _ => {
                let field: fn(&mut GearboxFmu) -> &mut i32 = match var {
                    Var::ZPlanet => |m| &mut m.params.z_planet,
                    Var::ZRing => |m| &mut m.params.z_ring,
                    Var::ZSun => |m| &mut m.params.z_sun,
                    Var::Z4 => |m| &mut m.params.z_4,
                    Var::Z4p => |m| &mut m.params.z_4p,
                    Var::Z5 => |m| &mut m.params.z_5,
                    Var::Z5p => |m| &mut m.params.z_5p,
                    Var::NPlanets => |m| &mut m.params.n_planets,
                    _ => {
                        return Err(ModelError::error(format!(
                            "{var:?} is not a settable Integer parameter"
                        )))
                    }
                };
                self.check_alone(|m| *field(m) = value)?;
                *field(self) = value;
            }
        }
        Ok(())
    }
}

impl Model for GearboxFmu {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable] {
        table::VARIABLES
    }

    fn new() -> Self {
        Self {
            params: Parameters::default(),
            k_s_from_geometry: false,
            geometry: SunShaftGeometry::default(),
            inputs: [0.0; 2],
            slopes: [0.0; 2],
            sim: None,
        }
    }

    fn get_real(&self, vr: u32) -> ModelResult<f64> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        let p = &self.params;
        let g = &self.geometry;
        let output = |which: Output| -> ModelResult<f64> {
            match &self.sim {
                Some(sim) => Ok(sim.output(which)),
                None => Ok(self.current()?.output(which)),
            }
        };
        let frequency = |k: usize| -> ModelResult<f64> {
            Ok(self
                .current()?
                .natural_frequencies_hz()
                .get(k)
                .copied()
                .unwrap_or(0.0))
        };
        let ratios = || crate::model::geometry::Ratios::from_parameters(p);
        if let Some(which) = output_of(var) {
            return output(which);
        }
        if let Some((k, derivative)) = state_of(var) {
            return self.state_value(k, derivative);
        }
        Ok(match var {
            Var::Q1 => self.sim.as_ref().map_or(self.inputs[0], |s| s.inputs()[0]),
            Var::Q2 => self.sim.as_ref().map_or(self.inputs[1], |s| s.inputs()[1]),
            Var::Beta => p.beta,
            Var::MPlanetary => p.m_planetary,
            Var::M4 => p.m_4,
            Var::M5 => p.m_5,
            Var::JRotor => p.j_rotor,
            Var::JCarrier => p.j_carrier,
            Var::JPlanet => p.j_planet,
            Var::JSun => p.j_sun,
            Var::J4 => p.j_4,
            Var::JInt => p.j_int,
            Var::J5p => p.j_5p,
            Var::JGen => p.j_gen,
            Var::MPlanet => p.m_planet,
            Var::KLss => p.k_lss,
            Var::KS => p.k_s,
            Var::KHss => p.k_hss,
            Var::KSp => p.k_sp,
            Var::KRp => p.k_rp,
            Var::K4 => p.k_4,
            Var::K5 => p.k_5,
            Var::OmegaRotorStart => p.omega_rotor_start,
            Var::G => g.shear_modulus,
            Var::D => g.d,
            Var::D1 => g.d1,
            Var::D2 => g.d2,
            Var::L1 => g.l1,
            Var::L2 => g.l2,
            Var::IP => ratios().i_p,
            Var::I2 => ratios().i_2,
            Var::I3 => ratios().i_3,
            Var::N => ratios().n,
            Var::KSEffective => self.parameters().sun_shaft_stiffness(),
            Var::F1 => frequency(0)?,
            Var::F2 => frequency(1)?,
            Var::F3 => frequency(2)?,
            Var::F4 => frequency(3)?,
            Var::F5 => frequency(4)?,
            Var::F6 => frequency(5)?,
            Var::F7 => frequency(6)?,
            Var::F8 => frequency(7)?,
            _ => return Err(unknown(vr, "Real")),
        })
    }

    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> ModelResult<()> {
        // Several outputs of a running model: evaluate them together, once.
        if let (Some(sim), true) = (&self.sim, vrs.len() > 2) {
            let y = sim.output_values();
            for (o, &vr) in out.iter_mut().zip(vrs) {
                *o = match Var::from_vr(vr).and_then(output_of) {
                    Some(which) => y[which as usize],
                    None => self.get_real(vr)?,
                };
            }
            return Ok(());
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.get_real(vr)?;
        }
        Ok(())
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        match var {
            Var::Q1 | Var::Q2 => {
                let i = if var == Var::Q1 { 0 } else { 1 };
                if !value.is_finite() {
                    return Err(ModelError::error(format!(
                        "{} = {value} must be finite",
                        ["Q1", "Q2"][i]
                    )));
                }
                // A newly set input holds until a derivative for it is set again.
                match &mut self.sim {
                    Some(sim) => {
                        let mut u = sim.inputs();
                        u[i] = value;
                        sim.set_inputs(u[0], u[1]).map_err(sim_error)?;
                        let mut du = sim.input_slopes();
                        if du[i] != 0.0 {
                            du[i] = 0.0;
                            sim.set_input_slopes(du[0], du[1]).map_err(sim_error)?;
                        }
                    }
                    None => {
                        self.inputs[i] = value;
                        self.slopes[i] = 0.0;
                    }
                }
                Ok(())
            }
            _ => self.set_real_param(var, value),
        }
    }

    fn set_inputs(&mut self, vrs: &[u32], values: &[f64]) -> ModelResult<()> {
        let Some(sim) = &mut self.sim else {
            for (&vr, &x) in vrs.iter().zip(values) {
                self.set_real(vr, x)?;
            }
            return Ok(());
        };
        // Both inputs in one update of the running model; a newly set input holds (slope 0).
        let (mut u, mut du) = (sim.inputs(), sim.input_slopes());
        for (&vr, &x) in vrs.iter().zip(values) {
            let i = match Var::from_vr(vr) {
                Some(Var::Q1) => 0,
                Some(Var::Q2) => 1,
                _ => return Err(unknown(vr, "Real input")),
            };
            u[i] = x;
            du[i] = 0.0;
        }
        sim.set_inputs_and_slopes(u, du).map_err(sim_error)
    }

    fn real_slot(vr: u32) -> Option<u16> {
        Var::from_vr(vr).and_then(slot_of)
    }

    /// Inputs by slot (0: Q1, 1: Q2) straight into the running model; before initialization,
    /// as [`Model::set_inputs`].
    fn set_input_slots(&mut self, vrs: &[u32], slots: &[u16], values: &[f64]) -> ModelResult<()> {
        let Some(sim) = &mut self.sim else {
            return self.set_inputs(vrs, values);
        };
        // A newly set input holds (slope 0); the model checks the values once more (the layer
        // checked them against the table's bounds, which are the model's own).
        let (mut u, mut du) = (sim.inputs(), sim.input_slopes());
        for (&slot, &x) in slots.iter().zip(values) {
            let i = usize::from(slot);
            if i >= u.len() {
                return Err(not_an_input_slot(slot));
            }
            u[i] = x;
            du[i] = 0.0;
        }
        sim.set_inputs_and_slopes(u, du).map_err(sim_error)
    }

    /// Inputs and outputs by slot; the outputs from the one evaluation of y = C x + D u the
    /// running model keeps until its state or inputs change. Before initialization, as
    /// [`Model::get_reals`]. Inline: the FMI functions that call it on every step are compiled
    /// in the cdylib crate `gearbox-fmu`.
    #[inline(always)]
    fn get_slots(&self, vrs: &[u32], slots: &[u16], out: &mut [f64]) -> ModelResult<()> {
        let Some(sim) = &self.sim else {
            return self.get_reals(vrs, out);
        };
        let (u, y) = (sim.inputs(), sim.output_values());
        let mut all = [0.0; OUTPUT_SLOT as usize + N_OUTPUTS];
        all[..OUTPUT_SLOT as usize].copy_from_slice(&u);
        all[OUTPUT_SLOT as usize..].copy_from_slice(&y);
        for (o, &slot) in out.iter_mut().zip(slots) {
            match all.get(usize::from(slot)) {
                Some(&v) => *o = v,
                None => return Err(unknown_slot(slot)),
            }
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> ModelResult<i32> {
        let p = &self.params;
        Ok(
            match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Integer"))? {
                Var::Model => p.model as i32,
                Var::Solver => p.solver as i32,
                Var::ZPlanet => p.z_planet,
                Var::ZRing => p.z_ring,
                Var::ZSun => p.z_sun,
                Var::Z4 => p.z_4,
                Var::Z4p => p.z_4p,
                Var::Z5 => p.z_5,
                Var::Z5p => p.z_5p,
                Var::NPlanets => p.n_planets,
                _ => return Err(unknown(vr, "Integer")),
            },
        )
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Integer"))?;
        self.set_integer_param(var, value)
    }

    fn get_boolean(&self, vr: u32) -> ModelResult<bool> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Boolean"))? {
            Var::Preload => Ok(self.params.preload),
            Var::KSFromGeometry => Ok(self.k_s_from_geometry),
            _ => Err(unknown(vr, "Boolean")),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Boolean"))? {
            Var::Preload => self.params.preload = value,
            Var::KSFromGeometry => self.k_s_from_geometry = value,
            _ => return Err(unknown(vr, "Boolean")),
        }
        Ok(())
    }

    fn initialize(&mut self, start_time: f64) -> ModelResult<()> {
        let mut sim = Drivetrain::with_inputs(self.parameters(), self.inputs).map_err(sim_error)?;
        sim.set_input_slopes(self.slopes[0], self.slopes[1])
            .map_err(sim_error)?;
        sim.set_time(start_time);
        self.sim = Some(sim);
        Ok(())
    }

    #[inline] // called on every step from the cdylib crate (see `get_slots`)
    fn do_step(&mut self, _t: f64, h: f64) -> ModelResult<()> {
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| ModelError::error("the model is not initialized"))?;
        sim.step(h).map_err(sim_error)
    }

    fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> ModelResult<()> {
        let i = match Var::from_vr(vr) {
            Some(Var::Q1) => 0,
            Some(Var::Q2) => 1,
            _ => {
                return Err(ModelError::error(format!(
                    "value reference {vr} is not an input of Gearbox"
                )))
            }
        };
        if order != 1 {
            return Err(ModelError::error(format!(
                "der({}) of order {order}: only first-order input derivatives are supported",
                ["Q1", "Q2"][i]
            )));
        }
        if !value.is_finite() || value.abs() > crate::drivetrain::INPUT_LIMIT {
            return Err(ModelError::error(format!(
                "der({}) = {value} must be finite and within ±{:e} N.m/s",
                ["Q1", "Q2"][i],
                crate::drivetrain::INPUT_LIMIT
            )));
        }
        match &mut self.sim {
            Some(sim) => {
                let mut du = sim.input_slopes();
                du[i] = value;
                sim.set_input_slopes(du[0], du[1]).map_err(sim_error)
            }
            None => {
                self.slopes[i] = value;
                Ok(())
            }
        }
    }

    fn output_derivative(&self, vr: u32, order: i32) -> ModelResult<f64> {
        let Some(which) = Var::from_vr(vr).and_then(output_of) else {
            return Err(ModelError::error(format!(
                "value reference {vr} is not an output of Gearbox"
            )));
        };
        if order != 1 {
            return Err(ModelError::error(format!(
                "output derivative of order {order}: only order 1 is provided"
            )));
        }
        Ok(self.current()?.output_rate(which))
    }

    fn get_continuous_states(&self, x: &mut [f64]) -> ModelResult<()> {
        // In Initialization Mode (where FMI 2.0 section 3.2.3 allows this call) the states are
        // the initial ones the present parameters and inputs give, as for `get_real` of x[k].
        let sim = self.current()?;
        let (z, n) = (sim.state(), sim.system().dof);
        for (k, xk) in x.iter_mut().enumerate() {
            *xk = fmi_index(k, n).map_or(0.0, |i| z[i]);
        }
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()> {
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| ModelError::error("the model is not initialized"))?;
        let n = sim.system().dof;
        let z: Vec<f64> = (0..2 * n)
            .map(|i| {
                let k = if i < n { i } else { FULL_DOF + i - n };
                x[k]
            })
            .collect();
        sim.set_state(&z).map_err(sim_error)
    }

    fn get_derivatives(&self, dx: &mut [f64]) -> ModelResult<()> {
        // In initialization mode: the derivatives of the state initialization would start from.
        let sim = self.current()?;
        let zdot = sim.system().derivative(&sim.state(), &sim.inputs());
        let n = sim.system().dof;
        for (k, d) in dx.iter_mut().enumerate() {
            *d = fmi_index(k, n).map_or(0.0, |i| zdot[i]);
        }
        Ok(())
    }

    fn set_time(&mut self, t: f64) -> ModelResult<()> {
        if let Some(sim) = &mut self.sim {
            sim.set_time(t);
        }
        Ok(())
    }

    /// Exact partial derivatives of the linear system: A and B for the state derivatives, the
    /// output map C and D for the outputs (each output evaluated at a unit state or input, which
    /// is exact for y = C x + D u).
    fn partial_derivative(&self, unknown: u32, known: u32) -> ModelResult<f64> {
        let sim = self.current()?;
        let sys = sim.system();
        let n = sys.dof;
        let nx = sys.states();
        let known_var = Var::from_vr(known).ok_or_else(|| unknown_vr(known))?;
        // The known as a unit vector in (x, u); None: a state the model does not use.
        let (kx, ku) = match known_var {
            Var::Q1 => (None, Some(0)),
            Var::Q2 => (None, Some(1)),
            v => match state_of(v) {
                Some((k, false)) => match fmi_index(k, n) {
                    Some(i) => (Some(i), None),
                    None => return Ok(0.0),
                },
                _ => {
                    return Err(ModelError::error(format!(
                        "{known_var:?} is neither an input nor a continuous state"
                    )))
                }
            },
        };
        let unknown_var = Var::from_vr(unknown).ok_or_else(|| unknown_vr(unknown))?;
        if let Some(which) = output_of(unknown_var) {
            let mut x = vec![0.0; nx];
            let mut u = [0.0; 2];
            if let Some(i) = kx {
                x[i] = 1.0;
            }
            if let Some(j) = ku {
                u[j] = 1.0;
            }
            return Ok(sys.output(which, &x, &u));
        }
        match state_of(unknown_var) {
            Some((k, true)) => {
                let Some(row) = fmi_index(k, n) else {
                    return Ok(0.0);
                };
                Ok(match (kx, ku) {
                    (Some(i), _) => sys.a[(row, i)],
                    (_, Some(j)) => sys.b[(row, j)],
                    _ => 0.0,
                })
            }
            _ => Err(ModelError::error(format!(
                "{unknown_var:?} is neither an output nor a state derivative"
            ))),
        }
    }

    fn serialize(&self) -> Vec<u8> {
        serial::encode(self)
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        serial::decode(bytes).map_err(|e| ModelError::error(format!("FMU state: {e}")))
    }
}
