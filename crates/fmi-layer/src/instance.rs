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
//!   other state is rejected with `fmi2Error` and changes nothing.
//! - A rejected `fmi2Set*` call with several values changes none of them.
//! - String values are UTF-8 without NUL bytes, at most
//!   [`STRING_MAX_BYTES`] long; a NULL string, invalid UTF-8 or
//!   a longer value is refused with a message naming the variable.
//! - `fmi2DoStep` requires `currentCommunicationPoint` to equal the instance time within
//!   [`time_tolerance`] (`1e-12 * max(1, |t|)`); after the step the instance time is
//!   `currentCommunicationPoint + communicationStepSize`, so importers that compute the
//!   communication points as `t0 + n*h` or by summing `h` are both accepted.
//! - A step after which a Real output of the model is not finite (an overflow, e.g. from an
//!   absurd step size) is refused with `fmi2Error` and the instance stays at the last
//!   communication point, unchanged.
//! - A model `Discard` from `do_step` returns `fmi2Discard` and moves to `StepFailed` (the
//!   model's values stay those of the last communication point; `fmi2GetBooleanStatus(
//!   fmi2Terminated)` is false, the importer may reset, restore a state or terminate). A model
//!   `Error` from `do_step` and a caught panic move to `Error`, from which only getters, state
//!   restore, `fmi2Reset` and `fmi2FreeInstance` are allowed.

use crate::bytes::{Reader, Writer};
use crate::guid::{fnv1a_64, guid};
use crate::logging::{Category, CATEGORIES};
use std::ffi::{c_char, CString};

use crate::table::{
    causality_name, variability_name, Causality, Kind, VarType, Variability, Variable,
    STRING_MAX_BYTES,
};
use crate::{Model, ModelError, Severity};

/// An FMI status as returned by the functions of the standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `fmi2OK`
    Ok,
    /// `fmi2Warning`
    Warning,
    /// `fmi2Discard`
    Discard,
    /// `fmi2Error`
    Error,
    /// `fmi2Fatal`
    Fatal,
}

impl Status {
    /// The log category of messages with this status.
    pub fn category(self) -> Category {
        match self {
            Status::Ok => Category::Calls,
            Status::Warning => Category::Warning,
            Status::Discard => Category::Discard,
            Status::Error => Category::Error,
            Status::Fatal => Category::Fatal,
        }
    }
}

/// A rejected call: the status to return and the message to log ([`Rejection`], read through
/// `Deref`: `e.status`, `e.message`). Boxed, so that an [`FmiResult`] is one pointer wide and
/// the calls of every communication step return `Ok` in a register rather than through memory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FmiError(Box<Rejection>);

/// What an [`FmiError`] holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rejection {
    /// `Discard`, `Error` or `Fatal`.
    pub status: Status,
    /// What was wrong, naming the variable and the reason (without the function name).
    pub message: String,
}

impl std::ops::Deref for FmiError {
    type Target = Rejection;
    fn deref(&self) -> &Rejection {
        &self.0
    }
}

impl std::ops::DerefMut for FmiError {
    fn deref_mut(&mut self) -> &mut Rejection {
        &mut self.0
    }
}

impl FmiError {
    /// An `fmi2Error`.
    #[cold]
    pub fn error(message: impl Into<String>) -> Self {
        Self(Box::new(Rejection {
            status: Status::Error,
            message: message.into(),
        }))
    }
    /// An `fmi2Discard`.
    #[cold]
    pub fn discard(message: impl Into<String>) -> Self {
        Self(Box::new(Rejection {
            status: Status::Discard,
            message: message.into(),
        }))
    }
}

impl From<ModelError> for FmiError {
    fn from(e: ModelError) -> Self {
        let fault = e.into_fault();
        match fault.severity {
            Severity::Discard => FmiError::discard(fault.message),
            Severity::Error => FmiError::error(fault.message),
        }
    }
}

impl std::fmt::Display for FmiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for FmiError {}

/// Result of an instance method.
pub type FmiResult<T = ()> = Result<T, FmiError>;

/// Which FMI version and interface type an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// FMI 2.0 Co-Simulation (`fmi2CoSimulation`).
    Fmi2Cs,
    /// FMI 2.0 Model Exchange (`fmi2ModelExchange`).
    Fmi2Me,
    /// FMI 3.0 Co-Simulation (`fmi3InstantiateCoSimulation`).
    Fmi3Cs,
    /// FMI 3.0 Model Exchange (`fmi3InstantiateModelExchange`).
    Fmi3Me,
}

impl Interface {
    /// Whether the importer integrates the continuous states (Model Exchange).
    pub fn is_me(self) -> bool {
        matches!(self, Interface::Fmi2Me | Interface::Fmi3Me)
    }
    /// Whether this is an FMI 3.0 interface.
    pub fn is_fmi3(self) -> bool {
        matches!(self, Interface::Fmi3Cs | Interface::Fmi3Me)
    }
    /// The interface's name in log messages.
    pub fn name(self) -> &'static str {
        match self {
            Interface::Fmi2Cs => "FMI 2.0 Co-Simulation",
            Interface::Fmi2Me => "FMI 2.0 Model Exchange",
            Interface::Fmi3Cs => "FMI 3.0 Co-Simulation",
            Interface::Fmi3Me => "FMI 3.0 Model Exchange",
        }
    }
}

/// The states of an instance (as in the Modelica Reference FMUs, whose state enum also covers
/// every version's modes). Co-Simulation uses StepComplete (FMI 3.0: Step Mode), Model Exchange
/// EventMode and ContinuousTimeMode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiState {
    /// Before `fmi2Instantiate` / after `fmi2FreeInstance`.
    StartAndEnd,
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep`.
    StepComplete,
    /// An asynchronous step is running (never entered: steps are synchronous).
    StepInProgress,
    /// The last `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    /// A step was canceled (never entered: steps are synchronous).
    StepCanceled,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a model error in `fmi2DoStep` or a caught panic.
    Error,
    /// Not recoverable (never entered: instances are independent, so a failing instance is
    /// put in `Error`).
    Fatal,
    /// Model Exchange (and FMI 3.0 Co-Simulation with `eventModeUsed`): Event Mode.
    EventMode,
    /// Model Exchange: Continuous-Time Mode, where the importer integrates the states.
    ContinuousTimeMode,
}

impl FmiState {
    const ALL: [FmiState; 12] = [
        FmiState::StartAndEnd,
        FmiState::Instantiated,
        FmiState::InitializationMode,
        FmiState::StepComplete,
        FmiState::StepInProgress,
        FmiState::StepFailed,
        FmiState::StepCanceled,
        FmiState::Terminated,
        FmiState::Error,
        FmiState::Fatal,
        FmiState::EventMode,
        FmiState::ContinuousTimeMode,
    ];

    /// The bit of this state in a [`Func::mask`].
    pub const fn bit(self) -> u32 {
        1 << self as u32
    }

    fn code(self) -> u8 {
        self as u8
    }

    fn from_code(code: u8) -> Option<FmiState> {
        Self::ALL.get(usize::from(code)).copied()
    }
}

const START_AND_END: u32 = FmiState::StartAndEnd.bit();
const INSTANTIATED: u32 = FmiState::Instantiated.bit();
const INIT: u32 = FmiState::InitializationMode.bit();
const STEP_COMPLETE: u32 = FmiState::StepComplete.bit();
const STEP_IN_PROGRESS: u32 = FmiState::StepInProgress.bit();
const STEP_FAILED: u32 = FmiState::StepFailed.bit();
const STEP_CANCELED: u32 = FmiState::StepCanceled.bit();
const TERMINATED: u32 = FmiState::Terminated.bit();
const ERROR: u32 = FmiState::Error.bit();
const EVENT: u32 = FmiState::EventMode.bit();
const CONT: u32 = FmiState::ContinuousTimeMode.bit();

/// Every state in which the instance exists and is not fatally broken.
const ALIVE: u32 = INSTANTIATED
    | INIT
    | STEP_COMPLETE
    | STEP_IN_PROGRESS
    | STEP_FAILED
    | STEP_CANCELED
    | TERMINATED
    | ERROR
    | EVENT
    | CONT;
/// The states in which values may be read.
const READABLE: u32 = INSTANTIATED
    | INIT
    | STEP_COMPLETE
    | STEP_FAILED
    | STEP_CANCELED
    | TERMINATED
    | ERROR
    | EVENT
    | CONT;

