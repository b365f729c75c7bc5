//! Shared by the fuzz targets (`fuzz/fuzz_targets/*.rs`), `tests/robustness.rs` and
//! `tests/conformance.rs` (each includes this file with `#[path]`): the FMI 2.0 C API of
//! `Gearbox` as a table of function pointers (exported into this binary below, or loaded with
//! `dlopen` from a shared library), a recording logger that checks every callback it gets, and
//! the byte decoders of the three fuzz targets. A crash input of a fuzz target is replayed in
//! `tests/robustness.rs` through the very same decoder.
#![allow(dead_code, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

pub use fmi_layer::fmi2::abi::sys;

// The FMI 2.0 functions of Gearbox, exported into this binary as `crates/gearbox-fmu` exports
// them into Gearbox.so (and as `fmi3.rs` does for FMI 3.0): `Api::linked` calls them.
fmi_layer::export_fmi2!(gearbox::fmu::GearboxFmu);
use sys::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
};

pub const OK: fmi2Status = sys::fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = sys::fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = sys::fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = sys::fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = sys::fmi2Status_fmi2Fatal;

/// Value references of `Gearbox.fmu` (src/fmu/table.rs).
pub mod vr {
    pub const Q1: u32 = 1;
    pub const Q2: u32 = 2;
    pub const DELTA: u32 = 10;
    pub const DELTA_SYNC: u32 = 11;
    pub const DELTA_VIB: u32 = 12;
    pub const M: u32 = 13;
    pub const ALPHA_SUN: u32 = 14;
    pub const OMEGA_ROTOR: u32 = 15;
    pub const OMEGA_GEN: u32 = 16;
    pub const OUTPUTS: [u32; 7] = [10, 11, 12, 13, 14, 15, 16];
    pub const MODEL: u32 = 100;
    pub const SOLVER: u32 = 101;
    pub const BETA: u32 = 102;
    pub const INTEGER_PARAMS: [u32; 10] = [100, 101, 110, 111, 112, 113, 114, 115, 116, 117];
    pub const REAL_PARAMS: [u32; 28] = [
        102, 120, 121, 122, 130, 131, 132, 133, 134, 135, 136, 137, 138, 140, 141, 142, 143, 144,
        145, 146, 150, 161, 162, 163, 164, 165, 166, 102,
    ];
    pub const J_ROTOR: u32 = 130;
    pub const OMEGA_ROTOR_START: u32 = 150;
    pub const PRELOAD: u32 = 151;
    pub const K_S_FROM_GEOMETRY: u32 = 160;
    pub const BOOLEAN_PARAMS: [u32; 2] = [151, 160];
    pub const I_P: u32 = 200;
    pub const N: u32 = 203;
    pub const F: [u32; 8] = [210, 211, 212, 213, 214, 215, 216, 217];
}

macro_rules! api {
    ($( $field:ident = $sym:ident ( $($arg:ident : $t:ty),* ) -> $ret:ty; )*) => {
        mod linked {
            use super::*;
            extern "C" {
                $( pub fn $sym($($arg: $t),*) -> $ret; )*
            }
        }

        /// The FMI 2.0 Co-Simulation API of one loaded binary.
        #[derive(Clone, Copy)]
        pub struct Api {
            $( pub $field: unsafe extern "C" fn($($t),*) -> $ret, )*
        }

        impl Api {
            /// The functions exported into this binary by `export_fmi2!` above.
            pub fn linked() -> Api {
                Api { $( $field: linked::$sym, )* }
            }

            /// Every FMI function of the shared library at `path`, opened with its own
            /// `dlopen` handle (never closed: the functions stay valid for the process).
            pub unsafe fn load(path: &str) -> Result<Api, String> {
                let cpath = CString::new(path).map_err(|e| e.to_string())?;
                let h = dlopen(cpath.as_ptr(), RTLD_NOW | RTLD_LOCAL);
                if h.is_null() {
                    return Err(format!("dlopen({path}) failed"));
                }
                $(
                    let p = dlsym(h, concat!(stringify!($sym), "\0").as_ptr().cast());
                    if p.is_null() {
                        return Err(format!("{path}: missing symbol {}", stringify!($sym)));
                    }
                    let $field: unsafe extern "C" fn($($t),*) -> $ret = std::mem::transmute(p);
                )*
                Ok(Api { $( $field, )* })
            }
        }
    };
}

const RTLD_NOW: i32 = 2;
const RTLD_LOCAL: i32 = 0;
extern "C" {
    fn dlopen(filename: *const c_char, flag: i32) -> *mut c_void;
    fn dlsym(handle: *mut c_void, symbol: *const c_char) -> *mut c_void;
}

