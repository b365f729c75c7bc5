//! The instance of a model and its state machine, in safe Rust, for every interface the layer
//! exports: FMI 2.0 Co-Simulation and Model Exchange, FMI 3.0 Co-Simulation and Model Exchange.
//!
//! The ABI fronts ([`crate::fmi2::abi`], [`crate::fmi3::abi`]) turn raw pointers into slices and
//! strings and call the methods here; every method returns a `Result` whose error names the
//! function, the variable and the reason. The error is logged once, at the boundary. Nothing
//! here knows an FMI C type: the fronts map [`Status`] and the state names to their version.
//! The one C-facing piece is String values: the instance owns the `CString`s that
//! `fmi2GetString` / `fmi3GetString` hand out ([`Instance::get_string`]), and receives the
//! bytes of the importer's C strings ([`Instance::set_string`]).
//!
//! # Behaviour
//! - Every function has a mask of the states it may be called in ([`Func::mask`]); a call in any
//!   other state is rejected with an error status.
//! - Every error status ends the run as the standards say: the instance enters the error state
//!   of its interface (FMI 2.0: Error; FMI 3.0: Terminated; see [`crate::state`]), where only
//!   getters, the FMU state functions, reset, free and the logging switch are allowed; a
//!   restored FMU state or `Reset` leaves it. The model keeps its values from before the
//!   failed call.
//! - A rejected `fmi2Set*` call with several values changes none of them. A value outside its
//!   variable's min/max is `fmi3Discard` in FMI 3.0 (section 2.2.3 names min/max violations as
//!   the use of `fmi3Discard`; the run may go on) and `fmi2Error` in FMI 2.0.
//! - String values are UTF-8 without NUL bytes, at most
//!   [`STRING_MAX_BYTES`](crate::table::STRING_MAX_BYTES) long; a NULL string, invalid UTF-8 or
//!   a longer value is refused with a message naming the variable.
//! - `fmi2DoStep` requires `currentCommunicationPoint` to equal the instance time within
//!   [`time_tolerance`] (`1e-12 * max(1, |t|)`); after the step the instance time is
//!   `currentCommunicationPoint + communicationStepSize`, so importers that compute the
//!   communication points as `t0 + n*h` or by summing `h` are both accepted.
//! - A step after which a Real output of the model is not finite (an overflow, e.g. from an
//!   absurd step size) is refused with an error; the model stays at the last communication
//!   point.
//! - A model `Discard` from `do_step` returns `fmi2Discard` and moves to `StepFailed` (the
//!   model's values stay those of the last communication point; `fmi2GetBooleanStatus(
//!   fmi2Terminated)` is false, the importer may reset, restore a state or terminate); FMI 3.0
//!   has no StepFailed, so there the instance stays in Step Mode.
//! - FMI 3.0 `fmi3SetTime` refuses a time below startTime, the second-last
//!   `fmi3CompletedIntegratorStep` or the last `fmi3EnterEventMode` (section 3.2.1).
//!
//! # Files
//! - here: the instance, its life cycle (instantiate, initialization, terminate, reset) and
//!   logging; the state machine itself is [`crate::state`], the statuses [`crate::status`];
//! - `verdict`: the value-reference index and the verdict cache of the Real getters and setters;
//! - `values`: the getters and setters of every type, input and output derivatives;
//! - `cosim`: `fmi2DoStep` / `fmi3DoStep` and FMI 2.0's status queries;
//! - `me`: Model Exchange (event and continuous-time mode, states, derivatives);
//! - `derivatives`: directional and adjoint derivatives;
//! - `snapshot`: FMU states, their registry and their serialized form.

mod cosim;
mod derivatives;
mod me;
mod snapshot;
mod values;
mod verdict;

pub use cosim::time_tolerance;
pub use snapshot::{
    deserialize_snapshot, serialize_snapshot, Snapshot, STATE_FORMAT_VERSION, STATE_MAGIC,
};

use crate::guid::guid;
use crate::logging::{Category, CATEGORIES};
use crate::state::{FmiState, Func, Interface};
use crate::status::{FmiError, FmiResult, Status};
use crate::Model;
use std::ffi::CString;
use verdict::{Verdict, VrIndex};

/// The receiver of log messages: `(status, category, message)`. The message is plain text;
/// the ABI layer escapes it for the importer's logger.
pub type LogSink = Box<dyn Fn(Status, Category, &str) + Send>;