/// The states an instance of `iface` can be in after instantiation (and so the states an FMU
/// state snapshot of it can claim): StepCanceled is never entered (steps are synchronous), so a
/// serialized state claiming it is forged and rejected; a Co-Simulation state restored into a
/// Model Exchange instance, or the reverse, is rejected too.
fn reachable(iface: Interface) -> u32 {
    match iface {
        Interface::Fmi2Cs => INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR,
        Interface::Fmi3Cs => INSTANTIATED | INIT | EVENT | STEP_COMPLETE | TERMINATED | ERROR,
        Interface::Fmi2Me | Interface::Fmi3Me => {
            INSTANTIATED | INIT | EVENT | CONT | TERMINATED | ERROR
        }
    }
}

/// The FMI functions that act on an instance, by what they do; [`Func::name_in`] gives the C
/// name of each in each version (`fmi2GetReal` / `fmi3GetFloat64`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Func {
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    // Model Exchange (FMI 2.0 and 3.0)
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    // FMI 3.0 only
    EnterStepMode,
    GetNumberOfContinuousStates,
    GetNumberOfEventIndicators,
    GetVariableDependencies,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EvaluateDiscreteStates,
    /// A getter or setter of a type no variable of the table has (FMI 3.0 `fmi3GetFloat32`,
    /// `fmi3SetBinary`, clocks, ...): only the empty call succeeds.
    OtherType,
    /// A function of an interface the FMU does not implement (FMI 3.0 Scheduled Execution).
    Unsupported,
}

impl Func {
    /// Every function, in declaration order: `Func::ALL[f as usize] == f`.
    pub const ALL: [Func; 52] = [
        Func::SetDebugLogging,
        Func::Instantiate,
        Func::FreeInstance,
        Func::SetupExperiment,
        Func::EnterInitializationMode,
        Func::ExitInitializationMode,
        Func::Terminate,
        Func::Reset,
        Func::GetReal,
        Func::GetInteger,
        Func::GetBoolean,
        Func::GetString,
        Func::SetReal,
        Func::SetInteger,
        Func::SetBoolean,
        Func::SetString,
        Func::GetFMUstate,
        Func::SetFMUstate,
        Func::FreeFMUstate,
        Func::SerializedFMUstateSize,
        Func::SerializeFMUstate,
        Func::DeSerializeFMUstate,
        Func::GetDirectionalDerivative,
        Func::SetRealInputDerivatives,
        Func::GetRealOutputDerivatives,
        Func::DoStep,
        Func::CancelStep,
        Func::GetStatus,
        Func::GetRealStatus,
        Func::GetIntegerStatus,
        Func::GetBooleanStatus,
        Func::GetStringStatus,
        Func::EnterEventMode,
        Func::NewDiscreteStates,
        Func::EnterContinuousTimeMode,
        Func::CompletedIntegratorStep,
        Func::SetTime,
        Func::SetContinuousStates,
        Func::GetDerivatives,
        Func::GetEventIndicators,
        Func::GetContinuousStates,
        Func::GetNominalsOfContinuousStates,
        Func::EnterStepMode,
        Func::GetNumberOfContinuousStates,
        Func::GetNumberOfEventIndicators,
        Func::GetVariableDependencies,
        Func::GetAdjointDerivative,
        Func::EnterConfigurationMode,
        Func::ExitConfigurationMode,
        Func::EvaluateDiscreteStates,
        Func::OtherType,
        Func::Unsupported,
    ];

