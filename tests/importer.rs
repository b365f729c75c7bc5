//! Importer-side test: load `Gearbox.fmu` through the `fmi` crate (an
//! independent FMI 2.0 importer), run a scenario and compare every output, bit for bit, with the
//! model core `gearbox::Drivetrain` run in-process with the same inputs.
//!
//! The FMU under test is packaged from the current sources by the packager itself
//! ([`common::archives`]).

mod common;

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::traits::{FmiImport, FmiStatus};
use fmi::CS;
use gearbox::{Drivetrain, ModelKind, Output, Parameters, SolverKind};

const OUTPUT_NAMES: [&str; 7] = [
    "delta",
    "delta_sync",
    "delta_vib",
    "M",
    "alpha_sun",
    "omega_rotor",
    "omega_gen",
];

fn fmu_path() -> PathBuf {
    common::fmi2_archive()
}

fn import() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(fmu_path()).expect("the fmi crate imports Gearbox.fmu")
}

/// Value reference of `name`, from the model description (as an importer finds it).
fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .get_model_variables()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name} in modelDescription.xml"))
        .value_reference
}

/// A varying load: rated torques with slow and fast wiggles.
fn load(k: usize) -> (f64, f64) {
    let x = k as f64;
    (
        768.7e3 * (1.0 + 0.2 * (0.013 * x).sin() + 0.05 * (0.41 * x).sin()),
        7957.7 * (1.0 + 0.1 * (0.007 * x).cos()),
    )
}

struct Scenario {
    model: ModelKind,
    solver: SolverKind,
    beta: f64,
    preload: bool,
    h: f64,
    steps: usize,
}

fn run(sc: &Scenario) {
    let imp = import();
    let q1 = vr(&imp, "Q1");
    let q2 = vr(&imp, "Q2");
    let outs: Vec<u32> = OUTPUT_NAMES.iter().map(|n| vr(&imp, n)).collect();
    let mut inst: Instance<CS> = imp
        .instantiate_cs("gearbox-importer-test", false, false)
        .expect("fmi2Instantiate");

    let (u1, u2) = load(0);
    inst.setup_experiment(None, 0.0, None)
        .expect("setupExperiment");
    inst.set_integer(&[vr(&imp, "model")], &[sc.model as i32])
        .expect("set model");
    inst.set_integer(&[vr(&imp, "solver")], &[sc.solver as i32])
        .expect("set solver");
    inst.set_real(&[vr(&imp, "beta")], &[sc.beta])
        .expect("set beta");
    inst.set_boolean(&[vr(&imp, "preload")], &[i32::from(sc.preload)])
        .expect("set preload");
    inst.set_real(&[q1, q2], &[u1, u2]).expect("set inputs");
    inst.enter_initialization_mode()
        .expect("enterInitializationMode");
    inst.exit_initialization_mode()
        .expect("exitInitializationMode");

    let params = Parameters {
        model: sc.model,
        solver: sc.solver,
        beta: sc.beta,
        preload: sc.preload,
        ..Parameters::default()
    };
    let mut sim = Drivetrain::with_inputs(params, [u1, u2]).expect("Drivetrain");

    let mut y = [0.0; 7];
    // The FMU computes each output with `Drivetrain::output`; compare with exactly that.
    // (`Drivetrain::outputs()` sums C x in another order; see `core_output_apis_agree`.)
    let check = |k: usize, y: &[f64; 7], sim: &Drivetrain| {
        for (i, &o) in Output::ALL.iter().enumerate() {
            let expected = sim.output(o);
            assert_eq!(
                y[i].to_bits(),
                expected.to_bits(),
                "step {k}: {} from the FMU {:e} != Drivetrain::output {:e}",
                OUTPUT_NAMES[i],
                y[i],
                expected
            );
        }
    };
    inst.get_real(&outs, &mut y).expect("getReal at t = 0");
    check(0, &y, &sim);

    let mut t = 0.0;
    for k in 0..sc.steps {
        let (u1, u2) = load(k);
        inst.set_real(&[q1, q2], &[u1, u2]).expect("setReal");
        sim.set_inputs(u1, u2).unwrap();
        // direct feed-through is visible before the step
        inst.get_real(&outs, &mut y).expect("getReal");
        check(k, &y, &sim);
        inst.do_step(t, sc.h, true).expect("doStep");
        sim.step(sc.h).unwrap();
        t += sc.h;
        inst.get_real(&outs, &mut y).expect("getReal");
        check(k + 1, &y, &sim);
        assert!(y.iter().all(|v| v.is_finite()));
    }
    inst.terminate().expect("terminate");
}

