//! String variables through both ABI fronts, as an importer calls them: a model with a fixed
//! and a tunable String parameter and a String output that joins them. The expectations are
//! the standard's: FMI 2.0 section 2.1.7 (get/set, the returned strings owned by the FMU) and
//! section 2.2.7 (`<String start="..."/>`), FMI 3.0 (`fmi3GetString` /
//! `fmi3SetString` with `nValues`, and `<String><Start value="..."/></String>`),
//! and the state rules of both (a fixed parameter only before the end of initialization).

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi_layer::bytes::{Reader, Writer};
use fmi_layer::fmi2::abi::{self, sys};
use fmi_layer::fmi3::abi as abi3;
use fmi_layer::state::Interface;
use fmi_layer::table::{
    string, Causality, DefaultExperiment, Initial, Kind, ModelInfo, Variability, Variable,
    STRING_MAX_BYTES,
};
use fmi_layer::{check_table, guid, Model, ModelError, ModelResult};

const LABEL: u32 = 1;
const NOTE: u32 = 2;
const JOINED: u32 = 3;
const X: u32 = 4;
const NOTE_START: &str = "a & b < c > \"d\" 'e'";

static VARIABLES: [Variable; 4] = [
    Variable {
        name: "label",
        value_reference: LABEL,
        kind: string("plain"),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        description: "A fixed String parameter",
        depends_on: &[],
    },
    Variable {
        name: "note",
        value_reference: NOTE,
        kind: string(NOTE_START),
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        initial: None,
        description: "A tunable String parameter whose start value needs XML escaping",
        depends_on: &[],
    },
    Variable {
        name: "joined",
        value_reference: JOINED,
        kind: Kind::String { start: None },
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: Some(Initial::Calculated),
        description: "label|note",
        depends_on: &[],
    },
    Variable {
        name: "x",
        value_reference: X,
        kind: Kind::Real {
            start: Some(0.0),
            unit: None,
            min: None,
            max: None,
        },
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        description: "A Real, for type mismatches",
        depends_on: &[],
    },
];

static INFO: ModelInfo = ModelInfo {
    model_name: "Labels",
    model_identifier: "Labels",
    description: "String variables",
    author: "test",
    version: "1",
    units: &[],
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.1,
    },
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    documentation_html: "",
    model_exchange: false,
    continuous_states: &[],
    provides_directional_derivative: false,
    linear: false,
};

#[derive(Clone, Debug, PartialEq)]
struct Labels {
    label: String,
    note: String,
    x: f64,
}

impl Model for Labels {
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn variables() -> &'static [Variable] {
        &VARIABLES
    }
    fn new() -> Self {
        Labels {
            label: "plain".into(),
            note: NOTE_START.into(),
            x: 0.0,
        }
    }
    fn get_real(&self, vr: u32) -> ModelResult<f64> {
        match vr {
            X => Ok(self.x),
            _ => Err(ModelError::error(format!("no Real {vr}"))),
        }
    }
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        match vr {
            X => {
                self.x = value;
                Ok(())
            }
            _ => Err(ModelError::error(format!("no Real {vr}"))),
        }
    }
    fn get_string(&self, vr: u32) -> ModelResult<String> {
        match vr {
            LABEL => Ok(self.label.clone()),
            NOTE => Ok(self.note.clone()),
            JOINED => Ok(format!("{}|{}", self.label, self.note)),
            _ => Err(ModelError::error(format!("no String {vr}"))),
        }
    }
    fn set_string(&mut self, vr: u32, value: &str) -> ModelResult<()> {
        if value == "refused" {
            return Err(ModelError::error("the model refuses \"refused\""));
        }
        match vr {
            LABEL => self.label = value.to_string(),
            NOTE => self.note = value.to_string(),
            _ => return Err(ModelError::error(format!("no settable String {vr}"))),
        }
        Ok(())
    }
    fn initialize(&mut self, _start_time: f64) -> ModelResult<()> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64) -> ModelResult<()> {
        Ok(())
    }
    fn serialize(&self) -> Vec<u8> {
        let mut w = Writer::default();
        w.str(&self.label);
        w.str(&self.note);
        w.f64(self.x);
        w.0
    }
    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        let mut r = Reader::new(bytes);
        let m = (|| -> Result<Labels, String> {
            let label = r.str("label")?;
            let note = r.str("note")?;
            let x = r.f64("x")?;
            r.finish()?;
            Ok(Labels { label, note, x })
        })()
        .map_err(ModelError::error)?;
        Ok(m)
    }
}