    /// The FMI 2.0 C name of the function, e.g. `fmi2DoStep`.
    pub fn name(self) -> &'static str {
        self.name_in(Interface::Fmi2Cs)
    }

    /// The C name of the function in the version of `iface`.
    pub fn name_in(self, iface: Interface) -> &'static str {
        let (two, three) = match self {
            Func::SetDebugLogging => ("fmi2SetDebugLogging", "fmi3SetDebugLogging"),
            Func::Instantiate => ("fmi2Instantiate", "fmi3Instantiate"),
            Func::FreeInstance => ("fmi2FreeInstance", "fmi3FreeInstance"),
            Func::SetupExperiment => ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
            Func::EnterInitializationMode => {
                ("fmi2EnterInitializationMode", "fmi3EnterInitializationMode")
            }
            Func::ExitInitializationMode => {
                ("fmi2ExitInitializationMode", "fmi3ExitInitializationMode")
            }
            Func::Terminate => ("fmi2Terminate", "fmi3Terminate"),
            Func::Reset => ("fmi2Reset", "fmi3Reset"),
            Func::GetReal => ("fmi2GetReal", "fmi3GetFloat64"),
            Func::GetInteger => ("fmi2GetInteger", "fmi3GetInt32"),
            Func::GetBoolean => ("fmi2GetBoolean", "fmi3GetBoolean"),
            Func::GetString => ("fmi2GetString", "fmi3GetString"),
            Func::SetReal => ("fmi2SetReal", "fmi3SetFloat64"),
            Func::SetInteger => ("fmi2SetInteger", "fmi3SetInt32"),
            Func::SetBoolean => ("fmi2SetBoolean", "fmi3SetBoolean"),
            Func::SetString => ("fmi2SetString", "fmi3SetString"),
            Func::GetFMUstate => ("fmi2GetFMUstate", "fmi3GetFMUState"),
            Func::SetFMUstate => ("fmi2SetFMUstate", "fmi3SetFMUState"),
            Func::FreeFMUstate => ("fmi2FreeFMUstate", "fmi3FreeFMUState"),
            Func::SerializedFMUstateSize => {
                ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize")
            }
            Func::SerializeFMUstate => ("fmi2SerializeFMUstate", "fmi3SerializeFMUState"),
            Func::DeSerializeFMUstate => ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
            Func::GetDirectionalDerivative => (
                "fmi2GetDirectionalDerivative",
                "fmi3GetDirectionalDerivative",
            ),
            Func::SetRealInputDerivatives => {
                ("fmi2SetRealInputDerivatives", "fmi3SetRealInputDerivatives")
            }
            Func::GetRealOutputDerivatives => {
                ("fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives")
            }
            Func::DoStep => ("fmi2DoStep", "fmi3DoStep"),
            Func::CancelStep => ("fmi2CancelStep", "fmi3CancelStep"),
            Func::GetStatus => ("fmi2GetStatus", "fmi3GetStatus"),
            Func::GetRealStatus => ("fmi2GetRealStatus", "fmi3GetRealStatus"),
            Func::GetIntegerStatus => ("fmi2GetIntegerStatus", "fmi3GetIntegerStatus"),
            Func::GetBooleanStatus => ("fmi2GetBooleanStatus", "fmi3GetBooleanStatus"),
            Func::GetStringStatus => ("fmi2GetStringStatus", "fmi3GetStringStatus"),
            Func::EnterEventMode => ("fmi2EnterEventMode", "fmi3EnterEventMode"),
            Func::NewDiscreteStates => ("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"),
            Func::EnterContinuousTimeMode => {
                ("fmi2EnterContinuousTimeMode", "fmi3EnterContinuousTimeMode")
            }
            Func::CompletedIntegratorStep => {
                ("fmi2CompletedIntegratorStep", "fmi3CompletedIntegratorStep")
            }
            Func::SetTime => ("fmi2SetTime", "fmi3SetTime"),
            Func::SetContinuousStates => ("fmi2SetContinuousStates", "fmi3SetContinuousStates"),
            Func::GetDerivatives => ("fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives"),
            Func::GetEventIndicators => ("fmi2GetEventIndicators", "fmi3GetEventIndicators"),
            Func::GetContinuousStates => ("fmi2GetContinuousStates", "fmi3GetContinuousStates"),
            Func::GetNominalsOfContinuousStates => (
                "fmi2GetNominalsOfContinuousStates",
                "fmi3GetNominalsOfContinuousStates",
            ),
            Func::EnterStepMode => ("fmi2EnterStepMode", "fmi3EnterStepMode"),
            Func::GetNumberOfContinuousStates => (
                "fmi2GetNumberOfContinuousStates",
                "fmi3GetNumberOfContinuousStates",
            ),
            Func::GetNumberOfEventIndicators => (
                "fmi2GetNumberOfEventIndicators",
                "fmi3GetNumberOfEventIndicators",
            ),
            Func::GetVariableDependencies => {
                ("fmi2GetVariableDependencies", "fmi3GetVariableDependencies")
            }
            Func::GetAdjointDerivative => ("fmi2GetAdjointDerivative", "fmi3GetAdjointDerivative"),
            Func::EnterConfigurationMode => {
                ("fmi2EnterConfigurationMode", "fmi3EnterConfigurationMode")
            }
            Func::ExitConfigurationMode => {
                ("fmi2ExitConfigurationMode", "fmi3ExitConfigurationMode")
            }
            Func::EvaluateDiscreteStates => {
                ("fmi2EvaluateDiscreteStates", "fmi3EvaluateDiscreteStates")
            }
            Func::OtherType => ("fmi2 getter or setter", "fmi3 getter or setter"),
            Func::Unsupported => ("fmi2 function", "fmi3 function"),
        };
        if iface.is_fmi3() {
            three
        } else {
            two
        }
    }

    /// The states in which the function may be called in FMI 2.0 Co-Simulation (bits of
    /// [`FmiState::bit`]).
    pub fn mask(self) -> u32 {
        self.mask_in(Interface::Fmi2Cs)
    }

    /// The states in which the function may be called by an instance of `iface`; 0 where the
    /// function does not belong to the interface (a Co-Simulation function called on a Model
    /// Exchange instance, or the reverse).
    #[inline]
    pub fn mask_in(self, iface: Interface) -> u32 {
        match iface {
            Interface::Fmi2Cs => self.mask_fmi2_cs(),
            Interface::Fmi2Me => self.mask_fmi2_me(),
            Interface::Fmi3Cs => self.mask_fmi3(false),
            Interface::Fmi3Me => self.mask_fmi3(true),
        }
    }

    #[inline]
    fn mask_fmi2_cs(self) -> u32 {
        match self {
            Func::SetDebugLogging => ALIVE,
            // not while an asynchronous step runs (FMI 2.0 section 4.2.4)
            Func::FreeInstance | Func::Reset => ALIVE & !STEP_IN_PROGRESS,
            Func::Instantiate => START_AND_END,
            Func::SetupExperiment | Func::EnterInitializationMode => INSTANTIATED,
            Func::ExitInitializationMode => INIT,
            Func::Terminate => STEP_COMPLETE | STEP_FAILED,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => READABLE,
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => {
                INSTANTIATED | INIT | STEP_COMPLETE
            }
            Func::GetFMUstate
            | Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => READABLE,
            Func::GetDirectionalDerivative => {
                INIT | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR
            }
            Func::SetRealInputDerivatives => INSTANTIATED | INIT | STEP_COMPLETE,
            Func::GetRealOutputDerivatives => {
                STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR
            }
            Func::DoStep => STEP_COMPLETE,
            Func::CancelStep => STEP_IN_PROGRESS,
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED,
            _ => 0,
        }
    }

    /// FMI 2.0 section 3.2.3 (the Model Exchange state machine).
    #[inline]
    fn mask_fmi2_me(self) -> u32 {
        match self {
            Func::SetDebugLogging | Func::FreeInstance | Func::Reset => ALIVE,
            Func::Instantiate => START_AND_END,
            Func::SetupExperiment | Func::EnterInitializationMode => INSTANTIATED,
            Func::ExitInitializationMode => INIT,
            Func::Terminate => EVENT | CONT,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => READABLE,
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => {
                INSTANTIATED | INIT | EVENT | CONT
            }
            Func::GetFMUstate
            | Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => READABLE,
            Func::GetDirectionalDerivative => INIT | EVENT | CONT | TERMINATED | ERROR,
            Func::EnterEventMode => EVENT | CONT,
            Func::NewDiscreteStates | Func::EnterContinuousTimeMode => EVENT,
            Func::CompletedIntegratorStep | Func::SetContinuousStates => CONT,
            Func::SetTime => EVENT | CONT,
            Func::GetDerivatives => EVENT | CONT | TERMINATED | ERROR,
            // The standard's table allows reading the states (and the event indicators) in
            // Initialization Mode too, unlike the derivatives.
            Func::GetContinuousStates | Func::GetEventIndicators => {
                INIT | EVENT | CONT | TERMINATED | ERROR
            }
            Func::GetNominalsOfContinuousStates => INSTANTIATED | EVENT | CONT | TERMINATED | ERROR,
            _ => 0,
        }
    }

    /// FMI 3.0 sections 3.2 (Model Exchange) and 4.2 (Co-Simulation); the FMU has no
    /// structural parameters, clocks or event indicators.
    #[inline]
    fn mask_fmi3(self, me: bool) -> u32 {
        let readable = READABLE & !STEP_FAILED & !STEP_CANCELED;
        let common = match self {
            Func::SetDebugLogging | Func::FreeInstance | Func::Reset => ALIVE,
            Func::Instantiate => START_AND_END,
            Func::EnterInitializationMode => INSTANTIATED,
            Func::ExitInitializationMode => INIT,
            Func::GetReal
            | Func::GetInteger
            | Func::GetBoolean
            | Func::GetString
            | Func::OtherType => readable,
            Func::GetFMUstate
            | Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => readable,
            Func::GetNumberOfContinuousStates
            | Func::GetNumberOfEventIndicators
            | Func::GetVariableDependencies => ALIVE,
            Func::GetDirectionalDerivative | Func::GetAdjointDerivative => {
                INIT | EVENT | CONT | STEP_COMPLETE | TERMINATED
            }
            Func::EnterConfigurationMode => INSTANTIATED | EVENT | STEP_COMPLETE,
            Func::NewDiscreteStates | Func::EvaluateDiscreteStates => EVENT,
            // Scheduled Execution functions: reachable in every state so that their error
            // message names the function and says it is not supported.
            Func::Unsupported => ALIVE,
            _ => 0,
        };
        let specific = if me {
            match self {
                Func::Terminate | Func::EnterEventMode => EVENT | CONT,
                // FMI 3.0 section 3.2: in Continuous-Time Mode only Float inputs may be set
                // (continuous-time variables); other types change only at events.
                Func::SetReal => INSTANTIATED | INIT | EVENT | CONT,
                Func::SetInteger | Func::SetBoolean | Func::SetString => {
                    INSTANTIATED | INIT | EVENT
                }
                Func::EnterContinuousTimeMode => EVENT,
                Func::CompletedIntegratorStep | Func::SetContinuousStates => CONT,
                Func::SetTime => EVENT | CONT,
                Func::GetDerivatives | Func::GetContinuousStates | Func::GetEventIndicators => {
                    INIT | EVENT | CONT | TERMINATED
                }
                // FMI 3.0 (unlike FMI 2.0): Initialization, Event and Continuous-Time Mode and
                // Terminated, as for the states themselves.
                Func::GetNominalsOfContinuousStates => INIT | EVENT | CONT | TERMINATED,
                _ => 0,
            }
        } else {
            match self {
                Func::Terminate => EVENT | STEP_COMPLETE,
                Func::EnterEventMode => STEP_COMPLETE,
                Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => {
                    INSTANTIATED | INIT | EVENT | STEP_COMPLETE
                }
                Func::EnterStepMode => EVENT,
                Func::GetRealOutputDerivatives => STEP_COMPLETE | TERMINATED,
                Func::DoStep => STEP_COMPLETE,
                _ => 0,
            }
        };
        common | specific
    }
}

/// The tolerance within which two times are taken as equal: `1e-12 * max(1, |t|)` seconds.
pub fn time_tolerance(t: f64) -> f64 {
    1e-12 * t.abs().max(1.0)
}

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
}

/// A saved FMU state (`fmi2FMUstate` points to one, owned by the instance's registry).
#[derive(Clone)]
pub struct Snapshot<M: Model> {
    model: M,
    layer: LayerState,
}

/// Magic bytes at the start of a serialized FMU state.
pub const STATE_MAGIC: [u8; 8] = *b"FMI2SLV\0";
/// Version of the serialized FMU state format.
pub const STATE_FORMAT_VERSION: u32 = 1;
/// Size of the layer fields in a serialized state: state u8, time f64, start time f64,
/// stop-time-defined u8, stop time f64, last step status u8.
const LAYER_BYTES: usize = 1 + 8 + 8 + 1 + 8 + 1;

/// Value reference → row of the variable table: a direct array when the value references are
/// small (the usual case), a sorted list otherwise.
#[derive(Debug, Clone)]
enum VrIndex {
    /// `rows[vr]` is the row, or `u32::MAX` when `vr` is unknown.
    Dense(Vec<u32>),
    /// (value reference, row), sorted by value reference.
    Sorted(Vec<(u32, usize)>),
}

impl VrIndex {
    /// Largest value reference for which the direct array is used.
    const DENSE_LIMIT: u32 = 1 << 16;

