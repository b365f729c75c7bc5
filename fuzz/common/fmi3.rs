//! FMI 3.0 counterpart of `harness.rs`, shared by the FMI 3.0 fuzz targets
//! (`fuzz/fuzz_targets/fmi3_*.rs`), `tests/conformance_fmi3.rs` (which also replays their
//! regressions) and `benches/fmi3.rs` (each includes this file with `#[path]`):
//!
//! - [`Api3`]: the FMI 3.0 C API as a table of function pointers, either loaded with `dlopen`
//!   from a shared library (the binary inside `target/fmu/fmi3/Gearbox.fmu`) or linked: this
//!   file exports the FMI 3.0 functions of `Gearbox` into the binary that includes it (with
//!   `fmi_layer::export_fmi3!`, exactly as `src/lib.rs` does under `--features fmi3`), so a fuzz
//!   target is instrumented through the whole FMI 3.0 front without a second build of the crate;
//! - [`Recorder3`]: a `logMessage` callback that records every message and checks its arguments;
//! - [`Fmu3`]: one instance with helpers (initialize, step, get/set, FMU state blobs);
//! - [`run_calls3`] and [`run_state_blobs3`]: the byte decoders of the two fuzz targets; a crash
//!   input is replayed by `tests/conformance_fmi3.rs` through the very same decoder.
#![allow(dead_code, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

pub use fmi_layer::fmi3::abi::sys as sys3;
use sys3::{
    fmi3Binary, fmi3Boolean, fmi3Byte, fmi3Clock, fmi3DependencyKind, fmi3FMUState, fmi3Float32,
    fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Int16, fmi3Int32, fmi3Int64, fmi3Int8,
    fmi3IntervalQualifier, fmi3Status, fmi3String, fmi3UInt16, fmi3UInt32, fmi3UInt64, fmi3UInt8,
    fmi3ValueReference,
};

// The FMI 3.0 functions of Gearbox, linked into the including binary (`Api3::linked`).
fmi_layer::export_fmi3!(gearbox::fmu::GearboxFmu);

pub const OK: fmi3Status = sys3::fmi3Status_fmi3OK;
pub const WARNING: fmi3Status = sys3::fmi3Status_fmi3Warning;
pub const DISCARD: fmi3Status = sys3::fmi3Status_fmi3Discard;
pub const ERROR: fmi3Status = sys3::fmi3Status_fmi3Error;
pub const FATAL: fmi3Status = sys3::fmi3Status_fmi3Fatal;

/// Value references of `Gearbox.fmu` (src/fmu/table.rs; the FMI 3.0 archive uses the same).
pub mod vr3 {
    pub const Q1: u32 = 1;
    pub const Q2: u32 = 2;
    pub const OUTPUTS: [u32; 7] = [10, 11, 12, 13, 14, 15, 16];
    pub const MODEL: u32 = 100;
    pub const SOLVER: u32 = 101;
    pub const BETA: u32 = 102;
    pub const J_ROTOR: u32 = 130;
    pub const PRELOAD: u32 = 151;
    /// x[1]: the first continuous state; x[k] is `X1 + k - 1`.
    pub const X1: u32 = 300;
    /// der(x[1]); der(x[k]) is `DX1 + k - 1`.
    pub const DX1: u32 = 320;
    /// Number of continuous states (fixed, sized for the full chain).
    pub const NX: usize = 16;
}

/// Rated load: Q1 = 768.7 kN·m, Q2 = 7957.7 N·m.
pub const RATED: [f64; 2] = [768.7e3, 7957.7];

macro_rules! api3 {
    ($( $field:ident = $sym:ident ( $($arg:ident : $t:ty),* ) -> $ret:ty; )*) => {
        mod linked3 {
            use super::*;
            extern "C" {
                $( pub fn $sym($($arg: $t),*) -> $ret; )*
            }
        }

        /// The FMI 3.0 API of one binary.
        #[derive(Clone, Copy)]
        pub struct Api3 {
            $( pub $field: unsafe extern "C" fn($($t),*) -> $ret, )*
        }

        impl Api3 {
            /// The functions exported into this binary by `export_fmi3!` above.
            pub fn linked() -> Api3 {
                Api3 { $( $field: linked3::$sym, )* }
            }

            /// Every FMI 3.0 function of the shared library at `path`, opened with its own
            /// `dlopen` handle (never closed: the functions stay valid for the process). A
            /// missing symbol is an error naming it.
            pub unsafe fn load(path: &str) -> Result<Api3, String> {
                let cpath = CString::new(path).map_err(|e| e.to_string())?;
                let h = dlopen3(cpath.as_ptr(), RTLD_NOW | RTLD_LOCAL);
                if h.is_null() {
                    return Err(format!("dlopen({path}) failed"));
                }
                $(
                    let p = dlsym3(h, concat!(stringify!($sym), "\0").as_ptr().cast());
                    if p.is_null() {
                        return Err(format!("{path}: missing symbol {}", stringify!($sym)));
                    }
                    let $field: unsafe extern "C" fn($($t),*) -> $ret = std::mem::transmute(p);
                )*
                Ok(Api3 { $( $field, )* })
            }
        }

        /// The C names of every function in [`Api3`].
        pub const API3_SYMBOLS: &[&str] = &[$( stringify!($sym), )*];
    };
}

const RTLD_NOW: i32 = 2;
const RTLD_LOCAL: i32 = 0;
extern "C" {
    #[link_name = "dlopen"]
    fn dlopen3(filename: *const c_char, flag: i32) -> *mut c_void;
    #[link_name = "dlsym"]
    fn dlsym3(handle: *mut c_void, symbol: *const c_char) -> *mut c_void;
}

type Log3 = sys3::fmi3LogMessageCallback;
type Inst = fmi3Instance;
type Vr = *const fmi3ValueReference;