/// What an FMU state snapshot holds besides the model.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LayerState {
    state: FmiState,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    last_step: Status,
    /// Model Exchange: the time of the last `EnterEventMode` (`f64::MIN` before the first).
    event_time: f64,
    /// Model Exchange: the times of the second-last and the last `CompletedIntegratorStep`
    /// (`f64::MIN` before them). With `event_time` and `start_time` they bound FMI 3.0's `fmi3SetTime`.
    completed: [f64; 2],
}

/// One instance of model `M` with the FMI layer's state.
pub struct Instance<M: Model> {
    model: M,
    layer: LayerState,
    iface: Interface,
    /// FMI 3.0 Co-Simulation: the importer asked for Event Mode (`eventModeUsed`).
    event_mode_used: bool,
    guid: String,
    /// `masks[f as usize]` is `f.mask_in(iface)`: the state check of every call is one lookup.
    masks: [u32; Func::ALL.len()],
    /// Value reference → row of the table.
    index: VrIndex,
    log: LogSink,
    enabled: [bool; CATEGORIES.len()],
    snapshots: Vec<Box<Snapshot<M>>>,
    /// The last list `get_real` accepted.
    get_verdict: std::cell::RefCell<Option<Verdict>>,
    /// The last list `set_real` accepted.
    set_verdict: Option<Verdict>,
    /// The C string handed out for each String variable by its table row (see
    /// [`Instance::get_string`]); empty until the first get.
    strings: Vec<Option<CString>>,
    /// The FMU's `resources` directory as the importer named it at instantiation.
    resources: Option<std::path::PathBuf>,
}

impl<M: Model> Instance<M> {
    /// A new instance in state `Instantiated` with every start value. With `logging_on`, every
    /// category is enabled; otherwise only the status categories (warnings, discards, errors)
    /// are, and `logCalls` is off.
    pub fn new(log: LogSink, logging_on: bool) -> Self {
        Self::for_interface(Interface::Fmi2Cs, log, logging_on)
    }

    /// A new instance of `iface` in state `Instantiated` (see [`Instance::new`]).
    pub fn for_interface(iface: Interface, log: LogSink, logging_on: bool) -> Self {
        let index = VrIndex::new(M::variables());
        let mut enabled = [true; CATEGORIES.len()];
        enabled[Category::Calls as usize] = logging_on;
        Self {
            model: M::new(),
            layer: Self::fresh_layer(),
            iface,
            event_mode_used: false,
            guid: guid::<M>(),
            masks: Func::ALL.map(|f| f.mask_in(iface)),
            index,
            log,
            enabled,
            snapshots: Vec::new(),
            get_verdict: std::cell::RefCell::new(None),
            set_verdict: None,
            strings: Vec::new(),
            resources: None,
        }
    }

    fn fresh_layer() -> LayerState {
        LayerState {
            state: FmiState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_step: Status::Ok,
            event_time: f64::MIN,
            completed: [f64::MIN; 2],
        }
    }

    /// The interface this instance was created for.
    pub fn interface(&self) -> Interface {
        self.iface
    }

    /// FMI 3.0 Co-Simulation: use Event Mode after initialization (`eventModeUsed`).
    pub fn set_event_mode_used(&mut self, used: bool) {
        self.event_mode_used = used;
    }

    /// The FMU's `resources` directory as the importer named it (see [`Model::set_resources`]):
    /// kept, and handed to the model now and after each reset.
    pub fn set_resources(&mut self, dir: Option<std::path::PathBuf>) {
        self.model.set_resources(dir.as_deref());
        self.resources = dir;
    }

    /// The `resources` directory the importer named at instantiation, if any.
    pub fn resources(&self) -> Option<&std::path::Path> {
        self.resources.as_deref()
    }

    /// The current state.
    pub fn state(&self) -> FmiState {
        self.layer.state
    }