    fn new(vars: &[Variable]) -> Self {
        let max = vars.iter().map(|v| v.value_reference).max().unwrap_or(0);
        if max < Self::DENSE_LIMIT {
            let mut rows = vec![u32::MAX; max as usize + 1];
            for (i, v) in vars.iter().enumerate() {
                rows[v.value_reference as usize] = i as u32;
            }
            VrIndex::Dense(rows)
        } else {
            let mut pairs: Vec<(u32, usize)> = vars
                .iter()
                .enumerate()
                .map(|(i, v)| (v.value_reference, i))
                .collect();
            pairs.sort_unstable();
            VrIndex::Sorted(pairs)
        }
    }

    fn row(&self, vr: u32) -> Option<usize> {
        match self {
            VrIndex::Dense(rows) => rows
                .get(vr as usize)
                .filter(|&&r| r != u32::MAX)
                .map(|&r| r as usize),
            VrIndex::Sorted(pairs) => pairs
                .binary_search_by_key(&vr, |&(r, _)| r)
                .ok()
                .map(|k| pairs[k].1),
        }
    }
}

/// Longest value-reference list whose verdict [`Verdict`] remembers.
const VERDICT_MAX: usize = 16;

/// A value-reference list that passed the per-variable checks of a get or set of Reals (known,
/// of type Real, readable or settable in `state`), with what those checks found: the table row
/// of each variable, the model's slot of each ([`Model::real_slot`]) and, for a set, the bounds
/// each value must lie within. An importer passes the same list on every communication step;
/// while the list and the state are the same, the verdict stands: the per-variable checks are
/// not repeated, only the checks on the values themselves (finite, within min/max, against the
/// bounds kept here, which are the table's), and the model gets slots, not value references.
#[derive(Debug, Clone, Copy)]
struct Verdict {
    state: FmiState,
    len: usize,
    vrs: [u32; VERDICT_MAX],
    rows: [u32; VERDICT_MAX],
    /// `Model::real_slot` of each variable; meaningful when `slotted`.
    slots: [u16; VERDICT_MAX],
    /// Every variable has a slot.
    slotted: bool,
    /// Every variable is an input (a set may then go in place, without a copy of the model).
    only_inputs: bool,
    /// A set's bounds: the table's min (−∞ where it has none) and max (+∞).
    min: [f64; VERDICT_MAX],
    max: [f64; VERDICT_MAX],
}

impl Verdict {
    /// The verdict on `vrs` (every one a Real of the table, already checked) in `state`;
    /// `None` for a list longer than [`VERDICT_MAX`].
    fn new<M: Model>(state: FmiState, vrs: &[u32], index: &VrIndex) -> Option<Verdict> {
        if vrs.len() > VERDICT_MAX {
            return None;
        }
        let mut v = Verdict {
            state,
            len: vrs.len(),
            vrs: [0; VERDICT_MAX],
            rows: [0; VERDICT_MAX],
            slots: [0; VERDICT_MAX],
            slotted: true,
            only_inputs: true,
            min: [f64::NEG_INFINITY; VERDICT_MAX],
            max: [f64::INFINITY; VERDICT_MAX],
        };
        v.vrs[..vrs.len()].copy_from_slice(vrs);
        for (i, &vr) in vrs.iter().enumerate() {
            let row = index.row(vr)?;
            let var = &M::variables()[row];
            v.rows[i] = row as u32;
            match M::real_slot(vr) {
                Some(slot) => v.slots[i] = slot,
                None => v.slotted = false,
            }
            v.only_inputs &= var.causality == Causality::Input;
            if let Kind::Real { min, max, .. } = var.kind {
                v.min[i] = min.unwrap_or(f64::NEG_INFINITY);
                v.max[i] = max.unwrap_or(f64::INFINITY);
            }
        }
        Some(v)
    }

    /// Whether the verdict is on this list in this state. Compared without a branch per
    /// element: the lists are short and the answer is almost always yes.
    #[inline]
    fn holds_for(&self, state: FmiState, vrs: &[u32]) -> bool {
        if self.state != state || self.len != vrs.len() {
            return false;
        }
        // Four at a time (one SSE2 compare), then the rest.
        let ours = &self.vrs[..self.len];
        let (ours4, ours_rest) = ours.split_at(ours.len() / 4 * 4);
        let (theirs4, theirs_rest) = vrs.split_at(ours4.len());
        let mut diff = [0u32; 4];
        for (a, b) in ours4.chunks_exact(4).zip(theirs4.chunks_exact(4)) {
            for ((d, x), y) in diff.iter_mut().zip(a).zip(b) {
                *d |= x ^ y;
            }
        }
        for (x, y) in ours_rest.iter().zip(theirs_rest) {
            diff[0] |= x ^ y;
        }
        diff == [0; 4]
    }

