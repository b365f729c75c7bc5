//! Cost of the FMI 3.0 front against FMI 2.0, through the C ABI of the binaries inside the
//! built archives (`target/fmu/fmi3/Gearbox.fmu` and `target/fmu/Gearbox.fmu`, each unpacked
//! and loaded with `dlopen`), in the same run and interleaved round by round:
//!
//! - Co-Simulation: `fmi3DoStep` + `fmi3GetFloat64` of the 7 outputs against `fmi2DoStep` +
//!   `fmi2GetReal` of the same 7 (both call the same core; the split into fronts must not add a
//!   layer to the hot path, so expect the same cost);
//! - Model Exchange: `fmi3SetContinuousStates` + `fmi3GetContinuousStateDerivatives` (16
//!   states) against the FMI 2.0 pair `fmi2SetContinuousStates` + `fmi2GetDerivatives`.
//!
//! Prints ns per call pair (best of 7 rounds) and asserts nothing about time. For instruction
//! counts, which do not depend on the load of the machine:
//! `FMI3_BENCH_STEPS=20000 valgrind --tool=callgrind target/release/deps/fmi3-*` and compare
//! the inclusive counts of `fmi3DoStep` and `fmi2DoStep`.
//!
//! `cargo bench --bench fmi3` (build the archives first: `cargo run --release -p fmu-build`).

#[path = "../fuzz/common/fmi3.rs"]
#[allow(unused)]
mod fmi3h;

use std::ffi::{c_char, c_int, c_void, CString};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fmi3h::{vr3, Api3, Fmu3, Kind3, OK, RATED};

type Instantiate2 = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const fmi::fmi2::CallbackFunctions,
    c_int,
    c_int,
) -> *mut c_void;
type Component2 = unsafe extern "C" fn(*mut c_void) -> c_int;
type Setup2 = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
type GetReal2 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int;
type SetReal2 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int;
type DoStep2 = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
type States2 = unsafe extern "C" fn(*mut c_void, *const f64, usize) -> c_int;
type Derivs2 = unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int;
type Free2 = unsafe extern "C" fn(*mut c_void);

/// Unpack `archive` into a directory that lives for the process; its modelDescription.xml.
fn unpack(archive: &Path) -> (PathBuf, String) {
    assert!(
        archive.is_file(),
        "{} is missing: run `cargo run --release -p fmu-build`",
        archive.display()
    );
    let dir = tempfile::Builder::new()
        .prefix("gearbox-bench")
        .tempdir()
        .unwrap();
    zip::ZipArchive::new(std::fs::File::open(archive).unwrap())
        .and_then(|mut z| z.extract(dir.path()))
        .expect("unpack the archive");
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
    let path = dir.path().to_path_buf();
    std::mem::forget(dir);
    (path, xml)
}

fn attr(xml: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    let at = xml
        .find(&key)
        .unwrap_or_else(|| panic!("{name} in the XML"))
        + key.len();
    xml[at..at + xml[at..].find('"').unwrap()].to_string()
}

/// One FMI 2.0 instance (CS or ME) of the FMI 2.0 archive's binary.
struct Fmu2 {
    c: *mut c_void,
    do_step: DoStep2,
    get_real: GetReal2,
    set_states: States2,
    derivs: Derivs2,
    free: Free2,
    _callbacks: Box<fmi::fmi2::CallbackFunctions>,
}

