//! Importer-side test of the FMI 3.0 archive: the Rust `fmi` crate (an independent FMI 3.0
//! importer, its `fmi3` feature) imports the FMI 3.0 `Gearbox.fmu` packaged for the test
//! ([`common::archives`]), runs Co-Simulation and Model Exchange, and every result is compared
//! bit for bit with the model core (`gearbox::Drivetrain`) run in-process with the same inputs
//! and steps.
//!
//! - CS: `fmi3DoStep` against `Drivetrain::step`, outputs against `Drivetrain::output`.
//! - ME: the test is the integrator (explicit Euler on the FMU's derivatives, with load
//!   changes); the FMU's derivatives and outputs at every step are compared with
//!   `StateSpace::derivative` and `Drivetrain::output` of a core model holding the same state.
//!
//! The `fmi` crate 0.8 cannot parse the `unit` and `nominal` attributes of FMI 3.0 `Float64`
//! variables (its schema marks the element strict and lacks both, which the FMI 3.0 standard
//! defines for Float64); the archive's modelDescription.xml is handed to it without them.
//! Nothing else is changed: the instantiation token, the value references and the binary are
//! the archive's.
//!
//! The archive is built by `cargo run --release -p fmu-build` (scripts/test.sh does it before
//! `cargo test`); without it these tests fail with a message saying so.

mod common;

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::FmiImport;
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

/// Attributes of `<Float64>` the `fmi` crate 0.8 schema knows (its `FmiFloat64`).
const KNOWN_FLOAT_ATTRIBUTES: [&str; 16] = [
    "name",
    "valueReference",
    "description",
    "causality",
    "variability",
    "canHandleMultipleSetPerTimeInstant",
    "clocks",
    "declaredType",
    "intermediateUpdate",
    "previous",
    "start",
    "initial",
    "min",
    "max",
    "derivative",
    "reinit",
];

/// The XML with the `<Float64>` attributes the `fmi` crate cannot read removed (see the module
/// docs), and the names of the attributes removed.
fn for_the_fmi_crate(xml: &str) -> (String, Vec<String>) {
    let mut out = String::with_capacity(xml.len());
    let mut removed = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find("<Float64 ") {
        out.push_str(&rest[..i + 9]);
        rest = &rest[i + 9..];
        let end = rest.find('>').expect("end of the element");
        let mut tag = &rest[..end];
        // attributes: name="value" separated by spaces
        while let Some(eq) = tag.find("=\"") {
            let name = tag[..eq].trim();
            let close = eq + 2 + tag[eq + 2..].find('"').expect("closing quote");
            if KNOWN_FLOAT_ATTRIBUTES.contains(&name) {
                out.push_str(&tag[..=close]);
            } else {
                removed.push(name.to_string());
            }
            tag = &tag[close + 1..];
        }
        out.push_str(tag);
        rest = &rest[end..];
    }
    out.push_str(rest);
    (out, removed)
}

/// The archive unpacked and imported, and its modelDescription.xml as written.
fn import() -> (Fmi3Import, String) {
    let p = common::fmi3_archive();
    let dir = tempfile::Builder::new()
        .prefix("gearbox-fmi3-import")
        .tempdir()
        .unwrap();
    zip::ZipArchive::new(std::fs::File::open(&p).unwrap())
        .and_then(|mut z| z.extract(dir.path()))
        .expect("unpack the FMI 3.0 archive");
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
    let imp = Fmi3Import::new(dir, &for_the_fmi_crate(&xml).0)
        .expect("the fmi crate reads the model description");
    (imp, xml)
}

/// Value reference of `name`, from the model description as the importer parsed it.
fn vr(imp: &Fmi3Import, name: &str) -> u32 {
    imp.model_description()
        .model_variables
        .find_by_name(name)
        .unwrap_or_else(|| panic!("no variable {name} in modelDescription.xml"))
        .value_reference()
}