    /// Whether every value is finite and within its bounds (what
    /// [`Instance::check_real_value`] accepts), without a branch per value.
    #[inline]
    fn values_in_bounds(&self, values: &[f64]) -> bool {
        values
            .iter()
            .zip(&self.min[..self.len])
            .zip(&self.max[..self.len])
            .fold(true, |ok, ((&x, &lo), &hi)| {
                ok & x.is_finite() & (x >= lo) & (x <= hi)
            })
    }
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
                "illegal call sequence: called in state {:?}",
                self.layer.state
            ))
        }
    }

    /// Put the instance in state `Error` (after a caught panic).
    pub fn poison(&mut self) {
        self.layer.state = FmiState::Error;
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

    fn lookup(&self, vr: u32) -> FmiResult<&'static Variable> {
        self.index
            .row(vr)
            .map(|i| &M::variables()[i])
            .ok_or_else(|| FmiError::error(format!("unknown value reference {vr}")))
    }

    fn lookup_typed(&self, vr: u32, ty: VarType) -> FmiResult<&'static Variable> {
        let v = self.lookup(vr)?;
        if v.kind.var_type() != ty {
            return Err(FmiError::error(format!(
                "variable {} (value reference {vr}) is of type {:?}, not {ty:?}",
                v.name,
                v.kind.var_type()
            )));
        }
        Ok(v)
    }

    fn check_readable(&self, v: &Variable) -> FmiResult {
        if self.layer.state == FmiState::Instantiated
            && !matches!(v.causality, Causality::Parameter | Causality::Input)
            && v.variability != Variability::Constant
        {
            return Err(FmiError::error(format!(
                "variable {} ({}) cannot be read before fmi2EnterInitializationMode",
                v.name,
                causality_name(v.causality)
            )));
        }
        Ok(())
    }

    fn check_settable(&self, v: &Variable) -> FmiResult {
        let state = self.layer.state;
        let allowed = match (v.causality, v.variability) {
            (_, Variability::Constant) => 0,
            (Causality::Parameter, Variability::Tunable) => {
                INSTANTIATED | INIT | STEP_COMPLETE | EVENT
            }
            (Causality::Parameter, _) => INSTANTIATED | INIT,
            (Causality::Input, _) => INSTANTIATED | INIT | STEP_COMPLETE | EVENT | CONT,
            _ => 0,
        };
        if allowed == 0 {
            return Err(FmiError::error(format!(
                "variable {} has causality {} and variability {} and cannot be set",
                v.name,
                causality_name(v.causality),
                variability_name(v.variability)
            )));
        }
        if allowed & state.bit() == 0 {
            let when = if allowed & CONT != 0 {
                "Instantiated, InitializationMode, StepComplete, EventMode or ContinuousTimeMode"
            } else if allowed & STEP_COMPLETE != 0 {
                "Instantiated, InitializationMode, StepComplete or EventMode"
            } else {
                "Instantiated or InitializationMode"
            };
            return Err(FmiError::error(format!(
                "variable {} ({}, {}) can only be set in {when}, not in {state:?}",
                v.name,
                causality_name(v.causality),
                variability_name(v.variability)
            )));
        }
        Ok(())
    }

    #[inline]
    fn check_pairs<T>(vrs: &[u32], values: &[T]) -> FmiResult {
        if vrs.len() != values.len() {
            return Err(pair_mismatch(vrs.len(), values.len()));
        }
        Ok(())
    }

    /// Apply `set` to every value on the model, all or nothing: with more than one value, some
    /// of them parameters, the changes are made on a copy that replaces the model only when all
    /// succeed.
    fn apply_all<T: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        set: impl Fn(&mut M, u32, T) -> crate::ModelResult<()>,
    ) -> FmiResult {
        // One value, or only inputs (which `Model` may not refuse once the table's checks
        // passed): set in place, no copy — the path of every communication step.
        let only_inputs = vrs.iter().all(|&vr| {
            self.lookup(vr)
                .is_ok_and(|v| v.causality == Causality::Input)
        });
        self.apply_checked(vrs, values, only_inputs, set)
    }

    /// [`Instance::apply_all`] with `only_inputs` known.
    fn apply_checked<T: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        only_inputs: bool,
        set: impl Fn(&mut M, u32, T) -> crate::ModelResult<()>,
    ) -> FmiResult {
        if vrs.len() == 1 || only_inputs {
            for (&vr, &x) in vrs.iter().zip(values) {
                set(&mut self.model, vr, x)?;
            }
            return Ok(());
        }
        let mut model = self.model.clone();
        for (&vr, &x) in vrs.iter().zip(values) {
            set(&mut model, vr, x)?;
        }
        self.model = model;
        Ok(())
    }

    /// `fmi2GetReal`: fills `out` only when every value reference is valid.
    #[inline]
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        let state = self.layer.state;
        {
            let verdict = self.get_verdict.borrow();
            if let Some(v) = verdict.as_ref().filter(|v| v.holds_for(state, vrs)) {
                // The list was accepted before in this state.
                let served = if v.slotted {
                    self.model.get_slots(vrs, &v.slots[..v.len], out)
                } else {
                    self.model.get_reals(vrs, out)
                };
                return match served {
                    Ok(()) => Ok(()),
                    Err(_) => self.get_each(vrs, out),
                };
            }
        }
        if self.iface.is_fmi3() && vrs.len() == 1 {
            // FMI 3.0's independent variable `time`, which the table does not hold.
            if vrs[0] == crate::structure::time_value_reference::<M>() {
                out[0] = self.layer.time;
                return Ok(());
            }
        }
        for &vr in vrs {
            self.check_readable(self.lookup_typed(vr, VarType::Real)?)?;
        }
        let verdict = Verdict::new::<M>(state, vrs, &self.index);
        let served = match &verdict {
            Some(v) if v.slotted => self.model.get_slots(vrs, &v.slots[..v.len], out),
            _ => self.model.get_reals(vrs, out),
        };
        *self.get_verdict.borrow_mut() = verdict;
        match served {
            Ok(()) => Ok(()),
            Err(_) => self.get_each(vrs, out),
        }
    }

    /// Every value of `vrs` on its own, naming the variable that fails.
    #[cold]
    fn get_each(&self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let v = self.lookup(vr)?;
            *o = self.model.get_real(vr).map_err(|e| with_name(v, e))?;
        }
        Ok(())
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        for &vr in vrs {
            self.check_readable(self.lookup_typed(vr, VarType::Integer)?)?;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let v = self.lookup(vr)?;
            *o = self.model.get_integer(vr).map_err(|e| with_name(v, e))?;
        }
        Ok(())
    }

    /// `fmi2GetBoolean`: `true` is written as 1, `false` as 0.
    pub fn get_boolean(&self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        for &vr in vrs {
            self.check_readable(self.lookup_typed(vr, VarType::Boolean)?)?;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let v = self.lookup(vr)?;
            *o = i32::from(self.model.get_boolean(vr).map_err(|e| with_name(v, e))?);
        }
        Ok(())
    }

    /// A getter or setter of a type no variable of the table has (`type_name`, e.g. `Float32`):
    /// the empty call succeeds, any value reference is an error naming what it is.
    pub fn check_absent(&self, vrs: &[u32], type_name: &str) -> FmiResult {
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => match self.lookup(vr) {
                Ok(v) => Err(FmiError::error(format!(
                    "variable {} (value reference {vr}) is of type {:?}, not {type_name}",
                    v.name,
                    v.kind.var_type()
                ))),
                Err(e) => Err(e),
            },
        }
    }

    /// The knowns unknown `vr` depends on and the kind of the dependency (`"fixed"` or
    /// `"dependent"`), as `<ModelStructure>` declares them.
    pub fn dependencies(&self, vr: u32) -> FmiResult<crate::structure::Unknown> {
        let v = self.lookup(vr)?;
        crate::structure::unknown_of::<M>(vr).ok_or_else(|| {
            FmiError::error(format!(
                "{} is not an output or a state derivative, so it has no declared dependencies",
                v.name
            ))
        })
    }

    /// `fmi2GetString` / `fmi3GetString`: `out[i]` points to the value of `vrs[i]`, a
    /// NUL-terminated UTF-8 string the instance owns; nothing is written unless every value
    /// reference is a readable String.
    ///
    /// # Lifetime of the returned strings
    /// FMI 2.0 (section 2.1.7) and FMI 3.0 (`fmi3GetString`) let the FMU free or overwrite the
    /// returned strings at the next call on the instance, so importers copy them at once. The
    /// instance keeps one C string per String variable and replaces it only when a later get
    /// of that same variable finds its value changed: a pointer stays valid across any number
    /// of other calls until then, or until `fmi2FreeInstance` / `fmi3FreeInstance`.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        let mut values = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let v = self.lookup_typed(vr, VarType::String)?;
            self.check_readable(v)?;
            let s = self.model.get_string(vr).map_err(|e| with_name(v, e))?;
            if s.len() > STRING_MAX_BYTES {
                return Err(FmiError::error(format!(
                    "{}: the model's value of {} bytes is longer than {STRING_MAX_BYTES} bytes",
                    v.name,
                    s.len()
                )));
            }
            let row = self
                .index
                .row(vr)
                .ok_or_else(|| FmiError::error(format!("unknown value reference {vr}")))?;
            let c = CString::new(s).map_err(|_| {
                FmiError::error(format!(
                    "{}: the model's value contains a NUL byte and is not a C string",
                    v.name
                ))
            })?;
            values.push((row, c));
        }
        if self.strings.len() < M::variables().len() {
            self.strings.resize(M::variables().len(), None);
        }
        for (o, (row, c)) in out.iter_mut().zip(values) {
            let slot = &mut self.strings[row];
            if slot.as_ref() != Some(&c) {
                *slot = Some(c);
            }
            *o = slot.as_ref().map_or(std::ptr::null(), |c| c.as_ptr());
        }
        Ok(())
    }

    /// `fmi2SetString` / `fmi3SetString`: `values[i]` is the C string the importer passed for
    /// `vrs[i]` (`None` for NULL), without its NUL. Every value reference must be a settable
    /// String and every value non-NULL, valid UTF-8 and at most [`STRING_MAX_BYTES`] long;
    /// when one is refused none is applied. The model copies what it keeps: the importer's
    /// memory is not used after the call.
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&[u8]>]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        let mut texts: Vec<&str> = Vec::with_capacity(vrs.len());
        for (i, (&vr, &x)) in vrs.iter().zip(values).enumerate() {
            let v = self.lookup_typed(vr, VarType::String)?;
            self.check_settable(v)?;
            let bytes = x.ok_or_else(|| {
                FmiError::error(format!("{}: value[{i}] is a NULL string", v.name))
            })?;
            if bytes.len() > STRING_MAX_BYTES {
                return Err(FmiError::error(format!(
                    "{}: value of {} bytes is longer than {STRING_MAX_BYTES} bytes",
                    v.name,
                    bytes.len()
                )));
            }
            let text = std::str::from_utf8(bytes).map_err(|e| {
                FmiError::error(format!(
                    "{}: value is not valid UTF-8 (invalid byte at offset {})",
                    v.name,
                    e.valid_up_to()
                ))
            })?;
            texts.push(text);
        }
        self.apply_all(vrs, &texts, |m, vr, x| {
            m.set_string(vr, x).map_err(|mut e| {
                let name = M::variables()
                    .iter()
                    .find(|v| v.value_reference == vr)
                    .map_or("?", |v| v.name);
                if !e.message.contains(name) {
                    e.message = format!("{name}: {}", e.message);
                }
                e
            })
        })
    }

    /// `fmi2SetReal`: every value is checked (settable, finite, within min/max) before any is
    /// applied.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        let state = self.layer.state;
        if let Some(v) = self
            .set_verdict
            .as_ref()
            .filter(|v| v.holds_for(state, vrs))
        {
            // The list was accepted before in this state: only the values are new.
            if !v.values_in_bounds(values) {
                Self::check_real_values(&v.rows[..v.len], values)?;
            }
            if v.slotted && v.only_inputs {
                return Ok(self.model.set_input_slots(vrs, &v.slots[..v.len], values)?);
            }
            if v.only_inputs {
                return Ok(self.model.set_inputs(vrs, values)?);
            }
            return self.apply_checked(vrs, values, false, |m, vr, x| m.set_real(vr, x));
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.lookup_typed(vr, VarType::Real)?;
            self.check_settable(v)?;
            Self::check_real_value(v, x)?;
        }
        let verdict = Verdict::new::<M>(state, vrs, &self.index);
        self.set_verdict = verdict;
        let only_inputs = match &verdict {
            Some(v) => v.only_inputs,
            None => vrs.iter().all(|&vr| {
                self.lookup(vr)
                    .is_ok_and(|v| v.causality == Causality::Input)
            }),
        };
        match verdict {
            Some(v) if v.slotted && v.only_inputs => {
                Ok(self.model.set_input_slots(vrs, &v.slots[..v.len], values)?)
            }
            _ if only_inputs => Ok(self.model.set_inputs(vrs, values)?),
            _ => self.apply_checked(vrs, values, false, |m, vr, x| m.set_real(vr, x)),
        }
    }

    /// [`Instance::check_real_value`] of every value, the variables given by their table rows:
    /// the first value refused, with its message.
    #[cold]
    fn check_real_values(rows: &[u32], values: &[f64]) -> FmiResult {
        let vars = M::variables();
        for (&row, &x) in rows.iter().zip(values) {
            Self::check_real_value(&vars[row as usize], x)?;
        }
        Ok(())
    }

    /// A Real value for variable `v`: finite and within the table's min/max.
    fn check_real_value(v: &Variable, x: f64) -> FmiResult {
        {
            if !x.is_finite() {
                return Err(FmiError::error(format!("{} = {x} is not finite", v.name)));
            }
            if let Kind::Real { min, max, unit, .. } = v.kind {
                // Formatted only for the message: this check runs on every communication step.
                let unit = || unit.map(|u| format!(" {u}")).unwrap_or_default();
                if let Some(min) = min {
                    if x < min {
                        let unit = unit();
                        return Err(FmiError::error(format!(
                            "{} = {x}{unit} is below its minimum {min}{unit}",
                            v.name
                        )));
                    }
                }
                if let Some(max) = max {
                    if x > max {
                        let unit = unit();
                        return Err(FmiError::error(format!(
                            "{} = {x}{unit} is above its maximum {max}{unit}",
                            v.name
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.lookup_typed(vr, VarType::Integer)?;
            self.check_settable(v)?;
            if let Kind::Integer { min, max, .. } = v.kind {
                if let Some(min) = min {
                    if x < min {
                        return Err(FmiError::error(format!(
                            "{} = {x} is below its minimum {min}",
                            v.name
                        )));
                    }
                }
                if let Some(max) = max {
                    if x > max {
                        return Err(FmiError::error(format!(
                            "{} = {x} is above its maximum {max}",
                            v.name
                        )));
                    }
                }
            }
        }
        self.apply_all(vrs, values, |m, vr, x| m.set_integer(vr, x))
    }

    /// `fmi2SetBoolean`: any nonzero value is `true` (C convention; `fmi2True` is 1).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        for &vr in vrs {
            let v = self.lookup_typed(vr, VarType::Boolean)?;
            self.check_settable(v)?;
        }
        let bools: Vec<bool> = values.iter().map(|&x| x != 0).collect();
        self.apply_all(vrs, &bools, |m, vr, x| m.set_boolean(vr, x))
    }

    /// `fmi2SetRealInputDerivatives`: only Real inputs, `order` 1, finite values, and only
    /// when the model can interpolate inputs.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        Self::check_pairs(vrs, orders)?;
        let info = M::info();
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = self.lookup_typed(vr, VarType::Real)?;
            if v.causality != Causality::Input {
                return Err(FmiError::error(format!(
                    "variable {} has causality {}; input derivatives can only be set for inputs",
                    v.name,
                    causality_name(v.causality)
                )));
            }
            if !info.can_interpolate_inputs {
                return Err(FmiError::error(format!(
                    "cannot set the derivative of {}: the FMU does not interpolate inputs (canInterpolateInputs=false)",
                    v.name
                )));
            }
            if order != 1 {
                return Err(FmiError::error(format!(
                    "order {order} of the derivative of {} is not supported (only 1)",
                    v.name
                )));
            }
            if !x.is_finite() {
                return Err(FmiError::error(format!(
                    "derivative of {} = {x} is not finite",
                    v.name
                )));
            }
        }
        let triples: Vec<(i32, f64)> = orders.iter().copied().zip(values.iter().copied()).collect();
        // Not the in-place path of input values: a model may bound input derivatives beyond
        // what the table states (the Gearbox refuses |du/dt| > 1e12 N·m/s), so several are set
        // on a copy that replaces the model only when every one was accepted.
        self.apply_checked(vrs, &triples, false, |m, vr, (order, x)| {
            m.set_input_derivative(vr, order, x)
        })
    }

    /// `fmi2GetRealOutputDerivatives`: only Real outputs, `1 <= order <= max`.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        Self::check_pairs(vrs, orders)?;
        let max = M::info().max_output_derivative_order;
        let mut vals = Vec::with_capacity(vrs.len());
        for (&vr, &order) in vrs.iter().zip(orders) {
            let v = self.lookup_typed(vr, VarType::Real)?;
            if v.causality != Causality::Output {
                return Err(FmiError::error(format!(
                    "variable {} has causality {}; output derivatives exist only for outputs",
                    v.name,
                    causality_name(v.causality)
                )));
            }
            if order < 1 || i64::from(order) > i64::from(max) {
                return Err(FmiError::error(format!(
                    "order {order} of the derivative of {} is outside 1..={max} (maxOutputDerivativeOrder)",
                    v.name
                )));
            }
            vals.push(
                self.model
                    .output_derivative(vr, order)
                    .map_err(|e| with_name(v, e))?,
            );
        }
        out.copy_from_slice(&vals);
        Ok(())
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
        let now = self.layer.time;
        if !t.is_finite() || (t - now).abs() > time_tolerance(now) {
            return Err(FmiError::error(format!(
                "currentCommunicationPoint = {t:e} s differs from the current time {now:e} s"
            )));
        }
        if !h.is_finite() || h <= 0.0 {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h:e} s must be finite and > 0"
            )));
        }
        if let Some(stop) = self.layer.stop_time {
            if t + h > stop + time_tolerance(stop) {
                return Err(FmiError::error(format!(
                    "step from {t:e} s by {h:e} s ends after stopTime = {stop:e} s"
                )));
            }
        }
        // The model leaves itself unchanged when it refuses a step (the contract of
        // `Model::do_step`), so no copy is needed on this hot path.
        match self.model.do_step(t, h) {
            Ok(()) => {
                self.layer.time = t + h;
                self.layer.last_step = Status::Ok;
                Ok(())
            }
            Err(e) => {
                let e = FmiError::from(e);
                // A refused step (fmi2Error) changes nothing and the instance goes on; a step the
                // model could not complete (fmi2Discard) ends in StepFailed, as the standard says.
                if e.status == Status::Discard {
                    self.layer.last_step = e.status;
                    // FMI 3.0 has no StepFailed state: the instance stays in Step Mode at the
                    // last communication point.
                    if !self.iface.is_fmi3() {
                        self.layer.state = FmiState::StepFailed;
                    }
                }
                Err(e)
            }
        }
    }

    /// The first Real output of `model` that is not finite, with its value: a step that
    /// overflows is refused rather than handing NaN or infinity to the importer.
    fn non_finite_output(model: &M) -> Option<(&'static str, f64)> {
        M::variables()
            .iter()
            .filter(|v| v.causality == Causality::Output && v.kind.var_type() == VarType::Real)
            .find_map(|v| match model.get_real(v.value_reference) {
                Ok(y) if !y.is_finite() => Some((v.name, y)),
                _ => None,
            })
    }

    /// `fmi2GetStatus`: only `fmi2DoStepStatus` is answered (with the status of the last
    /// step); every other kind returns `fmi2Discard`.
    pub fn get_status(&self, kind: StatusKind) -> FmiResult<Status> {
        match kind {
            StatusKind::DoStepStatus => Ok(self.layer.last_step),
            other => Err(FmiError::discard(format!(
                "status kind {other:?} is not an fmi2Status"
            ))),
        }
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the time of the last communication point.
    pub fn get_real_status(&self, kind: StatusKind) -> FmiResult<f64> {
        match kind {
            StatusKind::LastSuccessfulTime => Ok(self.layer.time),
            other => Err(FmiError::discard(format!(
                "status kind {other:?} is not a Real status"
            ))),
        }
    }

    /// `fmi2GetIntegerStatus`: no Integer status exists.
    pub fn get_integer_status(&self, kind: StatusKind) -> FmiResult<i32> {
        Err(FmiError::discard(format!(
            "status kind {kind:?} is not an Integer status"
        )))
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the FMU never asks to stop).
    pub fn get_boolean_status(&self, kind: StatusKind) -> FmiResult<bool> {
        match kind {
            StatusKind::Terminated => Ok(false),
            other => Err(FmiError::discard(format!(
                "status kind {other:?} is not a Boolean status"
            ))),
        }
    }

    /// `fmi2GetStringStatus`: `fmi2PendingStatus` is not available (steps are synchronous).
    pub fn get_string_status(&self, kind: StatusKind) -> FmiResult<()> {
        Err(FmiError::discard(format!(
            "status kind {kind:?} is not available: steps are synchronous, nothing is pending"
        )))
    }

    // ---- Model Exchange -------------------------------------------------------------

    fn check_state_count(what: &str, n: usize) -> FmiResult {
        let expected = M::info().continuous_states.len();
        if n != expected {
            return Err(FmiError::error(format!(
                "{what}: {n} values passed, the FMU has {expected} continuous states"
            )));
        }
        Ok(())
    }

    /// `fmi2EnterEventMode` / `fmi3EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> FmiResult {
        // FMI 3.0 section 4.2: a Co-Simulation instance enters Event Mode only when the
        // importer instantiated it with eventModeUsed = true.
        if self.iface == Interface::Fmi3Cs && !self.event_mode_used {
            return Err(FmiError::error(
                "the instance was created with eventModeUsed = false, so it has no Event Mode",
            ));
        }
        self.layer.state = FmiState::EventMode;
        Ok(())
    }

    /// `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates`: the model has no discrete states
    /// and no time events, so nothing changes and no further event iteration is needed.
    pub fn new_discrete_states(&mut self) -> FmiResult {
        Ok(())
    }

    /// `fmi2EnterContinuousTimeMode` / `fmi3EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> FmiResult {
        self.layer.state = FmiState::ContinuousTimeMode;
        Ok(())
    }

    /// `fmi3EnterStepMode`: from Event Mode (FMI 3.0 Co-Simulation with `eventModeUsed`).
    pub fn enter_step_mode(&mut self) -> FmiResult {
        self.layer.state = FmiState::StepComplete;
        Ok(())
    }

    /// `fmi2SetTime` / `fmi3SetTime`: any finite time (an integrator may step back after
    /// rejecting a step).
    pub fn set_time(&mut self, t: f64) -> FmiResult {
        if !t.is_finite() {
            return Err(FmiError::error(format!("time = {t} s is not finite")));
        }
        self.model.set_time(t)?;
        self.layer.time = t;
        Ok(())
    }

    /// `fmi2SetContinuousStates`: every value finite, as many as the FMU has states.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        Self::check_state_count("continuous states", x.len())?;
        let states = M::info().continuous_states;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let name = self.lookup(states[k].state).map_or("?", |v| v.name);
            return Err(FmiError::error(format!(
                "state {name} = {} is not finite",
                x[k]
            )));
        }
        self.model.set_continuous_states(x)?;
        Ok(())
    }

    /// `fmi2GetContinuousStates`.
    pub fn get_continuous_states(&self, x: &mut [f64]) -> FmiResult {
        Self::check_state_count("continuous states", x.len())?;
        self.model.get_continuous_states(x)?;
        Ok(())
    }

    /// `fmi2GetDerivatives`: dx/dt at the present states, inputs and time.
    pub fn get_derivatives(&self, dx: &mut [f64]) -> FmiResult {
        Self::check_state_count("state derivatives", dx.len())?;
        self.model.get_derivatives(dx)?;
        Ok(())
    }

    /// `fmi2GetNominalsOfContinuousStates`.
    pub fn get_nominals(&self, out: &mut [f64]) -> FmiResult {
        Self::check_state_count("nominals", out.len())?;
        for (o, s) in out.iter_mut().zip(M::info().continuous_states) {
            *o = s.nominal;
        }
        Ok(())
    }

    /// `fmi2GetEventIndicators`: the FMU has none, so only an empty array is accepted.
    pub fn get_event_indicators(&self, n: usize) -> FmiResult {
        if n != 0 {
            return Err(FmiError::error(format!(
                "{n} event indicators asked for, the FMU has none (numberOfEventIndicators = 0)"
            )));
        }
        Ok(())
    }

    // ---- Partial derivatives ----------------------------------------------------------

    /// Whether `v` may be an unknown of a directional derivative on this interface: an
    /// output, or (Model Exchange) a state derivative.
    fn check_unknown(&self, vr: u32) -> FmiResult<&'static Variable> {
        let v = self.lookup_typed(vr, VarType::Real)?;
        let is_derivative = M::info()
            .continuous_states
            .iter()
            .any(|s| s.derivative == vr);
        if v.causality == Causality::Output || (self.iface.is_me() && is_derivative) {
            return Ok(v);
        }
        Err(FmiError::error(format!(
            "{} cannot be an unknown of a partial derivative on {}: only outputs{}",
            v.name,
            self.iface.name(),
            if self.iface.is_me() {
                " and state derivatives"
            } else {
                ""
            }
        )))
    }

    /// Whether `v` may be a known: an input, or (Model Exchange) a continuous state.
    fn check_known(&self, vr: u32) -> FmiResult<&'static Variable> {
        let v = self.lookup_typed(vr, VarType::Real)?;
        let is_state = M::info().continuous_states.iter().any(|s| s.state == vr);
        if v.causality == Causality::Input || (self.iface.is_me() && is_state) {
            return Ok(v);
        }
        Err(FmiError::error(format!(
            "{} cannot be a known of a partial derivative on {}: only inputs{}",
            v.name,
            self.iface.name(),
            if self.iface.is_me() {
                " and continuous states"
            } else {
                ""
            }
        )))
    }

    /// The partial derivatives J[i][j] = ∂unknowns[i]/∂knowns[j], every pair checked first.
    fn jacobian(&self, unknowns: &[u32], knowns: &[u32]) -> FmiResult<Vec<f64>> {
        if !M::info().provides_directional_derivative {
            return Err(FmiError::error(
                "the FMU does not provide partial derivatives (providesDirectionalDerivative=false)",
            ));
        }
        for &u in unknowns {
            self.check_unknown(u)?;
        }
        for &k in knowns {
            self.check_known(k)?;
        }
        let mut jac = Vec::with_capacity(unknowns.len() * knowns.len());
        for &u in unknowns {
            for &k in knowns {
                let v = self.lookup(u)?;
                jac.push(
                    self.model
                        .partial_derivative(u, k)
                        .map_err(|e| with_name(v, e))?,
                );
            }
        }
        Ok(jac)
    }

    /// `fmi2GetDirectionalDerivative` / `fmi3GetDirectionalDerivative`:
    /// `sensitivity[i] = Σ_j ∂unknowns[i]/∂knowns[j] · seed[j]`, exact for a linear model.
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        Self::check_pairs(knowns, seed)?;
        Self::check_pairs(unknowns, sensitivity)?;
        Self::check_seed(seed)?;
        let jac = self.jacobian(unknowns, knowns)?;
        for (i, out) in sensitivity.iter_mut().enumerate() {
            let row = &jac[i * knowns.len()..(i + 1) * knowns.len()];
            *out = row.iter().zip(seed).map(|(j, s)| j * s).sum();
        }
        Ok(())
    }

    /// `fmi3GetAdjointDerivative`: `sensitivity[j] = Σ_i seed[i] · ∂unknowns[i]/∂knowns[j]`,
    /// the transposed product.
    pub fn adjoint_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        Self::check_pairs(unknowns, seed)?;
        Self::check_pairs(knowns, sensitivity)?;
        Self::check_seed(seed)?;
        let jac = self.jacobian(unknowns, knowns)?;
        for (j, out) in sensitivity.iter_mut().enumerate() {
            *out = seed
                .iter()
                .enumerate()
                .map(|(i, s)| s * jac[i * knowns.len() + j])
                .sum();
        }
        Ok(())
    }

    fn check_seed(seed: &[f64]) -> FmiResult {
        match seed.iter().position(|s| !s.is_finite()) {
            Some(i) => Err(FmiError::error(format!(
                "seed[{i}] = {} is not finite",
                seed[i]
            ))),
            None => Ok(()),
        }
    }

    // ---- FMU states -----------------------------------------------------------------

    /// A snapshot of the current instance.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            layer: self.layer,
        }
    }

    /// Store a snapshot in the registry and return its address (the `fmi2FMUstate`).
    pub fn register(&mut self, snapshot: Snapshot<M>) -> *mut Snapshot<M> {
        let mut b = Box::new(snapshot);
        let p: *mut Snapshot<M> = &mut *b;
        self.snapshots.push(b);
        p
    }

    fn find(&self, addr: usize) -> FmiResult<usize> {
        self.snapshots
            .iter()
            .position(|s| std::ptr::from_ref::<Snapshot<M>>(&**s) as usize == addr)
            .ok_or_else(|| {
                FmiError::error(format!(
                    "FMU state 0x{addr:x} was not created by this instance (or was already freed)"
                ))
            })
    }

    /// Overwrite the registered snapshot at `addr` with `snapshot`.
    pub fn overwrite(&mut self, addr: usize, snapshot: Snapshot<M>) -> FmiResult {
        let i = self.find(addr)?;
        *self.snapshots[i] = snapshot;
        Ok(())
    }

    /// `fmi2SetFMUstate`: restore the registered snapshot at `addr`.
    pub fn restore(&mut self, addr: usize) -> FmiResult {
        let i = self.find(addr)?;
        let s = &self.snapshots[i];
        self.model = s.model.clone();
        self.layer = s.layer;
        // A deserialized state does not carry the resources directory: this instance's holds.
        self.model.set_resources(self.resources.as_deref());
        Ok(())
    }

    /// `fmi2FreeFMUstate`: drop the registered snapshot at `addr`.
    pub fn free_snapshot(&mut self, addr: usize) -> FmiResult {
        let i = self.find(addr)?;
        self.snapshots.swap_remove(i);
        Ok(())
    }

    /// Number of snapshots in the registry.
    pub fn snapshot_count(&self) -> usize {
        self.snapshots.len()
    }

    /// `fmi2SerializeFMUstate`: the bytes of the registered snapshot at `addr`.
    pub fn serialize_snapshot(&self, addr: usize) -> FmiResult<Vec<u8>> {
        let i = self.find(addr)?;
        Ok(serialize_snapshot(&self.guid, &self.snapshots[i]))
    }

    /// `fmi2DeSerializeFMUstate`: parse bytes made by [`Instance::serialize_snapshot`].
    pub fn deserialize_snapshot(&self, bytes: &[u8]) -> FmiResult<Snapshot<M>> {
        deserialize_snapshot(self.iface, &self.guid, bytes).map_err(FmiError::error)
    }
}

