//! Cost of one Model Exchange right-hand side through the C ABI: ns per
//! `fmi2SetContinuousStates` (16 states) + `fmi2GetDerivatives` (16 derivatives), the pair a
//! variable-step solver calls for every evaluation, for the full chain and the two-mass model.
//! The FMI functions are the `extern "C"` ones the harness exports into this binary (the
//! same symbols the FMU's shared library exports). Prints figures; asserts nothing about time.
//!
//! `cargo bench --bench me`

#[path = "../fuzz/common/harness.rs"]
mod harness;

use harness::{sys, vr, Fmu, OK};
use std::hint::black_box;
use std::time::Instant;

const NX: usize = 16;

extern "C" {
    fn fmi2EnterContinuousTimeMode(c: sys::fmi2Component) -> sys::fmi2Status;
    fn fmi2SetContinuousStates(c: sys::fmi2Component, x: *const f64, nx: usize) -> sys::fmi2Status;
    fn fmi2GetDerivatives(c: sys::fmi2Component, dx: *mut f64, nx: usize) -> sys::fmi2Status;
    fn fmi2GetContinuousStates(c: sys::fmi2Component, x: *mut f64, nx: usize) -> sys::fmi2Status;
}

/// An ME instance of `model` (1 two-mass, 2 full) at rated load in Continuous-Time Mode.
fn instance(model: i32) -> Fmu {
    let f = Fmu::with_type(
        harness::Api::linked(),
        "bench",
        false,
        sys::fmi2Type_fmi2ModelExchange,
    );
    assert_eq!(f.set_ints(&[vr::MODEL], &[model]), OK);
    assert_eq!(f.setup(0.0), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.set_reals(&[vr::Q1, vr::Q2], &[768.7e3, 7957.7]), OK);
    assert_eq!(f.exit(), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, OK);
    f
}

/// Median over `runs` of the ns per (set states, get derivatives) pair, `n` pairs a run.
fn measure(f: &Fmu, runs: usize, n: usize) -> (f64, f64, f64) {
    let mut x = [0.0; NX];
    let mut dx = [0.0; NX];
    // SAFETY: buffers of NX values for a live instance.
    assert_eq!(
        unsafe { fmi2GetContinuousStates(f.c, x.as_mut_ptr(), NX) },
        OK
    );
    let mut per = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t0 = Instant::now();
        for i in 0..n {
            // a state that changes every call, as in a solver
            x[1] = 1e-6 * (i & 7) as f64;
            // SAFETY: as above.
            unsafe {
                black_box(fmi2SetContinuousStates(f.c, black_box(x.as_ptr()), NX));
                black_box(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), NX));
            }
            black_box(&dx);
        }
        per.push(t0.elapsed().as_nanos() as f64 / n as f64);
    }
    per.sort_by(f64::total_cmp);
    (per[0], per[runs / 2], per[runs - 1])
}

fn main() {
    println!("ME right-hand side through the C ABI: fmi2SetContinuousStates(16) + fmi2GetDerivatives(16)");
    println!("(median of 11 runs of 200000 pairs; min and max show the noise of a shared machine)");
    for (name, model) in [("full chain (8 DOF)", 2), ("two-mass", 1)] {
        let f = instance(model);
        measure(&f, 3, 20_000); // warm-up
        let (lo, med, hi) = measure(&f, 11, 200_000);
        println!("  {name:<20} {med:8.1} ns/pair   (min {lo:.1}, max {hi:.1})");
    }
}
