//! Replays the minimised fuzz corpora (`fuzz/seeds/<target>/`, from the campaigns described in
//! `fuzz/README.md`) through the decoders the fuzz targets use: every input must run to the end
//! with every check of `fuzz/common/harness.rs` and `fuzz/common/fmi3.rs` holding (valid
//! statuses, finite outputs after OK, rejected calls change nothing, clean logger use).
//!
//! Also checks the two shortcuts the harness takes for speed against what they stand for: the
//! instance fingerprint is the serialized FMU state the C API gives, and a bounded RK4 step
//! keeps every refusal.

#[path = "../fuzz/common/harness.rs"]
mod harness;

#[path = "../fuzz/common/fmi3.rs"]
mod fmi3;

use gearbox::drivetrain::Drivetrain;
use gearbox::model::params::{Parameters, SolverKind};
use harness::{vr, Fmu, OK};
use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(target);
    let mut n = 0;
    for entry in std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
    {
        let data = std::fs::read(entry.path()).unwrap();
        run(&data);
        n += 1;
    }
    n
}

#[test]
fn calls_seeds() {
    assert!(replay("calls", harness::run_calls) > 100);
}

#[test]
fn deserialize_seeds() {
    assert!(replay("deserialize", harness::run_deserialize) > 100);
}

#[test]
fn params_seeds() {
    assert!(replay("params", harness::run_params) > 100);
}

#[test]
fn fmi3_calls_seeds() {
    assert!(replay("fmi3_calls", fmi3::run_calls3) > 100);
}

#[test]
fn fmi3_state_blobs_seeds() {
    assert!(replay("fmi3_state_blobs", fmi3::run_state_blobs3) > 100);
}

/// Rated inputs (Q1, Q2) [N·m].
const RATED: [f64; 2] = [768.7e3, 7957.7];

#[test]
fn fingerprint_is_the_serialized_fmu_state() {
    let f = Fmu::new("fingerprint");
    let same = |what: &str| {
        let blob = f.blob().expect("fmi2GetFMUstate + fmi2SerializeFMUstate");
        assert_eq!(f.fingerprint(), Some(blob), "{what}");
    };
    same("instantiated");
    assert_eq!(f.set_reals(&[vr::BETA], &[2e-3]), OK);
    same("a parameter set");
    assert_eq!(f.setup(0.5), OK);
    same("after fmi2SetupExperiment (start time 0.5 s)");
    assert_eq!(f.enter(), OK);
    assert_eq!(f.set_reals(&[vr::Q1, vr::Q2], &RATED), OK);
    same("initialization mode with inputs");
    assert_eq!(f.exit(), OK);
    same("initialized");
    let before = f.fingerprint();
    assert_eq!(f.step(0.5, 1e-3), OK);
    same("after a step");
    assert_ne!(f.fingerprint(), before, "a step changes the fingerprint");
    // SAFETY: a live instance of the linked model.
    assert_eq!(unsafe { (f.api.terminate)(f.c) }, OK);
    same("terminated");
}

#[test]
fn fmi3_fingerprint_is_the_serialized_fmu_state() {
    for kind in [fmi3::Kind3::Cs, fmi3::Kind3::CsEvents, fmi3::Kind3::Me] {
        let f = fmi3::Fmu3::linked(kind, true);
        let same = |what: &str| {
            let blob = f.blob().expect("fmi3GetFMUState + fmi3SerializeFMUState");
            assert_eq!(f.fingerprint(), Some(blob), "{kind:?}: {what}");
        };
        same("instantiated");
        f.init(RATED);
        same("initialized");
        if kind == fmi3::Kind3::Cs {
            let before = f.fingerprint();
            assert_eq!(f.step(0.0, 1e-3).0, OK);
            same("after a step");
            assert_ne!(f.fingerprint(), before, "a step changes the fingerprint");
        }
    }
}

#[test]
fn bounded_rk4_steps_take_at_most_the_budget_and_keep_refusals() {
    let f = Fmu::new("rk4");
    assert_eq!(f.set_ints(&[vr::SOLVER], &[2]), OK);
    assert_eq!(f.setup(0.0), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.set_reals(&[vr::Q1, vr::Q2], &RATED), OK);
    assert_eq!(f.exit(), OK);
    // the same model outside the FMU: RK4 at the default parameters
    let sim = Drivetrain::new(Parameters {
        solver: SolverKind::Rk4,
        ..Parameters::default()
    })
    .unwrap();
    // 1 s takes RK4 thousands of sub-steps (the stiffest mode is kHz) and is accepted
    assert!(sim.rk4_substeps(1.0) > harness::RK4_SUBSTEP_BUDGET);
    let h = f.bound_step(1.0);
    assert!(h < 1.0 && h > 0.0, "bounded to {h}");
    assert!(sim.rk4_substeps(h) <= harness::RK4_SUBSTEP_BUDGET);
    assert_eq!(f.step(0.0, h), OK);
    // a step within the budget, or beyond the solver's limit (10^5 sub-steps), is passed on
    assert_eq!(f.bound_step(1e-3), 1e-3);
    assert!(sim.rk4_substeps(1e3) > gearbox::solver::rk4::MAX_SUBSTEPS);
    assert_eq!(f.bound_step(1e3), 1e3);
    assert_eq!(f.bound_step(f64::INFINITY), f64::INFINITY);
    assert_eq!(f.step(h, 1e3), harness::ERROR, "beyond RK4's limit");
    // the exact method's steps are never changed
    let g = Fmu::new("exact");
    g.init();
    assert_eq!(g.bound_step(1.0), 1.0);
}