/// The `fmi2StatusKind` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    /// `fmi2DoStepStatus`
    DoStepStatus,
    /// `fmi2PendingStatus`
    PendingStatus,
    /// `fmi2LastSuccessfulTime`
    LastSuccessfulTime,
    /// `fmi2Terminated`
    Terminated,
}

impl StatusKind {
    /// The kind with C value `code`, or an error naming it.
    pub fn from_code(code: u32) -> FmiResult<StatusKind> {
        match code {
            0 => Ok(StatusKind::DoStepStatus),
            1 => Ok(StatusKind::PendingStatus),
            2 => Ok(StatusKind::LastSuccessfulTime),
            3 => Ok(StatusKind::Terminated),
            _ => Err(FmiError::error(format!("unknown fmi2StatusKind {code}"))),
        }
    }
}

#[cold]
fn pair_mismatch(vrs: usize, values: usize) -> FmiError {
    FmiError::error(format!("{vrs} value references but {values} values"))
}

fn with_name(v: &Variable, e: ModelError) -> FmiError {
    let mut e = FmiError::from(e);
    if !e.message.contains(v.name) {
        e.message = format!("{}: {}", v.name, e.message);
    }
    e
}

fn status_code(s: Status) -> u8 {
    s as u8
}

fn status_from_code(c: u8) -> Option<Status> {
    [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
    ]
    .get(usize::from(c))
    .copied()
}