type M = Labels;

const OK: u32 = sys::fmi2Status_fmi2OK;
const ERROR: u32 = sys::fmi2Status_fmi2Error;

#[derive(Default)]
struct Log(Mutex<Vec<String>>);

impl Log {
    fn last(&self) -> String {
        self.0.lock().unwrap().last().cloned().unwrap_or_default()
    }
}

unsafe extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    _status: u32,
    _cat: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: the environment is the test's `Log`; the message is NUL-terminated.
    let log = unsafe { &*(env as *const Log) };
    let m = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    log.0.lock().unwrap().push(m);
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

fn new_fmu() -> Fmu {
    type Fixed =
        unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char);
    let log = Box::<Log>::default();
    // SAFETY: on x86-64 and aarch64 SysV a non-variadic callee with the fixed parameters is
    // called correctly through a variadic pointer when no variadic arguments are passed.
    let variadic = unsafe {
        std::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(
                *mut c_void,
                *const c_char,
                u32,
                *const c_char,
                *const c_char,
                ...
            ),
        >(logger as Fixed)
    };
    let cb = Box::new(sys::fmi2CallbackFunctions {
        logger: Some(variadic),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &*log as *const Log as *mut c_void,
    });
    let name = CString::new("labels").unwrap();
    let g = CString::new(guid::<M>()).unwrap();
    let c = unsafe {
        abi::instantiate::<M>(
            name.as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            null(),
            &*cb,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "{}", log.last());
    Fmu { c, log, _cb: cb }
}

impl Fmu {
    fn get(&self, vr: u32) -> String {
        let mut p: sys::fmi2String = null();
        assert_eq!(
            unsafe { abi::get_string::<M>(self.c, &vr, 1, &mut p) },
            OK,
            "{}",
            self.log.last()
        );
        unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
    }
    fn get_ptr(&self, vr: u32) -> sys::fmi2String {
        let mut p: sys::fmi2String = null();
        assert_eq!(unsafe { abi::get_string::<M>(self.c, &vr, 1, &mut p) }, OK);
        p
    }
    fn set(&self, vrs: &[u32], values: &[*const c_char]) -> u32 {
        assert_eq!(vrs.len(), values.len());
        unsafe { abi::set_string::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    fn set1(&self, vr: u32, value: &str) -> u32 {
        let c = CString::new(value).unwrap();
        self.set(&[vr], &[c.as_ptr()])
    }
    fn init(&self) {
        unsafe {
            assert_eq!(abi::setup_experiment::<M>(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(abi::enter_initialization_mode::<M>(self.c), OK);
            assert_eq!(abi::exit_initialization_mode::<M>(self.c), OK);
        }
    }
    /// An FMU state of the instance as it is now (freed with the instance).
    fn save(&self) -> sys::fmi2FMUstate {
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(unsafe { abi::get_fmu_state::<M>(self.c, &mut s) }, OK);
        s
    }
    /// After an fmi2Error the instance is in state Error (FMI 2.0 section 2.1.3): a setter is
    /// refused as an illegal call sequence. Restoring `saved`, an FMU state taken before the
    /// error, brings the run back.
    fn resume(&self, saved: sys::fmi2FMUstate) {
        assert_eq!(self.set1(NOTE, "in error"), ERROR);
        assert!(
            self.log.last().contains("called in state Error"),
            "{}",
            self.log.last()
        );
        assert_eq!(unsafe { abi::set_fmu_state::<M>(self.c, saved) }, OK);
    }
}

/// The attribute `attr` of the first element `element` whose `name` is `name`, unescaped.
fn xml_string_start(xml: &str, name: &str, fmi3: bool) -> Option<String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut inside = false;
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) | Event::Empty(e) => {
                let attr = |key: &str| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == key)
                        .map(|a| {
                            a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                                .unwrap()
                                .into_owned()
                        })
                };
                let tag = e.name().as_ref().to_string();
                if attr("name").as_deref() == Some(name) {
                    inside = true;
                    if fmi3 && tag != "String" {
                        return None;
                    }
                    continue;
                }
                if inside {
                    match (fmi3, tag.as_str()) {
                        (false, "String") => return attr("start"),
                        (true, "Start") => return attr("value"),
                        _ => return None,
                    }
                }
            }
            Event::Eof => return None,
            _ => {}
        }
    }
}