api! {
    get_types_platform = fmi2GetTypesPlatform() -> *const c_char;
    get_version = fmi2GetVersion() -> *const c_char;
    set_debug_logging = fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, cat: *const fmi2String) -> fmi2Status;
    instantiate = fmi2Instantiate(name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String,
        f: *const fmi2CallbackFunctions, visible: fmi2Boolean, on: fmi2Boolean) -> fmi2Component;
    free_instance = fmi2FreeInstance(c: fmi2Component) -> ();
    setup_experiment = fmi2SetupExperiment(c: fmi2Component, td: fmi2Boolean, tol: fmi2Real, t0: fmi2Real,
        sd: fmi2Boolean, t1: fmi2Real) -> fmi2Status;
    enter_initialization_mode = fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status;
    exit_initialization_mode = fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status;
    terminate = fmi2Terminate(c: fmi2Component) -> fmi2Status;
    reset = fmi2Reset(c: fmi2Component) -> fmi2Status;
    get_real = fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status;
    get_integer = fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status;
    get_boolean = fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status;
    get_string = fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status;
    set_real = fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status;
    set_integer = fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status;
    set_boolean = fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status;
    set_string = fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status;
    get_fmu_state = fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    set_fmu_state = fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status;
    free_fmu_state = fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    serialized_fmu_state_size = fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status;
    serialize_fmu_state = fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, size: usize) -> fmi2Status;
    deserialize_fmu_state = fmi2DeSerializeFMUstate(c: fmi2Component, b: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status;
    get_directional_derivative = fmi2GetDirectionalDerivative(c: fmi2Component, u: *const fmi2ValueReference, nu: usize,
        k: *const fmi2ValueReference, nk: usize, dk: *const fmi2Real, du: *mut fmi2Real) -> fmi2Status;
    set_real_input_derivatives = fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
        o: *const fmi2Integer, v: *const fmi2Real) -> fmi2Status;
    get_real_output_derivatives = fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
        o: *const fmi2Integer, v: *mut fmi2Real) -> fmi2Status;
    do_step = fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> fmi2Status;
    cancel_step = fmi2CancelStep(c: fmi2Component) -> fmi2Status;
    get_status = fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status;
    get_real_status = fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status;
    get_integer_status = fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status;
    get_boolean_status = fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status;
    get_string_status = fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status;
}

/// The GUID the importer must pass (the one in modelDescription.xml). Hashed from the
/// variable table once per process: it was a quarter of a fuzz execution's instructions.
pub fn guid() -> CString {
    static GUID: std::sync::OnceLock<CString> = std::sync::OnceLock::new();
    GUID.get_or_init(|| CString::new(fmi_layer::guid::<gearbox::fmu::GearboxFmu>()).unwrap())
        .clone()
}

// ---- the recording logger ----------------------------------------------------------------

/// One logged message.
#[derive(Debug, Clone)]
pub struct Message {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub text: String,
}

/// The `componentEnvironment` given to an instance: the logger records into it and checks
/// every argument. Keep it boxed (its address is the environment pointer) and alive until
/// the instance is freed.
pub struct Recorder {
    pub messages: Mutex<Vec<Message>>,
    /// Contract violations seen by the logger (NULL category, unknown environment, ...).
    pub violations: Mutex<Vec<String>>,
}

/// Addresses of live recorders: the logger checks `componentEnvironment` against these
/// before it dereferences it.
static LIVE: Mutex<Vec<usize>> = Mutex::new(Vec::new());
/// Violations that cannot be attributed to a recorder (unknown environment pointer).
pub static STRAY: Mutex<Vec<String>> = Mutex::new(Vec::new());

impl Recorder {
    pub fn new() -> Box<Recorder> {
        let r = Box::new(Recorder {
            messages: Mutex::new(Vec::new()),
            violations: Mutex::new(Vec::new()),
        });
        LIVE.lock().unwrap().push(&*r as *const Recorder as usize);
        r
    }
    pub fn env(&self) -> *mut c_void {
        self as *const Recorder as *mut c_void
    }
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
    pub fn messages(&self) -> Vec<Message> {
        self.messages.lock().unwrap().clone()
    }
    pub fn violations(&self) -> Vec<String> {
        self.violations.lock().unwrap().clone()
    }
    /// The callback struct for `fmi2Instantiate`: this logger, NULL memory functions (the FMU
    /// declares canNotUseMemoryManagementFunctions) and this environment.
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: logger_fn(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: self.env(),
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        let me = self as *const Recorder as usize;
        LIVE.lock().unwrap().retain(|&a| a != me);
    }
}

