//! FMI 2.0 conformance of `Gearbox` through its C ABI, Co-Simulation and Model Exchange.
//!
//! The contract is two tables, [`CONTRACT`] (Co-Simulation, FMI 2.0 section 4.2.4) and
//! [`ME_CONTRACT`] (Model Exchange, FMI 2.0 section 3.2.3): one row per function, the states in
//! which the standard's state-machine table allows it, the states in which this FMU accepts it
//! beyond the standard, and the status a benign call returns where it is allowed. The allowed
//! states are transcribed from the standard's tables (they agree with the `MASK_fmi2*` macros of
//! the Modelica Association's Reference FMUs and fmusdk), not from the code. Every row is driven
//! through every reachable state by [`in_state`] on a fresh instance; a call outside its states
//! must return `fmi2Error`, log the function name and the reason through the importer's logger,
//! put the instance in state Error (section 2.1.3: "the simulation cannot be continued with
//! this FMU instance") with nothing else changed (its serialized FMU state is the one before
//! with the state byte set to Error), and leave it usable after `fmi2Reset` (initialize, step
//! or evaluate the derivatives).
//!
//! Reachable Co-Simulation states: Instantiated, InitializationMode, StepComplete, Terminated
//! and Error (after an `fmi2DoStep` at the wrong communication point) by calls; StepFailed by
//! restoring an FMU state serialized in it (Gearbox itself never fails a step: every argument
//! error is rejected before the step starts). StepInProgress and StepCanceled do not exist for
//! this FMU (steps are synchronous).
//!
//! Reachable Model Exchange states: Instantiated, InitializationMode, EventMode (after
//! fmi2ExitInitializationMode), ContinuousTimeMode, Terminated, and Error (after an
//! `fmi2SetTime` of NaN), by calls.

#[path = "../fuzz/common/harness.rs"]
mod harness;

use harness::{sys, vr, Fmu, DISCARD, ERROR, OK};
use std::ffi::CStr;

fn null<T>() -> *const T {
    std::ptr::null()
}

fn nullm<T>() -> *mut T {
    std::ptr::null_mut()
}

/// The states an instance can be brought into.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum St {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Event,
    Cont,
}
use St::*;

/// The reachable Co-Simulation states.
const ALL: &[St] = &[
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];

/// The reachable Model Exchange states.
const ME_ALL: &[St] = &[Instantiated, Init, Event, Cont, Terminated, Error];

/// The interface an instance is created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Iface {
    Cs,
    Me,
}

/// The FMI functions that take an instance (fmi2Instantiate, fmi2FreeInstance,
/// fmi2GetTypesPlatform and fmi2GetVersion are tested on their own below).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum F {
    SetDebugLogging,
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
}

/// THE CONTRACT: (function, states where FMI 2.0 allows it, states where this FMU accepts it
/// beyond the standard, status of a benign call where accepted).
///
/// - Reading in Instantiated is an extension: parameters and inputs only (their start or set
///   values); outputs and calculated parameters are rejected there (tested below).
/// - fmi2GetDirectionalDerivative (outputs w.r.t. inputs) is provided.
/// - The Model Exchange functions do not belong to Co-Simulation: rejected in every state.
/// - fmi2CancelStep is allowed only in StepInProgress, which never exists.
/// - fmi2GetIntegerStatus has no kind to answer, fmi2GetStringStatus(fmi2PendingStatus) has
///   nothing pending: fmi2Discard, as the standard prescribes for a kind not provided.
#[rustfmt::skip]
const CONTRACT: &[(F, &[St], &[St], u32)] = &[
    (F::SetDebugLogging,          ALL,                                                    &[], OK),
    (F::SetupExperiment,          &[Instantiated],                                        &[], OK),
    (F::EnterInitializationMode,  &[Instantiated],                                        &[], OK),
    (F::ExitInitializationMode,   &[Init],                                                &[], OK),
    (F::Terminate,                &[StepComplete, StepFailed],                            &[], OK),
    (F::Reset,                    ALL,                                                    &[], OK),
    (F::GetReal,                  &[Init, StepComplete, StepFailed, Terminated, Error],  &[Instantiated], OK),
    (F::GetInteger,               &[Init, StepComplete, StepFailed, Terminated, Error],  &[Instantiated], OK),
    (F::GetBoolean,               &[Init, StepComplete, StepFailed, Terminated, Error],  &[Instantiated], OK),
    (F::GetString,                &[Init, StepComplete, StepFailed, Terminated, Error],  &[Instantiated], OK),
    (F::SetReal,                  &[Instantiated, Init, StepComplete],                    &[], OK),
    (F::SetInteger,               &[Instantiated, Init, StepComplete],                    &[], OK),
    (F::SetBoolean,               &[Instantiated, Init, StepComplete],                    &[], OK),
    (F::SetString,                &[Instantiated, Init, StepComplete],                    &[], OK),
    (F::GetFMUstate,              ALL,                                                    &[], OK),
    (F::SetFMUstate,              ALL,                                                    &[], OK),
    (F::FreeFMUstate,             ALL,                                                    &[], OK),
    (F::SerializedFMUstateSize,   ALL,                                                    &[], OK),
    (F::SerializeFMUstate,        ALL,                                                    &[], OK),
    (F::DeSerializeFMUstate,      ALL,                                                    &[], OK),
    (F::GetDirectionalDerivative, &[Init, StepComplete, StepFailed, Terminated, Error],  &[], OK),
    (F::SetRealInputDerivatives,  &[Instantiated, Init, StepComplete],                    &[], OK),
    (F::GetRealOutputDerivatives, &[StepComplete, StepFailed, Terminated, Error],         &[], OK),
    (F::DoStep,                   &[StepComplete],                                        &[], OK),
    (F::CancelStep,               &[],                                                    &[], ERROR),
    (F::GetStatus,                &[StepComplete, StepFailed, Terminated],                &[], OK),
    (F::GetRealStatus,            &[StepComplete, StepFailed, Terminated],                &[], OK),
    (F::GetIntegerStatus,         &[StepComplete, StepFailed, Terminated],                &[], DISCARD),
    (F::GetBooleanStatus,         &[StepComplete, StepFailed, Terminated],                &[], OK),
    (F::GetStringStatus,          &[StepComplete, StepFailed, Terminated],                &[], DISCARD),
    (F::EnterEventMode,           &[],                                                    &[], ERROR),
    (F::NewDiscreteStates,        &[],                                                    &[], ERROR),
    (F::EnterContinuousTimeMode,  &[],                                                    &[], ERROR),
    (F::CompletedIntegratorStep,  &[],                                                    &[], ERROR),
    (F::SetTime,                  &[],                                                    &[], ERROR),
    (F::SetContinuousStates,      &[],                                                    &[], ERROR),
    (F::GetDerivatives,           &[],                                                    &[], ERROR),
    (F::GetEventIndicators,       &[],                                                    &[], ERROR),
    (F::GetContinuousStates,      &[],                                                    &[], ERROR),
    (F::GetNominalsOfContinuousStates, &[],                                               &[], ERROR),
];

