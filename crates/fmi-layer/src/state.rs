//! The one state machine of every interface the layer exports (FMI 2.0 Co-Simulation and Model
//! Exchange, FMI 3.0 Co-Simulation and Model Exchange): the interfaces ([`Interface`]), the
//! states ([`FmiState`]), the functions that act on an instance ([`Func`]) and, for each
//! function and interface, the mask of the states it may be called in ([`Func::mask_in`]),
//! each taken from the standard's table.
//!
//! # The error state
//! Both standards end a run on an error: FMI 2.0 (section 2.1.3, `fmi2Error`: "the simulation
//! cannot be continued with this FMU instance"; the state machines of sections 3.2.3 and
//! 4.2.4 reach state *Error* from every state by an `fmi2Error` return) and FMI 3.0 (section
//! 2.3.1: "if any function called in super state FMU State Settable returns fmi3Error, the FMU
//! enters state Terminated"; FMI 3.0 has no Error state). [`Interface::error_state`] names the
//! state each version enters; every call that returns an error status, including a call
//! refused by its mask, enters it ([`crate::boundary::with_instance`]). The masks then allow
//! what the tables allow there: getters for debugging, the FMU state functions (restore a
//! state taken before), `Reset`, `FreeInstance`, `SetDebugLogging`; FMI 2.0's Error state
//! also takes the partial and output derivatives, FMI 3.0's Terminated the same as after
//! `fmi3Terminate`. `Reset` and a restored FMU state leave it. A discard (`fmi2Discard`,
//! `fmi3Discard`) leaves the instance in the state it was in.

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
    /// The error state of this interface: FMI 2.0's Error state (sections 3.2.3 and 4.2.4),
    /// FMI 3.0's Terminated (section 2.3.1).
    pub fn error_state(self) -> FmiState {
        if self.is_fmi3() {
            FmiState::Terminated
        } else {
            FmiState::Error
        }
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
    /// FMI 2.0: after any call that returned `fmi2Error` (or a caught panic). FMI 3.0 has no
    /// such state: its instances enter `Terminated` instead ([`Interface::error_state`]).
    Error,
    /// Not recoverable (never entered: instances are independent, so a failing instance is
    /// put in its error state).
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

    pub(crate) fn code(self) -> u8 {
        self as u8
    }

    pub(crate) fn from_code(code: u8) -> Option<FmiState> {
        Self::ALL.get(usize::from(code)).copied()
    }
}

pub(crate) const START_AND_END: u32 = FmiState::StartAndEnd.bit();
pub(crate) const INSTANTIATED: u32 = FmiState::Instantiated.bit();
pub(crate) const INIT: u32 = FmiState::InitializationMode.bit();
pub(crate) const STEP_COMPLETE: u32 = FmiState::StepComplete.bit();
pub(crate) const STEP_IN_PROGRESS: u32 = FmiState::StepInProgress.bit();
pub(crate) const STEP_FAILED: u32 = FmiState::StepFailed.bit();
pub(crate) const STEP_CANCELED: u32 = FmiState::StepCanceled.bit();
pub(crate) const TERMINATED: u32 = FmiState::Terminated.bit();
pub(crate) const ERROR: u32 = FmiState::Error.bit();
pub(crate) const EVENT: u32 = FmiState::EventMode.bit();
pub(crate) const CONT: u32 = FmiState::ContinuousTimeMode.bit();

/// Every state in which the instance exists and is not fatally broken.
pub(crate) const ALIVE: u32 = INSTANTIATED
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
pub(crate) const READABLE: u32 = INSTANTIATED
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
/// serialized state claiming it is forged and rejected, and so is an FMI 3.0 state claiming
/// Error (FMI 3.0 has none); a Co-Simulation state restored into a
/// Model Exchange instance, or the reverse, is rejected too.
pub(crate) fn reachable(iface: Interface) -> u32 {
    match iface {
        Interface::Fmi2Cs => INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR,
        Interface::Fmi3Cs => INSTANTIATED | INIT | EVENT | STEP_COMPLETE | TERMINATED,
        Interface::Fmi2Me => INSTANTIATED | INIT | EVENT | CONT | TERMINATED | ERROR,
        Interface::Fmi3Me => INSTANTIATED | INIT | EVENT | CONT | TERMINATED,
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
            Func::GetVariableDependencies => ALIVE,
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
                // Sections 3.2.1 and 3.3: Model Exchange only (a Co-Simulation instance has no
                // continuous states or event indicators for the importer).
                Func::GetNumberOfContinuousStates | Func::GetNumberOfEventIndicators => ALIVE,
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
