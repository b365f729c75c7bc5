//! The Gearbox variable table against the model and the interface contract.

use fmi_layer::table::{Causality, Kind};
use fmi_layer::Model;
use gearbox::fmu::GearboxFmu;
use gearbox::{Drivetrain, Parameters};

/// The names of `shared/design/interface.md`, which system files and scripts rely on.
const CONTRACT: &[&str] = &[
    "Q1",
    "Q2",
    "delta",
    "delta_sync",
    "delta_vib",
    "M",
    "alpha_sun",
    "omega_rotor",
    "omega_gen",
    "model",
    "solver",
    "beta",
    "z_planet",
    "z_ring",
    "z_sun",
    "z_4",
    "z_4p",
    "z_5",
    "z_5p",
    "n_planets",
    "m_planetary",
    "m_4",
    "m_5",
    "J_rotor",
    "J_carrier",
    "J_planet",
    "J_sun",
    "J_4",
    "J_int",
    "J_5p",
    "J_gen",
    "m_planet",
    "k_lss",
    "k_s",
    "k_hss",
    "k_sp",
    "k_rp",
    "k_4",
    "k_5",
    "omega_rotor_start",
    "preload",
    "i_p",
    "i_2",
    "i_3",
    "N",
    "f[1]",
    "f[2]",
    "f[3]",
    "f[4]",
    "f[5]",
    "f[6]",
    "f[7]",
    "f[8]",
];

#[test]
fn table_is_consistent_and_holds_the_contract() {
    fmi_layer::check_table::<GearboxFmu>().unwrap_or_else(|p| panic!("table problems: {p:#?}"));
    let vars = GearboxFmu::variables();
    for name in CONTRACT {
        assert!(
            vars.iter().any(|v| v.name == *name),
            "{name} missing from the table"
        );
    }
    for v in vars {
        assert!(!v.description.is_empty(), "{} has no description", v.name);
        if let Kind::Real { unit, .. } = v.kind {
            assert!(unit.is_some(), "{} has no unit", v.name);
        }
    }
}

#[test]
fn start_values_are_what_a_new_instance_holds() {
    let m = GearboxFmu::new();
    for v in GearboxFmu::variables() {
        let vr = v.value_reference;
        match v.kind {
            Kind::Real { start: Some(s), .. } => {
                assert_eq!(m.get_real(vr).unwrap(), s, "{}", v.name)
            }
            Kind::Integer { start: Some(s), .. } => {
                assert_eq!(m.get_integer(vr).unwrap(), s, "{}", v.name)
            }
            Kind::Boolean { start: Some(s) } => {
                assert_eq!(m.get_boolean(vr).unwrap(), s, "{}", v.name)
            }
            _ => {}
        }
    }
    // And those starts are the model's defaults.
    assert_eq!(m.parameters(), Parameters::default());
}

/// The value reference of the variable called `name`.
fn by_name(name: &str) -> u32 {
    GearboxFmu::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

#[test]
fn calculated_parameters_follow_the_model_core() {
    let mut m = GearboxFmu::new();
    m.set_real(by_name("k_s"), 2.2e8).unwrap();
    m.set_integer(by_name("model"), 1).unwrap();
    m.initialize(0.0).unwrap();
    let sim = Drivetrain::new(Parameters {
        k_s: 2.2e8,
        model: gearbox::ModelKind::TwoMass,
        ..Parameters::default()
    })
    .unwrap();
    let f = sim.natural_frequencies_hz();
    for k in 0..8 {
        let expected = f.get(k).copied().unwrap_or(0.0);
        assert_eq!(
            m.get_real(by_name(&format!("f[{}]", k + 1))).unwrap(),
            expected
        );
    }
    assert_eq!(m.get_real(by_name("N")).unwrap(), sim.ratios().n);
}

#[test]
fn rejected_parameters_name_themselves_and_change_nothing() {
    let mut m = GearboxFmu::new();
    for name in ["J_rotor", "J_gen", "k_s", "k_sp", "m_planet", "m_4"] {
        let vr = by_name(name);
        let before = m.get_real(vr).unwrap();
        let err = m.set_real(vr, -1.0).unwrap_err();
        assert!(err.message.starts_with(name), "{err}");
        assert_eq!(m.get_real(vr).unwrap(), before);
    }
    let err = m.set_integer(by_name("solver"), 3).unwrap_err();
    assert!(err.message.contains("solver"), "{err}");
    // Cross-parameter bounds are checked when initialization ends.
    m.set_integer(by_name("z_planet"), 200).unwrap();
    let err = m.initialize(0.0).unwrap_err();
    assert!(err.message.contains("z_ring"), "{err}");
    assert!(m.drivetrain().is_none());
}

#[test]
fn serialization_round_trips_bit_for_bit() {
    let mut m = GearboxFmu::new();
    m.set_real(1, 768.7e3).unwrap();
    m.set_real(2, 7957.7).unwrap();
    m.initialize(0.0).unwrap();
    for _ in 0..100 {
        m.do_step(0.0, 1e-3).unwrap();
    }
    let bytes = m.serialize();
    let mut back = GearboxFmu::deserialize(&bytes).unwrap();
    assert_eq!(back.serialize(), bytes);
    for _ in 0..100 {
        m.do_step(0.0, 1e-3).unwrap();
        back.do_step(0.0, 1e-3).unwrap();
    }
    for v in GearboxFmu::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let (a, b) = (
            m.get_real(v.value_reference).unwrap(),
            back.get_real(v.value_reference).unwrap(),
        );
        assert_eq!(a.to_bits(), b.to_bits(), "{}", v.name);
    }
    for cut in [0, 1, 10, bytes.len() / 2, bytes.len() - 1] {
        assert!(
            GearboxFmu::deserialize(&bytes[..cut]).is_err(),
            "truncated at {cut}"
        );
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(GearboxFmu::deserialize(&longer).is_err());
}

#[test]
fn readme_variable_table_is_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let readme = std::fs::read_to_string(path).unwrap();
    let (start, end) = ("<!-- variables:start -->\n", "<!-- variables:end -->");
    let a = readme
        .find(start)
        .expect("README has the variables:start marker")
        + start.len();
    let b = readme
        .find(end)
        .expect("README has the variables:end marker");
    let generated = gearbox::fmu::table::markdown();
    if std::env::var_os("UPDATE_README").is_some() {
        std::fs::write(
            path,
            format!("{}{}{}", &readme[..a], generated, &readme[b..]),
        )
        .unwrap();
        return;
    }
    assert_eq!(
        &readme[a..b],
        generated,
        "README's variable table drifted: run UPDATE_README=1 cargo test --test fmi_table"
    );
}