/// THE MODEL EXCHANGE CONTRACT (FMI 2.0 section 3.2.3, table of the ME state machine), same
/// columns as [`CONTRACT`].
///
/// - Reading in Instantiated is the same extension as in Co-Simulation.
/// - fmi2GetEventIndicators has no indicators to return (nz = 0): fmi2OK with an empty array.
/// - The Co-Simulation functions (fmi2DoStep, status queries, input/output derivatives,
///   fmi2CancelStep) do not belong to Model Exchange: rejected in every state.
#[rustfmt::skip]
const ME_CONTRACT: &[(F, &[St], &[St], u32)] = &[
    (F::SetDebugLogging,          ME_ALL,                                      &[], OK),
    (F::SetupExperiment,          &[Instantiated],                             &[], OK),
    (F::EnterInitializationMode,  &[Instantiated],                             &[], OK),
    (F::ExitInitializationMode,   &[Init],                                     &[], OK),
    (F::Terminate,                &[Event, Cont],                              &[], OK),
    (F::Reset,                    ME_ALL,                                      &[], OK),
    (F::GetReal,                  &[Init, Event, Cont, Terminated, Error],     &[Instantiated], OK),
    (F::GetInteger,               &[Init, Event, Cont, Terminated, Error],     &[Instantiated], OK),
    (F::GetBoolean,               &[Init, Event, Cont, Terminated, Error],     &[Instantiated], OK),
    (F::GetString,                &[Init, Event, Cont, Terminated, Error],     &[Instantiated], OK),
    (F::SetReal,                  &[Instantiated, Init, Event, Cont],          &[], OK),
    (F::SetInteger,               &[Instantiated, Init, Event, Cont],          &[], OK),
    (F::SetBoolean,               &[Instantiated, Init, Event, Cont],          &[], OK),
    (F::SetString,                &[Instantiated, Init, Event, Cont],          &[], OK),
    (F::GetFMUstate,              ME_ALL,                                      &[], OK),
    (F::SetFMUstate,              ME_ALL,                                      &[], OK),
    (F::FreeFMUstate,             ME_ALL,                                      &[], OK),
    (F::SerializedFMUstateSize,   ME_ALL,                                      &[], OK),
    (F::SerializeFMUstate,        ME_ALL,                                      &[], OK),
    (F::DeSerializeFMUstate,      ME_ALL,                                      &[], OK),
    (F::GetDirectionalDerivative, &[Init, Event, Cont, Terminated, Error],     &[], OK),
    (F::SetRealInputDerivatives,  &[],                                         &[], ERROR),
    (F::GetRealOutputDerivatives, &[],                                         &[], ERROR),
    (F::DoStep,                   &[],                                         &[], ERROR),
    (F::CancelStep,               &[],                                         &[], ERROR),
    (F::GetStatus,                &[],                                         &[], ERROR),
    (F::GetRealStatus,            &[],                                         &[], ERROR),
    (F::GetIntegerStatus,         &[],                                         &[], ERROR),
    (F::GetBooleanStatus,         &[],                                         &[], ERROR),
    (F::GetStringStatus,          &[],                                         &[], ERROR),
    (F::EnterEventMode,           &[Event, Cont],                              &[], OK),
    (F::NewDiscreteStates,        &[Event],                                    &[], OK),
    (F::EnterContinuousTimeMode,  &[Event],                                    &[], OK),
    (F::CompletedIntegratorStep,  &[Cont],                                     &[], OK),
    (F::SetTime,                  &[Event, Cont],                              &[], OK),
    (F::SetContinuousStates,      &[Cont],                                     &[], OK),
    (F::GetDerivatives,           &[Event, Cont, Terminated, Error],           &[], OK),
    (F::GetEventIndicators,       &[Init, Event, Cont, Terminated, Error],     &[], OK),
    (F::GetContinuousStates,      &[Init, Event, Cont, Terminated, Error],     &[], OK),
    (F::GetNominalsOfContinuousStates, &[Instantiated, Event, Cont, Terminated, Error], &[], OK),
];

/// Number of continuous states `Gearbox` exports (x[1]..x[16]).
const NX: usize = 16;

/// The Model Exchange functions, exported into this binary by the harness (the harness's [`harness::Api`]
/// carries the functions both interfaces share).
mod me {
    use super::sys::{fmi2Boolean, fmi2Component, fmi2EventInfo, fmi2Real, fmi2Status};
    extern "C" {
        pub fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status;
        pub fn fmi2NewDiscreteStates(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status;
        pub fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status;
        pub fn fmi2CompletedIntegratorStep(
            c: fmi2Component,
            no_prior: fmi2Boolean,
            enter_event_mode: *mut fmi2Boolean,
            terminate: *mut fmi2Boolean,
        ) -> fmi2Status;
        pub fn fmi2SetTime(c: fmi2Component, t: fmi2Real) -> fmi2Status;
        pub fn fmi2SetContinuousStates(
            c: fmi2Component,
            x: *const fmi2Real,
            nx: usize,
        ) -> fmi2Status;
        pub fn fmi2GetDerivatives(c: fmi2Component, dx: *mut fmi2Real, nx: usize) -> fmi2Status;
        pub fn fmi2GetEventIndicators(c: fmi2Component, z: *mut fmi2Real, nz: usize) -> fmi2Status;
        pub fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize)
            -> fmi2Status;
        pub fn fmi2GetNominalsOfContinuousStates(
            c: fmi2Component,
            x: *mut fmi2Real,
            nx: usize,
        ) -> fmi2Status;
    }
}

/// The C name of a function.
fn c_name(f: F) -> String {
    format!("fmi2{f:?}")
}

