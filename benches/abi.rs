//! Cost of the FMI layer: ns per `fmi2DoStep` + `fmi2GetReal` of all 7 outputs through the C ABI
//! of the built FMU's shared library (loaded with `libloading`), beside the model core's bare
//! `Drivetrain::step` (+ outputs) in the same run, and `fmi2DoStep` alone at a fixed h, four
//! sizes in turn and a new h every step. Prints figures; asserts nothing about time.
//!
//! `cargo bench --bench abi` (build the FMU first: `cargo run --release -p fmu-build`; without it
//! the bench loads `target/release/libgearbox_fmu.so`, from `cargo build --release -p gearbox-fmu`).

use std::ffi::{c_char, c_int, c_void, CString};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::CallbackFunctions;
use fmi::traits::FmiImport;
use gearbox::{Drivetrain, Output, Parameters};

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const CallbackFunctions,
    c_int,
    c_int,
) -> *mut c_void;
type SetupExperiment = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
type Component = unsafe extern "C" fn(*mut c_void) -> c_int;
type FreeInstance = unsafe extern "C" fn(*mut c_void);
type GetSetReal = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int;
type SetReal = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int;
type SetInteger = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int) -> c_int;
type DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;

const Q1: f64 = 768.7e3;
const Q2: f64 = 7957.7;
// value references of the contract (src/fmu/table.rs)
const VR_Q: [u32; 2] = [1, 2];
const VR_OUT: [u32; 7] = [10, 11, 12, 13, 14, 15, 16];
const VR_MODEL: u32 = 100;

struct Lib {
    _import: Option<Fmi2Import>,
    lib: libloading::Library,
    guid: String,
    resources: String,
    source: String,
}

fn load() -> Lib {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let fmu = root.join("target/fmu/Gearbox.fmu");
    if fmu.is_file() {
        let imp = fmi::import::from_path::<Fmi2Import>(&fmu).expect("import Gearbox.fmu");
        let so = imp
            .archive_path()
            .join(imp.shared_lib_path("Gearbox").unwrap());
        let lib = unsafe { libloading::Library::new(&so) }.expect("load the FMU's library");
        let guid = imp.model_description().guid.clone();
        let resources = format!("file://{}/resources", imp.archive_path().display());
        return Lib {
            _import: Some(imp),
            lib,
            guid,
            resources,
            source: fmu.display().to_string(),
        };
    }
    let so = root.join("target/release/libgearbox_fmu.so");
    let lib = unsafe { libloading::Library::new(&so) }.unwrap_or_else(|e| {
        panic!(
            "neither target/fmu/Gearbox.fmu nor {} ({e}): run `cargo run --release -p fmu-build`",
            so.display()
        )
    });
    // the GUID is what the binary reports when a wrong one is passed; read it from the XML instead
    let xml = std::fs::read_to_string(root.join("modelDescription/modelDescription.xml"))
        .expect("modelDescription/modelDescription.xml");
    let i = xml.find("guid=\"").expect("guid attribute") + 6;
    let guid = xml[i..i + xml[i..].find('"').unwrap()].to_string();
    Lib {
        _import: None,
        lib,
        guid,
        resources: "file:///tmp".into(),
        source: so.display().to_string(),
    }
}

struct Fmu<'a> {
    c: *mut c_void,
    do_step: libloading::Symbol<'a, DoStep>,
    get_real: libloading::Symbol<'a, GetSetReal>,
    set_real: libloading::Symbol<'a, SetReal>,
    free: libloading::Symbol<'a, FreeInstance>,
    _callbacks: Box<CallbackFunctions>,
}

impl<'a> Fmu<'a> {
    fn new(l: &'a Lib, model: i32) -> Self {
        unsafe {
            let inst: libloading::Symbol<Instantiate> = l.lib.get(b"fmi2Instantiate").unwrap();
            let setup: libloading::Symbol<SetupExperiment> =
                l.lib.get(b"fmi2SetupExperiment").unwrap();
            let enter: libloading::Symbol<Component> =
                l.lib.get(b"fmi2EnterInitializationMode").unwrap();
            let exit: libloading::Symbol<Component> =
                l.lib.get(b"fmi2ExitInitializationMode").unwrap();
            let set_int: libloading::Symbol<SetInteger> = l.lib.get(b"fmi2SetInteger").unwrap();
            let callbacks = Box::<CallbackFunctions>::default();
            let name = CString::new("bench").unwrap();
            let guid = CString::new(l.guid.clone()).unwrap();
            let res = CString::new(l.resources.clone()).unwrap();
            let c = inst(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                res.as_ptr(),
                &*callbacks,
                0,
                0,
            );
            assert!(!c.is_null(), "fmi2Instantiate returned NULL");
            assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(set_int(c, &VR_MODEL, 1, &model), 0);
            let set_real: libloading::Symbol<SetReal> = l.lib.get(b"fmi2SetReal").unwrap();
            assert_eq!(set_real(c, VR_Q.as_ptr(), 2, [Q1, Q2].as_ptr()), 0);
            assert_eq!(enter(c), 0);
            assert_eq!(exit(c), 0);
            Fmu {
                c,
                do_step: l.lib.get(b"fmi2DoStep").unwrap(),
                get_real: l.lib.get(b"fmi2GetReal").unwrap(),
                set_real,
                free: l.lib.get(b"fmi2FreeInstance").unwrap(),
                _callbacks: callbacks,
            }
        }
    }
}

