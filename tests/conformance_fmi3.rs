//! FMI 3.0 conformance of `Gearbox` through the C ABI of the binary inside the FMI 3.0
//! `Gearbox.fmu` packaged for the test ([`common::archives`]), loaded with `dlopen` as an
//! importer does.
//!
//! The contract is [`CONTRACT`]: one row per FMI 3.0 function that takes an instance, with the
//! states in which the FMI 3.0 standard allows it for Model Exchange (section 3.2, the state
//! machine of Model Exchange and its table of allowed calls) and for Co-Simulation (section
//! 4.2), the states where this FMU accepts it beyond the standard, and the status of a benign
//! call where it is accepted. The allowed states were written from the standard's tables and
//! cross-checked against the masks of the Modelica Reference FMUs (`src/fmi3Functions.c`),
//! not from this code. Every row is driven through every state on a fresh instance; a call
//! outside its states must return fmi3Error, log a message naming the function, and leave the
//! instance Terminated (section 2.3.1) with its serialized FMU state otherwise byte-identical.
//!
//! States: Instantiated, InitializationMode, EventMode, ContinuousTimeMode (ME) or StepMode
//! (CS), Terminated by fmi3Terminate and Terminated by an error. CS reaches EventMode only
//! with `eventModeUsed = true`.
//!
//! The archive is built by `cargo run --release -p fmu-build` (scripts/test.sh does it before
//! `cargo test`); without it these tests fail with a message saying so.

mod common;

#[path = "../fuzz/common/fmi3.rs"]
mod fmi3h;

use fmi3h::{vr3, Api3, Fmu3, Kind3, DISCARD, ERROR, OK, RATED};
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::OnceLock;

/// The FMI 3.0 binary of the archive, its instantiation token and modelDescription.xml.
struct Loaded {
    api: Api3,
    token: CString,
    xml: String,
}

fn loaded() -> &'static Loaded {
    static L: OnceLock<Loaded> = OnceLock::new();
    L.get_or_init(|| {
        let p = common::fmi3_archive();
        let dir = tempfile::Builder::new()
            .prefix("gearbox-fmi3")
            .tempdir()
            .unwrap();
        zip::ZipArchive::new(std::fs::File::open(&p).unwrap())
            .and_then(|mut z| z.extract(dir.path()))
            .expect("unpack the FMI 3.0 archive");
        let so = dir.path().join("binaries/x86_64-linux/Gearbox.so");
        let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
        let token = xml_attr(&xml, "instantiationToken").expect("instantiationToken in the XML");
        let token = CString::new(token).unwrap();
        // SAFETY: the FMU's own binary; its functions have the FMI 3.0 signatures.
        let api = unsafe { Api3::load(so.to_str().unwrap()) }.expect("load the FMI 3.0 binary");
        // The unpacked archive must outlive every test (the library stays loaded).
        std::mem::forget(dir);
        Loaded { api, token, xml }
    })
}

/// The first value of attribute `name` in `xml`.
fn xml_attr(xml: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let at = xml.find(&key)? + key.len();
    Some(xml[at..at + xml[at..].find('"')?].to_string())
}

fn new(kind: Kind3) -> Fmu3 {
    let l = loaded();
    Fmu3::new(l.api, &l.token, kind, false).expect("instantiate")
}

/// The states of the matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum St {
    Inst,
    Init,
    Event,
    /// ContinuousTimeMode (ME) or StepMode (CS).
    Run,
    Term,
    /// Terminated, entered by a call that returned fmi3Error (section 2.3.1: "if any function
    /// called in super state FMU State Settable returns fmi3Error, the FMU enters state
    /// Terminated"): the same state as `Term`, so every row allows there what it allows in
    /// `Term`.
    Failed,
}
use St::*;
const ALL: &[St] = &[Inst, Init, Event, Run, Term, Failed];

/// The state whose column of the contract holds for `s`: `Failed` is Terminated.
fn column(s: St) -> St {
    if s == Failed {
        Term
    } else {
        s
    }
}

/// A fresh instance of the interface (`me`) brought into `state`, at rated load; a CS instance
/// in StepMode has done one step of 1 ms, an ME instance in ContinuousTimeMode is at t = 0.
fn in_state(me: bool, state: St) -> Fmu3 {
    let kind = match (me, state) {
        (true, _) => Kind3::Me,
        (false, Event) => Kind3::CsEvents,
        (false, _) => Kind3::Cs,
    };
    let f = new(kind);
    if state == Inst {
        return f;
    }
    assert_eq!(f.enter_init(0.0), OK);
    assert_eq!(f.set_f64(&[vr3::Q1, vr3::Q2], &RATED), OK);
    if state == Init {
        return f;
    }
    assert_eq!(f.exit_init(), OK);
    // SAFETY: live instance.
    unsafe {
        match (me, state) {
            (_, Event) => {}
            (true, Run) => assert_eq!((f.api.enter_continuous_time_mode)(f.c), OK),
            (false, Run) => assert_eq!(f.step(0.0, 1e-3).0, OK),
            (true, Term) => assert_eq!((f.api.terminate)(f.c), OK),
            (false, Term) => {
                assert_eq!(f.step(0.0, 1e-3).0, OK);
                assert_eq!((f.api.terminate)(f.c), OK);
            }
            (true, Failed) => assert_eq!((f.api.set_time)(f.c, f64::NAN), ERROR),
            (false, Failed) => {
                assert_eq!(f.step(0.0, 1e-3).0, OK);
                assert_eq!(f.step(5.0, 1e-3).0, ERROR, "a step at the wrong time");
            }
            _ => unreachable!(),
        }
    }
    f
}

/// The FMI 3.0 functions that take an instance (instantiation, fmi3FreeInstance and
/// fmi3GetVersion are tested on their own below).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum F {
    SetDebugLogging,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat64,
    GetInt32,
    GetBoolean,
    GetString,
    GetFloat32,
    SetFloat64,
    SetInt32,
    SetBoolean,
    SetString,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
}

/// One row: the function; ME states the standard allows, ME states accepted beyond it; CS
/// states the standard allows, CS states accepted beyond it; status of a benign call where
/// accepted.
type Row = (
    F,
    &'static [St],
    &'static [St],
    &'static [St],
    &'static [St],
    u32,
);

