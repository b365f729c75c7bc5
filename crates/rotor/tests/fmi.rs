//! `Rotor.fmu` driven in-process through the FMI layer, as an importer would.

use fmi_layer::instance::Instance;
use fmi_layer::state::FmiState;
use fmi_layer::status::Status;
use fmi_layer::Model;
use rotor::aero::{Inflow, Rotor, RotorParameters, WarmStart, RATED_TORQUE};
use rotor::fmu::table::Var;
use rotor::fmu::RotorFmu;

fn instance() -> Instance<RotorFmu> {
    Instance::new(Box::new(|_: Status, _, _: &str| {}), false)
}

fn vr(v: Var) -> u32 {
    v as u32
}

#[test]
fn table_passes_the_layer_checks() {
    fmi_layer::check_table::<RotorFmu>().unwrap();
    let xml = fmi_layer::model_description_xml::<RotorFmu>();
    assert!(xml.contains("modelIdentifier=\"Rotor\""));
    assert!(fmi_layer::documentation_html::<RotorFmu>().contains("Prandtl"));
}

#[test]
fn every_output_depends_on_every_input() {
    let inputs = [vr(Var::V), vr(Var::Omega), vr(Var::Pitch)];
    for v in RotorFmu::variables() {
        if v.causality == fmi_layer::table::Causality::Output {
            assert_eq!(v.depends_on, &inputs, "{}", v.name);
        }
    }
}

#[test]
fn initialize_step_and_read_outputs() {
    let mut inst = instance();
    assert_eq!(inst.guid(), fmi_layer::guid::<RotorFmu>());
    inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[vr(Var::V), vr(Var::Omega)], &[9.0, 1.6])
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.state(), FmiState::StepComplete);
    let direct = RotorParameters::default()
        .loads(&Inflow {
            v: 9.0,
            omega: 1.6,
            pitch: 0.0,
        })
        .unwrap();
    let mut out = [0.0; 4];
    let outs = [vr(Var::Q1), vr(Var::PAero), vr(Var::Thrust), vr(Var::Tsr)];
    let mut t = 0.0;
    for k in 0..10 {
        inst.do_step(t, 1e-3).unwrap();
        t += 1e-3;
        if k == 5 {
            inst.set_real(&[vr(Var::V)], &[10.0]).unwrap();
        }
    }
    inst.set_real(&[vr(Var::V)], &[9.0]).unwrap();
    inst.get_real(&outs, &mut out).unwrap();
    // Warm-started from the solve at initialization: the same root to bem_tolerance, which
    // moves the loads by less than 1 % of the 0.5 % of rated torque and thrust the rotor is
    // held to (`tests/aero.rs` checks that bound).
    let budget = 0.01 * 0.005;
    assert!(
        (out[0] - direct.torque).abs() < budget * RATED_TORQUE,
        "{out:?}"
    );
    assert!((out[1] - direct.power).abs() < budget * RATED_TORQUE * 1.6);
    assert!((out[2] - direct.thrust).abs() < budget * direct.thrust);
    assert_eq!(out[3], direct.tsr);
    let mut b = [0];
    inst.get_boolean(&[vr(Var::BemConverged)], &mut b).unwrap();
    assert_eq!(b, [1]);
    let mut it = [0];
    inst.get_integer(&[vr(Var::BemIterationsMax)], &mut it)
        .unwrap();
    assert!(it[0] as u32 <= direct.iterations_max);
}

#[test]
fn non_convergence_is_an_output_not_an_error() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_integer(&[vr(Var::BemMaxIterations)], &[2])
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 0.01).unwrap();
    let mut b = [1];
    inst.get_boolean(&[vr(Var::BemConverged)], &mut b).unwrap();
    assert_eq!(b, [0]);
}

#[test]
fn inconsistent_parameters_fail_initialization_naming_them() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[vr(Var::HubRadius)], &[50.0]).unwrap();
    let e = inst.exit_initialization_mode().unwrap_err();
    assert!(e.message.contains("hub_radius"), "{}", e.message);
    assert!(inst.set_real(&[vr(Var::V)], &[-1.0]).is_err());
    assert!(inst.set_real(&[vr(Var::Radius)], &[0.0]).is_err());
}

#[test]
fn state_serialization_round_trips_and_rejects_bad_bytes() {
    let mut m = RotorFmu::new();
    m.set_real(vr(Var::V), 7.5).unwrap();
    m.set_real(vr(Var::ChordScale), 0.9).unwrap();
    m.set_boolean(vr(Var::Induction), false).unwrap();
    m.initialize(0.0).unwrap();
    let bytes = m.serialize();
    let back = RotorFmu::deserialize(&bytes).unwrap();
    assert_eq!(back.serialize(), bytes);
    assert_eq!(
        back.get_real(vr(Var::Q1)).unwrap(),
        m.get_real(vr(Var::Q1)).unwrap()
    );
    assert!(RotorFmu::deserialize(&bytes[..bytes.len() - 1])
        .unwrap_err()
        .message
        .contains("truncated"));
    let mut long = bytes.clone();
    long.push(0);
    assert!(RotorFmu::deserialize(&long)
        .unwrap_err()
        .message
        .contains("trailing"));
    let mut nan = bytes.clone();
    nan[4..12].copy_from_slice(&f64::NAN.to_le_bytes());
    assert!(RotorFmu::deserialize(&nan)
        .unwrap_err()
        .message
        .contains("not finite"));
    let mut version = bytes;
    version[0] = 9;
    assert!(RotorFmu::deserialize(&version).is_err());
    assert!(RotorFmu::deserialize(&[]).is_err());
}

