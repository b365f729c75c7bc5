//! The trait a model implements to become an FMI 2.0 Co-Simulation slave.

use crate::table::{ModelInfo, Variable};

/// How serious a rejected model call is, in FMI terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// `fmi2Discard`: the call was refused but the instance is fine (e.g. a step the model cannot take).
    Discard,
    /// `fmi2Error`: the call was invalid (bad value, bad reference); the instance keeps its previous state.
    Error,
}

/// An error returned by a model: what was wrong, naming the variable or parameter and the reason
/// ([`ModelFault`], read through `Deref`: `e.severity`, `e.message`). Boxed, so that a
/// [`ModelResult`] of `()` is one pointer wide and returns in a register.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError(Box<ModelFault>);

/// What a [`ModelError`] holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelFault {
    /// Severity as mapped to the FMI status.
    pub severity: Severity,
    /// Human-readable message, e.g. `"J_rotor = -1 must be > 0 kg.m2"`.
    pub message: String,
}

impl std::ops::Deref for ModelError {
    type Target = ModelFault;
    fn deref(&self) -> &ModelFault {
        &self.0
    }
}

impl std::ops::DerefMut for ModelError {
    fn deref_mut(&mut self) -> &mut ModelFault {
        &mut self.0
    }
}

impl ModelError {
    /// The severity and message, unboxed.
    pub fn into_fault(self) -> ModelFault {
        *self.0
    }

    /// An `fmi2Error` with the given message.
    #[cold]
    pub fn error(message: impl Into<String>) -> Self {
        Self(Box::new(ModelFault {
            severity: Severity::Error,
            message: message.into(),
        }))
    }
    /// An `fmi2Discard` with the given message.
    #[cold]
    pub fn discard(message: impl Into<String>) -> Self {
        Self(Box::new(ModelFault {
            severity: Severity::Discard,
            message: message.into(),
        }))
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ModelError {}

/// Result of a model call.
pub type ModelResult<T> = Result<T, ModelError>;

/// A model that the FMI layer can export.
///
/// The layer owns the FMI state machine, pointer checks, panic boundary, logging and the checks
/// that follow from the variable table (unknown value reference, wrong type, setting a variable
/// whose causality/variability forbids it in the current state, non-finite reals, table min/max).
/// The model only stores values, validates what the table cannot express, and steps.
///
/// Every method that can fail must leave `self` unchanged when it returns `Err`.
pub trait Model: Clone + Send + 'static {
    /// Static description of the model.
    fn info() -> &'static ModelInfo;

    /// The variable table. Value references are unique across it.
    fn variables() -> &'static [Variable];

    /// A new instance with every start value of the table.
    fn new() -> Self;

    /// Value of a Real variable (any causality). `vr` is a Real of the table.
    fn get_real(&self, vr: u32) -> ModelResult<f64>;
    /// Several Real values at once: `out[i]` for `vrs[i]`, each a Real of the table that may be
    /// read now. The default asks [`Model::get_real`] for each; a model whose outputs share work
    /// may compute them together. The values must equal what `get_real` returns.
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> ModelResult<()> {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.get_real(vr)?;
        }
        Ok(())
    }

    /// Set a Real parameter or input. `vr` is a settable Real of the table, `value` is finite and
    /// within the table's bounds. Setting an input must not fail for such a value: the layer
    /// sets several inputs in place, without a copy to fall back on.
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()>;

    /// Set several Real inputs at once (`vrs[i]` to `values[i]`), each a Real input of the table
    /// with a finite value within its bounds: the path of every communication step. The default
    /// calls [`Model::set_real`] for each; a model may apply them together. Like `set_real` of an
    /// input, it must not fail for such values.
    fn set_inputs(&mut self, vrs: &[u32], values: &[f64]) -> ModelResult<()> {
        for (&vr, &x) in vrs.iter().zip(values) {
            self.set_real(vr, x)?;
        }
        Ok(())
    }

    /// The slot of Real variable `vr` on the path of every communication step: an index the
    /// model chooses into its own inputs and outputs, so that [`Model::set_input_slots`] and
    /// [`Model::get_slots`] need not decode value references again. The layer asks once
    /// per value-reference list, when it checks the list, and passes the slots with every later
    /// call that brings the same list. `None` (the default, and for every variable that is not
    /// an input or output) keeps the variable on [`Model::set_inputs`] and [`Model::get_reals`].
    fn real_slot(vr: u32) -> Option<u16> {
        let _ = vr;
        None
    }

    /// Set Real inputs by slot: `slots[i]` is [`Model::real_slot`] of input `vrs[i]`, every
    /// value finite and within the table's bounds. Like [`Model::set_inputs`] (its default), it
    /// must not fail for such values.
    fn set_input_slots(&mut self, vrs: &[u32], slots: &[u16], values: &[f64]) -> ModelResult<()> {
        let _ = slots;
        self.set_inputs(vrs, values)
    }

    /// Read Real variables by slot: `out[i]` for `vrs[i]`, whose slot is `slots[i]` (each a
    /// Real of the table that may be read now). The values must equal what
    /// [`Model::get_real`] returns; the default is [`Model::get_reals`].
    fn get_slots(&self, vrs: &[u32], slots: &[u16], out: &mut [f64]) -> ModelResult<()> {
        let _ = slots;
        self.get_reals(vrs, out)
    }