#[test]
fn the_table_checks_and_both_model_descriptions_declare_escaped_start_values() {
    check_table::<M>().unwrap();
    let two = fmi_layer::fmi2::model_description_xml::<M>();
    let three = fmi_layer::fmi3::model_description_xml::<M>();
    // The raw text must not carry the markup characters: the parser reads back the original.
    assert!(!two.contains(NOTE_START) && !three.contains(NOTE_START));
    assert_eq!(
        xml_string_start(&two, "note", false).as_deref(),
        Some(NOTE_START)
    );
    assert_eq!(
        xml_string_start(&three, "note", true).as_deref(),
        Some(NOTE_START)
    );
    assert_eq!(
        xml_string_start(&two, "label", false).as_deref(),
        Some("plain")
    );
    assert_eq!(
        xml_string_start(&three, "label", true).as_deref(),
        Some("plain")
    );
    // A calculated output has no start value in either schema.
    assert!(two.contains("<String/>"), "{two}");
    assert_eq!(xml_string_start(&three, "joined", true), None);
    assert!(three.contains("name=\"joined\""));
    // The documentation lists the String variables with their start values.
    let html = fmi_layer::documentation_html::<M>();
    assert!(
        html.contains("<td>String</td><td>&quot;plain&quot;</td>"),
        "{html}"
    );
}

#[test]
fn a_table_with_a_bad_string_start_is_refused() {
    #[derive(Clone)]
    struct Bad;
    static BAD: [Variable; 1] = [Variable {
        name: "s",
        value_reference: 0,
        kind: Kind::String {
            start: Some("nul\0inside"),
        },
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        description: "bad",
        depends_on: &[],
    }];
    impl Model for Bad {
        fn info() -> &'static ModelInfo {
            &INFO
        }
        fn variables() -> &'static [Variable] {
            &BAD
        }
        fn new() -> Self {
            Bad
        }
        fn get_real(&self, _: u32) -> ModelResult<f64> {
            Ok(0.0)
        }
        fn set_real(&mut self, _: u32, _: f64) -> ModelResult<()> {
            Ok(())
        }
        fn initialize(&mut self, _: f64) -> ModelResult<()> {
            Ok(())
        }
        fn do_step(&mut self, _: f64, _: f64) -> ModelResult<()> {
            Ok(())
        }
        fn serialize(&self) -> Vec<u8> {
            Vec::new()
        }
        fn deserialize(_: &[u8]) -> ModelResult<Self> {
            Ok(Bad)
        }
    }
    let problems = check_table::<Bad>().unwrap_err();
    assert!(
        problems
            .iter()
            .any(|p| p.contains("s: start value contains a NUL byte")),
        "{problems:?}"
    );
}