api3! {
    get_version = fmi3GetVersion() -> *const c_char;
    set_debug_logging = fmi3SetDebugLogging(c: Inst, on: fmi3Boolean, n: usize, cat: *const fmi3String) -> fmi3Status;
    instantiate_me = fmi3InstantiateModelExchange(name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
        on: fmi3Boolean, env: fmi3InstanceEnvironment, log: Log3) -> Inst;
    instantiate_cs = fmi3InstantiateCoSimulation(name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
        on: fmi3Boolean, event: fmi3Boolean, early: fmi3Boolean, req: Vr, nreq: usize, env: fmi3InstanceEnvironment,
        log: Log3, update: sys3::fmi3IntermediateUpdateCallback) -> Inst;
    instantiate_se = fmi3InstantiateScheduledExecution(name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
        on: fmi3Boolean, env: fmi3InstanceEnvironment, log: Log3, clock: sys3::fmi3ClockUpdateCallback,
        lock: sys3::fmi3LockPreemptionCallback, unlock: sys3::fmi3UnlockPreemptionCallback) -> Inst;
    free_instance = fmi3FreeInstance(c: Inst) -> ();
    enter_initialization_mode = fmi3EnterInitializationMode(c: Inst, td: fmi3Boolean, tol: fmi3Float64, t0: fmi3Float64,
        sd: fmi3Boolean, t1: fmi3Float64) -> fmi3Status;
    exit_initialization_mode = fmi3ExitInitializationMode(c: Inst) -> fmi3Status;
    enter_event_mode = fmi3EnterEventMode(c: Inst) -> fmi3Status;
    terminate = fmi3Terminate(c: Inst) -> fmi3Status;
    reset = fmi3Reset(c: Inst) -> fmi3Status;
    get_float32 = fmi3GetFloat32(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Float32, nv: usize) -> fmi3Status;
    set_float32 = fmi3SetFloat32(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Float32, nv: usize) -> fmi3Status;
    get_float64 = fmi3GetFloat64(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Float64, nv: usize) -> fmi3Status;
    set_float64 = fmi3SetFloat64(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Float64, nv: usize) -> fmi3Status;
    get_int8 = fmi3GetInt8(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Int8, nv: usize) -> fmi3Status;
    set_int8 = fmi3SetInt8(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Int8, nv: usize) -> fmi3Status;
    get_uint8 = fmi3GetUInt8(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3UInt8, nv: usize) -> fmi3Status;
    set_uint8 = fmi3SetUInt8(c: Inst, vr: Vr, nvr: usize, v: *const fmi3UInt8, nv: usize) -> fmi3Status;
    get_int16 = fmi3GetInt16(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Int16, nv: usize) -> fmi3Status;
    set_int16 = fmi3SetInt16(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Int16, nv: usize) -> fmi3Status;
    get_uint16 = fmi3GetUInt16(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3UInt16, nv: usize) -> fmi3Status;
    set_uint16 = fmi3SetUInt16(c: Inst, vr: Vr, nvr: usize, v: *const fmi3UInt16, nv: usize) -> fmi3Status;
    get_int32 = fmi3GetInt32(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Int32, nv: usize) -> fmi3Status;
    set_int32 = fmi3SetInt32(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Int32, nv: usize) -> fmi3Status;
    get_uint32 = fmi3GetUInt32(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3UInt32, nv: usize) -> fmi3Status;
    set_uint32 = fmi3SetUInt32(c: Inst, vr: Vr, nvr: usize, v: *const fmi3UInt32, nv: usize) -> fmi3Status;
    get_int64 = fmi3GetInt64(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Int64, nv: usize) -> fmi3Status;
    set_int64 = fmi3SetInt64(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Int64, nv: usize) -> fmi3Status;
    get_uint64 = fmi3GetUInt64(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3UInt64, nv: usize) -> fmi3Status;
    set_uint64 = fmi3SetUInt64(c: Inst, vr: Vr, nvr: usize, v: *const fmi3UInt64, nv: usize) -> fmi3Status;
    get_boolean = fmi3GetBoolean(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Boolean, nv: usize) -> fmi3Status;
    set_boolean = fmi3SetBoolean(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Boolean, nv: usize) -> fmi3Status;
    get_string = fmi3GetString(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3String, nv: usize) -> fmi3Status;
    set_string = fmi3SetString(c: Inst, vr: Vr, nvr: usize, v: *const fmi3String, nv: usize) -> fmi3Status;
    get_binary = fmi3GetBinary(c: Inst, vr: Vr, nvr: usize, sizes: *mut usize, v: *mut fmi3Binary, nv: usize) -> fmi3Status;
    set_binary = fmi3SetBinary(c: Inst, vr: Vr, nvr: usize, sizes: *const usize, v: *const fmi3Binary, nv: usize) -> fmi3Status;
    get_clock = fmi3GetClock(c: Inst, vr: Vr, nvr: usize, v: *mut fmi3Clock) -> fmi3Status;
    set_clock = fmi3SetClock(c: Inst, vr: Vr, nvr: usize, v: *const fmi3Clock) -> fmi3Status;
    get_number_of_variable_dependencies = fmi3GetNumberOfVariableDependencies(c: Inst, vr: fmi3ValueReference, n: *mut usize) -> fmi3Status;
    get_variable_dependencies = fmi3GetVariableDependencies(c: Inst, vr: fmi3ValueReference, ed: *mut usize,
        ind: *mut fmi3ValueReference, ei: *mut usize, k: *mut fmi3DependencyKind, n: usize) -> fmi3Status;
    get_fmu_state = fmi3GetFMUState(c: Inst, s: *mut fmi3FMUState) -> fmi3Status;
    set_fmu_state = fmi3SetFMUState(c: Inst, s: fmi3FMUState) -> fmi3Status;
    free_fmu_state = fmi3FreeFMUState(c: Inst, s: *mut fmi3FMUState) -> fmi3Status;
    serialized_fmu_state_size = fmi3SerializedFMUStateSize(c: Inst, s: fmi3FMUState, size: *mut usize) -> fmi3Status;
    serialize_fmu_state = fmi3SerializeFMUState(c: Inst, s: fmi3FMUState, b: *mut fmi3Byte, size: usize) -> fmi3Status;
    deserialize_fmu_state = fmi3DeserializeFMUState(c: Inst, b: *const fmi3Byte, size: usize, s: *mut fmi3FMUState) -> fmi3Status;
    get_directional_derivative = fmi3GetDirectionalDerivative(c: Inst, u: Vr, nu: usize, k: Vr, nk: usize,
        seed: *const fmi3Float64, ns: usize, sens: *mut fmi3Float64, nsens: usize) -> fmi3Status;
    get_adjoint_derivative = fmi3GetAdjointDerivative(c: Inst, u: Vr, nu: usize, k: Vr, nk: usize,
        seed: *const fmi3Float64, ns: usize, sens: *mut fmi3Float64, nsens: usize) -> fmi3Status;
    enter_configuration_mode = fmi3EnterConfigurationMode(c: Inst) -> fmi3Status;
    exit_configuration_mode = fmi3ExitConfigurationMode(c: Inst) -> fmi3Status;
    get_interval_decimal = fmi3GetIntervalDecimal(c: Inst, vr: Vr, nvr: usize, i: *mut fmi3Float64, q: *mut fmi3IntervalQualifier) -> fmi3Status;
    get_interval_fraction = fmi3GetIntervalFraction(c: Inst, vr: Vr, nvr: usize, ct: *mut fmi3UInt64, r: *mut fmi3UInt64,
        q: *mut fmi3IntervalQualifier) -> fmi3Status;
    get_shift_decimal = fmi3GetShiftDecimal(c: Inst, vr: Vr, nvr: usize, s: *mut fmi3Float64) -> fmi3Status;
    get_shift_fraction = fmi3GetShiftFraction(c: Inst, vr: Vr, nvr: usize, ct: *mut fmi3UInt64, r: *mut fmi3UInt64) -> fmi3Status;
    set_interval_decimal = fmi3SetIntervalDecimal(c: Inst, vr: Vr, nvr: usize, i: *const fmi3Float64) -> fmi3Status;
    set_interval_fraction = fmi3SetIntervalFraction(c: Inst, vr: Vr, nvr: usize, ct: *const fmi3UInt64, r: *const fmi3UInt64) -> fmi3Status;
    set_shift_decimal = fmi3SetShiftDecimal(c: Inst, vr: Vr, nvr: usize, s: *const fmi3Float64) -> fmi3Status;
    set_shift_fraction = fmi3SetShiftFraction(c: Inst, vr: Vr, nvr: usize, ct: *const fmi3UInt64, r: *const fmi3UInt64) -> fmi3Status;
    evaluate_discrete_states = fmi3EvaluateDiscreteStates(c: Inst) -> fmi3Status;
    update_discrete_states = fmi3UpdateDiscreteStates(c: Inst, a: *mut fmi3Boolean, b: *mut fmi3Boolean, d: *mut fmi3Boolean,
        e: *mut fmi3Boolean, g: *mut fmi3Boolean, t: *mut fmi3Float64) -> fmi3Status;
    enter_continuous_time_mode = fmi3EnterContinuousTimeMode(c: Inst) -> fmi3Status;
    completed_integrator_step = fmi3CompletedIntegratorStep(c: Inst, p: fmi3Boolean, e: *mut fmi3Boolean, t: *mut fmi3Boolean) -> fmi3Status;
    set_time = fmi3SetTime(c: Inst, t: fmi3Float64) -> fmi3Status;
    set_continuous_states = fmi3SetContinuousStates(c: Inst, x: *const fmi3Float64, n: usize) -> fmi3Status;
    get_continuous_state_derivatives = fmi3GetContinuousStateDerivatives(c: Inst, x: *mut fmi3Float64, n: usize) -> fmi3Status;
    get_event_indicators = fmi3GetEventIndicators(c: Inst, x: *mut fmi3Float64, n: usize) -> fmi3Status;
    get_continuous_states = fmi3GetContinuousStates(c: Inst, x: *mut fmi3Float64, n: usize) -> fmi3Status;
    get_nominals_of_continuous_states = fmi3GetNominalsOfContinuousStates(c: Inst, x: *mut fmi3Float64, n: usize) -> fmi3Status;
    get_number_of_event_indicators = fmi3GetNumberOfEventIndicators(c: Inst, n: *mut usize) -> fmi3Status;
    get_number_of_continuous_states = fmi3GetNumberOfContinuousStates(c: Inst, n: *mut usize) -> fmi3Status;
    enter_step_mode = fmi3EnterStepMode(c: Inst) -> fmi3Status;
    get_output_derivatives = fmi3GetOutputDerivatives(c: Inst, vr: Vr, nvr: usize, o: *const fmi3Int32, v: *mut fmi3Float64,
        nv: usize) -> fmi3Status;
    do_step = fmi3DoStep(c: Inst, t: fmi3Float64, h: fmi3Float64, p: fmi3Boolean, e: *mut fmi3Boolean, term: *mut fmi3Boolean,
        early: *mut fmi3Boolean, last: *mut fmi3Float64) -> fmi3Status;
    activate_model_partition = fmi3ActivateModelPartition(c: Inst, clock: fmi3ValueReference, t: fmi3Float64) -> fmi3Status;
}