/// Code of a state in a serialized FMU state (`fmi_layer::state::FmiState` order).
fn state_code(s: St) -> u8 {
    match s {
        Instantiated => 1,
        Init => 2,
        StepComplete => 3,
        StepFailed => 5,
        Terminated => 7,
        Error => 8,
        Event => 10,
        Cont => 11,
    }
}

/// Restore into `f` its own FMU state with the state code patched to `state`.
fn force_state(f: &Fmu, state: St) {
    let blob = harness::patch_state_code(&f.blob().unwrap(), state_code(state));
    let s = f.deserialize(&blob).expect("deserialize a patched state");
    assert_eq!(f.set_state(s), OK);
    assert_eq!(f.free_state(s), OK);
}

/// A fresh instance of `iface` brought into `state` (inputs at rated load; one step done where
/// steps are; in Continuous-Time Mode, the states read back and set again).
fn in_state(iface: Iface, state: St) -> Fmu {
    let ty = match iface {
        Iface::Cs => sys::fmi2Type_fmi2CoSimulation,
        Iface::Me => sys::fmi2Type_fmi2ModelExchange,
    };
    let f = Fmu::with_type(harness::Api::linked(), "conformance", false, ty);
    if state == Instantiated {
        return f;
    }
    assert_eq!(f.setup(0.0), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.set_reals(&[vr::Q1, vr::Q2], &[768.7e3, 7957.7]), OK);
    if state == Init {
        return f;
    }
    assert_eq!(f.exit(), OK);
    if iface == Iface::Me {
        match state {
            Event => {}
            Cont => unsafe {
                assert_eq!(me::fmi2EnterContinuousTimeMode(f.c), OK);
                assert_eq!(me::fmi2SetTime(f.c, 1e-3), OK);
            },
            Terminated => assert_eq!(unsafe { (f.api.terminate)(f.c) }, OK),
            Error => assert_eq!(unsafe { me::fmi2SetTime(f.c, f64::NAN) }, ERROR),
            _ => unreachable!("{state:?} is not a Model Exchange state"),
        }
        return f;
    }
    assert_eq!(f.step(0.0, 1e-3), OK);
    match state {
        StepComplete => {}
        Terminated => assert_eq!(unsafe { (f.api.terminate)(f.c) }, OK),
        Error => assert_eq!(f.step(5.0, 1e-3), ERROR, "a step at the wrong time"),
        StepFailed => force_state(&f, state),
        _ => unreachable!("{state:?} is not a Co-Simulation state"),
    }
    f
}