#[test]
fn strings_round_trip_and_follow_the_state_rules() {
    let f = new_fmu();
    // Start values, readable in Instantiated (parameters).
    assert_eq!(f.get(LABEL), "plain");
    assert_eq!(f.get(NOTE), NOTE_START);
    // A calculated output is not readable before initialization.
    let mut p: sys::fmi2String = null();
    let fresh = f.save();
    assert_eq!(
        unsafe { abi::get_string::<M>(f.c, &JOINED, 1, &mut p) },
        ERROR
    );
    assert!(f.log.last().contains("joined"), "{}", f.log.last());
    f.resume(fresh);
    // Non-ASCII UTF-8 goes through unchanged.
    assert_eq!(f.set1(LABEL, "/tmp/Grüße/DISCON.IN"), OK);
    assert_eq!(f.get(LABEL), "/tmp/Grüße/DISCON.IN");
    // Several at once.
    let (a, b) = (CString::new("A").unwrap(), CString::new("").unwrap());
    assert_eq!(f.set(&[LABEL, NOTE], &[a.as_ptr(), b.as_ptr()]), OK);
    f.init();
    assert_eq!(f.get(JOINED), "A|");
    let ready = f.save();
    // After initialization: the fixed parameter is refused, the tunable one accepted.
    assert_eq!(f.set1(LABEL, "late"), ERROR);
    assert!(
        f.log
            .last()
            .contains("fmi2SetString: variable label (parameter, fixed) can only be set in Instantiated or InitializationMode"),
        "{}",
        f.log.last()
    );
    assert_eq!(f.get(LABEL), "A");
    f.resume(ready);
    assert_eq!(f.set1(NOTE, "tuned"), OK);
    assert_eq!(f.get(JOINED), "A|tuned");
    // An output cannot be set.
    assert_eq!(f.set1(JOINED, "x"), ERROR);
    assert!(f.log.last().contains("joined has causality output"));
}

#[test]
fn misuse_returns_fmi2error_naming_the_variable_and_changes_nothing() {
    let f = new_fmu();
    let fresh = f.save();
    let good = CString::new("good").unwrap();
    // NULL arrays with n > 0.
    assert_eq!(
        unsafe { abi::set_string::<M>(f.c, null(), 1, &good.as_ptr()) },
        ERROR
    );
    assert_eq!(
        f.log.last(),
        "fmi2SetString: vr is NULL but its length is 1"
    );
    f.resume(fresh);
    assert_eq!(
        unsafe { abi::set_string::<M>(f.c, &LABEL, 1, null()) },
        ERROR
    );
    assert_eq!(
        f.log.last(),
        "fmi2SetString: value is NULL but its length is 1"
    );
    f.resume(fresh);
    assert_eq!(
        unsafe { abi::get_string::<M>(f.c, &LABEL, 1, null_mut()) },
        ERROR
    );
    assert_eq!(
        f.log.last(),
        "fmi2GetString: value is NULL but its length is 1"
    );
    f.resume(fresh);
    // Empty calls are fine, with or without arrays.
    assert_eq!(unsafe { abi::set_string::<M>(f.c, null(), 0, null()) }, OK);
    assert_eq!(
        unsafe { abi::get_string::<M>(f.c, null(), 0, null_mut()) },
        OK
    );
    // A NULL element: named, and the other element is not applied either (all or nothing).
    assert_eq!(f.set(&[LABEL, NOTE], &[good.as_ptr(), null()]), ERROR);
    assert_eq!(
        f.log.last(),
        "fmi2SetString: note: value[1] is a NULL string"
    );
    assert_eq!(f.get(LABEL), "plain");
    f.resume(fresh);
    // Invalid UTF-8.
    let latin1 = CString::new(vec![b'G', 0xfc, b'r']).unwrap();
    assert_eq!(f.set(&[NOTE], &[latin1.as_ptr()]), ERROR);
    assert_eq!(
        f.log.last(),
        "fmi2SetString: note: value is not valid UTF-8 (invalid byte at offset 1)"
    );
    f.resume(fresh);
    // Too long: STRING_MAX_BYTES is accepted, one more byte is not.
    let longest = "x".repeat(STRING_MAX_BYTES);
    assert_eq!(f.set1(NOTE, &longest), OK);
    assert_eq!(f.get(NOTE), longest);
    let longest_set = f.save();
    let too_long = "y".repeat(STRING_MAX_BYTES + 1);
    assert_eq!(f.set1(NOTE, &too_long), ERROR);
    assert_eq!(
        f.log.last(),
        format!(
            "fmi2SetString: note: value of {} bytes is longer than {STRING_MAX_BYTES} bytes",
            STRING_MAX_BYTES + 1
        )
    );
    assert_eq!(f.get(NOTE), longest);
    f.resume(longest_set);
    // Type mismatches both ways, unknown value references.
    assert_eq!(f.set1(X, "1.0"), ERROR);
    assert_eq!(
        f.log.last(),
        "fmi2SetString: variable x (value reference 4) is of type Real, not String"
    );
    f.resume(fresh);
    let mut r = 0.0;
    assert_eq!(unsafe { abi::get_real::<M>(f.c, &LABEL, 1, &mut r) }, ERROR);
    assert_eq!(
        f.log.last(),
        "fmi2GetReal: variable label (value reference 1) is of type String, not Real"
    );
    f.resume(fresh);
    assert_eq!(f.set1(99, "a"), ERROR);
    assert_eq!(f.log.last(), "fmi2SetString: unknown value reference 99");
    f.resume(fresh);
    let mut p: sys::fmi2String = null();
    assert_eq!(unsafe { abi::get_string::<M>(f.c, &99, 1, &mut p) }, ERROR);
    assert_eq!(f.log.last(), "fmi2GetString: unknown value reference 99");
    f.resume(fresh);
    assert!(p.is_null(), "nothing is written on error");
    // The model refuses a value: the variable is named, nothing of the call is applied.
    let refused = CString::new("refused").unwrap();
    assert_eq!(
        f.set(&[LABEL, NOTE], &[good.as_ptr(), refused.as_ptr()]),
        ERROR
    );
    assert_eq!(
        f.log.last(),
        "fmi2SetString: note: the model refuses \"refused\""
    );
    f.resume(fresh);
    assert_eq!(f.get(LABEL), "plain");
}