impl Fmu2 {
    /// `me`: instantiate for Model Exchange and go to Continuous-Time Mode; else CS, initialized.
    fn new(lib: &'static libloading::Library, guid: &str, me: bool) -> Fmu2 {
        // SAFETY: the FMU's binary with the FMI 2.0 signatures above.
        unsafe {
            let sym = |n: &[u8]| -> *mut c_void {
                *lib.get::<*mut c_void>(n).unwrap_or_else(|e| panic!("{e}"))
            };
            let inst: Instantiate2 = std::mem::transmute(sym(b"fmi2Instantiate"));
            let setup: Setup2 = std::mem::transmute(sym(b"fmi2SetupExperiment"));
            let enter: Component2 = std::mem::transmute(sym(b"fmi2EnterInitializationMode"));
            let exit: Component2 = std::mem::transmute(sym(b"fmi2ExitInitializationMode"));
            let set_real: SetReal2 = std::mem::transmute(sym(b"fmi2SetReal"));
            let callbacks = Box::<fmi::fmi2::CallbackFunctions>::default();
            let name = CString::new("bench").unwrap();
            let guid = CString::new(guid).unwrap();
            let c = inst(
                name.as_ptr(),
                if me { 0 } else { 1 },
                guid.as_ptr(),
                c"file:///tmp".as_ptr(),
                &*callbacks,
                0,
                0,
            );
            assert!(!c.is_null(), "fmi2Instantiate returned NULL");
            assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(enter(c), 0);
            assert_eq!(
                set_real(c, [vr3::Q1, vr3::Q2].as_ptr(), 2, RATED.as_ptr()),
                0
            );
            assert_eq!(exit(c), 0);
            if me {
                let ctm: Component2 = std::mem::transmute(sym(b"fmi2EnterContinuousTimeMode"));
                assert_eq!(ctm(c), 0);
            }
            Fmu2 {
                c,
                do_step: std::mem::transmute::<*mut c_void, DoStep2>(sym(b"fmi2DoStep")),
                get_real: std::mem::transmute::<*mut c_void, GetReal2>(sym(b"fmi2GetReal")),
                set_states: std::mem::transmute::<*mut c_void, States2>(sym(
                    b"fmi2SetContinuousStates",
                )),
                derivs: std::mem::transmute::<*mut c_void, Derivs2>(sym(b"fmi2GetDerivatives")),
                free: std::mem::transmute::<*mut c_void, Free2>(sym(b"fmi2FreeInstance")),
                _callbacks: callbacks,
            }
        }
    }
}

impl Drop for Fmu2 {
    fn drop(&mut self) {
        // SAFETY: instantiated by this binary, freed once.
        unsafe { (self.free)(self.c) }
    }
}