unsafe fn opt_str(p: *const c_char) -> Option<String> {
    (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned())
}

/// The logger with the five fixed arguments. The FMU passes no variadic arguments (it
/// escapes `%`), and on x86-64 / AArch64 Linux a callee that ignores the variadic part is
/// called correctly through the variadic type, so this is what C importers commonly do too.
unsafe extern "C" fn record(
    env: *mut c_void,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let known = LIVE.lock().unwrap().contains(&(env as usize));
    if !known {
        STRAY.lock().unwrap().push(format!(
            "logger called with unknown componentEnvironment {env:p}"
        ));
        return;
    }
    // SAFETY: `env` is the address of a live Recorder (checked above).
    let rec = &*(env as *const Recorder);
    let mut bad = Vec::new();
    let category = opt_str(category).unwrap_or_else(|| {
        bad.push("NULL category".to_string());
        String::new()
    });
    let instance = opt_str(instance).unwrap_or_else(|| {
        bad.push("NULL instanceName".to_string());
        String::new()
    });
    let text = opt_str(message).unwrap_or_else(|| {
        bad.push("NULL message".to_string());
        String::new()
    });
    if status > FATAL {
        bad.push(format!("status {status} out of range"));
    }
    // A lone '%' would be read by a printf-style importer as a conversion with no argument.
    let mut chars = text.chars();
    while let Some(ch) = chars.next() {
        if ch == '%' && chars.next() != Some('%') {
            bad.push(format!("unescaped '%' in message {text:?}"));
            break;
        }
    }
    rec.violations.lock().unwrap().extend(bad);
    rec.messages.lock().unwrap().push(Message {
        instance,
        status,
        category,
        text,
    });
}

/// [`record`] as the standard's (variadic) logger type.
pub fn logger_fn() -> sys::fmi2CallbackLogger {
    type Fixed = unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String);
    // SAFETY: same calling convention for the fixed arguments (see `record`).
    Some(unsafe {
        std::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
        >(record as Fixed)
    })
}

// ---- an instance with its recorder ---------------------------------------------------------

/// Most RK4 sub-steps a fuzzed step takes ([`Fmu::bound_step`]). RK4 takes ρ h / 2.5
/// sub-steps of the same code (about 13 per ms at the default parameters, thousands per ms
/// for stiff fuzzed ones), so a step the solver accepts with 10⁴ sub-steps cost as much as a
/// hundred whole inputs and covers nothing a short one does not. A step beyond the sub-step
/// limit is passed on as it is (refused before any work), so that path stays covered.
pub const RK4_SUBSTEP_BUDGET: usize = 1000;

/// An instance of the FMU with its own recorder; freed on drop.
pub struct Fmu {
    pub api: Api,
    pub c: fmi2Component,
    pub rec: Box<Recorder>,
    _name: CString,
}

impl Fmu {
    pub fn new(name: &str) -> Fmu {
        Fmu::with_api(Api::linked(), name, false)
    }

    pub fn with_api(api: Api, name: &str, logging_on: bool) -> Fmu {
        Fmu::with_type(api, name, logging_on, sys::fmi2Type_fmi2CoSimulation)
    }