/// THE CONTRACT.
///
/// - Reading in Instantiated is an extension (as in FMI 2.0 here): parameters and inputs only,
///   their start or set values. The Reference FMUs accept it too.
/// - The getters and setters are called with no value reference for Int32, Boolean, String and
///   Float32 (the state check comes first; what a value reference may be set where is tested
///   by the variability tests), with Q1 for Float64.
/// - fmi3EnterConfigurationMode is allowed in Instantiated, Event and Step Mode, but the FMU
///   has no structural parameters: fmi3Error there ("no Configuration Mode").
///   fmi3ExitConfigurationMode is allowed only in (Re)Configuration Mode, never reached.
/// - fmi3GetNumberOfContinuousStates / fmi3GetNumberOfEventIndicators belong to Model
///   Exchange (sections 3.2.1, 3.3); a CS instance refuses them.
/// - The setters of the types without variables share the getters' states; fmi3SetString has
///   the states of the other setters (String variables exist in the layer).
/// - fmi3EnterEventMode in CS needs `eventModeUsed = true` (the StepMode instance here has it
///   false: rejected).
#[rustfmt::skip]
const CONTRACT: &[Row] = &[
    (F::SetDebugLogging,          ALL,                        &[],     ALL,                        &[],  OK),
    (F::EnterInitializationMode,  &[Inst],                    &[],     &[Inst],                    &[],  OK),
    (F::ExitInitializationMode,   &[Init],                    &[],     &[Init],                    &[],  OK),
    (F::EnterEventMode,           &[Event, Run],              &[],     &[],                        &[],  OK),
    (F::Terminate,                &[Event, Run],              &[],     &[Event, Run],              &[],  OK),
    (F::Reset,                    ALL,                        &[],     ALL,                        &[],  OK),
    (F::GetFloat64,               &[Init, Event, Run, Term],  &[Inst], &[Init, Event, Run, Term],  &[Inst], OK),
    (F::GetInt32,                 &[Init, Event, Run, Term],  &[Inst], &[Init, Event, Run, Term],  &[Inst], OK),
    (F::GetBoolean,               &[Init, Event, Run, Term],  &[Inst], &[Init, Event, Run, Term],  &[Inst], OK),
    (F::GetString,                &[Init, Event, Run, Term],  &[Inst], &[Init, Event, Run, Term],  &[Inst], OK),
    (F::GetFloat32,               &[Init, Event, Run, Term],  &[Inst], &[Init, Event, Run, Term],  &[Inst], OK),
    (F::SetFloat64,               &[Inst, Init, Event, Run],  &[],     &[Inst, Init, Event, Run],  &[],  OK),
    (F::SetInt32,                 &[Inst, Init, Event],       &[],     &[Inst, Init, Event, Run],  &[],  OK),
    (F::SetBoolean,               &[Inst, Init, Event],       &[],     &[Inst, Init, Event, Run],  &[],  OK),
    (F::SetString,                &[Inst, Init, Event],       &[],     &[Inst, Init, Event, Run],  &[],  OK),
    (F::GetNumberOfVariableDependencies, ALL,                 &[],     ALL,                        &[],  OK),
    (F::GetVariableDependencies,  ALL,                        &[],     ALL,                        &[],  OK),
    (F::GetFMUState,              ALL,                        &[],     ALL,                        &[],  OK),
    (F::SetFMUState,              ALL,                        &[],     ALL,                        &[],  OK),
    (F::FreeFMUState,             ALL,                        &[],     ALL,                        &[],  OK),
    (F::SerializedFMUStateSize,   ALL,                        &[],     ALL,                        &[],  OK),
    (F::SerializeFMUState,        ALL,                        &[],     ALL,                        &[],  OK),
    (F::DeserializeFMUState,      ALL,                        &[],     ALL,                        &[],  OK),
    (F::GetDirectionalDerivative, &[Init, Event, Run, Term],  &[],     &[Init, Event, Run, Term],  &[],  OK),
    (F::GetAdjointDerivative,     &[Init, Event, Run, Term],  &[],     &[Init, Event, Run, Term],  &[],  OK),
    (F::EnterConfigurationMode,   &[Inst, Event],             &[],     &[Inst, Event, Run],        &[],  ERROR),
    (F::ExitConfigurationMode,    &[],                        &[],     &[],                        &[],  OK),
    (F::EvaluateDiscreteStates,   &[Event],                   &[],     &[Event],                   &[],  OK),
    (F::UpdateDiscreteStates,     &[Event],                   &[],     &[Event],                   &[],  OK),
    (F::EnterContinuousTimeMode,  &[Event],                   &[],     &[],                        &[],  OK),
    (F::CompletedIntegratorStep,  &[Run],                     &[],     &[],                        &[],  OK),
    (F::SetTime,                  &[Event, Run],              &[],     &[],                        &[],  OK),
    (F::SetContinuousStates,      &[Run],                     &[],     &[],                        &[],  OK),
    (F::GetContinuousStateDerivatives, &[Init, Event, Run, Term], &[], &[],                        &[],  OK),
    (F::GetEventIndicators,       &[Init, Event, Run, Term],  &[],     &[],                        &[],  OK),
    (F::GetContinuousStates,      &[Init, Event, Run, Term],  &[],     &[],                        &[],  OK),
    (F::GetNominalsOfContinuousStates, &[Init, Event, Run, Term], &[], &[],                        &[],  OK),
    (F::GetNumberOfEventIndicators, ALL,                      &[],     &[],                        &[],  OK),
    (F::GetNumberOfContinuousStates, ALL,                     &[],     &[],                        &[],  OK),
    (F::EnterStepMode,            &[],                        &[],     &[Event],                   &[],  OK),
    (F::GetOutputDerivatives,     &[],                        &[],     &[Run, Term],               &[],  OK),
    (F::DoStep,                   &[],                        &[],     &[Run],                     &[],  OK),
];

/// The C name of a function.
fn c_name(f: F) -> String {
    format!("fmi3{f:?}")
}

