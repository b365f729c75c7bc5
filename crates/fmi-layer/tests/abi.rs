//! Drives the generic ABI functions through raw pointers, as an importer does, with the
//! oscillator of `toy-model`.

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi_layer::fmi2::abi::{self, sys};
use fmi_layer::{check_table, guid, model_description_xml, Model};
use toy_model::{vr, Oscillator};

type M = Oscillator;

const OK: u32 = sys::fmi2Status_fmi2OK;
const DISCARD: u32 = sys::fmi2Status_fmi2Discard;
const ERROR: u32 = sys::fmi2Status_fmi2Error;

/// What the logger received: (environment, instance name, status, category, message).
type Record = (usize, String, u32, String, String);

#[derive(Default)]
struct Log {
    records: Mutex<Vec<Record>>,
}

impl Log {
    fn messages(&self) -> Vec<String> {
        self.records
            .lock()
            .unwrap()
            .iter()
            .map(|r| r.4.clone())
            .collect()
    }
    fn last(&self) -> String {
        self.messages().last().cloned().unwrap_or_default()
    }
    fn clear(&self) {
        self.records.lock().unwrap().clear();
    }
}

unsafe extern "C" fn logger(
    env: *mut c_void,
    name: *const c_char,
    status: u32,
    cat: *const c_char,
    msg: *const c_char,
) {
    assert!(!env.is_null() && !name.is_null() && !cat.is_null() && !msg.is_null());
    // SAFETY: the environment is the `Log` the test passed; the strings are NUL-terminated.
    let log = unsafe { &*(env as *const Log) };
    let s = |p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.records
        .lock()
        .unwrap()
        .push((env as usize, s(name), status, s(cat), s(msg)));
}

fn callbacks(log: &Log) -> sys::fmi2CallbackFunctions {
    type Fixed =
        unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char);
    // SAFETY: on x86-64 and aarch64 SysV a non-variadic callee with the fixed parameters is
    // called correctly through a variadic pointer when no variadic arguments are passed.
    let variadic: unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        u32,
        *const c_char,
        *const c_char,
        ...
    ) = unsafe { std::mem::transmute::<Fixed, _>(logger as Fixed) };
    sys::fmi2CallbackFunctions {
        logger: Some(variadic),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

struct Fmu {
    c: sys::fmi2Component,
    log: Box<Log>,
    _cb: Box<sys::fmi2CallbackFunctions>,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { abi::free_instance::<M>(self.c) };
    }
}

fn instantiate_with(
    guid_str: &str,
    fmu_type: u32,
    logging_on: bool,
) -> (
    sys::fmi2Component,
    Box<Log>,
    Box<sys::fmi2CallbackFunctions>,
) {
    let log = Box::<Log>::default();
    let cb = Box::new(callbacks(&log));
    let name = CString::new("inst1").unwrap();
    let g = CString::new(guid_str).unwrap();
    let c = unsafe {
        abi::instantiate::<M>(
            name.as_ptr(),
            fmu_type,
            g.as_ptr(),
            null(),
            &*cb,
            0,
            i32::from(logging_on),
        )
    };
    (c, log, cb)
}

fn new_fmu() -> Fmu {
    let (c, log, cb) = instantiate_with(&guid::<M>(), sys::fmi2Type_fmi2CoSimulation, false);
    assert!(!c.is_null(), "{:?}", log.messages());
    Fmu { c, log, _cb: cb }
}