    /// The current time in s.
    pub fn time(&self) -> f64 {
        self.layer.time
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The GUID this instance was created for.
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// Whether messages of `category` are passed to the logger.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    /// Pass a message to the logger when its category is enabled.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if self.is_enabled(category) {
            (self.log)(status, category, message);
        }
    }

    /// Log a `logCalls` message built lazily.
    #[inline]
    pub fn log_call(&self, message: impl FnOnce() -> String) {
        if self.is_enabled(Category::Calls) {
            (self.log)(Status::Ok, Category::Calls, &message());
        }
    }

    /// Log a rejected call of `func` with its status category.
    pub fn log_error(&self, func: Func, error: &FmiError) {
        self.log(
            error.status,
            error.status.category(),
            &format!("{}: {}", func.name_in(self.iface), error.message),
        );
    }

    /// Reject `func` unless the current state is in its mask.
    #[inline]
    pub fn check_state(&self, func: Func) -> FmiResult {
        let mask = self.masks[func as usize];
        if mask & self.layer.state.bit() != 0 {
            Ok(())
        } else {
            Err(self.state_error(mask))
        }
    }

    /// Why a function with `mask` is refused in the current state.
    #[cold]
    fn state_error(&self, mask: u32) -> FmiError {
        if mask == 0 {
            FmiError::error(format!(
                "not available to an instance of {}",
                self.iface.name()
            ))
        } else {
            FmiError::error(format!(
                "illegal call sequence: called in state {:?}{}",
                self.layer.state,
                self.error_state_note()
            ))
        }
    }

    /// Why an instance in FMI 2.0's Error state refuses a call (empty elsewhere: FMI 3.0's
    /// error state is Terminated, whose refusals need no note).
    fn error_state_note(&self) -> &'static str {
        if self.layer.state == FmiState::Error {
            ", entered after an earlier fmi2Error (FMI 2.0 section 2.1.3): restore an FMU state \
             taken before, or call fmi2Reset or fmi2FreeInstance"
        } else {
            ""
        }
    }

    /// Enter the error state of the interface ([`Interface::error_state`]): after any call
    /// that returned `fmi2Error` / `fmi3Error`, and after a caught panic.
    pub fn enter_error_state(&mut self) {
        self.layer.state = self.iface.error_state();
    }

    /// `fmi2SetDebugLogging`: switch the listed categories (all when `categories` is empty)
    /// on or off. An unknown category rejects the whole call.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult {
        if categories.is_empty() {
            self.enabled = [on; CATEGORIES.len()];
            return Ok(());
        }
        let mut enabled = self.enabled;
        for name in categories {
            let c = Category::from_name(name).ok_or_else(|| {
                let known: Vec<&str> = CATEGORIES.iter().map(|c| c.0).collect();
                FmiError::error(format!(
                    "unknown log category \"{name}\" (known: {})",
                    known.join(", ")
                ))
            })?;
            enabled[c as usize] = on;
        }
        self.enabled = enabled;
        Ok(())
    }

    /// `fmi2SetupExperiment`. The tolerance is accepted and not used.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        if let Some(tol) = tolerance {
            if !tol.is_finite() || tol <= 0.0 {
                return Err(FmiError::error(format!(
                    "tolerance = {tol} must be finite and > 0"
                )));
            }
        }
        if !start_time.is_finite() {
            return Err(FmiError::error(format!(
                "startTime = {start_time} must be finite"
            )));
        }
        if let Some(stop) = stop_time {
            if !stop.is_finite() || stop < start_time {
                return Err(FmiError::error(format!(
                    "stopTime = {stop} must be finite and >= startTime = {start_time}"
                )));
            }
        }
        self.layer.start_time = start_time;
        self.layer.time = start_time;
        self.layer.stop_time = stop_time;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.layer.state = FmiState::InitializationMode;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: [`Model::initialize`]; on error, or when a Real output of
    /// the initialized model is not finite, the instance stays in initialization mode, unchanged.
    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        let mut model = self.model.clone();
        model.initialize(self.layer.start_time)?;
        if let Some((name, y)) = Self::non_finite_output(&model) {
            return Err(FmiError::error(format!(
                "the parameters and inputs give output {name} = {y} at the start; initialization is refused and the instance stays in initialization mode"
            )));
        }
        self.model = model;
        self.layer.time = self.layer.start_time;
        self.layer.state = if self.iface.is_me() || self.event_mode_used {
            FmiState::EventMode
        } else {
            FmiState::StepComplete
        };
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> FmiResult {
        self.layer.state = FmiState::Terminated;
        self.model.terminate()?;
        Ok(())
    }

    /// `fmi2Reset`: a fresh model with start values in state `Instantiated`; logger, log
    /// categories, GUID and saved FMU states are kept.
    pub fn reset(&mut self) -> FmiResult {
        self.model = M::new();
        self.model.set_resources(self.resources.as_deref());
        self.layer = Self::fresh_layer();
        Ok(())
    }
}