/// A benign call of `func` (valid arguments) on `f`.
fn call(f: &Fmu, func: F) -> u32 {
    let (a, c) = (f.api, f.c);
    let q = [vr::Q1];
    let jr = [vr::J_ROTOR];
    // SAFETY: every pointer is valid for the length passed with it.
    unsafe {
        match func {
            F::SetDebugLogging => {
                let cats = [c"logStatusError".as_ptr()];
                (a.set_debug_logging)(c, 1, 1, cats.as_ptr())
            }
            F::SetupExperiment => (a.setup_experiment)(c, 1, 1e-6, 0.0, 1, 100.0),
            F::EnterInitializationMode => (a.enter_initialization_mode)(c),
            F::ExitInitializationMode => (a.exit_initialization_mode)(c),
            F::Terminate => (a.terminate)(c),
            F::Reset => (a.reset)(c),
            F::GetReal => {
                let mut v = [0.0];
                (a.get_real)(c, jr.as_ptr(), 1, v.as_mut_ptr())
            }
            F::GetInteger => {
                let mut v = [0];
                (a.get_integer)(c, [vr::MODEL].as_ptr(), 1, v.as_mut_ptr())
            }
            F::GetBoolean => {
                let mut v = [0];
                (a.get_boolean)(c, [vr::PRELOAD].as_ptr(), 1, v.as_mut_ptr())
            }
            // no String variables: the benign call has no value references
            F::GetString => (a.get_string)(c, std::ptr::null(), 0, std::ptr::null_mut()),
            F::SetReal => (a.set_real)(c, q.as_ptr(), 1, [1000.0].as_ptr()),
            // no Integer/Boolean variable is settable in every one of these states: nvr = 0
            F::SetInteger => (a.set_integer)(c, std::ptr::null(), 0, std::ptr::null()),
            F::SetBoolean => (a.set_boolean)(c, std::ptr::null(), 0, std::ptr::null()),
            F::SetString => (a.set_string)(c, std::ptr::null(), 0, std::ptr::null()),
            F::GetFMUstate => {
                let mut s = std::ptr::null_mut();
                let st = (a.get_fmu_state)(c, &mut s);
                if st == OK {
                    assert_eq!(f.free_state(s), OK);
                }
                st
            }
            F::SetFMUstate => {
                let s = f.get_state().unwrap();
                let st = (a.set_fmu_state)(c, s);
                assert_eq!(f.free_state(s), OK);
                st
            }
            F::FreeFMUstate => {
                let mut s = f.get_state().unwrap();
                let st = (a.free_fmu_state)(c, &mut s);
                assert!(
                    s.is_null() || st != OK,
                    "fmi2FreeFMUstate must set the pointer to NULL"
                );
                st
            }
            F::SerializedFMUstateSize => {
                let s = f.get_state().unwrap();
                let mut n = 0;
                let st = (a.serialized_fmu_state_size)(c, s, &mut n);
                assert_eq!(f.free_state(s), OK);
                st
            }
            F::SerializeFMUstate => {
                let s = f.get_state().unwrap();
                let mut n = 0;
                assert_eq!((a.serialized_fmu_state_size)(c, s, &mut n), OK);
                let mut buf = vec![0u8; n];
                let st = (a.serialize_fmu_state)(c, s, buf.as_mut_ptr().cast(), n);
                assert_eq!(f.free_state(s), OK);
                st
            }
            F::DeSerializeFMUstate => {
                let blob = f.blob().unwrap();
                let mut s = std::ptr::null_mut();
                let st = (a.deserialize_fmu_state)(c, blob.as_ptr().cast(), blob.len(), &mut s);
                if st == OK {
                    assert_eq!(f.free_state(s), OK);
                }
                st
            }
            F::GetDirectionalDerivative => {
                let mut du = [0.0];
                (a.get_directional_derivative)(
                    c,
                    [vr::M].as_ptr(),
                    1,
                    q.as_ptr(),
                    1,
                    [1.0].as_ptr(),
                    du.as_mut_ptr(),
                )
            }
            F::SetRealInputDerivatives => {
                (a.set_real_input_derivatives)(c, q.as_ptr(), 1, [1].as_ptr(), [10.0].as_ptr())
            }
            F::GetRealOutputDerivatives => {
                let mut v = [0.0];
                (a.get_real_output_derivatives)(
                    c,
                    [vr::M].as_ptr(),
                    1,
                    [1].as_ptr(),
                    v.as_mut_ptr(),
                )
            }
            F::DoStep => (a.do_step)(c, f.time().unwrap_or(1e-3), 1e-3, 1),
            F::CancelStep => (a.cancel_step)(c),
            F::GetStatus => {
                let mut v = 99;
                (a.get_status)(c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut v)
            }
            F::GetRealStatus => {
                let mut v = -1.0;
                (a.get_real_status)(c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut v)
            }
            F::GetIntegerStatus => {
                let mut v = 0;
                (a.get_integer_status)(c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut v)
            }
            F::GetBooleanStatus => {
                let mut v = 7;
                let st = (a.get_boolean_status)(c, sys::fmi2StatusKind_fmi2Terminated, &mut v);
                if st == OK {
                    assert_eq!(v, 0, "fmi2Terminated is false");
                }
                st
            }
            F::GetStringStatus => {
                let mut v = std::ptr::null();
                (a.get_string_status)(c, sys::fmi2StatusKind_fmi2PendingStatus, &mut v)
            }
            F::EnterEventMode => me::fmi2EnterEventMode(c),
            F::NewDiscreteStates => {
                let mut info = sys::fmi2EventInfo {
                    newDiscreteStatesNeeded: 7,
                    terminateSimulation: 7,
                    nominalsOfContinuousStatesChanged: 7,
                    valuesOfContinuousStatesChanged: 7,
                    nextEventTimeDefined: 7,
                    nextEventTime: -1.0,
                };
                let st = me::fmi2NewDiscreteStates(c, &mut info);
                if st == OK {
                    // no discrete states, no time events: every flag false (section 3.2.2)
                    assert_eq!(info.newDiscreteStatesNeeded, 0);
                    assert_eq!(info.terminateSimulation, 0);
                    assert_eq!(info.nominalsOfContinuousStatesChanged, 0);
                    assert_eq!(info.valuesOfContinuousStatesChanged, 0);
                    assert_eq!(info.nextEventTimeDefined, 0);
                }
                st
            }
            F::EnterContinuousTimeMode => me::fmi2EnterContinuousTimeMode(c),
            F::CompletedIntegratorStep => {
                let (mut enter, mut term) = (7, 7);
                let st = me::fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut term);
                if st == OK {
                    assert_eq!((enter, term), (0, 0), "no events, no termination");
                }
                st
            }
            F::SetTime => me::fmi2SetTime(c, 2e-3),
            F::SetContinuousStates => {
                let x = [0.0; NX];
                me::fmi2SetContinuousStates(c, x.as_ptr(), NX)
            }
            F::GetDerivatives => {
                let mut dx = [f64::NAN; NX];
                let st = me::fmi2GetDerivatives(c, dx.as_mut_ptr(), NX);
                if st == OK {
                    assert!(dx.iter().all(|d| d.is_finite()), "{dx:?}");
                }
                st
            }
            F::GetEventIndicators => me::fmi2GetEventIndicators(c, nullm(), 0),
            F::GetContinuousStates => {
                let mut x = [f64::NAN; NX];
                let st = me::fmi2GetContinuousStates(c, x.as_mut_ptr(), NX);
                if st == OK {
                    assert!(x.iter().all(|v| v.is_finite()), "{x:?}");
                }
                st
            }
            F::GetNominalsOfContinuousStates => {
                let mut x = [f64::NAN; NX];
                let st = me::fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), NX);
                if st == OK {
                    assert!(x.iter().all(|v| v.is_finite() && *v > 0.0), "{x:?}");
                }
                st
            }
        }
    }
}

/// The instance is usable: reset, initialize, a step (Co-Simulation) or the derivatives at
/// the initial states in Continuous-Time Mode (Model Exchange), finite outputs.
fn assert_usable(f: &Fmu, iface: Iface, ctx: &str) {
    assert_eq!(unsafe { (f.api.reset)(f.c) }, OK, "{ctx}: fmi2Reset");
    assert_eq!(f.setup(0.0), OK, "{ctx}");
    assert_eq!(f.enter(), OK, "{ctx}");
    assert_eq!(
        f.set_reals(&[vr::Q1, vr::Q2], &[768.7e3, 7957.7]),
        OK,
        "{ctx}"
    );
    assert_eq!(f.exit(), OK, "{ctx}: {:?}", f.rec.messages());
    match iface {
        Iface::Cs => assert_eq!(f.step(0.0, 1e-3), OK, "{ctx}: fmi2DoStep after reset"),
        Iface::Me => unsafe {
            assert_eq!(me::fmi2EnterContinuousTimeMode(f.c), OK, "{ctx}");
            let mut x = [f64::NAN; NX];
            assert_eq!(me::fmi2GetContinuousStates(f.c, x.as_mut_ptr(), NX), OK);
            assert_eq!(me::fmi2SetContinuousStates(f.c, x.as_ptr(), NX), OK);
            let mut dx = [f64::NAN; NX];
            assert_eq!(me::fmi2GetDerivatives(f.c, dx.as_mut_ptr(), NX), OK);
            assert!(dx.iter().all(|d| d.is_finite()), "{ctx}: {dx:?}");
        },
    }
    assert!(f.outputs().iter().all(|y| y.is_finite()), "{ctx}");
}

/// The functions of a contract table with the four that take no instance, sorted.
fn listed(table: &[(F, &[St], &[St], u32)]) -> Vec<String> {
    let mut names: Vec<String> = table.iter().map(|r| c_name(r.0)).collect();
    names.extend(
        [
            "fmi2GetTypesPlatform",
            "fmi2GetVersion",
            "fmi2Instantiate",
            "fmi2FreeInstance",
        ]
        .map(String::from),
    );
    names.sort();
    let before = names.len();
    names.dedup();
    assert_eq!(before, names.len(), "a function is listed twice");
    names
}