#[test]
fn returned_pointers_stay_valid_until_the_same_variable_is_read_with_a_new_value() {
    let f = new_fmu();
    let first = f.get_ptr(LABEL);
    // Other calls, a set of the same variable included, leave the returned string alone.
    assert_eq!(f.set1(NOTE, "other"), OK);
    let _ = f.get_ptr(NOTE);
    assert_eq!(f.set1(LABEL, "second"), OK);
    assert_eq!(unsafe { CStr::from_ptr(first) }.to_str().unwrap(), "plain");
    // Reading an unchanged value again returns the same pointer.
    assert_eq!(f.get_ptr(NOTE), f.get_ptr(NOTE));
    // Reading the changed value gives the new text.
    let second = f.get_ptr(LABEL);
    assert_eq!(
        unsafe { CStr::from_ptr(second) }.to_str().unwrap(),
        "second"
    );
    // Several at once, the same variable twice: both point to the same current value.
    let vrs = [LABEL, LABEL, NOTE];
    let mut out = [null(); 3];
    assert_eq!(
        unsafe { abi::get_string::<M>(f.c, vrs.as_ptr(), 3, out.as_mut_ptr()) },
        OK
    );
    let texts: Vec<&str> = out
        .iter()
        .map(|&p| unsafe { CStr::from_ptr(p) }.to_str().unwrap())
        .collect();
    assert_eq!(texts, ["second", "second", "other"]);
}