/// Serialize a snapshot: magic, format version (u32), GUID (u32 length + bytes), payload length
/// (u64), payload = layer fields + model bytes, then FNV-1a 64 of everything before (u64).
/// Integers and floats are little-endian; floats are stored by their bits.
pub fn serialize_snapshot<M: Model>(guid: &str, s: &Snapshot<M>) -> Vec<u8> {
    let model = s.model.serialize();
    let mut w = Writer(Vec::with_capacity(64 + guid.len() + model.len()));
    w.bytes(&STATE_MAGIC);
    w.u32(STATE_FORMAT_VERSION);
    w.u32(guid.len() as u32);
    w.bytes(guid.as_bytes());
    w.u64((LAYER_BYTES + model.len()) as u64);
    let l = &s.layer;
    w.u8(l.state.code());
    w.f64(l.time);
    w.f64(l.start_time);
    w.bool(l.stop_time.is_some());
    w.f64(l.stop_time.unwrap_or(0.0));
    w.u8(status_code(l.last_step));
    w.bytes(&model);
    let sum = fnv1a_64(&w.0);
    w.u64(sum);
    w.0
}

/// Parse bytes made by [`serialize_snapshot`]; every inconsistency is an error message.
pub fn deserialize_snapshot<M: Model>(
    iface: Interface,
    guid: &str,
    bytes: &[u8],
) -> Result<Snapshot<M>, String> {
    parse_snapshot(iface, guid, bytes).map_err(|e| {
        if e.starts_with("serialized FMU state") || e.starts_with("not a serialized") {
            e
        } else {
            format!("serialized FMU state: {e}")
        }
    })
}

