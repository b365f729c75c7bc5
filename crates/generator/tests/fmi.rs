//! `Generator.fmu` driven in-process through the FMI layer, as an importer would.

use fmi_layer::instance::Instance;
use fmi_layer::state::FmiState;
use fmi_layer::status::Status;
use fmi_layer::Model;
use generator::fmu::table::Var;
use generator::fmu::GeneratorFmu;

fn instance() -> Instance<GeneratorFmu> {
    Instance::new(Box::new(|_: Status, _, _: &str| {}), false)
}

fn vr(v: Var) -> u32 {
    v as u32
}

fn get(inst: &Instance<GeneratorFmu>, v: Var) -> f64 {
    let mut out = [0.0];
    inst.get_real(&[vr(v)], &mut out).unwrap();
    out[0]
}

#[test]
fn table_passes_the_layer_checks() {
    fmi_layer::check_table::<GeneratorFmu>().unwrap();
    let xml = fmi_layer::model_description_xml::<GeneratorFmu>();
    assert!(xml.contains("modelIdentifier=\"Generator\""));
    assert!(fmi_layer::documentation_html::<GeneratorFmu>().contains("9549"));
}

#[test]
fn rated_torque_mode_through_the_layer() {
    let mut inst = instance();
    assert_eq!(inst.guid(), fmi_layer::guid::<GeneratorFmu>());
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.state(), FmiState::StepComplete);
    inst.set_real(&[vr(Var::OmegaGen)], &[170.0]).unwrap();
    inst.do_step(0.0, 1e-3).unwrap();
    let t = 1.5e6 / (1800.0 * std::f64::consts::PI / 30.0);
    assert!((get(&inst, Var::Q2) - t).abs() < 1e-9);
    assert!((get(&inst, Var::PEl) - t * 170.0).abs() < 1e-6);
    assert!((get(&inst, Var::TRated) - t).abs() < 1e-9);
}

#[test]
fn variable_speed_with_lag_through_the_layer() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_integer(&[vr(Var::Mode)], &[2]).unwrap();
    inst.set_real(&[vr(Var::Tau), vr(Var::OmegaGen)], &[0.02, 100.0])
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    let k = get(&inst, Var::KOpt);
    let q0 = k * 100.0 * 100.0;
    assert!(
        (get(&inst, Var::Q2) - q0).abs() < 1e-9,
        "the lag starts in equilibrium"
    );
    // A speed step: Q2 does not jump, then approaches the new law value exponentially.
    inst.set_real(&[vr(Var::OmegaGen)], &[150.0]).unwrap();
    assert!((get(&inst, Var::Q2) - q0).abs() < 1e-9);
    let q_law = k * 150.0 * 150.0;
    let mut t = 0.0;
    for _ in 0..30 {
        inst.do_step(t, 1e-3).unwrap();
        t += 1e-3;
    }
    let exact = q_law + (q0 - q_law) * (-t / 0.02_f64).exp();
    assert!((get(&inst, Var::Q2) - exact).abs() < 1e-8 * q_law);
    assert!((get(&inst, Var::PEl) - get(&inst, Var::Q2) * 150.0).abs() < 1e-6);
}

#[test]
fn bad_values_are_rejected_naming_the_variable() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let e = inst.set_integer(&[vr(Var::Mode)], &[4]).unwrap_err();
    assert!(e.message.contains("mode"), "{}", e.message);
    let e = inst.set_real(&[vr(Var::PRated)], &[0.0]).unwrap_err();
    assert!(e.message.contains("P_rated"), "{}", e.message);
    let e = inst.set_real(&[vr(Var::Efficiency)], &[0.0]).unwrap_err();
    assert!(e.message.contains("efficiency"), "{}", e.message);
    assert_eq!(get(&inst, Var::Efficiency), 1.0);
}

#[test]
fn lag_state_serialization_round_trips_and_rejects_bad_bytes() {
    let mut m = GeneratorFmu::new();
    m.set_integer(vr(Var::Mode), 2).unwrap();
    m.set_real(vr(Var::Tau), 0.1).unwrap();
    m.initialize(0.0).unwrap();
    m.set_real(vr(Var::OmegaGen), 120.0).unwrap();
    m.do_step(0.0, 0.01).unwrap();
    let bytes = m.serialize();
    let back = GeneratorFmu::deserialize(&bytes).unwrap();
    assert_eq!(back.serialize(), bytes);
    assert_eq!(
        back.get_real(vr(Var::Q2)).unwrap(),
        m.get_real(vr(Var::Q2)).unwrap()
    );
    let (mut a, mut b) = (m.clone(), back);
    a.do_step(0.01, 0.01).unwrap();
    b.do_step(0.01, 0.01).unwrap();
    assert_eq!(
        a.get_real(vr(Var::Q2)).unwrap(),
        b.get_real(vr(Var::Q2)).unwrap()
    );
    assert!(GeneratorFmu::deserialize(&bytes[..bytes.len() - 3])
        .unwrap_err()
        .message
        .contains("truncated"));
    let mut long = bytes.clone();
    long.extend_from_slice(&[1, 2]);
    assert!(GeneratorFmu::deserialize(&long)
        .unwrap_err()
        .message
        .contains("trailing"));
    let mut inf = bytes.clone();
    let n = inf.len();
    inf[n - 8..].copy_from_slice(&f64::INFINITY.to_le_bytes());
    assert!(GeneratorFmu::deserialize(&inf)
        .unwrap_err()
        .message
        .contains("not finite"));
    let mut mode = bytes;
    mode[4] = 7;
    assert!(GeneratorFmu::deserialize(&mode)
        .unwrap_err()
        .message
        .contains("mode"));
}

#[test]
fn fmu_state_restores_the_lag() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_integer(&[vr(Var::Mode)], &[2]).unwrap();
    inst.set_real(&[vr(Var::Tau)], &[0.05]).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set_real(&[vr(Var::OmegaGen)], &[100.0]).unwrap();
    inst.do_step(0.0, 0.01).unwrap();
    let addr = inst.register(inst.snapshot()) as usize;
    let q = get(&inst, Var::Q2);
    inst.do_step(0.01, 0.01).unwrap();
    assert_ne!(get(&inst, Var::Q2), q);
    let bytes = inst.serialize_snapshot(addr).unwrap();
    let snap = inst.deserialize_snapshot(&bytes).unwrap();
    let addr2 = inst.register(snap) as usize;
    inst.restore(addr2).unwrap();
    assert_eq!(get(&inst, Var::Q2), q);
}