/// The instantiation token of the linked model (what `modelDescription.xml` carries).
pub fn token3() -> CString {
    CString::new(fmi_layer::guid::<gearbox::fmu::GearboxFmu>()).unwrap()
}

// ---- the recording logger ----------------------------------------------------------------

/// One logged message.
#[derive(Debug, Clone)]
pub struct Message3 {
    pub status: fmi3Status,
    pub category: String,
    pub text: String,
}

/// The `instanceEnvironment` of an instance: the logger records into it and checks every
/// argument. Keep it boxed (its address is the environment) and alive until the instance is freed.
pub struct Recorder3 {
    pub messages: Mutex<Vec<Message3>>,
    /// Contract violations seen by the logger (NULL category or message, bad status).
    pub violations: Mutex<Vec<String>>,
}

impl Recorder3 {
    pub fn new() -> Box<Recorder3> {
        Box::new(Recorder3 {
            messages: Mutex::new(Vec::new()),
            violations: Mutex::new(Vec::new()),
        })
    }
    pub fn env(&self) -> *mut c_void {
        (self as *const Recorder3).cast_mut().cast()
    }
    pub fn take(&self) -> Vec<Message3> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
    pub fn violations(&self) -> Vec<String> {
        self.violations.lock().unwrap().clone()
    }
}

/// The `logMessage` callback: records into the [`Recorder3`] the environment points to.
///
/// # Safety
/// `env` is the address of a live [`Recorder3`] (every instance here is created with one).
pub unsafe extern "C" fn record3(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: contract of this function.
    let rec = unsafe { &*(env as *const Recorder3) };
    let text = |p: fmi3String, what: &str| -> String {
        if p.is_null() {
            rec.violations
                .lock()
                .unwrap()
                .push(format!("logMessage with NULL {what}"));
            return String::new();
        }
        // SAFETY: non-NULL strings from the FMU are NUL-terminated.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    };
    let (category, text) = (text(category, "category"), text(message, "message"));
    if status > FATAL {
        rec.violations
            .lock()
            .unwrap()
            .push(format!("logMessage with status {status}"));
    }
    rec.messages.lock().unwrap().push(Message3 {
        status,
        category,
        text,
    });
}

// ---- one instance ---------------------------------------------------------------------------

/// Which FMI 3.0 interface an [`Fmu3`] was instantiated for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind3 {
    /// `fmi3InstantiateCoSimulation(eventModeUsed = false)`.
    Cs,
    /// `fmi3InstantiateCoSimulation(eventModeUsed = true)`.
    CsEvents,
    /// `fmi3InstantiateModelExchange`.
    Me,
}