impl Drop for Fmu<'_> {
    fn drop(&mut self) {
        unsafe { (self.free)(self.c) }
    }
}

/// Best of 5 rounds of `n` iterations, ns per iteration.
fn time(n: usize, mut f: impl FnMut(usize)) -> f64 {
    for i in 0..n / 10 {
        f(i);
    }
    let mut best = f64::INFINITY;
    for r in 0..5 {
        let t0 = Instant::now();
        for i in 0..n {
            f(r * n + i);
        }
        best = best.min(t0.elapsed().as_nanos() as f64 / n as f64);
    }
    best
}

fn main() {
    let l = load();
    println!("FMI layer cost, shared library from {}", l.source);
    println!(
        "{:<34} {:>10} {:>10} {:>10} {:>10}",
        "case", "core ns", "FMI ns", "overhead", "FMI+set"
    );
    for (label, model, h) in [
        ("full model, exact, h = 1 ms", 2, 1e-3),
        ("full model, exact, h = 10 ms", 2, 1e-2),
        ("two-mass, exact, h = 1 ms", 1, 1e-3),
    ] {
        let n: usize = std::env::var("ABI_BENCH_STEPS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(200_000);
        let params = Parameters {
            model: if model == 1 {
                gearbox::ModelKind::TwoMass
            } else {
                gearbox::ModelKind::Full
            },
            ..Parameters::default()
        };
        let mut sim = Drivetrain::with_inputs(params, [Q1, Q2]).unwrap();
        let core = time(n, |_| {
            sim.step(black_box(h)).unwrap();
            black_box(sim.outputs());
        });
        let mut sim2 = Drivetrain::with_inputs(params, [Q1, Q2]).unwrap();
        let core_each = time(n, |_| {
            sim2.step(black_box(h)).unwrap();
            for o in Output::ALL {
                black_box(sim2.output(o));
            }
        });
        let clone_ns = time(n / 10, |_| {
            black_box(sim2.clone());
        });
        let mut sim3 = Drivetrain::with_inputs(params, [Q1, Q2]).unwrap();
        let core_step = time(n, |_| sim3.step(black_box(h)).unwrap());

        let fmu = Fmu::new(&l, model);
        let mut t = 0.0;
        let mut y = [0.0f64; 7];
        let fmi_ns = time(n, |_| unsafe {
            let s = (fmu.do_step)(fmu.c, t, h, 1);
            debug_assert_eq!(s, 0);
            t += h;
            (fmu.get_real)(fmu.c, VR_OUT.as_ptr(), 7, y.as_mut_ptr());
            black_box(&y);
        });
        let mut t2 = 0.0;
        let fmu2 = Fmu::new(&l, model);
        let fmi_set = time(n, |i| unsafe {
            let u = [Q1 + (i % 7) as f64, Q2];
            (fmu2.set_real)(fmu2.c, VR_Q.as_ptr(), 2, u.as_ptr());
            (fmu2.do_step)(fmu2.c, t2, h, 1);
            t2 += h;
            (fmu2.get_real)(fmu2.c, VR_OUT.as_ptr(), 7, y.as_mut_ptr());
            black_box(&y);
        });
        let mut t3 = 0.0;
        let fmu3 = Fmu::new(&l, model);
        let step_only = time(n, |_| unsafe {
            (fmu3.do_step)(fmu3.c, t3, h, 1);
            t3 += h;
        });
        assert!(y.iter().all(|v| v.is_finite()));
        println!(
            "{label:<34} {core:>10.1} {fmi_ns:>10.1} {:>9.0}% {fmi_set:>10.1}",
            (fmi_ns - core) / core * 100.0
        );
        println!(
            "{:<34} fmi2DoStep alone {step_only:.1} ns; the whole step (set 2 + DoStep + get 7) is {:.2}x it",
            "",
            fmi_set / step_only
        );
        println!(
            "{:<34} bare step {core_step:.1} ns, step + 7x output() {core_each:.1} ns (FMI vs that: {:+.0}%), Drivetrain::clone {clone_ns:.1} ns",
            "",
            (fmi_ns - core_each) / core_each * 100.0
        );
    }
    // fmi2DoStep alone as masters call it: one size, four in turn, a new one every step.
    let n: usize = std::env::var("ABI_BENCH_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(200_000);
    println!("fmi2DoStep alone, full model (ns per call)");
    let four = [1e-3, 2e-3, 5e-4, 1.5e-3];
    let sizes: [(&str, &dyn Fn(usize) -> f64); 3] = [
        ("fixed h = 1 ms", &|_| 1e-3),
        ("four sizes in turn", &|i| four[i % 4]),
        ("a new h every step", &|i| {
            1e-3 * (0.5 + (i as f64 * 0.618_033_988_749_895).fract())
        }),
    ];
    for (label, h) in sizes {
        let fmu = Fmu::new(&l, 2);
        let mut t = 0.0;
        let ns = time(n, |i| unsafe {
            let hi = h(i);
            let s = (fmu.do_step)(fmu.c, t, hi, 1);
            debug_assert_eq!(s, 0);
            t += hi;
        });
        println!("  {label:<32} {ns:>10.1}");
    }
}