    /// An instance of interface `ty` (fmi2CoSimulation or fmi2ModelExchange).
    pub fn with_type(api: Api, name: &str, logging_on: bool, ty: sys::fmi2Type) -> Fmu {
        let rec = Recorder::new();
        let cb = rec.callbacks();
        let cname = CString::new(name).unwrap();
        let guid = guid();
        // SAFETY: valid strings and callbacks; `cb` is copied by the FMU.
        let c = unsafe {
            (api.instantiate)(
                cname.as_ptr(),
                ty,
                guid.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &cb,
                0,
                fmi2Boolean::from(logging_on),
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", rec.messages());
        Fmu {
            api,
            c,
            rec,
            _name: cname,
        }
    }

    pub fn setup(&self, t0: f64) -> fmi2Status {
        unsafe { (self.api.setup_experiment)(self.c, 0, 0.0, t0, 0, 0.0) }
    }
    pub fn enter(&self) -> fmi2Status {
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit(&self) -> fmi2Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    /// Setup, enter and exit initialization mode; panics unless all are OK.
    pub fn init(&self) {
        assert_eq!(self.setup(0.0), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.exit(), OK, "{:?}", self.rec.messages());
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }
    pub fn set_reals(&self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len());
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn set_ints(&self, vrs: &[u32], vals: &[i32]) -> fmi2Status {
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn set_bools(&self, vrs: &[u32], vals: &[i32]) -> fmi2Status {
        unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn get_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut out = vec![0.0; vrs.len()];
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn outputs(&self) -> Vec<f64> {
        self.get_reals(&vr::OUTPUTS)
            .expect("fmi2GetReal of the outputs")
    }
    /// The current time (fmi2LastSuccessfulTime), when the state allows asking.
    pub fn time(&self) -> Option<f64> {
        let mut t = 0.0;
        let s = unsafe {
            (self.api.get_real_status)(self.c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        };
        (s == OK).then_some(t)
    }
    /// A new FMU state, or the status of the failed call.
    pub fn get_state(&self) -> Result<fmi2FMUstate, fmi2Status> {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { (self.api.get_fmu_state)(self.c, &mut s) };
        if st == OK {
            Ok(s)
        } else {
            Err(st)
        }
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    /// After an fmi2Error the instance is in state Error (FMI 2.0 section 2.1.3): it refuses
    /// fmi2EnterInitializationMode as an illegal call sequence there, and restoring `saved`, an
    /// FMU state taken before the error, brings the run back.
    pub fn resume(&self, saved: fmi2FMUstate) {
        assert_eq!(self.enter(), ERROR);
        let msgs = self.rec.messages();
        let last = msgs.last().map(|m| m.text.as_str()).unwrap_or("");
        assert!(last.contains("called in state Error"), "{last}");
        assert_eq!(self.set_state(saved), OK);
    }
    pub fn free_state(&self, mut s: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.free_fmu_state)(self.c, &mut s) }
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut n = 0usize;
        let st = unsafe { (self.api.serialized_fmu_state_size)(self.c, s, &mut n) };
        if st != OK {
            return Err(st);
        }
        let mut buf = vec![0u8; n];
        let st = unsafe { (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr().cast(), n) };
        if st == OK {
            Ok(buf)
        } else {
            Err(st)
        }
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi2FMUstate, fmi2Status> {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe {
            (self.api.deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        if st == OK {
            Ok(s)
        } else {
            Err(st)
        }
    }
    /// The serialized form of the instance now (everything an FMU state holds), via a
    /// temporary FMU state; `None` when the state machine does not allow it.
    pub fn blob(&self) -> Option<Vec<u8>> {
        let s = self.get_state().ok()?;
        let b = self.serialize(s).ok();
        assert_eq!(self.free_state(s), OK);
        b
    }
    /// Whether this instance runs in the functions exported into this binary (not in a
    /// shared library loaded with `dlopen`).
    pub fn is_linked(&self) -> bool {
        self.api.get_version as usize == Api::linked().get_version as usize
    }

    /// What the instance is now: exactly the bytes [`Fmu::blob`] returns (the serialized FMU
    /// state: layer state, time, start and stop time, last step status, model), made without
    /// going through the C API when the model is linked: no FMU state is registered, sized,
    /// serialized twice and freed, and nothing is logged. A rejected call must leave it
    /// unchanged. Through a loaded library (whose instance layout this binary does not know)
    /// it is [`Fmu::blob`].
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
        // `fmi_layer::fmi2::abi::instantiate` leaked (this binary's own types), alive until
        // `self` drops; the reference lives no longer than `&self`, and no FMI call on the
        // instance runs meanwhile (the harness is single-threaded and reads between calls).
        self.is_linked().then(|| unsafe {
            &*(self.c as *const fmi_layer::instance::Instance<gearbox::fmu::GearboxFmu>)
        })
    }

    /// `h`, or a shorter step where `h` would take RK4 more than [`RK4_SUBSTEP_BUDGET`]
    /// sub-steps and be accepted (see there). Any other step, and every step through a
    /// loaded library, is `h` itself.
    pub fn bound_step(&self, h: f64) -> f64 {
        self.instance()
            .and_then(|i| i.model().drivetrain())
            .map_or(h, |sim| sim.step_within_rk4_budget(h, RK4_SUBSTEP_BUDGET))
    }

    /// Panics on any logger contract violation or caught panic reported so far.
    pub fn assert_clean(&self) {
        let v = self.rec.violations();
        assert!(v.is_empty(), "logger contract violations: {v:?}");
        let stray = STRAY.lock().unwrap().clone();
        assert!(stray.is_empty(), "stray logger calls: {stray:?}");
        for m in self.rec.messages() {
            assert!(
                !m.text.contains("internal error (panic)"),
                "a panic was caught inside the FMU: {m:?}"
            );
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `c` came from fmi2Instantiate of this API and is freed once.
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// The state byte of FMI 2.0's Error state in a serialized FMU state (`fmi_layer::state::FmiState`
/// order).
pub const ERROR_STATE_CODE: u8 = 8;

/// A serialized FMU state with its state-machine byte replaced by `code` and the checksum
/// recomputed (the layout of `fmi_layer::instance::serialize_snapshot`): a way to bring an
/// instance into states the model never enters by itself (StepFailed, Error).
pub fn patch_state_code(blob: &[u8], code: u8) -> Vec<u8> {
    let guid_len = u32::from_le_bytes(blob[12..16].try_into().unwrap()) as usize;
    let at = 16 + guid_len + 8;
    let mut b = blob.to_vec();
    b[at] = code;
    fix_checksum(&mut b);
    b
}

/// Recompute the trailing FNV-1a 64 checksum of a serialized FMU state.
pub fn fix_checksum(b: &mut [u8]) {
    if b.len() < 8 {
        return;
    }
    let end = b.len() - 8;
    let sum = fmi_layer::guid::fnv1a_64(&b[..end]);
    b[end..].copy_from_slice(&sum.to_le_bytes());
}

// ---- fuzz input decoding -------------------------------------------------------------------

/// A cursor over fuzz bytes; reads past the end give zeros.
pub struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

/// Real values an importer might pass by mistake, picked by a byte.
const SPECIAL: [f64; 24] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e-3,
    1e-6,
    0.5,
    10.0,
    1e3,
    1e6,
    1e9,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    f64::EPSILON,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    768.7e3,
    7957.7,
    -7957.7,
];

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, at: 0 }
    }
    pub fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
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
    /// A real: a special value, a small multiple of one, or raw bits.
    pub fn f64(&mut self) -> f64 {
        let sel = self.u8();
        match sel {
            0..=127 => SPECIAL[usize::from(sel) % SPECIAL.len()],
            128..=223 => {
                let base = SPECIAL[usize::from(self.u8()) % SPECIAL.len()];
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
    /// A value reference: mostly of the table, sometimes arbitrary.
    pub fn vr(&mut self) -> u32 {
        const ALL: [u32; 16] = [
            1, 2, 10, 11, 12, 13, 14, 16, 100, 101, 102, 130, 150, 151, 203, 217,
        ];
        match self.u8() % 8 {
            0..=5 => ALL[usize::from(self.u8()) % ALL.len()],
            6 => u32::from(self.u8()),
            _ => self.u32(),
        }
    }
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
}

/// `n` strings for `fmi2SetString` / `fmi3SetString`, each `None` (a NULL element), a short
/// path, bytes that are not UTF-8, or a string one byte longer than the layer's limit.
pub fn fuzz_strings(b: &mut Bytes, n: usize) -> Vec<Option<CString>> {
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

/// Check the status is one of the five an FMI 2.0 function may return synchronously.
fn valid_status(s: fmi2Status, what: &str) {
    assert!(s <= FATAL, "{what} returned status {s}");
    assert_ne!(s, FATAL, "{what} returned fmi2Fatal");
}

/// After a successful step every output the FMU reports must be finite.
fn check_outputs(f: &Fmu, what: &str) {
    if let Ok(y) = f.get_reals(&vr::OUTPUTS) {
        assert!(
            y.iter().all(|v| v.is_finite()),
            "{what}: fmi2GetReal returned OK with non-finite outputs {y:?}"
        );
    }
}

/// Fuzz target (a): decode `data` into a sequence of FMI calls with arbitrary arguments on
/// one instance. Checks: no crash, no caught panic, no logger contract violation, every
/// rejected call leaves the instance unchanged but for the error state an fmi2Error enters
/// (its serialized FMU state is byte-identical otherwise), outputs after a successful step are
/// finite.
pub fn run_calls(data: &[u8]) {
    let mut b = Bytes::new(data);
    let f = Fmu::with_api(Api::linked(), "fuzz", b.u8() & 1 == 1);
    let api = f.api;
    let c = f.c;
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut ops = 0;
    // The instance's fingerprint when known to be current: after a rejected call it is the
    // one taken after the call, so only a call that may have changed the instance (fmi2OK,
    // fmi2Warning) makes the next call take a new one.
    let mut known: Option<Option<Vec<u8>>> = None;
    while !b.done() && ops < 64 {
        ops += 1;
        let op = b.u8() % 26;
        let before = known.take().unwrap_or_else(|| f.fingerprint());
        let what = format!("op {op}");
        // SAFETY: every pointer passed below is valid for the length passed with it, or NULL.
        let s: fmi2Status = unsafe {
            match op {
                0 => {
                    let (td, tol, t0, sd, t1) = (b.u8() & 1, b.f64(), b.f64(), b.u8() & 1, b.f64());
                    (api.setup_experiment)(c, td.into(), tol, t0, sd.into(), t1)
                }
                1 => (api.enter_initialization_mode)(c),
                2 => (api.exit_initialization_mode)(c),
                3..=5 => {
                    let t = if b.u8() % 4 == 0 {
                        b.f64()
                    } else {
                        f.time().unwrap_or(0.0)
                    };
                    let h = f.bound_step(b.step_size());
                    let s = (api.do_step)(c, t, h, 0);
                    if s == OK {
                        check_outputs(&f, &format!("fmi2DoStep(t={t:e}, h={h:e})"));
                    }
                    s
                }
                6 => {
                    let vrs = b.vrs();
                    let vals: Vec<f64> = vrs.iter().map(|_| b.f64()).collect();
                    (api.set_real)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
                }
                7 => {
                    let vrs = b.vrs();
                    let vals: Vec<i32> = vrs.iter().map(|_| b.i32()).collect();
                    (api.set_integer)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
                }
                8 => {
                    let vrs = b.vrs();
                    let vals: Vec<i32> = vrs.iter().map(|_| b.i32()).collect();
                    (api.set_boolean)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
                }
                9 => {
                    let vrs = b.vrs();
                    let mut out = vec![0.0; vrs.len()];
                    (api.get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
                }
                10 => {
                    let vrs = b.vrs();
                    let mut out = vec![0; vrs.len()];
                    (api.get_integer)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
                }
                11 => {
                    let vrs = b.vrs();
                    let mut out = vec![0; vrs.len()];
                    (api.get_boolean)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
                }
                12 => {
                    let vrs = b.vrs();
                    let mut out = vec![std::ptr::null(); vrs.len()];
                    let held = fuzz_strings(&mut b, vrs.len());
                    let strs: Vec<*const c_char> = held
                        .iter()
                        .map(|s| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
                        .collect();
                    // now and then a NULL array with a nonzero length
                    let null_array = b.u8() % 8 == 0;
                    if b.u8() & 1 == 0 {
                        let p = if null_array {
                            std::ptr::null_mut()
                        } else {
                            out.as_mut_ptr()
                        };
                        (api.get_string)(c, vrs.as_ptr(), vrs.len(), p)
                    } else {
                        let p = if null_array {
                            std::ptr::null()
                        } else {
                            strs.as_ptr()
                        };
                        (api.set_string)(c, vrs.as_ptr(), vrs.len(), p)
                    }
                }
                13 => {
                    let vrs = b.vrs();
                    let orders: Vec<i32> = vrs.iter().map(|_| b.i32()).collect();
                    let vals: Vec<f64> = vrs.iter().map(|_| b.f64()).collect();
                    (api.set_real_input_derivatives)(
                        c,
                        vrs.as_ptr(),
                        vrs.len(),
                        orders.as_ptr(),
                        vals.as_ptr(),
                    )
                }
                14 => {
                    let vrs = b.vrs();
                    let orders: Vec<i32> = vrs.iter().map(|_| b.i32()).collect();
                    let mut out = vec![0.0; vrs.len()];
                    (api.get_real_output_derivatives)(
                        c,
                        vrs.as_ptr(),
                        vrs.len(),
                        orders.as_ptr(),
                        out.as_mut_ptr(),
                    )
                }
                15 => {
                    // new state, or overwrite one of ours
                    let mut s = match (b.u8(), states.len()) {
                        (k, n) if n > 0 && k & 1 == 1 => states[usize::from(k) % n],
                        _ => std::ptr::null_mut(),
                    };
                    let was_null = s.is_null();
                    let st = (api.get_fmu_state)(c, &mut s);
                    if st == OK && was_null {
                        states.push(s);
                    }
                    st
                }
                16 => {
                    let k = b.u8();
                    let s = if states.is_empty() || k == 255 {
                        // a pointer the FMU never handed out: compared, never dereferenced
                        (0x1000 + usize::from(k) * 8) as fmi2FMUstate
                    } else {
                        states[usize::from(k) % states.len()]
                    };
                    (api.set_fmu_state)(c, s)
                }
                17 => {
                    if states.is_empty() {
                        let mut s: fmi2FMUstate = std::ptr::null_mut();
                        (api.free_fmu_state)(c, &mut s)
                    } else {
                        let i = usize::from(b.u8()) % states.len();
                        let mut s = states.swap_remove(i);
                        (api.free_fmu_state)(c, &mut s)
                    }
                }
                18 => {
                    // serialize one of ours (or the current state), mutate, deserialize
                    let src = if states.is_empty() {
                        None
                    } else {
                        Some(states[usize::from(b.u8()) % states.len()])
                    };
                    let bytes = match src {
                        Some(s) => f.serialize(s).ok(),
                        None => f.blob(),
                    };
                    let mut bytes = bytes.unwrap_or_default();
                    let edits = b.u8() % 4;
                    for _ in 0..edits {
                        if bytes.is_empty() {
                            break;
                        }
                        let at = b.u32() as usize % bytes.len();
                        bytes[at] ^= b.u8();
                    }
                    if b.u8() & 1 == 1 {
                        fix_checksum(&mut bytes);
                    }
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    let st =
                        (api.deserialize_fmu_state)(c, bytes.as_ptr().cast(), bytes.len(), &mut s);
                    if st == OK {
                        states.push(s);
                    }
                    st
                }
                19 => (api.terminate)(c),
                20 => (api.reset)(c),
                21 => {
                    const CATS: [&CStr; 6] = [
                        c"logStatusWarning",
                        c"logStatusDiscard",
                        c"logStatusError",
                        c"logStatusFatal",
                        c"logCalls",
                        c"bogus",
                    ];
                    let n = usize::from(b.u8() % 3);
                    let cats: Vec<*const c_char> = (0..n)
                        .map(|_| CATS[usize::from(b.u8()) % CATS.len()].as_ptr())
                        .collect();
                    (api.set_debug_logging)(c, (b.u8() & 1).into(), cats.len(), cats.as_ptr())
                }
                22 => {
                    let kind = u32::from(b.u8() % 6);
                    match b.u8() % 5 {
                        0 => {
                            let mut v = 0;
                            (api.get_status)(c, kind, &mut v)
                        }
                        1 => {
                            let mut v = 0.0;
                            (api.get_real_status)(c, kind, &mut v)
                        }
                        2 => {
                            let mut v = 0;
                            (api.get_integer_status)(c, kind, &mut v)
                        }
                        3 => {
                            let mut v = 0;
                            (api.get_boolean_status)(c, kind, &mut v)
                        }
                        _ => {
                            let mut v = std::ptr::null();
                            (api.get_string_status)(c, kind, &mut v)
                        }
                    }
                }
                23 => (api.cancel_step)(c),
                24 => {
                    let u = [vr::M];
                    let k = [vr::Q1];
                    let dk = [1.0];
                    let mut du = [0.0];
                    (api.get_directional_derivative)(
                        c,
                        u.as_ptr(),
                        1,
                        k.as_ptr(),
                        1,
                        dk.as_ptr(),
                        du.as_mut_ptr(),
                    )
                }
                _ => {
                    // NULL arrays with a nonzero length must be rejected, never dereferenced
                    let n = usize::from(b.u8() % 3);
                    let vrs = [vr::Q1, vr::Q2, vr::M];
                    let mut out = [0.0; 3];
                    match b.u8() % 6 {
                        0 => (api.get_real)(c, std::ptr::null(), n, out.as_mut_ptr()),
                        1 => (api.get_real)(c, vrs.as_ptr(), n, std::ptr::null_mut()),
                        2 => (api.set_real)(c, vrs.as_ptr(), n, std::ptr::null()),
                        3 => (api.set_integer)(c, std::ptr::null(), n, std::ptr::null()),
                        4 => (api.set_real_input_derivatives)(
                            c,
                            vrs.as_ptr(),
                            n,
                            std::ptr::null(),
                            std::ptr::null(),
                        ),
                        _ => (api.get_status)(c, 0, std::ptr::null_mut()),
                    }
                }
            }
        };
        valid_status(s, &what);
        if s != OK && s != WARNING {
            // Nothing lost: a rejected call leaves the instance as it was, except that an
            // fmi2Error puts it in state Error (FMI 2.0 section 2.1.3).
            let after = f.fingerprint();
            let expected = match &before {
                Some(b) if s == ERROR => Some(patch_state_code(b, ERROR_STATE_CODE)),
                _ => before.clone(),
            };
            assert!(
                expected == after,
                "{what} returned {s} but changed the instance beyond its state: {:?}",
                f.rec.messages().last()
            );
            known = Some(after);
        }
    }
    for mut s in states {
        unsafe { (api.free_fmu_state)(c, &mut s) };
    }
    f.assert_clean();
}

/// Fuzz target (b): `fmi2DeSerializeFMUstate` on arbitrary bytes (mode 0), or on a valid
/// blob with a few bytes changed and the checksum fixed (mode 1, which reaches the model's
/// own decoder), or truncated/extended (mode 2). An accepted state is restored and stepped.
pub fn run_deserialize(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mode = b.u8() % 3;
    let initialized = b.u8() & 1 == 1;
    let f = Fmu::new("fuzz-deserialize");
    if initialized {
        f.init();
        for i in 0..3 {
            assert_eq!(f.set_reals(&[vr::Q1, vr::Q2], &[768.7e3, 7957.7]), OK);
            assert_eq!(f.step(f64::from(i) * 1e-3, 1e-3), OK);
        }
    }
    let bytes = match mode {
        0 => b.rest().to_vec(),
        _ => {
            let mut blob = f.blob().expect("blob");
            let edits = 1 + b.u8() % 8;
            for _ in 0..edits {
                let at = b.u32() as usize % blob.len();
                blob[at] ^= b.u8().max(1);
            }
            if mode == 2 {
                let keep = b.u32() as usize % (blob.len() + 16);
                blob.resize(keep, b.u8());
            }
            if b.u8() % 4 != 0 {
                fix_checksum(&mut blob);
            }
            blob
        }
    };
    let before = f.fingerprint();
    match f.deserialize(&bytes) {
        Ok(s) => {
            let st = f.set_state(s);
            valid_status(st, "fmi2SetFMUstate");
            if st == OK {
                for _ in 0..3 {
                    let t = f.time();
                    if let Some(t) = t {
                        let s = f.step(t, 1e-3);
                        valid_status(s, "fmi2DoStep");
                        if s == OK {
                            check_outputs(&f, "fmi2DoStep after a deserialized state");
                        }
                    }
                }
                let _ = f.get_reals(&vr::OUTPUTS);
                let _ = f.get_reals(&vr::F);
            }
            assert_eq!(f.free_state(s), OK);
        }
        Err(st) => {
            valid_status(st, "fmi2DeSerializeFMUstate");
            // Unchanged but for state Error (FMI 2.0 section 2.1.3).
            assert_eq!(
                before.map(|b| patch_state_code(&b, ERROR_STATE_CODE)),
                f.fingerprint(),
                "a rejected deserialization changed the instance beyond its state"
            );
        }
    }
    f.assert_clean();
}

/// Fuzz target (c): arbitrary parameter values (table vrs, any values), then initialization
/// with some inputs and a few steps of arbitrary (mostly sensible) sizes.
pub fn run_params(data: &[u8]) {
    let mut b = Bytes::new(data);
    let f = Fmu::new("fuzz-params");
    let n = b.u8() % 12;
    // A refused value puts the instance in state Error (FMI 2.0 section 2.1.3); the importer
    // here restores the state after the last accepted value and goes on.
    let mut saved = f.get_state().unwrap();
    let mut keep_or_restore = |s: fmi2Status| {
        if s == ERROR {
            f.resume(saved);
        } else {
            assert_eq!(f.free_state(saved), OK);
            saved = f.get_state().unwrap();
        }
    };
    for _ in 0..n {
        let s = match b.u8() % 3 {
            0 => {
                let v = vr::REAL_PARAMS[usize::from(b.u8()) % vr::REAL_PARAMS.len()];
                f.set_reals(&[v], &[b.f64()])
            }
            1 => {
                let v = vr::INTEGER_PARAMS[usize::from(b.u8()) % vr::INTEGER_PARAMS.len()];
                f.set_ints(&[v], &[b.i32()])
            }
            _ => {
                let v = vr::BOOLEAN_PARAMS[usize::from(b.u8()) % vr::BOOLEAN_PARAMS.len()];
                f.set_bools(&[v], &[i32::from(b.u8() & 1)])
            }
        };
        valid_status(s, "fmi2Set* of a parameter");
        keep_or_restore(s);
    }
    keep_or_restore(f.get_reals(&[vr::I_P, vr::N]).err().unwrap_or(OK));
    assert_eq!(f.setup(0.0), OK);
    assert_eq!(f.enter(), OK);
    let (q1, q2) = (b.f64(), b.f64());
    valid_status(
        f.set_reals(&[vr::Q1, vr::Q2], &[q1, q2]),
        "fmi2SetReal(Q1, Q2)",
    );
    let _ = f.get_reals(&vr::F);
    let _ = f.get_reals(&vr::OUTPUTS);
    let s = f.exit();
    valid_status(s, "fmi2ExitInitializationMode");
    if s == OK {
        check_outputs(&f, "fmi2ExitInitializationMode");
        let mut t = 0.0;
        for _ in 0..(1 + b.u8() % 6) {
            let h = f.bound_step(b.step_size());
            let s = f.step(t, h);
            valid_status(s, "fmi2DoStep");
            if s == OK {
                t += h;
                check_outputs(&f, &format!("fmi2DoStep(h={h:e}) with fuzzed parameters"));
            }
        }
    }
    f.assert_clean();
}