fn parse_snapshot<M: Model>(
    iface: Interface,
    guid: &str,
    bytes: &[u8],
) -> Result<Snapshot<M>, String> {
    let mut r = Reader::new(bytes);
    let magic = r.array::<8>("magic")?;
    if magic != STATE_MAGIC {
        return Err("not a serialized FMU state of this FMU (wrong magic bytes)".into());
    }
    let version = r.u32("format version")?;
    if version != STATE_FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {STATE_FORMAT_VERSION}"
        ));
    }
    let guid_len = r.u32("GUID length")? as usize;
    let their = r.bytes(guid_len, "GUID")?;
    if their != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to GUID {}, this FMU has GUID {guid}",
            String::from_utf8_lossy(their)
        ));
    }
    let payload_len = r.u64("payload length")?;
    let expected_total = u64::try_from(r.position())
        .ok()
        .and_then(|p| p.checked_add(payload_len))
        .and_then(|p| p.checked_add(8));
    if expected_total != Some(bytes.len() as u64) {
        return Err(format!(
            "serialized FMU state has {} bytes, its header announces a payload of {payload_len} bytes ({} in all)",
            bytes.len(),
            expected_total.map_or_else(|| "overflow".to_string(), |t| t.to_string())
        ));
    }
    let body_end = bytes.len() - 8;
    let mut sum_bytes = [0u8; 8];
    sum_bytes.copy_from_slice(&bytes[body_end..]);
    if u64::from_le_bytes(sum_bytes) != fnv1a_64(&bytes[..body_end]) {
        return Err("serialized FMU state is corrupted (checksum mismatch)".into());
    }
    let payload_len = payload_len as usize;
    if payload_len < LAYER_BYTES {
        return Err(format!(
            "serialized FMU state payload of {payload_len} bytes is too short"
        ));
    }
    let code = r.u8("state")?;
    let state = FmiState::from_code(code)
        .filter(|s| s.bit() & reachable(iface) != 0)
        .ok_or_else(|| format!("serialized FMU state has an invalid state code {code}"))?;
    let time = r.f64("time")?;
    let start_time = r.f64("start time")?;
    let stop_defined = r.bool("stop time flag")?;
    let stop = r.f64("stop time")?;
    let last = r.u8("last step status")?;
    let last_step = status_from_code(last)
        .ok_or_else(|| format!("serialized FMU state has an invalid status code {last}"))?;
    let model_bytes = r.bytes(payload_len - LAYER_BYTES, "model state")?;
    let model =
        M::deserialize(model_bytes).map_err(|e| format!("model state rejected: {}", e.message))?;
    Ok(Snapshot {
        model,
        layer: LayerState {
            state,
            time,
            start_time,
            stop_time: stop_defined.then_some(stop),
            last_step,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::Func;

    /// The table of masks is indexed by `Func as usize`: `Func::ALL` must list every function
    /// once, in declaration order (a function added to the enum and not to the list shifts the
    /// later discriminants or leaves the last one out).
    #[test]
    fn func_all_lists_every_function_in_order() {
        for (i, f) in Func::ALL.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?} is at position {i} of Func::ALL");
        }
        assert_eq!(Func::ALL.len(), Func::Unsupported as usize + 1);
    }
}