    /// Value of an Integer variable.
    fn get_integer(&self, vr: u32) -> ModelResult<i32> {
        Err(ModelError::error(format!(
            "no Integer variable with value reference {vr}"
        )))
    }
    /// Set an Integer parameter or input, within the table's bounds.
    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        let _ = value;
        Err(ModelError::error(format!(
            "no Integer variable with value reference {vr}"
        )))
    }
    /// Value of a Boolean variable.
    fn get_boolean(&self, vr: u32) -> ModelResult<bool> {
        Err(ModelError::error(format!(
            "no Boolean variable with value reference {vr}"
        )))
    }
    /// Set a Boolean parameter or input.
    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        let _ = value;
        Err(ModelError::error(format!(
            "no Boolean variable with value reference {vr}"
        )))
    }

    /// Value of a String variable. The layer hands it to the importer as a C string, so it
    /// must hold no NUL byte and be at most [`crate::table::STRING_MAX_BYTES`] long.
    fn get_string(&self, vr: u32) -> ModelResult<String> {
        Err(ModelError::error(format!(
            "no String variable with value reference {vr}"
        )))
    }
    /// Set a String parameter or input: `value` is valid UTF-8 without NUL bytes, at most
    /// [`crate::table::STRING_MAX_BYTES`] long (the layer has checked it). As for Reals,
    /// setting an input must not fail for such a value: several inputs are set in place. A
    /// String the model holds is part of an in-memory FMU state (`fmi2GetFMUstate` clones the
    /// model) and of a serialized one exactly when [`Model::serialize`] writes it.
    fn set_string(&mut self, vr: u32, value: &str) -> ModelResult<()> {
        let _ = value;
        Err(ModelError::error(format!(
            "no String variable with value reference {vr}"
        )))
    }

    /// `fmi2ExitInitializationMode`: validate all parameters together and prepare stepping from
    /// `start_time` (s). On `Err` the instance stays in initialization mode, unchanged.
    fn initialize(&mut self, start_time: f64) -> ModelResult<()>;

    /// The FMU's unpacked `resources` directory as the importer named it at instantiation
    /// (FMI 2.0 `fmuResourceLocation`, a `file:` URI; FMI 3.0 `resourcePath`; see
    /// [`crate::resources`]), or `None` when it named none that is a local path. Called after
    /// [`Model::new`] at instantiation and again after each reset. The default ignores it.
    fn set_resources(&mut self, dir: Option<&std::path::Path>) {
        let _ = dir;
    }

    /// `fmi2Terminate` / `fmi3Terminate`: end the run (release what the run holds, make a
    /// final call to an external library). The instance is terminated whatever this returns;
    /// an `Err` is reported to the importer and logged.
    fn terminate(&mut self) -> ModelResult<()> {
        Ok(())
    }

    /// `fmi2DoStep`: advance the model from time `t` by `h` seconds (finite, > 0) with the inputs
    /// held, or ramped where input derivatives were set. After it, outputs describe `t + h` and
    /// are finite. A step that would make any output non-finite, or that the model cannot take,
    /// returns `Err` with the model unchanged (`Severity::Error`: the instance goes on) or
    /// `Severity::Discard` (the instance moves to StepFailed).
    fn do_step(&mut self, t: f64, h: f64) -> ModelResult<()>;

    /// `fmi2SetRealInputDerivatives`: the `order`-th time derivative of input `vr` over the next
    /// step(s). Only called when [`ModelInfo::can_interpolate_inputs`]; `order` ≥ 1, value finite.
    fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> ModelResult<()> {
        let _ = (order, value);
        Err(ModelError::error(format!(
            "input derivatives are not supported (value reference {vr})"
        )))
    }

    /// `fmi2GetRealOutputDerivatives`: the `order`-th time derivative of output `vr` now.
    /// Only called for `1 <= order <= max_output_derivative_order`.
    fn output_derivative(&self, vr: u32, order: i32) -> ModelResult<f64> {
        let _ = order;
        Err(ModelError::error(format!(
            "output derivatives are not supported (value reference {vr})"
        )))
    }

    // ---- Model Exchange: the continuous states of `ModelInfo::continuous_states` ----------

    /// The continuous states x, in the order of [`ModelInfo::continuous_states`]
    /// (`x.len()` equals its length). The default serves a model without states.
    fn get_continuous_states(&self, x: &mut [f64]) -> ModelResult<()> {
        no_states(x.len())
    }

    /// Set the continuous states (finite values, `x.len()` as above) while the importer
    /// integrates them; outputs and derivatives then follow from them.
    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()> {
        no_states(x.len())
    }

    /// The state derivatives dx/dt at the present states, inputs and time.
    fn get_derivatives(&self, dx: &mut [f64]) -> ModelResult<()> {
        no_states(dx.len())
    }

    /// Model Exchange: the importer sets the independent variable time (s, finite).
    fn set_time(&mut self, t: f64) -> ModelResult<()> {
        let _ = t;
        Ok(())
    }

    /// ∂unknown/∂known at the present point, for `ModelInfo::provides_directional_derivative`:
    /// `unknown` an output or a state derivative, `known` an input or a continuous state (value
    /// references of the table; the layer has checked their roles).
    fn partial_derivative(&self, unknown: u32, known: u32) -> ModelResult<f64> {
        Err(ModelError::error(format!(
            "partial derivatives are not provided (unknown {unknown}, known {known})"
        )))
    }

    /// The complete instance state (parameters, inputs, dynamic state) as bytes, so that
    /// [`Model::deserialize`] restores it bit for bit. The layer adds a header and checksum.
    fn serialize(&self) -> Vec<u8>;

    /// Rebuild an instance from [`Model::serialize`] output; `Err` on any malformed input.
    fn deserialize(bytes: &[u8]) -> ModelResult<Self>;
}

fn no_states(n: usize) -> ModelResult<()> {
    if n == 0 {
        Ok(())
    } else {
        Err(ModelError::error(format!(
            "the model has no continuous states, {n} were passed"
        )))
    }
}