/// Runs `rounds` rounds of `n` iterations of each case, interleaved (a, b, a, b, ...), and
/// returns the best ns per iteration of each: interleaving exposes both cases to the same
/// background load.
fn race(n: usize, rounds: usize, cases: &mut [&mut dyn FnMut()]) -> Vec<f64> {
    let mut best = vec![f64::INFINITY; cases.len()];
    for r in 0..=rounds {
        for (k, f) in cases.iter_mut().enumerate() {
            let t0 = Instant::now();
            for _ in 0..n {
                f();
            }
            let ns = t0.elapsed().as_nanos() as f64 / n as f64;
            // round 0 warms up
            if r > 0 {
                best[k] = best[k].min(ns);
            }
        }
    }
    best
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let (dir3, xml3) = unpack(&root.join("target/fmu/fmi3/Gearbox.fmu"));
    let (dir2, xml2) = unpack(&root.join("target/fmu/Gearbox.fmu"));
    let token = CString::new(attr(&xml3, "instantiationToken")).unwrap();
    let guid = attr(&xml2, "guid");
    // SAFETY: the FMU's own binaries.
    let api3 = unsafe {
        Api3::load(
            dir3.join("binaries/x86_64-linux/Gearbox.so")
                .to_str()
                .unwrap(),
        )
    }
    .unwrap();
    let lib2: &'static libloading::Library = Box::leak(Box::new(
        // SAFETY: as above.
        unsafe { libloading::Library::new(dir2.join("binaries/linux64/Gearbox.so")) }.unwrap(),
    ));
    let n: usize = std::env::var("FMI3_BENCH_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let rounds = 7;
    println!("FMI 3.0 against FMI 2.0 through the C ABI of the archives' binaries ({n} calls x {rounds} rounds, best round, interleaved)");

    // --- Co-Simulation: step + 7 outputs ---
    for (label, h) in [
        ("CS full model, exact, h = 1 ms", 1e-3),
        ("CS full model, exact, h = 10 ms", 1e-2),
    ] {
        let f3 = Fmu3::new(api3, &token, Kind3::Cs, false).unwrap();
        f3.init(RATED);
        let f2 = Fmu2::new(lib2, &guid, false);
        let (mut t3, mut t2) = (0.0, 0.0);
        let mut y3 = [0.0f64; 7];
        let mut y2 = [0.0f64; 7];
        let out = vr3::OUTPUTS;
        let mut c3 = || {
            let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
            // SAFETY: live instance, out-pointers to locals, buffers of 7.
            unsafe {
                let s = (api3.do_step)(f3.c, t3, h, true, &mut e, &mut term, &mut early, &mut last);
                debug_assert_eq!(s, OK);
                (api3.get_float64)(f3.c, out.as_ptr(), 7, y3.as_mut_ptr(), 7);
            }
            t3 = last;
            black_box(&y3);
        };
        let mut c2 = || {
            // SAFETY: live instance, buffers of 7.
            unsafe {
                let s = (f2.do_step)(f2.c, t2, h, 1);
                debug_assert_eq!(s, 0);
                (f2.get_real)(f2.c, out.as_ptr(), 7, y2.as_mut_ptr());
            }
            t2 += h;
            black_box(&y2);
        };
        let best = race(n, rounds, &mut [&mut c3, &mut c2]);
        assert!(y3.iter().all(|v| v.is_finite()) && y2.iter().all(|v| v.is_finite()));
        println!(
            "{label:<36} fmi3DoStep+GetFloat64 {:>7.1} ns   fmi2DoStep+GetReal {:>7.1} ns   FMI 3 / FMI 2 = {:.3}",
            best[0],
            best[1],
            best[0] / best[1]
        );
    }

    // --- Model Exchange: set states + derivatives ---
    let f3 = Fmu3::new(api3, &token, Kind3::Me, false).unwrap();
    f3.init(RATED);
    // SAFETY: live instance.
    assert_eq!(unsafe { (api3.enter_continuous_time_mode)(f3.c) }, OK);
    let f2 = Fmu2::new(lib2, &guid, true);
    let x0 = f3.get_x().unwrap();
    let (mut x3, mut x2) = (x0.clone(), x0.clone());
    let (mut dx3, mut dx2) = ([0.0f64; 16], [0.0f64; 16]);
    let mut k3 = 0u32;
    let mut k2 = 0u32;
    let mut m3 = || {
        k3 = k3.wrapping_add(1);
        x3[0] = x0[0] + 1e-9 * f64::from(k3 % 64);
        // SAFETY: live instance, buffers of 16.
        unsafe {
            (api3.set_continuous_states)(f3.c, x3.as_ptr(), 16);
            (api3.get_continuous_state_derivatives)(f3.c, dx3.as_mut_ptr(), 16);
        }
        black_box(&dx3);
    };
    let mut m2 = || {
        k2 = k2.wrapping_add(1);
        x2[0] = x0[0] + 1e-9 * f64::from(k2 % 64);
        // SAFETY: live instance, buffers of 16.
        unsafe {
            (f2.set_states)(f2.c, x2.as_ptr(), 16);
            (f2.derivs)(f2.c, dx2.as_mut_ptr(), 16);
        }
        black_box(&dx2);
    };
    let best = race(n, rounds, &mut [&mut m3, &mut m2]);
    assert!(dx3.iter().all(|v| v.is_finite()));
    assert_eq!(
        dx3.map(f64::to_bits),
        dx2.map(f64::to_bits),
        "FMI 3 and FMI 2 derivatives differ"
    );
    println!(
        "{:<36} fmi3SetContinuousStates+GetContinuousStateDerivatives {:>7.1} ns   fmi2SetContinuousStates+GetDerivatives {:>7.1} ns   ratio {:.3}",
        "ME full model, 16 states",
        best[0],
        best[1],
        best[0] / best[1]
    );
}