impl Fmu {
    fn init(&self) {
        unsafe {
            assert_eq!(abi::setup_experiment::<M>(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(abi::enter_initialization_mode::<M>(self.c), OK);
            assert_eq!(abi::exit_initialization_mode::<M>(self.c), OK);
        }
    }
    fn get(&self, r: u32) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(
            unsafe { abi::get_real::<M>(self.c, &r, 1, &mut v) },
            OK,
            "{}",
            self.log.last()
        );
        v
    }
    fn set(&self, r: u32, v: f64) -> u32 {
        unsafe { abi::set_real::<M>(self.c, &r, 1, &v) }
    }
    fn step(&self, t: f64, h: f64) -> u32 {
        unsafe { abi::do_step::<M>(self.c, t, h, 0) }
    }
    /// An FMU state of the instance as it is now (freed with the instance).
    fn save(&self) -> sys::fmi2FMUstate {
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(unsafe { abi::get_fmu_state::<M>(self.c, &mut s) }, OK);
        s
    }
    /// After an fmi2Error the instance is in state Error (FMI 2.0 section 2.1.3): a call not
    /// allowed there is refused as an illegal call sequence. Restoring `saved`, an FMU state
    /// taken before the error, brings the run back.
    fn resume(&self, saved: sys::fmi2FMUstate) {
        assert_eq!(
            unsafe { abi::enter_initialization_mode::<M>(self.c) },
            ERROR
        );
        assert!(
            self.log.last().contains("called in state Error"),
            "{}",
            self.log.last()
        );
        assert_eq!(unsafe { abi::set_fmu_state::<M>(self.c, saved) }, OK);
    }
}

#[test]
fn table_is_consistent_and_xml_well_formed() {
    check_table::<M>().unwrap();
    let xml = model_description_xml::<M>();
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut depth = 0i32;
    loop {
        match reader.read_event().expect("well-formed XML") {
            quick_xml::events::Event::Start(_) => depth += 1,
            quick_xml::events::Event::End(_) => depth -= 1,
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(depth, 0);
    assert!(xml.contains(&format!("guid=\"{}\"", guid::<M>())));
    assert!(xml.contains("<Unknown index=\"8\" dependencies=\"5\" dependenciesKind=\"fixed\"/>"));
    assert_eq!(xml, model_description_xml::<M>(), "deterministic");
    let g = guid::<M>();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
}

#[test]
fn life_cycle_matches_closed_form() {
    let f = new_fmu();
    assert_eq!(f.set(vr::K, 9.0), OK);
    f.init();
    let h = 0.01;
    for n in 0..200 {
        assert_eq!(f.step(n as f64 * h, h), OK, "{}", f.log.last());
    }
    let x = f.get(vr::X);
    let exact = Oscillator::exact_position(1.0, 9.0, 1.0, 0.0, 0.0, 2.0);
    assert!((x - exact).abs() < 1e-12, "{x} vs {exact}");
    let mut t = 0.0;
    assert_eq!(
        unsafe {
            abi::get_real_status::<M>(f.c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        },
        OK
    );
    assert!((t - 2.0).abs() < 1e-12);
    let mut b = 1;
    assert_eq!(
        unsafe { abi::get_boolean_status::<M>(f.c, sys::fmi2StatusKind_fmi2Terminated, &mut b) },
        OK
    );
    assert_eq!(b, 0);
    assert_eq!(unsafe { abi::terminate::<M>(f.c) }, OK);
    assert_eq!(unsafe { abi::reset::<M>(f.c) }, OK);
    // After reset: start values again, and a new run works.
    f.init();
    assert_eq!(f.get(vr::K), 4.0);
    assert_eq!(f.step(0.0, 0.5), OK);
}

#[test]
fn misuse_is_rejected_and_changes_nothing() {
    let f = new_fmu();
    let fresh = f.save();
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert_eq!(
        f.log.last(),
        "fmi2DoStep: illegal call sequence: called in state Instantiated"
    );
    f.resume(fresh);
    assert_eq!(unsafe { abi::exit_initialization_mode::<M>(f.c) }, ERROR);
    f.resume(fresh);
    assert_eq!(unsafe { abi::cancel_step::<M>(f.c) }, ERROR);
    f.resume(fresh);
    // Restored, the instance goes on.
    f.init();
    let ready = f.save();
    assert_eq!(
        unsafe { abi::setup_experiment::<M>(f.c, 0, 0.0, 0.0, 0, 0.0) },
        ERROR
    );
    f.resume(ready);
    assert_eq!(f.step(0.5, 0.1), ERROR, "wrong communication point");
    assert!(
        f.log.last().contains("currentCommunicationPoint"),
        "{}",
        f.log.last()
    );
    f.resume(ready);
    for h in [0.0, f64::NAN, -1.0] {
        assert_eq!(f.step(0.0, h), ERROR, "h = {h}");
        f.resume(ready);
    }
    assert_eq!(f.step(0.0, 0.1), OK);
    let stepped = f.save();
    // Fixed parameter after initialization; output; calculated parameter.
    assert_eq!(f.set(vr::M, 2.0), ERROR);
    assert!(
        f.log
            .last()
            .contains("m (parameter, fixed) can only be set in"),
        "{}",
        f.log.last()
    );
    f.resume(stepped);
    assert_eq!(f.set(vr::X, 2.0), ERROR);
    assert!(
        f.log.last().contains("x has causality output"),
        "{}",
        f.log.last()
    );
    f.resume(stepped);
    assert_eq!(f.set(vr::F0, 2.0), ERROR);
    f.resume(stepped);
    // Tunable parameter and input may be set.
    assert_eq!(
        unsafe { abi::set_integer::<M>(f.c, &vr::MAX_STEP_MS, 1, &500) },
        OK
    );
    assert_eq!(f.set(vr::F, 1.0), OK);
    // Discard: step larger than max_step_ms.
    let x = f.get(vr::X);
    assert_eq!(f.step(0.1, 1.0), DISCARD);
    assert_eq!(f.get(vr::X), x);
    let failed = f.save();
    assert_eq!(f.step(0.1, 0.1), ERROR, "StepFailed: no further steps");
    f.resume(failed);
    // StepFailed allows fmi2Terminate (FMI 2.0 section 4.2.4).
    assert_eq!(unsafe { abi::terminate::<M>(f.c) }, OK);
}

#[test]
fn stop_time_is_enforced() {
    let f = new_fmu();
    unsafe {
        assert_eq!(abi::setup_experiment::<M>(f.c, 1, 1e-6, 0.0, 1, 1.0), OK);
        assert_eq!(abi::enter_initialization_mode::<M>(f.c), OK);
        assert_eq!(abi::exit_initialization_mode::<M>(f.c), OK);
    }
    assert_eq!(f.step(0.0, 0.75), OK);
    let at = f.save();
    assert_eq!(f.step(0.75, 0.5), ERROR);
    assert!(f.log.last().contains("stopTime"));
    f.resume(at);
    assert_eq!(f.step(0.75, 0.25), OK);
}

#[test]
fn bad_values_and_references() {
    let f = new_fmu();
    let fresh = f.save();
    assert_eq!(f.set(vr::K, f64::NAN), ERROR);
    assert_eq!(f.log.last(), "fmi2SetReal: k = NaN is not finite");
    f.resume(fresh);
    assert_eq!(f.set(vr::K, -1.0), ERROR);
    assert!(
        f.log.last().contains("k = -1 N/m is below its minimum"),
        "{}",
        f.log.last()
    );
    f.resume(fresh);
    assert_eq!(f.set(99, 1.0), ERROR);
    assert_eq!(f.log.last(), "fmi2SetReal: unknown value reference 99");
    f.resume(fresh);
    let mut i = 0;
    assert_eq!(
        unsafe { abi::get_integer::<M>(f.c, &vr::K, 1, &mut i) },
        ERROR
    );
    assert!(f
        .log
        .last()
        .contains("variable k (value reference 1) is of type Real, not Integer"));
    f.resume(fresh);
    assert_eq!(
        unsafe { abi::set_integer::<M>(f.c, &vr::MAX_STEP_MS, 1, &0) },
        ERROR
    );
    assert!(f.log.last().contains("below its minimum 1"));
    f.resume(fresh);
    // All or nothing: the second value is bad, so the first is not applied either.
    let vrs = [vr::M, vr::K];
    let vals = [2.0, -5.0];
    assert_eq!(
        unsafe { abi::set_real::<M>(f.c, vrs.as_ptr(), 2, vals.as_ptr()) },
        ERROR
    );
    // Read in state Error (allowed for debugging, FMI 2.0 section 4.2.4), before the restore.
    assert_eq!(f.get(vr::M), 1.0);
    f.resume(fresh);
    let vals = [2.0, 5.0];
    assert_eq!(
        unsafe { abi::set_real::<M>(f.c, vrs.as_ptr(), 2, vals.as_ptr()) },
        OK
    );
    assert_eq!(f.get(vr::M), 2.0);
    // Outputs cannot be read before initialization; parameters can.
    let mut x = 0.0;
    assert_eq!(unsafe { abi::get_real::<M>(f.c, &vr::X, 1, &mut x) }, ERROR);
    f.resume(fresh);
    // Booleans: nonzero is true.
    assert_eq!(
        unsafe { abi::set_boolean::<M>(f.c, &vr::FROZEN, 1, &7) },
        OK
    );
    let mut b = 0;
    assert_eq!(
        unsafe { abi::get_boolean::<M>(f.c, &vr::FROZEN, 1, &mut b) },
        OK
    );
    assert_eq!(b, 1);
    // Strings: the oscillator has none (tests/strings.rs drives a model that has).
    let mut s: sys::fmi2String = null();
    assert_eq!(
        unsafe { abi::get_string::<M>(f.c, null(), 0, null_mut()) },
        OK
    );
    assert_eq!(
        unsafe { abi::get_string::<M>(f.c, &vr::K, 1, &mut s) },
        ERROR
    );
    f.resume(fresh);
    assert_eq!(unsafe { abi::get_string::<M>(f.c, &77, 1, &mut s) }, ERROR);
    assert_eq!(f.log.last(), "fmi2GetString: unknown value reference 77");
    f.resume(fresh);
    assert_eq!(
        unsafe {
            abi::get_directional_derivative::<M>(f.c, null(), 0, null(), 0, null(), null_mut())
        },
        ERROR
    );
}

#[test]
fn null_pointers() {
    let f = new_fmu();
    unsafe {
        assert_eq!(abi::do_step::<M>(null_mut(), 0.0, 0.1, 0), ERROR);
        assert_eq!(abi::get_real::<M>(null_mut(), null(), 0, null_mut()), ERROR);
        abi::free_instance::<M>(null_mut());
        assert_eq!(
            abi::get_real::<M>(f.c, null(), 0, null_mut()),
            OK,
            "nvr = 0 allows NULL arrays"
        );
        let fresh = f.save();
        assert_eq!(abi::get_real::<M>(f.c, null(), 1, null_mut()), ERROR);
        assert_eq!(f.log.last(), "fmi2GetReal: vr is NULL but its length is 1");
        f.resume(fresh);
        assert_eq!(abi::set_real::<M>(f.c, &vr::K, 1, null()), ERROR);
        assert!(f.log.last().contains("is NULL"), "{}", f.log.last());
        f.resume(fresh);
        assert_eq!(abi::get_fmu_state::<M>(f.c, null_mut()), ERROR);
        assert!(f.log.last().contains("is NULL"), "{}", f.log.last());
        f.resume(fresh);
        assert_eq!(abi::set_fmu_state::<M>(f.c, null_mut()), ERROR);
        f.resume(fresh);
        assert_eq!(abi::set_debug_logging::<M>(f.c, 1, 1, null()), ERROR);
        assert!(f.log.last().contains("is NULL"), "{}", f.log.last());
        f.resume(fresh);
        let cb = callbacks(&f.log);
        let g = CString::new(guid::<M>()).unwrap();
        assert!(abi::instantiate::<M>(null(), 1, g.as_ptr(), null(), &cb, 0, 0).is_null());
        assert!(f.log.last().contains("instanceName is NULL"));
        assert!(abi::instantiate::<M>(c"x".as_ptr(), 1, null(), null(), &cb, 0, 0).is_null());
        assert!(
            abi::instantiate::<M>(c"x".as_ptr(), 1, g.as_ptr(), null(), null(), 0, 0).is_null()
        );
        // A NULL logger is never called.
        let quiet = sys::fmi2CallbackFunctions { logger: None, ..cb };
        let c = abi::instantiate::<M>(c"q".as_ptr(), 1, g.as_ptr(), null(), &quiet, 0, 1);
        assert!(!c.is_null());
        assert_eq!(abi::do_step::<M>(c, 0.0, 1.0, 0), ERROR);
        abi::free_instance::<M>(c);
    }
}

#[test]
fn guid_and_type_mismatch() {
    let (c, log, _cb) = instantiate_with("{00000000-0000-0000-0000-000000000000}", 1, false);
    assert!(c.is_null());
    let m = log.last();
    assert!(
        m.contains("GUID mismatch")
            && m.contains("{00000000-0000-0000-0000-000000000000}")
            && m.contains(&guid::<M>()),
        "{m}"
    );
    // fmi2Type has two values: 0 = fmi2ModelExchange, 1 = fmi2CoSimulation.
    let (c, log, _cb) = instantiate_with(&guid::<M>(), 7, false);
    assert!(c.is_null());
    assert!(log.last().contains("fmuType = 7"), "{}", log.last());
}

#[test]
fn logger_gets_environment_name_and_category() {
    let f = new_fmu();
    f.set(99, 0.0);
    let recs = f.log.records.lock().unwrap();
    let env = &*f.log as *const Log as usize;
    assert!(!recs.is_empty());
    for (e, name, status, cat, _) in recs.iter() {
        assert_eq!(*e, env);
        assert_eq!(name, "inst1");
        assert_eq!(*status, ERROR);
        assert_eq!(cat, "logStatusError");
    }
}

#[test]
fn debug_logging_filter() {
    let f = new_fmu();
    let cats = [c"logCalls".as_ptr()];
    unsafe {
        assert_eq!(abi::set_debug_logging::<M>(f.c, 1, 1, cats.as_ptr()), OK);
        f.log.clear();
        f.get(vr::K);
        assert!(f
            .log
            .messages()
            .iter()
            .any(|m| m.contains("fmi2GetReal called")));
        let err = [c"logStatusError".as_ptr()];
        assert_eq!(abi::set_debug_logging::<M>(f.c, 0, 0, null()), OK);
        f.log.clear();
        f.get(vr::K);
        f.set(99, 0.0);
        assert!(f.log.messages().is_empty(), "{:?}", f.log.messages());
        assert_eq!(abi::set_debug_logging::<M>(f.c, 1, 1, err.as_ptr()), OK);
        f.set(99, 0.0);
        assert_eq!(f.log.messages().len(), 1);
        let bad = [c"logCalls".as_ptr(), c"nonsense".as_ptr()];
        assert_eq!(abi::set_debug_logging::<M>(f.c, 1, 2, bad.as_ptr()), ERROR);
        assert!(f.log.last().contains("unknown log category \"nonsense\""));
        f.log.clear();
        f.get(vr::K);
        assert!(
            f.log.messages().is_empty(),
            "a rejected call enables nothing"
        );
    }
}

#[test]
fn message_hashes_are_escaped() {
    let f = new_fmu();
    let cats = [c"nope#1%s".as_ptr()];
    assert_eq!(
        unsafe { abi::set_debug_logging::<M>(f.c, 1, 1, cats.as_ptr()) },
        ERROR
    );
    assert!(f.log.last().contains("nope##1%%s"), "{}", f.log.last());
}

fn serialize(f: &Fmu, s: sys::fmi2FMUstate) -> Vec<u8> {
    let mut n = 0usize;
    assert_eq!(
        unsafe { abi::serialized_fmu_state_size::<M>(f.c, s, &mut n) },
        OK
    );
    let mut buf = vec![0 as c_char; n];
    assert_eq!(
        unsafe { abi::serialize_fmu_state::<M>(f.c, s, buf.as_mut_ptr(), n) },
        OK
    );
    buf.into_iter().map(|b| b as u8).collect()
}

#[test]
fn fmu_state_roundtrip_bit_for_bit() {
    let f = new_fmu();
    f.init();
    f.set(vr::F, 0.5);
    let rate = 0.25;
    assert_eq!(
        unsafe { abi::set_real_input_derivatives::<M>(f.c, &vr::F, 1, &1, &rate) },
        OK
    );
    let ready = f.save();
    assert_eq!(
        unsafe { abi::set_real_input_derivatives::<M>(f.c, &vr::F, 1, &2, &rate) },
        ERROR
    );
    f.resume(ready);
    assert_eq!(
        unsafe { abi::set_real_input_derivatives::<M>(f.c, &vr::X, 1, &1, &rate) },
        ERROR
    );
    f.resume(ready);
    for n in 0..10 {
        assert_eq!(f.step(n as f64 * 0.1, 0.1), OK);
    }
    let mut s: sys::fmi2FMUstate = null_mut();
    assert_eq!(unsafe { abi::get_fmu_state::<M>(f.c, &mut s) }, OK);
    assert!(!s.is_null());
    let bytes = serialize(&f, s);
    let run = |from: f64| {
        let mut out = Vec::new();
        for n in 0..10 {
            assert_eq!(f.step(from + n as f64 * 0.1, 0.1), OK);
            out.push(f.get(vr::X).to_bits());
        }
        out
    };
    let first = run(1.0);
    assert_eq!(unsafe { abi::set_fmu_state::<M>(f.c, s) }, OK);
    assert_eq!(run(1.0), first);
    // Deserialize into a new state and restore it.
    let mut s2: sys::fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe {
            abi::deserialize_fmu_state::<M>(f.c, bytes.as_ptr().cast(), bytes.len(), &mut s2)
        },
        OK
    );
    assert_eq!(serialize(&f, s2), bytes);
    assert_eq!(unsafe { abi::set_fmu_state::<M>(f.c, s2) }, OK);
    assert_eq!(run(1.0), first);
    // Output derivatives.
    let mut d = 0.0;
    assert_eq!(
        unsafe { abi::get_real_output_derivatives::<M>(f.c, &vr::X, 1, &1, &mut d) },
        OK
    );
    assert_eq!(d, f.get(vr::V));
    assert_eq!(
        unsafe { abi::get_real_output_derivatives::<M>(f.c, &vr::X, 1, &2, &mut d) },
        ERROR
    );
    // From here the instance is in state Error, where the output derivatives and the FMU
    // state functions are still allowed (FMI 2.0 section 4.2.4): their own checks are tested.
    assert_eq!(
        unsafe { abi::get_real_output_derivatives::<M>(f.c, &vr::K, 1, &1, &mut d) },
        ERROR
    );
    // A foreign pointer is rejected, not dereferenced.
    let mut foreign = 0u64;
    assert_eq!(
        unsafe { abi::set_fmu_state::<M>(f.c, (&mut foreign as *mut u64).cast()) },
        ERROR
    );
    assert!(f.log.last().contains("was not created by this instance"));
    // Free sets NULL; freeing again is a no-op; the freed pointer is rejected.
    let old = s;
    assert_eq!(unsafe { abi::free_fmu_state::<M>(f.c, &mut s) }, OK);
    assert!(s.is_null());
    assert_eq!(unsafe { abi::free_fmu_state::<M>(f.c, &mut s) }, OK);
    assert_eq!(unsafe { abi::set_fmu_state::<M>(f.c, old) }, ERROR);
    // Another instance does not accept this instance's state.
    let g = new_fmu();
    assert_eq!(unsafe { abi::set_fmu_state::<M>(g.c, s2) }, ERROR);
    // ... but accepts its serialized bytes.
    let mut s3: sys::fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe {
            abi::deserialize_fmu_state::<M>(g.c, bytes.as_ptr().cast(), bytes.len(), &mut s3)
        },
        OK
    );
    assert_eq!(unsafe { abi::set_fmu_state::<M>(g.c, s3) }, OK);
    assert_eq!(g.get(vr::X).to_bits(), {
        assert_eq!(unsafe { abi::set_fmu_state::<M>(f.c, s2) }, OK);
        f.get(vr::X).to_bits()
    });
}

#[test]
fn corrupted_and_truncated_states_are_rejected() {
    let f = new_fmu();
    f.init();
    let mut s: sys::fmi2FMUstate = null_mut();
    assert_eq!(unsafe { abi::get_fmu_state::<M>(f.c, &mut s) }, OK);
    let bytes = serialize(&f, s);
    let try_load = |b: &[u8]| {
        let mut t: sys::fmi2FMUstate = null_mut();
        let st =
            unsafe { abi::deserialize_fmu_state::<M>(f.c, b.as_ptr().cast(), b.len(), &mut t) };
        (st, t)
    };
    for n in 0..bytes.len() {
        let (st, t) = try_load(&bytes[..n]);
        assert_eq!(st, ERROR, "truncated to {n}");
        assert!(t.is_null());
    }
    for i in 0..bytes.len() {
        let mut b = bytes.clone();
        b[i] ^= 0x40;
        assert_eq!(try_load(&b).0, ERROR, "flipped byte {i}");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(try_load(&longer).0, ERROR);
    let mut b = bytes.clone();
    b[0] = b'X';
    try_load(&b);
    assert!(f.log.last().contains("wrong magic"), "{}", f.log.last());
    assert_eq!(try_load(&bytes).0, OK);
    // Serializing into a buffer of the wrong size is rejected.
    let mut buf = vec![0 as c_char; bytes.len() - 1];
    assert_eq!(
        unsafe { abi::serialize_fmu_state::<M>(f.c, s, buf.as_mut_ptr(), buf.len()) },
        ERROR
    );
}

#[test]
fn exported_symbols_are_the_fmi_functions() {
    let names: Vec<&str> = fmi_layer::EXPORTED_FUNCTIONS.to_vec();
    // FMI 2.0: the common functions and those of Co-Simulation (34) and Model Exchange (10).
    assert_eq!(names.len(), 44);
    assert!(names.contains(&"fmi2GetDerivatives") && names.contains(&"fmi2DoStep"));
    assert_eq!(unsafe { CStr::from_ptr(abi::get_version()) }, c"2.0");
    assert_eq!(
        unsafe { CStr::from_ptr(abi::get_types_platform()) },
        c"default"
    );
    let _ = M::new();
}