/// A benign call of `func` (valid arguments) on `f`; `t` is the instance time.
fn call(f: &Fmu3, func: F, t: f64) -> u32 {
    let (a, c) = (f.api, f.c);
    let q = [vr3::Q1];
    let none: [u32; 0] = [];
    let nx = vr3::NX;
    // SAFETY: every pointer is valid for the length passed with it; FMU states passed back
    // were made by this instance.
    unsafe {
        match func {
            F::SetDebugLogging => {
                let cats = [c"logStatusError".as_ptr()];
                (a.set_debug_logging)(c, true, 1, cats.as_ptr())
            }
            F::EnterInitializationMode => {
                (a.enter_initialization_mode)(c, true, 1e-6, 0.0, true, 10.0)
            }
            F::ExitInitializationMode => (a.exit_initialization_mode)(c),
            F::EnterEventMode => (a.enter_event_mode)(c),
            F::Terminate => (a.terminate)(c),
            F::Reset => (a.reset)(c),
            F::GetFloat64 => {
                let mut v = [0.0];
                (a.get_float64)(c, [vr3::J_ROTOR].as_ptr(), 1, v.as_mut_ptr(), 1)
            }
            F::GetInt32 => {
                let mut v = [0];
                (a.get_int32)(c, [vr3::MODEL].as_ptr(), 1, v.as_mut_ptr(), 1)
            }
            F::GetBoolean => {
                let mut v = [false];
                (a.get_boolean)(c, [vr3::PRELOAD].as_ptr(), 1, v.as_mut_ptr(), 1)
            }
            F::GetString => (a.get_string)(c, none.as_ptr(), 0, std::ptr::null_mut(), 0),
            F::GetFloat32 => (a.get_float32)(c, none.as_ptr(), 0, std::ptr::null_mut(), 0),
            F::SetFloat64 => (a.set_float64)(c, q.as_ptr(), 1, [RATED[0]].as_ptr(), 1),
            F::SetInt32 => (a.set_int32)(c, none.as_ptr(), 0, std::ptr::null(), 0),
            F::SetBoolean => (a.set_boolean)(c, none.as_ptr(), 0, std::ptr::null(), 0),
            F::SetString => (a.set_string)(c, none.as_ptr(), 0, std::ptr::null(), 0),
            F::GetNumberOfVariableDependencies => {
                let mut n = 0;
                (a.get_number_of_variable_dependencies)(c, 13, &mut n)
            }
            F::GetVariableDependencies => {
                let (mut ed, mut ind, mut ei) = ([0usize; 7], [0u32; 7], [0usize; 7]);
                let mut k = [0; 7];
                (a.get_variable_dependencies)(
                    c,
                    13,
                    ed.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    ei.as_mut_ptr(),
                    k.as_mut_ptr(),
                    7,
                )
            }
            F::GetFMUState => {
                let mut s = std::ptr::null_mut();
                let r = (a.get_fmu_state)(c, &mut s);
                if r == OK {
                    assert_eq!(f.free_state(s), OK);
                }
                r
            }
            F::SetFMUState => with_state(f, |s| (a.set_fmu_state)(c, s)),
            F::FreeFMUState => match f.get_state() {
                Ok(mut s) => (a.free_fmu_state)(c, &mut s),
                Err(e) => e,
            },
            F::SerializedFMUStateSize => with_state(f, |s| {
                let mut n = 0;
                (a.serialized_fmu_state_size)(c, s, &mut n)
            }),
            F::SerializeFMUState => with_state(f, |s| {
                let mut b = vec![0u8; 4096];
                let mut n = 0;
                assert_eq!((a.serialized_fmu_state_size)(c, s, &mut n), OK);
                (a.serialize_fmu_state)(c, s, b.as_mut_ptr(), n)
            }),
            F::DeserializeFMUState => {
                let blob = f.blob().expect("blob");
                let mut s = std::ptr::null_mut();
                let r = (a.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), &mut s);
                if r == OK {
                    assert_eq!(f.free_state(s), OK);
                }
                r
            }
            F::GetDirectionalDerivative | F::GetAdjointDerivative => {
                // alpha_sun w.r.t. Q1: a known both interfaces allow (CS: inputs only)
                let (u, k) = ([14u32], [vr3::Q1]);
                let mut out = [0.0];
                let g = if func == F::GetAdjointDerivative {
                    a.get_adjoint_derivative
                } else {
                    a.get_directional_derivative
                };
                g(
                    c,
                    u.as_ptr(),
                    1,
                    k.as_ptr(),
                    1,
                    [1.0].as_ptr(),
                    1,
                    out.as_mut_ptr(),
                    1,
                )
            }
            F::EnterConfigurationMode => (a.enter_configuration_mode)(c),
            F::ExitConfigurationMode => (a.exit_configuration_mode)(c),
            F::EvaluateDiscreteStates => (a.evaluate_discrete_states)(c),
            F::UpdateDiscreteStates => {
                let mut fl = [true; 5];
                let mut next = f64::NAN;
                let [p, q, r, s, u] = &mut fl;
                let st = (a.update_discrete_states)(c, p, q, r, s, u, &mut next);
                if st == OK {
                    assert_eq!(fl, [false; 5], "fmi3UpdateDiscreteStates flags");
                }
                st
            }
            F::EnterContinuousTimeMode => (a.enter_continuous_time_mode)(c),
            F::CompletedIntegratorStep => {
                let (mut e, mut term) = (true, true);
                let st = (a.completed_integrator_step)(c, true, &mut e, &mut term);
                if st == OK {
                    assert!(
                        !e && !term,
                        "fmi3CompletedIntegratorStep asks for an event or termination"
                    );
                }
                st
            }
            F::SetTime => (a.set_time)(c, t),
            F::SetContinuousStates => (a.set_continuous_states)(c, vec![0.0; nx].as_ptr(), nx),
            F::GetContinuousStateDerivatives => {
                (a.get_continuous_state_derivatives)(c, vec![0.0; nx].as_mut_ptr(), nx)
            }
            F::GetEventIndicators => (a.get_event_indicators)(c, std::ptr::null_mut(), 0),
            F::GetContinuousStates => (a.get_continuous_states)(c, vec![0.0; nx].as_mut_ptr(), nx),
            F::GetNominalsOfContinuousStates => {
                (a.get_nominals_of_continuous_states)(c, vec![0.0; nx].as_mut_ptr(), nx)
            }
            F::GetNumberOfEventIndicators => {
                let mut n = 99;
                let st = (a.get_number_of_event_indicators)(c, &mut n);
                if st == OK {
                    assert_eq!(n, 0, "event indicators");
                }
                st
            }
            F::GetNumberOfContinuousStates => {
                let mut n = 0;
                let st = (a.get_number_of_continuous_states)(c, &mut n);
                if st == OK {
                    assert_eq!(n, 16, "continuous states");
                }
                st
            }
            F::EnterStepMode => (a.enter_step_mode)(c),
            F::GetOutputDerivatives => {
                let mut v = [0.0];
                (a.get_output_derivatives)(c, [13u32].as_ptr(), 1, [1].as_ptr(), v.as_mut_ptr(), 1)
            }
            F::DoStep => f.step(t, 1e-3).0,
        }
    }
}

/// `body` on an FMU state taken now (freed afterwards); the status of GetFMUState if that fails.
fn with_state(f: &Fmu3, body: impl FnOnce(fmi3h::sys3::fmi3FMUState) -> u32) -> u32 {
    match f.get_state() {
        Ok(s) => {
            let r = body(s);
            assert_eq!(f.free_state(s), OK);
            r
        }
        Err(e) => e,
    }
}

/// Where the FMU answers a call the standard allows with an error: (ME?, function, state,
/// status, why). Listed, not hidden: the matrix fails when one of these changes, so a fix
/// must remove its entry.
const DEVIATIONS: &[(bool, F, St, u32, &str)] = &[];