/// A varying load: rated torques with slow and fast wiggles, and a step at k = 300.
fn load(k: usize) -> (f64, f64) {
    let x = k as f64;
    let step = if k >= 300 { 1.3 } else { 1.0 };
    (
        768.7e3 * step * (1.0 + 0.2 * (0.013 * x).sin() + 0.05 * (0.41 * x).sin()),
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

impl Scenario {
    fn params(&self) -> Parameters {
        Parameters {
            model: self.model,
            solver: self.solver,
            beta: self.beta,
            preload: self.preload,
            ..Parameters::default()
        }
    }
}

fn check_outputs(what: &str, y: &[f64; 7], sim: &Drivetrain) {
    for (i, &o) in Output::ALL.iter().enumerate() {
        let expected = sim.output(o);
        assert_eq!(
            y[i].to_bits(),
            expected.to_bits(),
            "{what}: {} from the FMU {:e} != Drivetrain::output {:e}",
            OUTPUT_NAMES[i],
            y[i],
            expected
        );
    }
}

/// Parameters and start inputs through the importer, then initialization.
fn setup<I: Common + GetSet>(imp: &Fmi3Import, inst: &mut I, sc: &Scenario, u: (f64, f64)) {
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("fmi3EnterInitializationMode");
    inst.set_int32(&[vr(imp, "model")], &[sc.model as i32])
        .expect("set model");
    inst.set_int32(&[vr(imp, "solver")], &[sc.solver as i32])
        .expect("set solver");
    inst.set_float64(&[vr(imp, "beta")], &[sc.beta])
        .expect("set beta");
    inst.set_boolean(&[vr(imp, "preload")], &[sc.preload])
        .expect("set preload");
    inst.set_float64(&[vr(imp, "Q1"), vr(imp, "Q2")], &[u.0, u.1])
        .expect("set inputs");
    inst.exit_initialization_mode()
        .expect("fmi3ExitInitializationMode");
}

fn run_cs(sc: &Scenario) {
    let (imp, _) = import();
    let (q1, q2) = (vr(&imp, "Q1"), vr(&imp, "Q2"));
    let outs: Vec<u32> = OUTPUT_NAMES.iter().map(|n| vr(&imp, n)).collect();
    let mut inst = imp
        .instantiate_cs("gearbox-fmi3-cs", false, false, false, false, &[])
        .expect("fmi3InstantiateCoSimulation");
    let u0 = load(0);
    setup(&imp, &mut inst, sc, u0);
    let mut sim = Drivetrain::with_inputs(sc.params(), [u0.0, u0.1]).expect("Drivetrain");
    let mut y = [0.0; 7];
    inst.get_float64(&outs, &mut y)
        .expect("get outputs at t = 0");
    check_outputs("CS t = 0", &y, &sim);
    let mut t = 0.0;
    for k in 0..sc.steps {
        let (u1, u2) = load(k);
        inst.set_float64(&[q1, q2], &[u1, u2])
            .expect("fmi3SetFloat64");
        sim.set_inputs(u1, u2).unwrap();
        inst.get_float64(&outs, &mut y).unwrap();
        check_outputs(&format!("CS step {k}, after the inputs"), &y, &sim);
        let (mut event, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        inst.do_step(t, sc.h, true, &mut event, &mut term, &mut early, &mut last)
            .expect("fmi3DoStep");
        assert!(!event && !term && !early, "fmi3DoStep flags");
        sim.step(sc.h).unwrap();
        t += sc.h;
        assert_eq!(last, t, "lastSuccessfulTime");
        inst.get_float64(&outs, &mut y).unwrap();
        check_outputs(&format!("CS step {k}"), &y, &sim);
    }
    inst.terminate().expect("fmi3Terminate");
}

fn run_me(sc: &Scenario) {
    let (imp, _) = import();
    let (q1, q2) = (vr(&imp, "Q1"), vr(&imp, "Q2"));
    let outs: Vec<u32> = OUTPUT_NAMES.iter().map(|n| vr(&imp, n)).collect();
    let mut inst = imp
        .instantiate_me("gearbox-fmi3-me", false, false)
        .expect("fmi3InstantiateModelExchange");
    let u0 = load(0);
    setup(&imp, &mut inst, sc, u0);
    let nx = inst.get_number_of_continuous_states().unwrap();
    assert_eq!(nx, 16);
    assert_eq!(inst.get_number_of_event_indicators().unwrap(), 0);
    let mut flags = fmi::EventFlags::default();
    inst.update_discrete_states(&mut flags)
        .expect("fmi3UpdateDiscreteStates");
    assert!(!flags.discrete_states_need_update && !flags.terminate_simulation);
    inst.enter_continuous_time_mode()
        .expect("fmi3EnterContinuousTimeMode");

    let mut sim = Drivetrain::with_inputs(sc.params(), [u0.0, u0.1]).expect("Drivetrain");
    let n = sim.system().dof;
    let mut x = vec![0.0; nx];
    inst.get_continuous_states(&mut x).unwrap();
    // the FMU's x[1..16] hold the core state [q, q'] at x[1..n] and x[9..8+n], zeros elsewhere
    let to_core = |x: &[f64]| -> Vec<f64> {
        (0..2 * n)
            .map(|i| x[if i < n { i } else { 8 + i - n }])
            .collect()
    };
    let z0 = sim.state();
    assert_eq!(to_core(&x), z0.as_slice(), "initial states");
    let (mut dx, mut y) = (vec![0.0; nx], [0.0; 7]);
    let mut t = 0.0;
    for k in 0..sc.steps {
        let (u1, u2) = load(k);
        inst.set_float64(&[q1, q2], &[u1, u2]).unwrap();
        sim.set_inputs(u1, u2).unwrap();
        inst.get_continuous_state_derivatives(&mut dx).unwrap();
        inst.get_float64(&outs, &mut y).unwrap();
        let zdot = sim.system().derivative(&sim.state(), &sim.inputs());
        for (i, d) in to_core(&dx).iter().enumerate() {
            assert_eq!(
                d.to_bits(),
                zdot[i].to_bits(),
                "ME step {k}: derivative {i}: {d:e} vs {:e}",
                zdot[i]
            );
        }
        check_outputs(&format!("ME step {k}"), &y, &sim);
        // explicit Euler by the importer; the core gets the very same state
        for i in 0..nx {
            x[i] += sc.h * dx[i];
        }
        t += sc.h;
        inst.set_time(t).unwrap();
        inst.set_continuous_states(&x).unwrap();
        let (mut enter, mut term) = (true, true);
        inst.completed_integrator_step(true, &mut enter, &mut term)
            .unwrap();
        assert!(!enter && !term);
        sim.set_time(t);
        sim.set_state(&to_core(&x)).unwrap();
    }
    inst.get_float64(&outs, &mut y).unwrap();
    check_outputs("ME end", &y, &sim);
    inst.enter_event_mode().unwrap();
    inst.terminate().unwrap();
}

const FULL: Scenario = Scenario {
    model: ModelKind::Full,
    solver: SolverKind::Exact,
    beta: 0.0,
    preload: false,
    h: 1e-3,
    steps: 600,
};

#[test]
fn cs_full_model_matches_model_core_bit_for_bit() {
    run_cs(&FULL);
}

#[test]
fn cs_two_mass_preloaded_matches_model_core_bit_for_bit() {
    run_cs(&Scenario {
        model: ModelKind::TwoMass,
        preload: true,
        ..FULL
    });
}

#[test]
fn cs_rk4_damped_large_steps_match_model_core_bit_for_bit() {
    run_cs(&Scenario {
        solver: SolverKind::Rk4,
        beta: 1e-5,
        h: 1e-2,
        steps: 100,
        ..FULL
    });
}

#[test]
fn me_full_model_derivatives_and_outputs_match_model_core_bit_for_bit() {
    run_me(&Scenario { h: 1e-5, ..FULL });
}

#[test]
fn me_two_mass_derivatives_and_outputs_match_model_core_bit_for_bit() {
    run_me(&Scenario {
        model: ModelKind::TwoMass,
        preload: true,
        h: 1e-5,
        ..FULL
    });
}

/// The workaround removes only attributes that carry no information the tests use (units and
/// nominal values), and keeps every variable.
#[test]
fn the_xml_workaround_removes_only_units_and_nominals() {
    let (_, xml) = import();
    let (stripped, removed) = for_the_fmi_crate(&xml);
    assert!(!removed.is_empty());
    for name in &removed {
        assert!(
            ["unit", "nominal"].contains(&name.as_str()),
            "removed {name}"
        );
    }
    assert_eq!(
        xml.matches("<Float64 ").count(),
        stripped.matches("<Float64 ").count()
    );
    assert_eq!(
        xml.matches("valueReference=").count(),
        stripped.matches("valueReference=").count()
    );
}