#[test]
fn contract_table_covers_every_function_once() {
    let mut exported: Vec<String> = fmi_layer::EXPORTED_FUNCTIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    exported.sort();
    assert_eq!(listed(CONTRACT), exported, "Co-Simulation contract");
    assert_eq!(listed(ME_CONTRACT), exported, "Model Exchange contract");
}

/// The functions of only one interface: FMI 2.0 section 4 (Co-Simulation) and section 3
/// (Model Exchange).
const CS_ONLY: &[F] = &[
    F::SetRealInputDerivatives,
    F::GetRealOutputDerivatives,
    F::DoStep,
    F::CancelStep,
    F::GetStatus,
    F::GetRealStatus,
    F::GetIntegerStatus,
    F::GetBooleanStatus,
    F::GetStringStatus,
];
const ME_ONLY: &[F] = &[
    F::EnterEventMode,
    F::NewDiscreteStates,
    F::EnterContinuousTimeMode,
    F::CompletedIntegratorStep,
    F::SetTime,
    F::SetContinuousStates,
    F::GetDerivatives,
    F::GetEventIndicators,
    F::GetContinuousStates,
    F::GetNominalsOfContinuousStates,
];

/// The reason a rejected call must give: the function is not part of the instance's interface
/// at all, or it is called in the wrong state.
fn rejection_reason(iface: Iface, func: F) -> &'static str {
    match iface {
        Iface::Cs if ME_ONLY.contains(&func) => {
            "not available to an instance of FMI 2.0 Co-Simulation"
        }
        Iface::Me if CS_ONLY.contains(&func) => {
            "not available to an instance of FMI 2.0 Model Exchange"
        }
        _ => "illegal call sequence",
    }
}

/// Drive every row of `table` through every state of `states` on instances of `iface`.
fn check_matrix(iface: Iface, table: &[(F, &[St], &[St], u32)], states: &[St]) -> usize {
    let mut cases = 0;
    for &(func, allowed, extension, expected) in table {
        for &state in states {
            let ctx = format!("{iface:?} {} in {state:?}", c_name(func));
            let f = in_state(iface, state);
            let before = f
                .blob()
                .expect("fmi2GetFMUstate and serialization work in every state");
            f.rec.take();
            let status = call(&f, func);
            if allowed.contains(&state) || extension.contains(&state) {
                assert_eq!(status, expected, "{ctx}: {:?}", f.rec.messages());
                if expected != OK {
                    assert_eq!(
                        f.blob().unwrap(),
                        before,
                        "{ctx}: a rejected call changed the instance"
                    );
                }
            } else {
                assert_eq!(
                    status,
                    ERROR,
                    "{ctx} must be rejected: {:?}",
                    f.rec.messages()
                );
                // FMI 2.0 section 2.1.3 and the state machines of sections 3.2.3 and 4.2.4:
                // an fmi2Error return puts the instance in state Error; nothing else changes.
                assert_eq!(
                    f.blob().unwrap(),
                    harness::patch_state_code(&before, state_code(Error)),
                    "{ctx}: a rejected call must leave the instance in state Error, unchanged otherwise"
                );
                let msgs = f.rec.messages();
                assert!(
                    msgs.iter().any(|m| m.status == ERROR
                        && m.category == "logStatusError"
                        && m.instance == "conformance"
                        && m.text.contains(&c_name(func))
                        && m.text.contains(rejection_reason(iface, func))),
                    "{ctx}: no error message naming the function and `{}`: {msgs:?}",
                    rejection_reason(iface, func)
                );
            }
            f.assert_clean();
            assert_usable(&f, iface, &ctx);
            f.assert_clean();
            cases += 1;
        }
    }
    cases
}

#[test]
fn every_function_in_every_state() {
    let cases = check_matrix(Iface::Cs, CONTRACT, ALL);
    assert_eq!(cases, CONTRACT.len() * ALL.len());
}

#[test]
fn every_model_exchange_function_in_every_state() {
    let cases = check_matrix(Iface::Me, ME_CONTRACT, ME_ALL);
    assert_eq!(cases, ME_CONTRACT.len() * ME_ALL.len());
}

#[test]
fn functions_without_an_instance() {
    let api = harness::Api::linked();
    unsafe {
        assert_eq!(
            CStr::from_ptr((api.get_types_platform)()).to_str().unwrap(),
            "default"
        );
        assert_eq!(CStr::from_ptr((api.get_version)()).to_str().unwrap(), "2.0");
        // fmi2FreeInstance(NULL) is a no-op
        (api.free_instance)(std::ptr::null_mut());
    }
}

#[test]
fn null_component_is_rejected_by_every_function() {
    let api = harness::Api::linked();
    let n = std::ptr::null_mut();
    let mut r = 0.0;
    let mut i = 0;
    let mut b = 0;
    let mut st = 0;
    let mut s = std::ptr::null_mut();
    let mut sz = 0usize;
    let mut strp = std::ptr::null();
    let v = [vr::Q1];
    unsafe {
        let results = [
            (api.set_debug_logging)(n, 1, 0, std::ptr::null()),
            (api.setup_experiment)(n, 0, 0.0, 0.0, 0, 0.0),
            (api.enter_initialization_mode)(n),
            (api.exit_initialization_mode)(n),
            (api.terminate)(n),
            (api.reset)(n),
            (api.get_real)(n, v.as_ptr(), 1, &mut r),
            (api.get_integer)(n, v.as_ptr(), 1, &mut i),
            (api.get_boolean)(n, v.as_ptr(), 1, &mut i),
            (api.get_string)(n, v.as_ptr(), 1, &mut strp),
            (api.set_real)(n, v.as_ptr(), 1, &r),
            (api.set_integer)(n, v.as_ptr(), 1, &i),
            (api.set_boolean)(n, v.as_ptr(), 1, &i),
            (api.set_string)(n, v.as_ptr(), 1, &strp),
            (api.get_fmu_state)(n, &mut s),
            (api.set_fmu_state)(n, s),
            (api.free_fmu_state)(n, &mut s),
            (api.serialized_fmu_state_size)(n, s, &mut sz),
            (api.serialize_fmu_state)(n, s, std::ptr::null_mut(), 0),
            (api.deserialize_fmu_state)(n, std::ptr::null(), 0, &mut s),
            (api.get_directional_derivative)(n, v.as_ptr(), 1, v.as_ptr(), 1, &r, &mut r),
            (api.set_real_input_derivatives)(n, v.as_ptr(), 1, &i, &r),
            (api.get_real_output_derivatives)(n, v.as_ptr(), 1, &i, &mut r),
            (api.do_step)(n, 0.0, 1e-3, 0),
            (api.cancel_step)(n),
            (api.get_status)(n, 0, &mut st),
            (api.get_real_status)(n, 2, &mut r),
            (api.get_integer_status)(n, 0, &mut i),
            (api.get_boolean_status)(n, 3, &mut i),
            (api.get_string_status)(n, 1, &mut strp),
            me::fmi2EnterEventMode(n),
            me::fmi2NewDiscreteStates(n, nullm()),
            me::fmi2EnterContinuousTimeMode(n),
            me::fmi2CompletedIntegratorStep(n, 1, &mut i, &mut b),
            me::fmi2SetTime(n, 0.0),
            me::fmi2SetContinuousStates(n, &r, 1),
            me::fmi2GetDerivatives(n, &mut r, 1),
            me::fmi2GetEventIndicators(n, &mut r, 0),
            me::fmi2GetContinuousStates(n, &mut r, 1),
            me::fmi2GetNominalsOfContinuousStates(n, &mut r, 1),
        ];
        assert_eq!(results.len(), CONTRACT.len());
        assert!(results.iter().all(|&x| x == ERROR), "{results:?}");
    }
}