#[test]
fn fmu_state_through_the_layer() {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    let addr = inst.register(inst.snapshot()) as usize;
    let bytes = inst.serialize_snapshot(addr).unwrap();
    let mut q = [0.0];
    inst.get_real(&[vr(Var::Q1)], &mut q).unwrap();
    inst.set_real(&[vr(Var::V)], &[5.0]).unwrap();
    let snap = inst.deserialize_snapshot(&bytes).unwrap();
    let addr2 = inst.register(snap) as usize;
    inst.restore(addr2).unwrap();
    let mut q2 = [0.0];
    inst.get_real(&[vr(Var::Q1)], &mut q2).unwrap();
    assert_eq!(q, q2);
}

#[test]
fn inputs_are_solved_once_on_the_first_read_and_equal_an_eager_evaluation() {
    let mut m = RotorFmu::new();
    m.initialize(0.0).unwrap();
    let p = *m.parameters();
    let rotor = Rotor::new(p).unwrap();
    let mut warm = WarmStart::new();
    for (k, (v, omega, pitch)) in [(8.0, 1.3, 0.0), (14.0, 1.95, 0.1), (4.0, 2.3, 0.26)]
        .into_iter()
        .enumerate()
    {
        m.set_real(vr(Var::V), v).unwrap();
        m.set_real(vr(Var::Omega), omega).unwrap();
        m.set_real(vr(Var::Pitch), pitch).unwrap();
        assert!(!m.loads_cached(), "setting inputs must not solve the rotor");
        m.do_step(k as f64 * 0.01, 0.01).unwrap();
        let q1 = m.get_real(vr(Var::Q1)).unwrap();
        assert!(m.loads_cached(), "the first read solves the rotor");
        // The FMU starts each solve from the last (warm_start, default): the same as the
        // library's warm-started evaluation of the same sequence, bit for bit.
        let eager = rotor
            .loads_warm(&Inflow { v, omega, pitch }, &mut warm)
            .unwrap();
        assert_eq!(q1.to_bits(), eager.torque.to_bits());
        assert_eq!(m.get_real(vr(Var::Thrust)).unwrap(), eager.thrust);
        assert_eq!(m.get_real(vr(Var::PAero)).unwrap(), eager.power);
        assert_eq!(
            m.get_integer(vr(Var::BemEvaluations)).unwrap() as u32,
            eager.iterations_total
        );
    }
    // A parameter change drops the cache and the warm start, and the new value is used.
    m.set_real(vr(Var::Rho), 1.0).unwrap();
    assert!(!m.loads_cached());
    let eager = RotorParameters { rho: 1.0, ..p }.loads(m.inflow()).unwrap();
    assert_eq!(m.get_real(vr(Var::Q1)).unwrap(), eager.torque);
    // Without the warm start every solve is the cold one, a pure function of the inputs.
    m.set_boolean(vr(Var::WarmStart), false).unwrap();
    for (v, omega, pitch) in [(9.0, 1.5, 0.0), (9.1, 1.5, 0.0), (9.0, 1.5, 0.0)] {
        m.set_real(vr(Var::V), v).unwrap();
        m.set_real(vr(Var::Omega), omega).unwrap();
        m.set_real(vr(Var::Pitch), pitch).unwrap();
        let cold = RotorParameters { rho: 1.0, ..p }
            .loads(&Inflow { v, omega, pitch })
            .unwrap();
        assert_eq!(
            m.get_real(vr(Var::Q1)).unwrap().to_bits(),
            cold.torque.to_bits()
        );
    }
}

#[test]
fn fmu_state_replays_bit_for_bit() {
    // The pitch moving at every step, and held (the warm start then keeps its evaluations at
    // that pitch, which the state carries).
    for pitch_rate in [0.01, 0.0] {
        replay_bit_for_bit(pitch_rate);
    }
}

fn replay_bit_for_bit(pitch_rate: f64) {
    let mut inst = instance();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_boolean(&[vr(Var::HubLoss)], &[1]).unwrap();
    inst.exit_initialization_mode().unwrap();
    let outs = [vr(Var::Q1), vr(Var::PAero), vr(Var::Thrust), vr(Var::Tsr)];
    let run = |inst: &mut Instance<RotorFmu>, from: usize, to: usize| {
        let mut trace = vec![];
        for k in from..to {
            let x = k as f64;
            inst.set_real(
                &[vr(Var::V), vr(Var::Omega), vr(Var::Pitch)],
                &[8.0 + 0.3 * x, 1.2 + 0.05 * x, 0.02 + pitch_rate * x],
            )
            .unwrap();
            inst.do_step(0.1 * x, 0.1).unwrap();
            let mut y = [0.0; 4];
            inst.get_real(&outs, &mut y).unwrap();
            trace.push(y.map(f64::to_bits));
        }
        trace
    };
    run(&mut inst, 0, 5);
    // Saved after a read (loads cached) and serialized: the copy has no cache.
    let addr = inst.register(inst.snapshot()) as usize;
    let bytes = inst.serialize_snapshot(addr).unwrap();
    let first = run(&mut inst, 5, 15);
    inst.restore(addr).unwrap();
    assert_eq!(run(&mut inst, 5, 15), first);
    let snap = inst.deserialize_snapshot(&bytes).unwrap();
    let addr2 = inst.register(snap) as usize;
    inst.restore(addr2).unwrap();
    assert_eq!(run(&mut inst, 5, 15), first);
}