#[test]
fn fmu_states_restore_and_serialize_the_strings_the_model_serializes() {
    let f = new_fmu();
    assert_eq!(f.set1(LABEL, "before"), OK);
    let mut s: sys::fmi2FMUstate = null_mut();
    assert_eq!(unsafe { abi::get_fmu_state::<M>(f.c, &mut s) }, OK);
    assert_eq!(f.set1(LABEL, "after"), OK);
    assert_eq!(unsafe { abi::set_fmu_state::<M>(f.c, s) }, OK);
    assert_eq!(f.get(LABEL), "before");
    let mut size = 0;
    assert_eq!(
        unsafe { abi::serialized_fmu_state_size::<M>(f.c, s, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { abi::serialize_fmu_state::<M>(f.c, s, bytes.as_mut_ptr().cast(), size) },
        OK
    );
    assert_eq!(f.set1(LABEL, "after"), OK);
    let mut t: sys::fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { abi::deserialize_fmu_state::<M>(f.c, bytes.as_ptr().cast(), size, &mut t) },
        OK,
        "{}",
        f.log.last()
    );
    assert_eq!(unsafe { abi::set_fmu_state::<M>(f.c, t) }, OK);
    assert_eq!(f.get(LABEL), "before");
    unsafe {
        assert_eq!(abi::free_fmu_state::<M>(f.c, &mut s), OK);
        assert_eq!(abi::free_fmu_state::<M>(f.c, &mut t), OK);
    }
}

unsafe extern "C" fn logger3(
    env: *mut c_void,
    _status: u32,
    _cat: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: the environment is the test's `Log`; the message is NUL-terminated.
    let log = unsafe { &*(env as *const Log) };
    let m = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    log.0.lock().unwrap().push(m);
}

#[test]
fn the_fmi3_front_checks_counts_and_the_same_rules() {
    let log = Box::<Log>::default();
    let name = CString::new("labels3").unwrap();
    let token = CString::new(guid::<M>()).unwrap();
    let c = unsafe {
        abi3::instantiate::<M>(
            Interface::Fmi3Cs,
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            &*log as *const Log as *mut c_void,
            Some(logger3),
        )
    };
    assert!(!c.is_null(), "{}", log.last());
    let get = |vr: u32| {
        let mut p: *const c_char = null();
        assert_eq!(
            unsafe { abi3::get_string::<M>(c, &vr, 1, &mut p, 1) },
            OK,
            "{}",
            log.last()
        );
        unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
    };
    assert_eq!(get(NOTE), NOTE_START);
    let v = CString::new("three").unwrap();
    assert_eq!(
        unsafe { abi3::set_string::<M>(c, &LABEL, 1, &v.as_ptr(), 1) },
        OK
    );
    assert_eq!(get(LABEL), "three");
    // After an fmi3Error the instance is Terminated (FMI 3.0 section 2.3.1), where setters are
    // refused; restoring an FMU state taken before brings the run back.
    let mut saved: sys::fmi2FMUstate = null_mut();
    assert_eq!(unsafe { abi::get_fmu_state::<M>(c, &mut saved) }, OK);
    let resume = || {
        assert_eq!(
            unsafe { abi3::set_string::<M>(c, &LABEL, 1, &v.as_ptr(), 1) },
            ERROR
        );
        assert!(
            log.last().contains("called in state Terminated"),
            "{}",
            log.last()
        );
        assert_eq!(unsafe { abi::set_fmu_state::<M>(c, saved) }, OK);
    };
    // nValues must equal nValueReferences (every variable is a scalar).
    assert_eq!(
        unsafe { abi3::set_string::<M>(c, &LABEL, 1, &v.as_ptr(), 2) },
        ERROR
    );
    assert!(
        log.last()
            .starts_with("fmi3SetString: 1 value references but nValues = 2"),
        "{}",
        log.last()
    );
    resume();
    assert_eq!(
        unsafe { abi3::set_string::<M>(c, &LABEL, 1, &null(), 1) },
        ERROR
    );
    assert_eq!(
        log.last(),
        "fmi3SetString: label: value[0] is a NULL string"
    );
    resume();
    unsafe {
        assert_eq!(
            abi3::enter_initialization_mode::<M>(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(
            abi3::simple::<M>(
                c,
                fmi_layer::state::Func::ExitInitializationMode,
                fmi_layer::instance::Instance::<M>::exit_initialization_mode
            ),
            OK
        );
    }
    assert_eq!(get(JOINED), "three|".to_string() + NOTE_START);
    assert_eq!(
        unsafe { abi3::set_string::<M>(c, &LABEL, 1, &v.as_ptr(), 1) },
        ERROR
    );
    assert!(
        log.last()
            .contains("label (parameter, fixed) can only be set in"),
        "{}",
        log.last()
    );
    unsafe { abi::free_instance::<M>(c) };
}