#[test]
fn instantiate_rejects_bad_arguments_with_a_message() {
    let api = harness::Api::linked();
    let rec = harness::Recorder::new();
    let cb = rec.callbacks();
    let guid = harness::guid();
    let name = c"bad";
    let co = sys::fmi2Type_fmi2CoSimulation;
    unsafe {
        let null = std::ptr::null();
        // NULL callback struct: nobody to tell, NULL
        assert!((api.instantiate)(
            name.as_ptr(),
            co,
            guid.as_ptr(),
            null,
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        for (why, n, ty, g) in [
            ("unknown type", name.as_ptr(), 7, guid.as_ptr()),
            (
                "wrong GUID",
                name.as_ptr(),
                co,
                c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            ),
            ("NULL GUID", name.as_ptr(), co, null),
            ("NULL instanceName", null, co, guid.as_ptr()),
        ] {
            rec.take();
            let c = (api.instantiate)(n, ty, g, null, &cb, 0, 0);
            assert!(c.is_null(), "{why}: instantiated");
            let msgs = rec.take();
            assert!(
                msgs.iter()
                    .any(|m| m.status == ERROR && m.text.contains("fmi2Instantiate")),
                "{why}: no message: {msgs:?}"
            );
        }
        // A NULL logger (and NULL memory functions) is fine: the FMU logs nothing and runs.
        let quiet = sys::fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let c = (api.instantiate)(name.as_ptr(), co, guid.as_ptr(), null, &quiet, 1, 1);
        assert!(!c.is_null());
        assert_eq!(
            (api.do_step)(c, 0.0, 1e-3, 0),
            ERROR,
            "rejected without a logger, no crash"
        );
        // The error left the instance in state Error; fmi2Reset brings it back to Instantiated.
        assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!((api.reset)(c), OK);
        assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((api.enter_initialization_mode)(c), OK);
        assert_eq!((api.exit_initialization_mode)(c), OK);
        assert_eq!((api.do_step)(c, 0.0, 1e-3, 0), OK);
        (api.free_instance)(c);
    }
    assert!(rec.violations().is_empty());
}

#[test]
fn null_arrays_with_zero_and_nonzero_length() {
    let f = in_state(Iface::Cs, StepComplete);
    let (a, c) = (f.api, f.c);
    let before = f.blob().unwrap();
    let saved = f.get_state().unwrap();
    // Each refused call puts the instance in state Error (FMI 2.0 section 2.1.3); the restore
    // of the state taken before lets the next call meet the same instance.
    let r = |status: u32| -> u32 {
        if status == ERROR {
            f.resume(saved);
        }
        status
    };
    unsafe {
        for n in [0usize, 1, 3] {
            let want = if n == 0 { OK } else { ERROR };
            let got = [
                r((a.get_real)(c, null(), n, nullm())),
                r((a.get_integer)(c, null(), n, nullm())),
                r((a.get_boolean)(c, null(), n, nullm())),
                r((a.get_string)(c, null(), n, nullm())),
                r((a.set_real)(c, null(), n, null())),
                r((a.set_integer)(c, null(), n, null())),
                r((a.set_boolean)(c, null(), n, null())),
                r((a.set_string)(c, null(), n, null())),
                r((a.set_real_input_derivatives)(c, null(), n, null(), null())),
                r((a.get_real_output_derivatives)(
                    c,
                    null(),
                    n,
                    null(),
                    nullm(),
                )),
                r((a.set_debug_logging)(c, 1, n, null())),
            ];
            assert!(got.iter().all(|&s| s == want), "nvr = {n}: {got:?}");
            // valid vr array, NULL values
            let vrs = [vr::Q1, vr::Q2, vr::M];
            if n > 0 {
                let got = [
                    r((a.get_real)(c, vrs.as_ptr(), n, nullm())),
                    r((a.set_real)(c, vrs.as_ptr(), n, null())),
                    r((a.set_real_input_derivatives)(
                        c,
                        vrs.as_ptr(),
                        n,
                        [1, 1, 1].as_ptr(),
                        null(),
                    )),
                    r((a.set_real_input_derivatives)(
                        c,
                        vrs.as_ptr(),
                        n,
                        null(),
                        [0.0; 3].as_ptr(),
                    )),
                    r((a.get_real_output_derivatives)(
                        c,
                        vrs.as_ptr(),
                        n,
                        null(),
                        [0.0; 3].as_mut_ptr(),
                    )),
                ];
                assert!(got.iter().all(|&s| s == ERROR), "nvr = {n}: {got:?}");
            }
        }
        // NULL out-pointers of single values
        assert_eq!(r((a.get_fmu_state)(c, nullm())), ERROR);
        assert_eq!(r((a.free_fmu_state)(c, nullm())), ERROR);
        assert_eq!(r((a.set_fmu_state)(c, nullm())), ERROR);
        assert_eq!(r((a.serialized_fmu_state_size)(c, nullm(), nullm())), ERROR);
        assert_eq!(r((a.get_status)(c, 0, nullm())), ERROR);
        assert_eq!(r((a.get_real_status)(c, 2, nullm())), ERROR);
        assert_eq!(r((a.get_boolean_status)(c, 3, nullm())), ERROR);
        assert_eq!(r((a.get_string_status)(c, 1, nullm())), ERROR);
        // fmi2FreeFMUstate of a NULL state is a no-op
        let mut s: sys::fmi2FMUstate = nullm();
        assert_eq!(r((a.free_fmu_state)(c, &mut s)), OK);
        // a state pointer this instance never made: compared, never dereferenced
        assert_eq!(r((a.set_fmu_state)(c, 0x10 as _)), ERROR);
        let mut bogus = 0x10 as sys::fmi2FMUstate;
        assert_eq!(r((a.free_fmu_state)(c, &mut bogus)), ERROR);
        assert_eq!(
            r((a.get_fmu_state)(c, &mut bogus)),
            ERROR,
            "overwrite of a foreign state"
        );
        // serialized state: NULL buffer with nonzero size, wrong size, NULL out
        let st = f.get_state().unwrap();
        let mut n = 0;
        assert_eq!(r((a.serialized_fmu_state_size)(c, st, &mut n)), OK);
        assert_eq!(r((a.serialize_fmu_state)(c, st, nullm(), n)), ERROR);
        let mut buf = vec![0u8; n + 1];
        assert_eq!(
            r((a.serialize_fmu_state)(
                c,
                st,
                buf.as_mut_ptr().cast(),
                n + 1
            )),
            ERROR
        );
        assert_eq!(
            r((a.serialize_fmu_state)(
                c,
                st,
                buf.as_mut_ptr().cast(),
                n - 1
            )),
            ERROR
        );
        assert_eq!(r((a.deserialize_fmu_state)(c, null(), 10, &mut s)), ERROR);
        assert_eq!(
            r((a.deserialize_fmu_state)(c, buf.as_ptr().cast(), 0, &mut s)),
            ERROR
        );
        assert_eq!(
            r((a.deserialize_fmu_state)(
                c,
                buf.as_ptr().cast(),
                n,
                nullm()
            )),
            ERROR
        );
        assert_eq!(f.free_state(st), OK);
        // a state of another instance is foreign here
        let g = in_state(Iface::Cs, StepComplete);
        let other = g.get_state().unwrap();
        assert_eq!(r((a.set_fmu_state)(c, other)), ERROR);
        assert_eq!(g.free_state(other), OK);
    }
    assert_eq!(
        f.blob().unwrap(),
        before,
        "rejected calls changed the instance"
    );
    assert_eq!(f.free_state(saved), OK);
    f.assert_clean();
}

#[test]
fn wrong_types_and_unknown_value_references() {
    for state in [Instantiated, Init, StepComplete] {
        let f = in_state(Iface::Cs, state);
        let before = f.blob().unwrap();
        let saved = f.get_state().unwrap();
        let (a, c) = (f.api, f.c);
        // Each refused call puts the instance in state Error (FMI 2.0 section 2.1.3); the
        // restore of the state taken before lets the next call meet the same instance.
        let r = |status: u32| -> u32 {
            if status == ERROR {
                f.resume(saved);
            }
            status
        };
        let mut rv = [0.0; 2];
        let mut i = [0; 2];
        let mut s = [std::ptr::null(); 2];
        unsafe {
            for bad in [
                [vr::Q1, 99_999],
                [7, vr::Q1],
                [u32::MAX, vr::Q1],
                [vr::MODEL, vr::Q1],
            ] {
                assert_eq!(
                    r((a.get_real)(c, bad.as_ptr(), 2, rv.as_mut_ptr())),
                    ERROR,
                    "{bad:?}"
                );
                assert_eq!(
                    r((a.set_real)(c, bad.as_ptr(), 2, [1.0, 2.0].as_ptr())),
                    ERROR,
                    "{bad:?}"
                );
            }
            for bad in [vr::Q1, vr::PRELOAD, 99_999, u32::MAX] {
                assert_eq!(
                    r((a.get_integer)(c, [bad].as_ptr(), 1, i.as_mut_ptr())),
                    ERROR
                );
                assert_eq!(
                    r((a.set_integer)(c, [bad].as_ptr(), 1, [2].as_ptr())),
                    ERROR
                );
            }
            for bad in [vr::Q1, vr::MODEL, 99_999] {
                assert_eq!(
                    r((a.get_boolean)(c, [bad].as_ptr(), 1, i.as_mut_ptr())),
                    ERROR
                );
                assert_eq!(
                    r((a.set_boolean)(c, [bad].as_ptr(), 1, [1].as_ptr())),
                    ERROR
                );
            }
            for any in [vr::Q1, vr::MODEL, 99_999] {
                assert_eq!(
                    r((a.get_string)(c, [any].as_ptr(), 1, s.as_mut_ptr())),
                    ERROR
                );
                assert_eq!(
                    r((a.set_string)(
                        c,
                        [any].as_ptr(),
                        1,
                        [c"x".as_ptr()].as_ptr()
                    )),
                    ERROR
                );
            }
            // outputs and calculated parameters cannot be set
            for v in [vr::M, vr::DELTA, vr::N, vr::F[1]] {
                assert_eq!(
                    r((a.set_real)(c, [v].as_ptr(), 1, [1.0].as_ptr())),
                    ERROR,
                    "vr {v}"
                );
            }
            // input derivatives only for inputs, order 1, finite
            for (v, o, x) in [
                (vr::M, 1, 1.0),
                (vr::Q1, 0, 1.0),
                (vr::Q1, 2, 1.0),
                (vr::Q1, 1, f64::NAN),
                (vr::J_ROTOR, 1, 1.0),
                (99, 1, 1.0),
            ] {
                assert_eq!(
                    r((a.set_real_input_derivatives)(
                        c,
                        [v].as_ptr(),
                        1,
                        [o].as_ptr(),
                        [x].as_ptr()
                    )),
                    ERROR,
                    "{v} {o} {x}"
                );
            }
            // out-of-range and non-finite values
            for (v, x) in [
                (vr::Q1, f64::NAN),
                (vr::Q2, f64::INFINITY),
                (vr::BETA, -1.0),
                (vr::J_ROTOR, 0.0),
            ] {
                assert_eq!(
                    r((a.set_real)(c, [v].as_ptr(), 1, [x].as_ptr())),
                    ERROR,
                    "{v} = {x} in {state:?}"
                );
            }
            for (v, x) in [
                (vr::MODEL, 0),
                (vr::MODEL, 3),
                (vr::SOLVER, -1),
                (110, 0),
                (117, 0),
            ] {
                assert_eq!(
                    r((a.set_integer)(c, [v].as_ptr(), 1, [x].as_ptr())),
                    ERROR,
                    "{v} = {x}"
                );
            }
        }
        if state == Instantiated {
            // extension: parameters and inputs are readable before initialization, nothing else
            assert!(f.get_reals(&[vr::J_ROTOR, vr::Q1]).is_ok());
            for v in [vr::M, vr::DELTA, vr::N, vr::F[0]] {
                assert_eq!(
                    f.get_reals(&[v]),
                    Err(ERROR),
                    "vr {v} before initialization"
                );
                f.resume(saved);
            }
        }
        if state == StepComplete {
            // fixed parameters cannot change during the simulation
            assert_eq!(r(f.set_reals(&[vr::J_ROTOR], &[1.0])), ERROR);
            assert_eq!(r(f.set_ints(&[vr::MODEL], &[1])), ERROR);
            assert_eq!(r(f.set_bools(&[vr::PRELOAD], &[1])), ERROR);
        }
        assert_eq!(
            f.blob().unwrap(),
            before,
            "{state:?}: a rejected call changed the instance"
        );
        assert_eq!(f.free_state(saved), OK);
        f.assert_clean();
        // every rejection was logged with its function's name
        let msgs = f.rec.messages();
        assert!(
            msgs.iter()
                .all(|m| m.status == ERROR && m.text.starts_with("fmi2")),
            "{msgs:?}"
        );
    }
}

#[test]
fn bad_step_arguments_are_rejected_and_change_nothing() {
    let f = in_state(Iface::Cs, StepComplete);
    let before = f.blob().unwrap();
    let saved = f.get_state().unwrap();
    let t = f.time().unwrap();
    for (tc, h) in [
        (t, 0.0),
        (t, -1e-3),
        (t, f64::NAN),
        (t, f64::INFINITY),
        (t, -0.0),
        (f64::NAN, 1e-3),
        (t + 1e-3, 1e-3),
        (t - 1e-3, 1e-3),
        (0.0, 1e-3),
        (f64::INFINITY, 1e-3),
    ] {
        assert_eq!(f.step(tc, h), ERROR, "fmi2DoStep({tc}, {h})");
        // State Error (FMI 2.0 section 2.1.3), nothing else changed; a restore resumes.
        assert_eq!(
            f.blob().unwrap(),
            harness::patch_state_code(&before, state_code(Error))
        );
        f.resume(saved);
    }
    assert_eq!(f.blob().unwrap(), before);
    assert_eq!(f.free_state(saved), OK);
    // stop time: a step beyond it is rejected
    let g = Fmu::new("stop");
    unsafe { assert_eq!((g.api.setup_experiment)(g.c, 0, 0.0, 0.0, 1, 2e-3), OK) };
    assert_eq!(g.enter(), OK);
    assert_eq!(g.exit(), OK);
    assert_eq!(g.step(0.0, 1e-3), OK);
    assert_eq!(g.step(1e-3, 1e-3), OK);
    assert_eq!(g.step(2e-3, 1e-3), ERROR);
    // bad experiment setups
    let h = Fmu::new("setup");
    let fresh = h.get_state().unwrap();
    unsafe {
        for (td, tol, t0, sd, t1) in [
            (1, -1.0, 0.0, 0, 0.0),
            (1, f64::NAN, 0.0, 0, 0.0),
            (0, 0.0, f64::NAN, 0, 0.0),
            (0, 0.0, 1.0, 1, 0.5),
            (0, 0.0, 0.0, 1, f64::INFINITY),
        ] {
            assert_eq!((h.api.setup_experiment)(h.c, td, tol, t0, sd, t1), ERROR);
            let msgs = h.rec.messages();
            assert!(
                msgs.last()
                    .is_some_and(|m| m.text.contains("fmi2SetupExperiment: ")
                        && !m.text.contains("illegal call sequence")),
                "{msgs:?}"
            );
            h.resume(fresh);
        }
    }
    f.assert_clean();
    g.assert_clean();
    h.assert_clean();
}

#[test]
fn logger_gets_its_environment_and_categories() {
    let f = Fmu::with_api(harness::Api::linked(), "logging", true);
    f.init();
    assert_eq!(f.step(0.0, 1e-3), OK);
    let msgs = f.rec.take();
    assert!(
        msgs.iter()
            .any(|m| m.category == "logCalls" && m.text.contains("fmi2DoStep")),
        "{msgs:?}"
    );
    assert!(msgs.iter().all(|m| m.instance == "logging"));
    let saved = f.get_state().unwrap();
    unsafe {
        // unknown category rejects the whole call
        let cats = [c"logCalls".as_ptr(), c"noSuchCategory".as_ptr()];
        assert_eq!((f.api.set_debug_logging)(f.c, 0, 2, cats.as_ptr()), ERROR);
        f.resume(saved);
        assert_eq!((f.api.set_debug_logging)(f.c, 0, 1, cats.as_ptr()), OK);
    }
    assert_eq!(f.free_state(saved), OK);
    f.rec.take();
    assert_eq!(f.step(1e-3, 1e-3), OK);
    assert!(f.rec.take().is_empty(), "logCalls switched off");
    // '%' in a message must reach a printf-style logger escaped (checked by the recorder)
    assert_eq!(f.set_reals(&[vr::Q1], &[f64::NAN]), ERROR);
    assert!(!f.rec.messages().is_empty());
    f.assert_clean();
}

#[test]
fn forged_state_codes_in_a_serialized_state_are_rejected() {
    let f = in_state(Iface::Cs, StepComplete);
    let blob = f.blob().unwrap();
    // StartAndEnd, StepInProgress, StepCanceled, Fatal and out of range cannot have been saved
    for code in [0u8, 4, 6, 9, 10, 255] {
        let forged = harness::patch_state_code(&blob, code);
        assert_eq!(f.deserialize(&forged), Err(ERROR), "state code {code}");
    }
    for st in ALL {
        let ok = harness::patch_state_code(&blob, state_code(*st));
        let s = f.deserialize(&ok).expect("a state that can be saved");
        assert_eq!(f.free_state(s), OK);
    }
    f.assert_clean();
}