fn run_matrix(me: bool) {
    let mut failures = Vec::new();
    for &(func, me_std, me_ext, cs_std, cs_ext, benign) in CONTRACT {
        let (std, ext) = if me {
            (me_std, me_ext)
        } else {
            (cs_std, cs_ext)
        };
        for &state in ALL {
            let f = in_state(me, state);
            let t = if !me && matches!(state, Run | Term | Failed) {
                1e-3
            } else {
                0.0
            };
            let before = f.blob().expect("serialize the state before the call");
            f.rec.take();
            let allowed = std.contains(&column(state)) || ext.contains(&column(state));
            let s = call(&f, func, t);
            let msgs = f.rec.take();
            let what = format!(
                "{} {} in {state:?}",
                if me { "ME" } else { "CS" },
                c_name(func)
            );
            let deviation = DEVIATIONS
                .iter()
                .find(|d| d.0 == me && d.1 == func && d.2 == state);
            if let Some(&(_, _, _, status, why)) = deviation {
                eprintln!("{what}: known deviation ({why})");
                if s != status {
                    failures.push(format!(
                        "{what}: status {s}, the listed deviation says {status}: update DEVIATIONS"
                    ));
                }
            } else if allowed {
                if s != benign {
                    failures.push(format!(
                        "{what}: status {s}, expected {benign} (allowed); log {msgs:?}"
                    ));
                }
            } else {
                if s != ERROR {
                    failures.push(format!(
                        "{what}: status {s}, expected fmi3Error (not allowed)"
                    ));
                }
                if !msgs
                    .iter()
                    .any(|m| m.status == ERROR && m.text.contains(&c_name(func)))
                {
                    failures.push(format!(
                        "{what}: no error message naming the function: {msgs:?}"
                    ));
                }
                // Section 2.3.1: the instance is now Terminated, with nothing else changed.
                if f.blob() != Some(fmi3h::patch_state_code3(&before, fmi3h::TERMINATED_CODE)) {
                    failures.push(format!(
                        "{what}: the rejected call must leave the instance Terminated, unchanged otherwise"
                    ));
                }
            }
            f.assert_clean();
        }
    }
    assert!(
        failures.is_empty(),
        "{} deviations:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn model_exchange_functions_by_states_follow_the_standard() {
    run_matrix(true);
}

#[test]
fn co_simulation_functions_by_states_follow_the_standard() {
    run_matrix(false);
}

#[test]
fn every_fmi3_function_is_exported() {
    // Api3::load checks every symbol; the list is the standard's 75 functions
    // (fmi3FunctionTypes.h), in the order of its sections.
    assert_eq!(fmi3h::API3_SYMBOLS.len(), 75);
    let _ = loaded();
    // SAFETY: fmi3GetVersion takes nothing and returns a static string.
    let v = unsafe { std::ffi::CStr::from_ptr((loaded().api.get_version)()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
}

#[test]
fn do_step_reports_no_event_no_termination_no_early_return() {
    let f = in_state(false, Run);
    let mut t = 1e-3;
    for h in [1e-3, 2.5e-3, 1e-2, 1e-4] {
        let (s, flags, last) = f.step(t, h);
        assert_eq!(s, OK);
        assert_eq!(
            flags, [false; 3],
            "eventHandlingNeeded, terminateSimulation, earlyReturn"
        );
        // lastSuccessfulTime is the end of the step (no early return)
        assert_eq!(last, t + h);
        t = last;
    }
}

#[test]
fn number_of_continuous_states_is_16_for_both_models() {
    for model in [1, 2] {
        let f = new(Kind3::Me);
        assert_eq!(f.set_i32(&[vr3::MODEL], &[model]), OK);
        let mut n = 0;
        // SAFETY: out-pointer to a local.
        assert_eq!(
            unsafe { (f.api.get_number_of_continuous_states)(f.c, &mut n) },
            OK
        );
        assert_eq!(
            n, 16,
            "model = {model}: the state vector is fixed, sized for the full chain"
        );
        f.init(RATED);
        assert_eq!(f.get_x().unwrap().len(), 16);
    }
}

/// `(unknown vr, [(known vr, kind)])` for every `<Output>` and `<ContinuousStateDerivative>`
/// of the XML's `<ModelStructure>`, read with plain string scanning.
fn xml_dependencies(xml: &str) -> Vec<(u32, Vec<(u32, String)>)> {
    let attr = |el: &str, name: &str| -> Option<String> {
        let key = format!(" {name}=\"");
        let at = el.find(&key)? + key.len();
        Some(el[at..at + el[at..].find('"')?].to_string())
    };
    let ms = &xml[xml.find("<ModelStructure>").unwrap()..xml.find("</ModelStructure>").unwrap()];
    ms.split('<')
        .filter(|e| e.starts_with("Output ") || e.starts_with("ContinuousStateDerivative "))
        .map(|e| {
            let vr = attr(e, "valueReference").unwrap().parse().unwrap();
            let deps: Vec<u32> = attr(e, "dependencies")
                .map(|d| d.split_whitespace().map(|x| x.parse().unwrap()).collect())
                .unwrap_or_default();
            let kinds: Vec<String> = attr(e, "dependenciesKind")
                .map(|d| d.split_whitespace().map(str::to_string).collect())
                .unwrap_or_default();
            assert_eq!(deps.len(), kinds.len(), "ModelStructure of {vr}");
            (vr, deps.into_iter().zip(kinds).collect())
        })
        .collect()
}

#[test]
fn variable_dependencies_match_the_model_structure() {
    let l = loaded();
    let expected = xml_dependencies(&l.xml);
    // 7 outputs and 16 derivatives
    assert_eq!(expected.len(), 23);
    let f = in_state(true, Event);
    for (vr, deps) in expected {
        let mut n = 0;
        // SAFETY: buffers sized n.
        unsafe {
            assert_eq!(
                (f.api.get_number_of_variable_dependencies)(f.c, vr, &mut n),
                OK
            );
            assert_eq!(n, deps.len(), "number of dependencies of {vr}");
            let (mut ed, mut ind, mut ei) = (vec![9usize; n], vec![0u32; n], vec![9usize; n]);
            let mut k = vec![99; n];
            assert_eq!(
                (f.api.get_variable_dependencies)(
                    f.c,
                    vr,
                    ed.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    ei.as_mut_ptr(),
                    k.as_mut_ptr(),
                    n
                ),
                OK
            );
            for i in 0..n {
                assert_eq!(ind[i], deps[i].0, "dependency {i} of {vr}");
                // every variable is a scalar: element index 0
                assert_eq!((ed[i], ei[i]), (0, 0));
                let kind = match deps[i].1.as_str() {
                    "fixed" => fmi3h::sys3::fmi3DependencyKind_fmi3Fixed,
                    "constant" => fmi3h::sys3::fmi3DependencyKind_fmi3Constant,
                    "tunable" => fmi3h::sys3::fmi3DependencyKind_fmi3Tunable,
                    "discrete" => fmi3h::sys3::fmi3DependencyKind_fmi3Discrete,
                    _ => fmi3h::sys3::fmi3DependencyKind_fmi3Dependent,
                };
                assert_eq!(k[i], kind, "kind of dependency {i} of {vr}");
            }
            // a wrong count is refused, naming the count
            f.rec.take();
            if n > 0 {
                assert_eq!(
                    (f.api.get_variable_dependencies)(
                        f.c,
                        vr,
                        ed.as_mut_ptr(),
                        ind.as_mut_ptr(),
                        ei.as_mut_ptr(),
                        k.as_mut_ptr(),
                        n - 1
                    ),
                    ERROR
                );
                assert!(f
                    .rec
                    .take()
                    .iter()
                    .any(|m| m.text.contains("fmi3GetVariableDependencies")));
            }
        }
    }
    // a parameter has no declared dependencies: an error naming it
    let mut n = 0;
    // SAFETY: out-pointer to a local.
    assert_eq!(
        unsafe { (f.api.get_number_of_variable_dependencies)(f.c, vr3::J_ROTOR, &mut n) },
        ERROR
    );
}

#[test]
fn fmu_state_round_trip_replays_bit_for_bit() {
    for me in [false, true] {
        let f = in_state(me, Run);
        let blob = f.blob().unwrap();
        let run = |f: &Fmu3| -> Vec<u64> {
            let mut out = Vec::new();
            for k in 0..50 {
                let u = [RATED[0] * (1.0 + 0.1 * f64::from(k).sin()), RATED[1]];
                assert_eq!(f.set_f64(&[vr3::Q1, vr3::Q2], &u), OK);
                if me {
                    let mut x = f.get_x().unwrap();
                    let dx = f.get_dx().unwrap();
                    for i in 0..vr3::NX {
                        x[i] += 1e-4 * dx[i];
                    }
                    assert_eq!(f.set_x(&x), OK);
                    out.extend(dx.iter().map(|v| v.to_bits()));
                } else {
                    assert_eq!(f.step(1e-3 * f64::from(k + 1), 1e-3).0, OK);
                }
                out.extend(
                    f.get_f64(&vr3::OUTPUTS)
                        .unwrap()
                        .iter()
                        .map(|v| v.to_bits()),
                );
            }
            out
        };
        let first = run(&f);
        // restore into a new instance of the same interface, from the bytes only
        let g = new(f.kind);
        let s = g.deserialize(&blob).expect("deserialize");
        assert_eq!(g.set_state(s), OK);
        assert_eq!(g.free_state(s), OK);
        assert_eq!(
            g.blob().unwrap(),
            blob,
            "the restored instance serializes to the same bytes"
        );
        assert_eq!(
            run(&g),
            first,
            "replay after a serialize/deserialize round trip"
        );
        // a CS state is refused by an ME instance and the reverse, with no change
        let other = new(if me { Kind3::Cs } else { Kind3::Me });
        let before = other.blob().unwrap();
        assert_eq!(other.deserialize(&blob).map(|_| ()), Err(ERROR));
        assert!(
            other.blob().unwrap() == fmi3h::patch_state_code3(&before, fmi3h::TERMINATED_CODE),
            "refused: Terminated (section 2.3.1), nothing else changed"
        );
    }
}

/// The FMU's own derivative function (ME) at state x and inputs u.
fn derivatives_at(f: &Fmu3, x: &[f64], u: [f64; 2]) -> Vec<f64> {
    assert_eq!(f.set_f64(&[vr3::Q1, vr3::Q2], &u), OK);
    assert_eq!(f.set_x(x), OK);
    f.get_dx().unwrap()
}

/// A state with every mode excited, from the rated equilibrium start plus deflections.
fn busy_state(f: &Fmu3) -> Vec<f64> {
    let mut x = f.get_x().unwrap();
    for (k, xk) in x.iter_mut().enumerate() {
        // deflections ~1e-4 rad, speeds ~1 rad/s
        *xk += if k < 8 { 1e-4 } else { 1.0 } * (0.3 + 0.1 * k as f64);
    }
    x
}

#[test]
fn directional_derivative_equals_central_differences_of_the_derivatives() {
    for model in [2, 1] {
        let f = new(Kind3::Me);
        assert_eq!(f.set_i32(&[vr3::MODEL], &[model]), OK);
        f.init(RATED);
        // SAFETY: live instance.
        assert_eq!(unsafe { (f.api.enter_continuous_time_mode)(f.c) }, OK);
        let x0 = busy_state(&f);
        let unknowns: Vec<u32> = (0..16).map(|k| vr3::DX1 + k).collect();
        let mut knowns: Vec<u32> = (0..16).map(|k| vr3::X1 + k).collect();
        knowns.extend([vr3::Q1, vr3::Q2]);
        for (j, &kn) in knowns.iter().enumerate() {
            // the FMU's own derivatives at x0 ± h e_j (or u ± h e_j)
            let (hx, hu) = (1e-6, 1.0);
            let eval = |sign: f64| {
                let mut x = x0.clone();
                let mut u = RATED;
                if j < 16 {
                    x[j] += sign * hx;
                } else {
                    u[j - 16] += sign * hu;
                }
                derivatives_at(&f, &x, u)
            };
            let (plus, minus) = (eval(1.0), eval(-1.0));
            let h = if j < 16 { hx } else { hu };
            let fd: Vec<f64> = plus
                .iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect();
            // back at x0, u0 for the exact derivative
            derivatives_at(&f, &x0, RATED);
            let mut dd = vec![0.0; 16];
            // SAFETY: buffers valid for their lengths.
            let s = unsafe {
                (f.api.get_directional_derivative)(
                    f.c,
                    unknowns.as_ptr(),
                    16,
                    [kn].as_ptr(),
                    1,
                    [1.0].as_ptr(),
                    1,
                    dd.as_mut_ptr(),
                    16,
                )
            };
            assert_eq!(s, OK);
            for i in 0..16 {
                // A linear system: the central difference is exact up to rounding of the
                // differences, |f(x±h)| ε / h.
                let scale = plus[i].abs().max(minus[i].abs()).max(1.0);
                let tol = 1e3 * f64::EPSILON * scale / h + 1e-9 * dd[i].abs();
                assert!(
                    (dd[i] - fd[i]).abs() <= tol,
                    "model {model}: d der(x[{}]) / d {kn}: directional {:e}, central difference {:e} (tol {tol:e})",
                    i + 1,
                    dd[i],
                    fd[i]
                );
            }
        }
    }
}

#[test]
fn adjoint_equals_the_transpose_product() {
    let f = in_state(true, Run);
    let unknowns: Vec<u32> = (0..16).map(|k| vr3::DX1 + k).chain(vr3::OUTPUTS).collect();
    let knowns: Vec<u32> = (0..16)
        .map(|k| vr3::X1 + k)
        .chain([vr3::Q1, vr3::Q2])
        .collect();
    let (nu, nk) = (unknowns.len(), knowns.len());
    // the Jacobian column by column from unit seeds of the directional derivative
    let mut jac = vec![vec![0.0; nk]; nu];
    for (j, &k) in knowns.iter().enumerate() {
        let mut col = vec![0.0; nu];
        // SAFETY: buffers valid for their lengths.
        let s = unsafe {
            (f.api.get_directional_derivative)(
                f.c,
                unknowns.as_ptr(),
                nu,
                [k].as_ptr(),
                1,
                [1.0].as_ptr(),
                1,
                col.as_mut_ptr(),
                nu,
            )
        };
        assert_eq!(s, OK);
        for i in 0..nu {
            jac[i][j] = col[i];
        }
    }
    // seeds v over the unknowns: the adjoint is v^T J, one value per known
    let v: Vec<f64> = (0..nu).map(|i| ((i as f64) * 0.37).sin()).collect();
    let mut adj = vec![0.0; nk];
    // SAFETY: buffers valid for their lengths.
    let s = unsafe {
        (f.api.get_adjoint_derivative)(
            f.c,
            unknowns.as_ptr(),
            nu,
            knowns.as_ptr(),
            nk,
            v.as_ptr(),
            nu,
            adj.as_mut_ptr(),
            nk,
        )
    };
    assert_eq!(s, OK);
    for j in 0..nk {
        let expected: f64 = (0..nu).map(|i| v[i] * jac[i][j]).sum();
        let scale: f64 = (0..nu)
            .map(|i| (v[i] * jac[i][j]).abs())
            .sum::<f64>()
            .max(1e-300);
        assert!(
            (adj[j] - expected).abs() <= 1e-12 * scale,
            "adjoint for known {}: {:e}, transpose product {:e}",
            knowns[j],
            adj[j],
            expected
        );
    }
    // and the directional derivative with a combined seed is J s
    let seed: Vec<f64> = (0..nk).map(|j| ((j as f64) * 0.61).cos()).collect();
    let mut dd = vec![0.0; nu];
    // SAFETY: buffers valid for their lengths.
    let s = unsafe {
        (f.api.get_directional_derivative)(
            f.c,
            unknowns.as_ptr(),
            nu,
            knowns.as_ptr(),
            nk,
            seed.as_ptr(),
            nk,
            dd.as_mut_ptr(),
            nu,
        )
    };
    assert_eq!(s, OK);
    for i in 0..nu {
        let expected: f64 = (0..nk).map(|j| jac[i][j] * seed[j]).sum();
        let scale: f64 = (0..nk)
            .map(|j| (jac[i][j] * seed[j]).abs())
            .sum::<f64>()
            .max(1e-300);
        assert!((dd[i] - expected).abs() <= 1e-12 * scale, "J s row {i}");
    }
}

#[test]
fn wrong_instantiation_token_gives_null_and_a_message() {
    let l = loaded();
    for kind in [Kind3::Cs, Kind3::Me] {
        let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let e = Fmu3::new(l.api, &bad, kind, false)
            .err()
            .expect("NULL for a wrong token");
        assert!(e.contains("instantiationToken"), "message: {e}");
    }
    // NULL token and NULL name
    let rec = fmi3h::Recorder3::new();
    // SAFETY: NULL strings are what is being tested; the recorder outlives the call.
    let c = unsafe {
        (l.api.instantiate_me)(
            std::ptr::null(),
            l.token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            rec.env(),
            Some(fmi3h::record3),
        )
    };
    assert!(c.is_null());
    // SAFETY: as above.
    let c = unsafe {
        (l.api.instantiate_me)(
            c"x".as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            false,
            false,
            rec.env(),
            Some(fmi3h::record3),
        )
    };
    assert!(c.is_null());
    let msgs = rec.take();
    assert_eq!(msgs.len(), 2, "{msgs:?}");
    assert!(msgs
        .iter()
        .all(|m| m.status == ERROR && m.text.contains("fmi3InstantiateModelExchange")));
    // Scheduled Execution is not implemented: NULL with a message
    // SAFETY: valid strings; no callbacks beyond the logger are called.
    let c = unsafe {
        (l.api.instantiate_se)(
            c"x".as_ptr(),
            l.token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            rec.env(),
            Some(fmi3h::record3),
            None,
            None,
            None,
        )
    };
    assert!(c.is_null());
    assert!(rec
        .take()
        .iter()
        .any(|m| m.text.contains("Scheduled Execution")));
    // fmi3FreeInstance(NULL) is a no-op
    // SAFETY: NULL is allowed.
    unsafe { (l.api.free_instance)(std::ptr::null_mut()) };
}

#[test]
fn null_pointers_nan_values_and_unknown_value_references_are_refused_without_change() {
    let f = in_state(false, Run);
    let (a, c) = (f.api, f.c);
    let before = f.blob().unwrap();
    let saved = f.get_state().unwrap();
    // Each refused call makes the instance Terminated (FMI 3.0 section 2.3.1) with nothing
    // else changed; a restore of the state taken before lets the next call meet the same one.
    let check = |what: &str, s: u32| {
        assert_eq!(s, ERROR, "{what}");
        let msgs = f.rec.take();
        assert!(
            msgs.iter()
                .any(|m| m.status == ERROR && m.text.contains(what)),
            "{what}: {msgs:?}"
        );
        assert!(
            f.blob().unwrap() == fmi3h::patch_state_code3(&before, fmi3h::TERMINATED_CODE),
            "{what} changed the instance beyond its state"
        );
        f.resume(saved);
    };
    // SAFETY: NULL pointers with nonzero counts are what is being tested; the FMU must refuse
    // them before any access.
    unsafe {
        let mut v = [0.0];
        check(
            "fmi3GetFloat64",
            (a.get_float64)(c, std::ptr::null(), 1, v.as_mut_ptr(), 1),
        );
        check(
            "fmi3GetFloat64",
            (a.get_float64)(c, [13u32].as_ptr(), 1, std::ptr::null_mut(), 1),
        );
        check(
            "fmi3SetFloat64",
            (a.set_float64)(c, [1u32].as_ptr(), 1, std::ptr::null(), 1),
        );
        check(
            "fmi3SetFloat64",
            (a.set_float64)(c, [1u32].as_ptr(), 1, [f64::NAN].as_ptr(), 1),
        );
        check(
            "fmi3SetFloat64",
            (a.set_float64)(c, [1u32].as_ptr(), 1, [f64::INFINITY].as_ptr(), 1),
        );
        check(
            "fmi3SetFloat64",
            (a.set_float64)(c, [1u32, 2].as_ptr(), 2, [1.0].as_ptr(), 1),
        );
        check(
            "fmi3GetFloat64",
            (a.get_float64)(c, [99_999u32].as_ptr(), 1, v.as_mut_ptr(), 1),
        );
        check(
            "fmi3SetFloat64",
            (a.set_float64)(c, [2u32, 99_999].as_ptr(), 2, [1.0, 2.0].as_ptr(), 2),
        );
        let mut i = [0];
        check(
            "fmi3GetInt32",
            (a.get_int32)(c, [99_999u32].as_ptr(), 1, i.as_mut_ptr(), 1),
        );
        check(
            "fmi3GetInt32",
            (a.get_int32)(c, [1u32].as_ptr(), 1, i.as_mut_ptr(), 1),
        );
        check(
            "fmi3DoStep",
            (a.do_step)(
                c,
                1e-3,
                1e-3,
                true,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
            ),
        );
        check("fmi3DoStep", f.step(1e-3, f64::NAN).0);
        check("fmi3DoStep", f.step(1e-3, -1e-3).0);
        check("fmi3DoStep", f.step(0.5, 1e-3).0);
        check(
            "fmi3GetFMUState",
            (a.get_fmu_state)(c, std::ptr::null_mut()),
        );
        check(
            "fmi3DeserializeFMUState",
            (a.deserialize_fmu_state)(c, std::ptr::null(), 10, &mut std::ptr::null_mut()),
        );
        check("fmi3DeserializeFMUState", {
            let mut b = before.clone();
            let n = b.len();
            b[n / 2] ^= 0x40;
            (a.deserialize_fmu_state)(c, b.as_ptr(), b.len(), &mut std::ptr::null_mut())
        });
        check(
            "fmi3GetDirectionalDerivative",
            (a.get_directional_derivative)(
                c,
                [13u32].as_ptr(),
                1,
                [1u32].as_ptr(),
                1,
                std::ptr::null(),
                1,
                v.as_mut_ptr(),
                1,
            ),
        );
        check(
            "fmi3GetDirectionalDerivative",
            (a.get_directional_derivative)(
                c,
                [vr3::J_ROTOR].as_ptr(),
                1,
                [1u32].as_ptr(),
                1,
                [1.0].as_ptr(),
                1,
                v.as_mut_ptr(),
                1,
            ),
        );
        check(
            "fmi3GetOutputDerivatives",
            (a.get_output_derivatives)(c, [13u32].as_ptr(), 1, [7].as_ptr(), v.as_mut_ptr(), 1),
        );
        // Float32 and the other types have no variables: a value reference is refused,
        // naming the type
        let mut fv = [0.0f32];
        assert_eq!(
            (a.get_float32)(c, [1u32].as_ptr(), 1, fv.as_mut_ptr(), 1),
            ERROR
        );
        assert!(f.rec.take().iter().any(|m| m.text.contains("Float32")));
        f.resume(saved);
        let mut u8v = [0u8];
        assert_eq!(
            (a.get_uint8)(c, [1u32].as_ptr(), 1, u8v.as_mut_ptr(), 1),
            ERROR
        );
        assert!(f.rec.take().iter().any(|m| m.text.contains("UInt8")));
        f.resume(saved);
        assert_eq!((a.activate_model_partition)(c, 1, 0.0), ERROR);
        assert!(f
            .rec
            .take()
            .iter()
            .any(|m| m.text.contains("fmi3ActivateModelPartition")));
        f.resume(saved);
    }
    assert_eq!(f.blob().unwrap(), before);
    assert_eq!(f.free_state(saved), OK);
    // still usable
    assert_eq!(f.step(1e-3, 1e-3).0, OK);
    f.assert_clean();
}

#[test]
fn model_exchange_nan_states_and_wrong_counts_are_refused() {
    let f = in_state(true, Run);
    let before = f.blob().unwrap();
    let saved = f.get_state().unwrap();
    // Each refused call makes the instance Terminated (FMI 3.0 section 2.3.1) with nothing
    // else changed, and names the function; a restore brings the run back.
    let refused = |name: &str, s: u32| {
        assert_eq!(s, ERROR, "{name}");
        let msgs = f.rec.take();
        assert!(
            msgs.iter().any(|m| m.text.contains(name)),
            "no message naming {name}: {msgs:?}"
        );
        assert!(
            f.blob().unwrap() == fmi3h::patch_state_code3(&before, fmi3h::TERMINATED_CODE),
            "{name} changed the instance beyond its state"
        );
        f.resume(saved);
    };
    let mut x = f.get_x().unwrap();
    x[3] = f64::NAN;
    refused("fmi3SetContinuousStates", f.set_x(&x));
    refused("fmi3SetContinuousStates", f.set_x(&x[..15]));
    let mut dx = vec![0.0; 15];
    // SAFETY: buffer of 15 with a count of 15: the FMU must refuse the count.
    refused("fmi3GetContinuousStateDerivatives", unsafe {
        (f.api.get_continuous_state_derivatives)(f.c, dx.as_mut_ptr(), 15)
    });
    // SAFETY: NULL with a nonzero count must be refused.
    refused("fmi3SetContinuousStates", unsafe {
        (f.api.set_continuous_states)(f.c, std::ptr::null(), 16)
    });
    refused("fmi3SetTime", f.set_time(f64::NAN));
    assert_eq!(f.blob().unwrap(), before);
    assert_eq!(f.free_state(saved), OK);
    let _ = DISCARD;
}

/// `fmi3CompletedIntegratorStep` on a live instance, its out-flags checked.
fn completed_step(f: &Fmu3) -> u32 {
    let (mut enter, mut term) = (true, true);
    // SAFETY: live instance, both out-pointers writable.
    let s = unsafe { (f.api.completed_integrator_step)(f.c, true, &mut enter, &mut term) };
    assert!(!enter && !term, "no event, no termination");
    s
}

/// FMI 3.0 `fmi3SetTime` (section 3.2.1): the time must not be below startTime, the time of
/// the second-last `fmi3CompletedIntegratorStep`, or the time of the last `fmi3EnterEventMode`;
/// an FMU state taken before an event carries the bounds of its own time.
#[test]
fn set_time_keeps_the_bounds_of_the_standard() {
    let f = new(Kind3::Me);
    assert_eq!(f.enter_init(0.0), OK);
    assert_eq!(f.set_f64(&[vr3::Q1, vr3::Q2], &RATED), OK);
    assert_eq!(f.exit_init(), OK);
    // A refused time makes the instance Terminated (section 2.3.1): each check restores the
    // state taken just before.
    let refused = |t: f64, why: &str| {
        let saved = f.get_state().unwrap();
        assert_eq!(f.set_time(t), ERROR, "{why}");
        assert!(
            f.rec.take().iter().any(|m| m.text.contains(why)),
            "no message naming {why}"
        );
        f.resume(saved);
        assert_eq!(f.free_state(saved), OK);
    };
    refused(-1.0, "startTime");
    // SAFETY: live instance.
    assert_eq!(unsafe { (f.api.enter_continuous_time_mode)(f.c) }, OK);
    for t in [1e-3, 2e-3] {
        assert_eq!(f.set_time(t), OK);
        assert_eq!(completed_step(&f), OK);
    }
    // Completed steps at 1 ms and 2 ms: an integrator may go back to 1 ms, not before it.
    assert_eq!(f.set_time(1.5e-3), OK);
    assert_eq!(f.set_time(1e-3), OK);
    refused(0.999e-3, "second-last fmi3CompletedIntegratorStep");
    assert_eq!(f.set_time(1.5e-3), OK);
    let before_event = f.blob().unwrap();
    // SAFETY: live instance.
    assert_eq!(unsafe { (f.api.enter_event_mode)(f.c) }, OK);
    refused(1.2e-3, "last fmi3EnterEventMode");
    assert_eq!(f.set_time(1.5e-3), OK);
    // The serialized state taken before the event restores the bounds of that moment.
    let s = f.deserialize(&before_event).unwrap();
    assert_eq!(f.set_state(s), OK);
    assert_eq!(f.free_state(s), OK);
    assert_eq!(f.set_time(1.2e-3), OK, "{:?}", f.rec.take());
    refused(0.5e-3, "second-last fmi3CompletedIntegratorStep");
    f.assert_clean();
}

/// A version-1 serialized state (written before the event and integrator-step times were
/// kept) is still read: the same blob without those 24 bytes, version 1, its length and
/// checksum fixed, restores the same outputs.
#[test]
fn a_version_1_serialized_state_is_read() {
    let f = in_state(false, Run);
    let v2 = f.blob().unwrap();
    let y = f.get_f64(&vr3::OUTPUTS).unwrap();
    assert_eq!(u32::from_le_bytes(v2[8..12].try_into().unwrap()), 2);
    let guid_len = u32::from_le_bytes(v2[12..16].try_into().unwrap()) as usize;
    let layer = 16 + guid_len + 8; // state byte
    let times = layer + 1 + 8 + 8 + 1 + 8 + 1; // after the last-step status byte
    let mut v1 = v2[..times].to_vec();
    v1.extend_from_slice(&v2[times + 24..]);
    v1[8..12].copy_from_slice(&1u32.to_le_bytes());
    let payload = (v1.len() - layer - 8) as u64;
    v1[layer - 8..layer].copy_from_slice(&payload.to_le_bytes());
    fmi3h::fix_checksum3(&mut v1);
    let g = in_state(false, Run);
    assert_eq!(g.step(1e-3, 0.05).0, OK);
    let s = g.deserialize(&v1).expect("a version-1 state is read");
    assert_eq!(g.set_state(s), OK);
    assert_eq!(g.free_state(s), OK);
    assert_eq!(g.get_f64(&vr3::OUTPUTS).unwrap(), y);
    assert_eq!(g.step(1e-3, 1e-3).0, OK, "{:?}", g.rec.take());
    // An unknown version is refused with a message naming the versions read.
    let mut v9 = v2.clone();
    v9[8..12].copy_from_slice(&9u32.to_le_bytes());
    fmi3h::fix_checksum3(&mut v9);
    assert_eq!(g.deserialize(&v9).map(|_| ()), Err(ERROR));
    assert!(g
        .rec
        .take()
        .iter()
        .any(|m| m.text.contains("format version 9") && m.text.contains("versions 1 and 2")));
}

/// A value outside its variable's min/max is `fmi3Discard` (FMI 3.0 section 2.2.3: "examples
/// for usage of fmi3Discard are handling of min/max violation"): nothing changes and the run
/// goes on. NaN stays an illegal argument (fmi3Error).
#[test]
fn a_value_beyond_its_bounds_is_discarded() {
    let f = in_state(false, Run);
    let before = f.blob().unwrap();
    assert_eq!(
        f.set_f64(&[vr3::Q1], &[2e12]),
        DISCARD,
        "Q1 above its max of 1e12 N.m"
    );
    assert!(f
        .rec
        .take()
        .iter()
        .any(|m| m.status == DISCARD && m.text.contains("above its maximum")));
    assert_eq!(f.set_f64(&[vr3::Q1, vr3::Q2], &[-2e12, 1.0]), DISCARD);
    assert_eq!(
        f.blob().unwrap(),
        before,
        "nothing changed, still in Step Mode"
    );
    // An illegal argument anywhere in the call is an error, even after a value out of bounds.
    let saved = f.get_state().unwrap();
    assert_eq!(f.set_f64(&[vr3::Q1, 9999], &[2e12, 1.0]), ERROR);
    f.resume(saved);
    assert_eq!(f.set_f64(&[vr3::Q1, vr3::Q2], &[2e12, f64::NAN]), ERROR);
    f.resume(saved);
    assert_eq!(f.free_state(saved), OK);
    assert_eq!(f.blob().unwrap(), before, "nothing changed");
    assert_eq!(f.step(1e-3, 1e-3).0, OK);
    f.assert_clean();
}

trait SetTime {
    fn set_time(&self, t: f64) -> u32;
}
impl SetTime for Fmu3 {
    fn set_time(&self, t: f64) -> u32 {
        // SAFETY: live instance.
        unsafe { (self.api.set_time)(self.c, t) }
    }
}

/// The regression inputs of the FMI 3.0 fuzz targets, replayed through the same decoders.
fn replay(target: &str, run: fn(&[u8])) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/regressions")
        .join(target);
    let mut n = 0;
    if let Ok(entries) = std::fs::read_dir(&dir) {
        for e in entries {
            let p = e.unwrap().path();
            if p.is_file() {
                run(&std::fs::read(&p).unwrap());
                n += 1;
            }
        }
    }
    eprintln!("{target}: {n} regression inputs replayed");
}

#[test]
fn fuzz_regressions_fmi3_calls() {
    replay("fmi3_calls", fmi3h::run_calls3);
    // and a few fixed sequences through the decoder (one per interface)
    for seed in [[0u8; 64], [1u8; 64], [2u8; 64]] {
        fmi3h::run_calls3(&seed);
    }
}

#[test]
fn fuzz_regressions_fmi3_state_blobs() {
    replay("fmi3_state_blobs", fmi3h::run_state_blobs3);
    for seed in [[0u8; 32], [1u8; 32], [2u8; 32], [5u8; 32]] {
        fmi3h::run_state_blobs3(&seed);
    }
}

/// Pseudo-random inputs (xorshift64, fixed seed) through both decoders: a short, deterministic
/// fuzz run inside `cargo test`.
#[test]
fn fmi3_decoders_survive_pseudo_random_inputs() {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s
    };
    for i in 0..300 {
        let len = 8 + (next() % 400) as usize;
        let data: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        if i % 2 == 0 {
            fmi3h::run_calls3(&data);
        } else {
            fmi3h::run_state_blobs3(&data);
        }
    }
}