/// Most RK4 sub-steps a fuzzed step takes ([`Fmu3::bound_step`]): an accepted step of 10⁴
/// sub-steps runs the same code as a short one at the cost of a hundred inputs. A step
/// beyond the sub-step limit is passed on as it is (refused before any work).
pub const RK4_SUBSTEP_BUDGET3: usize = 1000;

/// One FMI 3.0 instance with its logger; freed on drop.
pub struct Fmu3 {
    pub api: Api3,
    pub c: fmi3Instance,
    pub kind: Kind3,
    pub rec: Box<Recorder3>,
}

impl Fmu3 {
    /// An instance of the linked model.
    pub fn linked(kind: Kind3, logging_on: bool) -> Fmu3 {
        Fmu3::new(Api3::linked(), &token3(), kind, logging_on).expect("instantiate")
    }

    /// An instance from `api` with the instantiation token `token`; `Err` with the logged
    /// messages when instantiation returns NULL.
    pub fn new(api: Api3, token: &CStr, kind: Kind3, logging_on: bool) -> Result<Fmu3, String> {
        let rec = Recorder3::new();
        let name = c"fmi3-test";
        // SAFETY: valid strings; the recorder outlives the instance (owned by Fmu3).
        let c = unsafe {
            match kind {
                Kind3::Me => (api.instantiate_me)(
                    name.as_ptr(),
                    token.as_ptr(),
                    std::ptr::null(),
                    false,
                    logging_on,
                    rec.env(),
                    Some(record3),
                ),
                Kind3::Cs | Kind3::CsEvents => (api.instantiate_cs)(
                    name.as_ptr(),
                    token.as_ptr(),
                    std::ptr::null(),
                    false,
                    logging_on,
                    kind == Kind3::CsEvents,
                    false,
                    std::ptr::null(),
                    0,
                    rec.env(),
                    Some(record3),
                    None,
                ),
            }
        };
        if c.is_null() {
            return Err(format!("instantiation returned NULL: {:?}", rec.take()));
        }
        Ok(Fmu3 { api, c, kind, rec })
    }