#[test]
fn full_model_exact_matches_model_core_bit_for_bit() {
    run(&Scenario {
        model: ModelKind::Full,
        solver: SolverKind::Exact,
        beta: 0.0,
        preload: false,
        h: 1e-3,
        steps: 1000,
    });
}

#[test]
fn two_mass_exact_matches_model_core_bit_for_bit() {
    run(&Scenario {
        model: ModelKind::TwoMass,
        solver: SolverKind::Exact,
        beta: 0.0,
        preload: true,
        h: 1e-3,
        steps: 1000,
    });
}

#[test]
fn full_model_rk4_damped_matches_model_core_bit_for_bit() {
    run(&Scenario {
        model: ModelKind::Full,
        solver: SolverKind::Rk4,
        beta: 1e-5,
        preload: true,
        h: 1e-3,
        steps: 200,
    });
}

#[test]
fn full_model_large_steps_match_model_core_bit_for_bit() {
    run(&Scenario {
        model: ModelKind::Full,
        solver: SolverKind::Exact,
        beta: 2e-6,
        preload: false,
        h: 1e-2,
        steps: 100,
    });
}

#[test]
fn fmu_state_round_trip_through_the_fmi_crate() {
    let imp = import();
    let q1 = vr(&imp, "Q1");
    let m = vr(&imp, "M");
    let mut inst = imp
        .instantiate_cs("state", false, false)
        .expect("instantiate");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set_real(&[q1], &[768.7e3]).unwrap();
    let h = 1e-3;
    for k in 0..100 {
        inst.do_step(k as f64 * h, h, true).unwrap();
    }
    let state = inst.get_fmu_state().expect("getFMUstate");
    let blob = inst.serialize_fmu_state(&state).expect("serialize");
    let mut first = Vec::new();
    for k in 100..300 {
        inst.do_step(k as f64 * h, h, true).unwrap();
        let mut y = [0.0];
        inst.get_real(&[m], &mut y).unwrap();
        first.push(y[0].to_bits());
    }
    let restored = inst.deserialize_fmu_state(&blob).expect("deserialize");
    assert!(inst.set_fmu_state(&restored).ok().is_ok());
    for (i, k) in (100..300).enumerate() {
        inst.do_step(k as f64 * h, h, true).unwrap();
        let mut y = [0.0];
        inst.get_real(&[m], &mut y).unwrap();
        assert_eq!(
            y[0].to_bits(),
            first[i],
            "M differs after restore, step {k}"
        );
    }
}

/// `Drivetrain::output` and `Drivetrain::outputs` go through one evaluation and agree bit for bit.
#[test]
fn core_output_apis_agree() {
    let mut sim = Drivetrain::new(Parameters::default()).unwrap();
    let mut bad = Vec::new();
    for k in 0..200 {
        let (u1, u2) = load(k);
        sim.set_inputs(u1, u2).unwrap();
        sim.step(1e-3).unwrap();
        let all = sim.outputs().as_array();
        for (i, &o) in Output::ALL.iter().enumerate() {
            if sim.output(o).to_bits() != all[i].to_bits() {
                bad.push(format!(
                    "step {k} {}: {:e} vs {:e}",
                    OUTPUT_NAMES[i],
                    sim.output(o),
                    all[i]
                ));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "{} mismatches, first: {:?}",
        bad.len(),
        &bad[..bad.len().min(5)]
    );
}