    pub fn enter_init(&self, t0: f64) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { (self.api.enter_initialization_mode)(self.c, false, 0.0, t0, false, 0.0) }
    }
    pub fn exit_init(&self) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    /// Initialize at t = 0 with `u` = (Q1, Q2): CS ends in Step Mode, CS with events and ME in
    /// Event Mode.
    pub fn init(&self, u: [f64; 2]) {
        assert_eq!(self.enter_init(0.0), OK);
        assert_eq!(self.set_f64(&[vr3::Q1, vr3::Q2], &u), OK);
        assert_eq!(self.exit_init(), OK);
    }
    pub fn set_f64(&self, vrs: &[u32], v: &[f64]) -> fmi3Status {
        // SAFETY: slices valid for their lengths.
        unsafe { (self.api.set_float64)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    pub fn set_i32(&self, vrs: &[u32], v: &[i32]) -> fmi3Status {
        // SAFETY: slices valid for their lengths.
        unsafe { (self.api.set_int32)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    pub fn set_bool(&self, vrs: &[u32], v: &[bool]) -> fmi3Status {
        // SAFETY: slices valid for their lengths.
        unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    pub fn get_f64(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi3Status> {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: slices valid for their lengths.
        let s = unsafe {
            (self.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
        };
        if s == OK {
            Ok(v)
        } else {
            Err(s)
        }
    }
    /// `fmi3DoStep(t, h)`: the status and the four output arguments (eventHandlingNeeded,
    /// terminateSimulation, earlyReturn, lastSuccessfulTime).
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, [bool; 3], f64) {
        let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: out-pointers to locals.
        let s = unsafe {
            (self.api.do_step)(self.c, t, h, true, &mut e, &mut term, &mut early, &mut last)
        };
        (s, [e, term, early], last)
    }
    pub fn set_x(&self, x: &[f64]) -> fmi3Status {
        // SAFETY: slice valid for its length.
        unsafe { (self.api.set_continuous_states)(self.c, x.as_ptr(), x.len()) }
    }
    pub fn get_x(&self) -> Result<Vec<f64>, fmi3Status> {
        let mut x = vec![0.0; vr3::NX];
        // SAFETY: slice valid for its length.
        let s = unsafe { (self.api.get_continuous_states)(self.c, x.as_mut_ptr(), x.len()) };
        if s == OK {
            Ok(x)
        } else {
            Err(s)
        }
    }
    pub fn get_dx(&self) -> Result<Vec<f64>, fmi3Status> {
        let mut x = vec![0.0; vr3::NX];
        // SAFETY: slice valid for its length.
        let s =
            unsafe { (self.api.get_continuous_state_derivatives)(self.c, x.as_mut_ptr(), x.len()) };
        if s == OK {
            Ok(x)
        } else {
            Err(s)
        }
    }
    pub fn get_state(&self) -> Result<fmi3FMUState, fmi3Status> {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: out-pointer to a local.
        let st = unsafe { (self.api.get_fmu_state)(self.c, &mut s) };
        if st == OK {
            Ok(s)
        } else {
            Err(st)
        }
    }
    /// After an fmi3Error the instance is Terminated (FMI 3.0 section 2.3.1): it refuses
    /// fmi3ExitInitializationMode as an illegal call sequence there, and restoring `saved`, an
    /// FMU state taken before the error, brings the run back.
    pub fn resume(&self, saved: fmi3FMUState) {
        assert_eq!(self.exit_init(), ERROR);
        let msgs = self.rec.take();
        let last = msgs.last().map(|m| m.text.as_str()).unwrap_or("");
        assert!(last.contains("called in state Terminated"), "{last}");
        assert_eq!(self.set_state(saved), OK);
    }
    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        // SAFETY: a state of this instance.
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    pub fn free_state(&self, mut s: fmi3FMUState) -> fmi3Status {
        // SAFETY: a state of this instance, freed once.
        unsafe { (self.api.free_fmu_state)(self.c, &mut s) }
    }
    pub fn serialize(&self, s: fmi3FMUState) -> Result<Vec<u8>, fmi3Status> {
        let mut n = 0usize;
        // SAFETY: out-pointer to a local; buffer of the size asked for.
        unsafe {
            let st = (self.api.serialized_fmu_state_size)(self.c, s, &mut n);
            if st != OK {
                return Err(st);
            }
            let mut b = vec![0u8; n];
            let st = (self.api.serialize_fmu_state)(self.c, s, b.as_mut_ptr(), n);
            if st != OK {
                return Err(st);
            }
            Ok(b)
        }
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi3FMUState, fmi3Status> {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: buffer valid for its length; out-pointer to a local.
        let st = unsafe {
            (self.api.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        };
        if st == OK {
            Ok(s)
        } else {
            Err(st)
        }
    }
    /// The serialized FMU state of the instance now (the whole of what it is).
    pub fn blob(&self) -> Option<Vec<u8>> {
        let s = self.get_state().ok()?;
        let b = self.serialize(s).ok();
        assert_eq!(self.free_state(s), OK);
        b
    }
    /// Whether this instance runs in the model linked into this binary ([`Api3::linked`]),
    /// not in a shared library loaded with `dlopen`.
    pub fn is_linked(&self) -> bool {
        self.api.get_version as usize == Api3::linked().get_version as usize
    }

    /// What the instance is now: exactly the bytes [`Fmu3::blob`] returns (the serialized
    /// FMU state), made without going through the C API when the model is linked (no FMU
    /// state registered, sized, serialized twice and freed, nothing logged). Through a loaded
    /// library (whose instance layout this binary does not know) it is [`Fmu3::blob`].
    pub fn fingerprint(&self) -> Option<Vec<u8>> {
        match self.instance() {
            Some(inst) => Some(fmi_layer::instance::serialize_snapshot(
                inst.guid(),
                &inst.snapshot(),
            )),
            None => self.blob(),
        }
    }

    /// The instance behind `c` when the model is linked into this binary; `None` through a
    /// loaded library. Only for reading between FMI calls.
    fn instance(&self) -> Option<&fmi_layer::instance::Instance<gearbox::fmu::GearboxFmu>> {
        // SAFETY: with the linked API, `c` is the `Box<Instance<GearboxFmu>>` that
        // `fmi_layer::fmi3::abi::instantiate` leaked (this binary's own types), alive until
        // `self` drops; the reference lives no longer than `&self`, and no FMI call on the
        // instance runs meanwhile (single-threaded, read between calls).
        self.is_linked().then(|| unsafe {
            &*(self.c as *const fmi_layer::instance::Instance<gearbox::fmu::GearboxFmu>)
        })
    }

    /// `h`, or a shorter step where `h` would take RK4 more than [`RK4_SUBSTEP_BUDGET3`]
    /// sub-steps and be accepted (as `harness::Fmu::bound_step`). Any other step, and every
    /// step through a loaded library, is `h` itself.
    pub fn bound_step(&self, h: f64) -> f64 {
        self.instance()
            .and_then(|i| i.model().drivetrain())
            .map_or(h, |sim| sim.step_within_rk4_budget(h, RK4_SUBSTEP_BUDGET3))
    }

    /// No logger contract violation and no caught panic so far.
    pub fn assert_clean(&self) {
        let v = self.rec.violations();
        assert!(v.is_empty(), "logger contract violations: {v:?}");
        let panics: Vec<_> = self
            .rec
            .messages
            .lock()
            .unwrap()
            .iter()
            .filter(|m| m.text.contains("panic"))
            .cloned()
            .collect();
        assert!(panics.is_empty(), "caught panics: {panics:?}");
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: `c` came from this API's instantiate and is freed once.
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// Recompute the trailing FNV-1a 64 checksum of a serialized FMU state (the blob format of
/// `fmi_layer::instance`: the checksum covers every byte before it).
pub fn fix_checksum3(b: &mut [u8]) {
    if b.len() < 8 {
        return;
    }
    let end = b.len() - 8;
    let sum = fmi_layer::guid::fnv1a_64(&b[..end]);
    b[end..].copy_from_slice(&sum.to_le_bytes());
}

/// The state byte of Terminated, the state an fmi3Error enters, in a serialized FMU state
/// (`fmi_layer::state::FmiState` order).
pub const TERMINATED_CODE: u8 = 7;

/// A serialized FMU state with its state-machine byte replaced by `code` and the checksum
/// recomputed (as `patch_state_code` of `harness.rs`, for the FMI 3.0 blobs of the same layout).
pub fn patch_state_code3(blob: &[u8], code: u8) -> Vec<u8> {
    let guid_len = u32::from_le_bytes(blob[12..16].try_into().unwrap()) as usize;
    let mut b = blob.to_vec();
    b[16 + guid_len + 8] = code;
    fix_checksum3(&mut b);
    b
}

// ---- fuzz input decoding -------------------------------------------------------------------

/// `n` strings for `fmi3SetString`, each `None` (a NULL element), a short path, bytes that are
/// not UTF-8, or a string one byte longer than the layer's limit (as `fuzz_strings` in
/// `harness.rs`).
pub fn fuzz_strings3(b: &mut Bytes3, n: usize) -> Vec<Option<CString>> {
    (0..n)
        .map(|_| match b.u8() % 5 {
            0 => None,
            1 => Some(c"DISCON.IN".to_owned()),
            2 => CString::new(vec![b'a', 0xc3, 0x28, b.u8().max(1)]).ok(),
            3 => CString::new(vec![b'x'; fmi_layer::table::STRING_MAX_BYTES + 1]).ok(),
            _ => CString::new(
                (0..usize::from(b.u8() % 16))
                    .map(|_| b.u8().max(1))
                    .collect::<Vec<u8>>(),
            )
            .ok(),
        })
        .collect()
}

/// A cursor over fuzz bytes; reads past the end give zeros.
pub struct Bytes3<'a> {
    data: &'a [u8],
    at: usize,
}

/// Reals an importer might pass by mistake, picked by a byte.
const SPECIAL3: [f64; 20] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e-3,
    1e-6,
    1e3,
    1e9,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    768.7e3,
    7957.7,
    -7957.7,
    1e-4,
];

impl<'a> Bytes3<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes3 { data, at: 0 }
    }
    pub fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }
    pub fn rest(&mut self) -> &'a [u8] {
        let r = self.data.get(self.at..).unwrap_or(&[]);
        self.at = self.data.len();
        r
    }
    /// A real: a special value, a scaled one, or raw bits.
    pub fn f64(&mut self) -> f64 {
        let sel = self.u8();
        match sel {
            0..=127 => SPECIAL3[usize::from(sel) % SPECIAL3.len()],
            128..=223 => {
                let base = SPECIAL3[usize::from(self.u8()) % SPECIAL3.len()];
                base * (f64::from(self.u8() as i8) / 16.0)
            }
            _ => f64::from_bits(self.u64()),
        }
    }
    /// A step size: mostly sensible, sometimes not.
    pub fn step_size(&mut self) -> f64 {
        match self.u8() % 8 {
            0..=3 => [1e-3, 1e-4, 2e-3, 0.01][usize::from(self.u8()) % 4],
            4 => 1e-3 * f64::from(self.u8().max(1)),
            _ => self.f64(),
        }
    }
    /// A value reference: mostly of the table (inputs, outputs, parameters, states,
    /// derivatives), sometimes arbitrary.
    pub fn vr(&mut self) -> u32 {
        const ALL: [u32; 20] = [
            1, 2, 10, 13, 14, 16, 100, 101, 102, 130, 151, 203, 217, 300, 307, 308, 315, 320, 328,
            335,
        ];
        match self.u8() % 8 {
            0..=5 => ALL[usize::from(self.u8()) % ALL.len()],
            6 => u32::from(self.u8()) + if self.bool() { 256 } else { 0 },
            _ => self.u32(),
        }
    }
    /// Up to 4 value references, and a count that usually (not always) matches.
    pub fn vrs(&mut self) -> Vec<u32> {
        let n = usize::from(self.u8() % 5);
        (0..n).map(|_| self.vr()).collect()
    }
    pub fn i32(&mut self) -> i32 {
        match self.u8() % 4 {
            0 => i32::from(self.u8() % 4),
            1 => [1, 2, 23, 43, 99, 111, 0, -1][usize::from(self.u8()) % 8],
            2 => [i32::MAX, i32::MIN, 1_000_000, 100_000][usize::from(self.u8()) % 4],
            _ => self.u32() as i32,
        }
    }
    /// A length for a buffer of `n` elements: usually `n`, sometimes one off or 0.
    pub fn len_for(&mut self, n: usize) -> usize {
        match self.u8() % 8 {
            0 => 0,
            1 => n + 1,
            2 => n.saturating_sub(1),
            _ => n,
        }
    }
}

/// The status is one of the five an FMI 3.0 function returns, and not fmi3Fatal (instances
/// are independent, nothing here is fatal).
pub fn valid_status3(s: fmi3Status, what: &str) {
    assert!(s <= FATAL, "{what} returned status {s}");
    assert_ne!(s, FATAL, "{what} returned fmi3Fatal");
}

fn check_outputs3(f: &Fmu3, what: &str) {
    if let Ok(y) = f.get_f64(&vr3::OUTPUTS) {
        assert!(
            y.iter().all(|v| v.is_finite()),
            "{what}: fmi3GetFloat64 returned OK with non-finite outputs {y:?}"
        );
    }
}

/// Fuzz target `fmi3_calls`: decode `data` into up to 64 FMI 3.0 calls with arbitrary
/// arguments on one instance (CS, CS with Event Mode or ME, chosen by the first byte).
/// Checks: no crash, no caught panic, no logger contract violation, a status from the
/// standard's five and never fmi3Fatal, every rejected call leaves the instance unchanged (its
/// serialized FMU state is byte-identical), outputs are finite after every accepted step or
/// state update, the out-flags of fmi3DoStep are all false.
pub fn run_calls3(data: &[u8]) {
    let mut b = Bytes3::new(data);
    let kind = [Kind3::Cs, Kind3::CsEvents, Kind3::Me][usize::from(b.u8() % 3)];
    let f = Fmu3::linked(kind, b.bool());
    let (api, c) = (f.api, f.c);
    let mut states: Vec<fmi3FMUState> = Vec::new();
    let mut t = 0.0f64;
    let mut ops = 0;
    // The fingerprint after each call is the one before the next.
    let mut now = f.fingerprint();
    while !b.done() && ops < 64 {
        ops += 1;
        let before = now;
        let op = b.u8() % 36;
        let mut mutating = true;
        // SAFETY: every pointer below is valid for the length passed with it (or NULL with a
        // length the FMU must then refuse, which is what is being tested).
        let (name, s) = unsafe {
            match op {
                0 => ("fmi3EnterInitializationMode", {
                    let t0 = if b.bool() { 0.0 } else { b.f64() };
                    let r = (api.enter_initialization_mode)(
                        c,
                        b.bool(),
                        b.f64(),
                        t0,
                        b.bool(),
                        b.f64(),
                    );
                    if r == OK {
                        t = t0;
                    }
                    r
                }),
                1 => (
                    "fmi3ExitInitializationMode",
                    (api.exit_initialization_mode)(c),
                ),
                2 => ("fmi3EnterEventMode", (api.enter_event_mode)(c)),
                3 => ("fmi3Terminate", (api.terminate)(c)),
                4 => ("fmi3Reset", {
                    let r = (api.reset)(c);
                    t = 0.0;
                    r
                }),
                5 | 6 => ("fmi3SetFloat64", {
                    let vrs = b.vrs();
                    let vals: Vec<f64> = vrs.iter().map(|_| b.f64()).collect();
                    // nValues of 0, one short, or right (never more than the buffer holds)
                    let n = b.len_for(vals.len()).min(vals.len());
                    (api.set_float64)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), n)
                }),
                7 => ("fmi3SetInt32", {
                    let vrs = b.vrs();
                    let vals: Vec<i32> = vrs.iter().map(|_| b.i32()).collect();
                    (api.set_int32)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len())
                }),
                8 => ("fmi3SetBoolean", {
                    let vrs = b.vrs();
                    let vals: Vec<bool> = vrs.iter().map(|_| b.bool()).collect();
                    (api.set_boolean)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len())
                }),
                9 => {
                    mutating = false;
                    ("fmi3GetFloat64", {
                        let vrs = b.vrs();
                        let mut v = vec![0.0; vrs.len()];
                        (api.get_float64)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
                    })
                }
                10 => {
                    mutating = false;
                    ("fmi3GetInt32", {
                        let vrs = b.vrs();
                        let mut v = vec![0; vrs.len()];
                        (api.get_int32)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
                    })
                }
                11 => {
                    mutating = false;
                    ("fmi3GetBoolean", {
                        let vrs = b.vrs();
                        let mut v = vec![false; vrs.len()];
                        (api.get_boolean)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
                    })
                }
                12..=14 => ("fmi3DoStep", {
                    let tc = if b.u8() % 8 == 0 { b.f64() } else { t };
                    let h = f.bound_step(b.step_size());
                    let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
                    let r =
                        (api.do_step)(c, tc, h, b.bool(), &mut e, &mut term, &mut early, &mut last);
                    if r == OK {
                        assert!(!e && !term && !early, "fmi3DoStep flags {e} {term} {early}");
                        assert!(last.is_finite(), "lastSuccessfulTime {last}");
                        t = last;
                        check_outputs3(&f, "fmi3DoStep");
                    }
                    r
                }),
                15 => ("fmi3EnterStepMode", (api.enter_step_mode)(c)),
                16 => (
                    "fmi3EnterContinuousTimeMode",
                    (api.enter_continuous_time_mode)(c),
                ),
                17 => ("fmi3UpdateDiscreteStates", {
                    let mut fl = [true; 5];
                    let mut next = f64::NAN;
                    let [a, bb, d, e, g] = &mut fl;
                    (api.update_discrete_states)(c, a, bb, d, e, g, &mut next)
                }),
                18 => ("fmi3SetTime", {
                    let tt = if b.bool() { t + b.step_size() } else { b.f64() };
                    let r = (api.set_time)(c, tt);
                    if r == OK {
                        t = tt;
                    }
                    r
                }),
                19 | 20 => ("fmi3SetContinuousStates", {
                    let mut x = f.get_x().unwrap_or_else(|_| vec![0.0; vr3::NX]);
                    for _ in 0..(b.u8() % 4) {
                        let k = usize::from(b.u8()) % vr3::NX;
                        x[k] = b.f64();
                    }
                    let n = b.len_for(vr3::NX).min(vr3::NX);
                    let r = (api.set_continuous_states)(c, x.as_ptr(), n);
                    if r == OK {
                        check_outputs3(&f, "fmi3SetContinuousStates");
                    }
                    r
                }),
                21 => {
                    mutating = false;
                    ("fmi3GetContinuousStateDerivatives", {
                        let mut dx = vec![0.0; vr3::NX];
                        let n = b.len_for(vr3::NX).min(vr3::NX);
                        let r = (api.get_continuous_state_derivatives)(c, dx.as_mut_ptr(), n);
                        if r == OK {
                            assert!(dx.iter().all(|v| v.is_finite()), "derivatives {dx:?}");
                        }
                        r
                    })
                }
                22 => ("fmi3CompletedIntegratorStep", {
                    let (mut e, mut term) = (true, true);
                    let r = (api.completed_integrator_step)(c, b.bool(), &mut e, &mut term);
                    if r == OK {
                        assert!(!e && !term);
                    }
                    r
                }),
                23 => {
                    mutating = false;
                    ("fmi3GetDirectionalDerivative", {
                        let (u, k) = (b.vrs(), b.vrs());
                        let seed: Vec<f64> = k.iter().map(|_| b.f64()).collect();
                        let mut out = vec![0.0; u.len()];
                        let f = if b.bool() {
                            api.get_directional_derivative
                        } else {
                            api.get_adjoint_derivative
                        };
                        // the adjoint takes seeds per unknown and gives one value per known:
                        // pass buffers long enough for both readings
                        let n = u.len().max(k.len());
                        let mut seed = seed;
                        seed.resize(n, 0.5);
                        out.resize(n, 0.0);
                        f(
                            c,
                            u.as_ptr(),
                            u.len(),
                            k.as_ptr(),
                            k.len(),
                            seed.as_ptr(),
                            b.len_for(n).min(n),
                            out.as_mut_ptr(),
                            b.len_for(n).min(n),
                        )
                    })
                }
                24 => ("fmi3GetFMUState", {
                    let mut s: fmi3FMUState = std::ptr::null_mut();
                    let r = (api.get_fmu_state)(c, &mut s);
                    if r == OK {
                        states.push(s);
                    }
                    r
                }),
                25 if !states.is_empty() => ("fmi3SetFMUState", {
                    let s = states[usize::from(b.u8()) % states.len()];
                    (api.set_fmu_state)(c, s)
                }),
                26 if !states.is_empty() => ("fmi3FreeFMUState", {
                    let i = usize::from(b.u8()) % states.len();
                    let mut s = states.swap_remove(i);
                    (api.free_fmu_state)(c, &mut s)
                }),
                27 => ("fmi3DeserializeFMUState", {
                    // the serialized state now, as an importer gets it
                    let mut blob = f.blob().unwrap_or_default();
                    if !blob.is_empty() && b.bool() {
                        let at = b.u32() as usize % blob.len();
                        blob[at] ^= b.u8().max(1);
                        if b.bool() {
                            fix_checksum3(&mut blob);
                        }
                    }
                    let mut s: fmi3FMUState = std::ptr::null_mut();
                    let r = (api.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), &mut s);
                    if r == OK {
                        states.push(s);
                    }
                    r
                }),
                28 => {
                    mutating = false;
                    ("fmi3GetOutputDerivatives", {
                        let vrs = b.vrs();
                        let orders: Vec<i32> = vrs.iter().map(|_| b.i32() % 3).collect();
                        let mut v = vec![0.0; vrs.len()];
                        (api.get_output_derivatives)(
                            c,
                            vrs.as_ptr(),
                            vrs.len(),
                            orders.as_ptr(),
                            v.as_mut_ptr(),
                            v.len(),
                        )
                    })
                }
                29 => {
                    mutating = false;
                    ("fmi3GetVariableDependencies", {
                        let v = b.vr();
                        let mut n = 0usize;
                        let r = (api.get_number_of_variable_dependencies)(c, v, &mut n);
                        if r == OK {
                            let m = b.len_for(n);
                            let mut ed = vec![0usize; m];
                            let mut ind = vec![0u32; m];
                            let mut ei = vec![0usize; m];
                            let mut k = vec![0 as fmi3DependencyKind; m];
                            (api.get_variable_dependencies)(
                                c,
                                v,
                                ed.as_mut_ptr(),
                                ind.as_mut_ptr(),
                                ei.as_mut_ptr(),
                                k.as_mut_ptr(),
                                m,
                            )
                        } else {
                            r
                        }
                    })
                }
                30 => (
                    "fmi3EnterConfigurationMode",
                    (api.enter_configuration_mode)(c),
                ),
                31 => (
                    "fmi3ExitConfigurationMode",
                    (api.exit_configuration_mode)(c),
                ),
                32 if b.bool() => ("fmi3SetFloat32", {
                    let vrs = b.vrs();
                    let vals = vec![1.0f32; vrs.len()];
                    (api.set_float32)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len())
                }),
                32 if b.bool() => ("fmi3SetString", {
                    let vrs = b.vrs();
                    let held = fuzz_strings3(&mut b, vrs.len());
                    let strs: Vec<*const c_char> = held
                        .iter()
                        .map(|s| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
                        .collect();
                    let n = b.len_for(strs.len()).min(strs.len());
                    (api.set_string)(c, vrs.as_ptr(), vrs.len(), strs.as_ptr(), n)
                }),
                32 => {
                    mutating = false;
                    ("fmi3GetString", {
                        let vrs = b.vrs();
                        let mut v = vec![std::ptr::null(); vrs.len()];
                        let n = b.len_for(v.len()).min(v.len());
                        (api.get_string)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n)
                    })
                }
                33 => (
                    "fmi3EvaluateDiscreteStates",
                    (api.evaluate_discrete_states)(c),
                ),
                34 => ("fmi3SetDebugLogging", {
                    let cats = [
                        c"logStatusError".as_ptr(),
                        c"logCalls".as_ptr(),
                        c"nonsense".as_ptr(),
                    ];
                    let n = usize::from(b.u8() % 4);
                    (api.set_debug_logging)(c, b.bool(), n, cats.as_ptr())
                }),
                _ => {
                    mutating = false;
                    ("fmi3GetNumberOfContinuousStates", {
                        let mut n = 0usize;
                        let r = (api.get_number_of_continuous_states)(c, &mut n);
                        if r == OK {
                            assert_eq!(n, vr3::NX);
                        }
                        r
                    })
                }
            }
        };
        valid_status3(s, name);
        let after = f.fingerprint();
        if s != OK && s != WARNING {
            // Unchanged, except that an fmi3Error makes the instance Terminated (section 2.3.1).
            let expected = match &before {
                Some(b) if s == ERROR => Some(patch_state_code3(b, TERMINATED_CODE)),
                _ => before.clone(),
            };
            assert_eq!(
                expected, after,
                "a rejected {name} changed the instance beyond its state"
            );
        } else if !mutating {
            assert_eq!(before, after, "{name} (a getter) changed the instance");
        }
        now = after;
    }
    for s in states {
        assert_eq!(f.free_state(s), OK);
    }
    f.assert_clean();
}

/// Fuzz target `fmi3_state_blobs`: `fmi3DeserializeFMUState` on arbitrary bytes (mode 0), on a
/// valid blob of a CS or ME instance with a few bytes changed and the checksum fixed (mode 1,
/// which reaches the model's own decoder), or truncated/extended (mode 2), restored into an
/// instance of the same or the other interface. An accepted state is restored and driven a
/// few steps (CS) or a few derivative evaluations (ME), whose results must be finite; a
/// rejected one must leave the instance byte-identical.
pub fn run_state_blobs3(data: &[u8]) {
    let mut b = Bytes3::new(data);
    let mode = b.u8() % 3;
    let src_kind = if b.bool() { Kind3::Me } else { Kind3::Cs };
    let dst_kind = if b.u8() % 4 == 0 {
        if src_kind == Kind3::Me {
            Kind3::Cs
        } else {
            Kind3::Me
        }
    } else {
        src_kind
    };
    let initialized = b.bool();
    let src = Fmu3::linked(src_kind, false);
    if initialized {
        src.init(RATED);
        if src_kind == Kind3::Cs {
            for i in 0..3 {
                assert_eq!(src.step(f64::from(i) * 1e-3, 1e-3).0, OK);
            }
        } else {
            // SAFETY: live instance.
            assert_eq!(unsafe { (src.api.enter_continuous_time_mode)(src.c) }, OK);
            let mut x = src.get_x().unwrap();
            x[0] += 1e-4;
            assert_eq!(src.set_x(&x), OK);
        }
    }
    let bytes = match mode {
        0 => b.rest().to_vec(),
        _ => {
            let mut blob = src.blob().expect("blob");
            for _ in 0..(1 + b.u8() % 8) {
                let at = b.u32() as usize % blob.len();
                blob[at] ^= b.u8().max(1);
            }
            if mode == 2 {
                let keep = b.u32() as usize % (blob.len() + 16);
                blob.resize(keep, b.u8());
            }
            if b.u8() % 4 != 0 {
                fix_checksum3(&mut blob);
            }
            blob
        }
    };
    let f = if dst_kind == src_kind {
        src
    } else {
        drop(src);
        Fmu3::linked(dst_kind, false)
    };
    let before = f.fingerprint();
    match f.deserialize(&bytes) {
        Ok(s) => {
            let st = f.set_state(s);
            valid_status3(st, "fmi3SetFMUState");
            if st == OK {
                if f.kind == Kind3::Me {
                    if let Ok(dx) = f.get_dx() {
                        assert!(dx.iter().all(|v| v.is_finite()), "derivatives {dx:?}");
                    }
                } else {
                    let mut t = None;
                    for _ in 0..3 {
                        // the time is not readable through FMI 3.0: try a step from 0 and from
                        // the last successful time
                        let tc = t.unwrap_or(0.0);
                        let (s, flags, last) = f.step(tc, 1e-3);
                        valid_status3(s, "fmi3DoStep");
                        if s == OK {
                            assert_eq!(flags, [false; 3]);
                            t = Some(last);
                            check_outputs3(&f, "fmi3DoStep after a deserialized state");
                        }
                    }
                }
                let _ = f.get_f64(&vr3::OUTPUTS);
            }
            assert_eq!(f.free_state(s), OK);
        }
        Err(st) => {
            valid_status3(st, "fmi3DeserializeFMUState");
            // Unchanged but Terminated (FMI 3.0 section 2.3.1).
            assert_eq!(
                before.map(|b| patch_state_code3(&b, TERMINATED_CODE)),
                f.fingerprint(),
                "a rejected deserialization changed the instance beyond its state"
            );
        }
    }
    f.assert_clean();
}
