//! The variable table of `Gearbox.fmu`: one row per variable, the single source of value
//! references, get/set dispatch, `modelDescription.xml` and the FMU's documentation.
//! The names are a contract that system files and scripts rely on (the README lists them); they
//! and the value references never change once released.

use fmi_layer::table::{
    boolean, calculated, integer, real, Causality, Initial, Kind, UnitDefinition,
};

use crate::drivetrain::INPUT_LIMIT;

const fn ratio() -> Kind {
    Kind::Real {
        start: None,
        unit: Some("1"),
        min: Some(1.0),
        max: None,
    }
}
const POS: Option<f64> = Some(0.0);
const CALC: Option<Initial> = Some(Initial::Calculated);

fmi_layer::variable_table! {
    Q1 = 1, "Q1", real(0.0, "N.m", Some(-INPUT_LIMIT), Some(INPUT_LIMIT)), Input, Continuous, None,
        "Aerodynamic torque on the rotor (main shaft), positive driving", [];
    Q2 = 2, "Q2", real(0.0, "N.m", Some(-INPUT_LIMIT), Some(INPUT_LIMIT)), Input, Continuous, None,
        "Generator electromagnetic torque on the high-speed shaft, positive braking", [];

    Delta = 10, "delta", calculated("rad", None), Output, Continuous, CALC,
        "Dynamic transmission error theta_gen - N*theta_rotor at the generator shaft (eq. 19)", [X2, X3, X4, X5, X6, X7, X8];
    DeltaSync = 11, "delta_sync", calculated("rad", None), Output, Continuous, CALC,
        "Quasi-static (synchronization) part of delta under the present inputs (eq. 23, corrected)", [Q1, Q2];
    DeltaVib = 12, "delta_vib", calculated("rad", None), Output, Continuous, CALC,
        "Free-vibration part of delta, delta - delta_sync (eq. 23, corrected)", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8];
    M = 13, "M", calculated("N.m", None), Output, Continuous, CALC,
        "Sun-shaft torque k_s*(theta_sun - theta_4), positive when carrying driving torque (eq. 24)", [X2, X3, X4, X5, X6, X7, X8];
    AlphaSun = 14, "alpha_sun", calculated("rad/s2", None), Output, Continuous, CALC,
        "Angular acceleration of the sun gear", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    OmegaRotor = 15, "omega_rotor", calculated("rad/s", None), Output, Continuous, CALC,
        "Rotor speed, for a coupled rotor model", [X9];
    OmegaGen = 16, "omega_gen", calculated("rad/s", None), Output, Continuous, CALC,
        "Generator-shaft speed, for a coupled generator model", [X9, X10, X11, X12, X13, X14, X15, X16];

    Model = 100, "model", integer(2, 1, Some(2)), Parameter, Fixed, None,
        "Model: 1 = two-mass reduced model (paper section 4), 2 = full 8-DOF chain (paper section 3)", [];
    Solver = 101, "solver", integer(1, 1, Some(2)), Parameter, Fixed, None,
        "Integrator: 1 = exact (matrix exponential), 2 = RK4 with stable sub-steps (the paper's method)", [];
    Beta = 102, "beta", real(0.0, "s", Some(0.0), None), Parameter, Fixed, None,
        "Stiffness-proportional damping coefficient, C = beta*K", [];
    ZPlanet = 110, "z_planet", integer(43, 1, None), Parameter, Fixed, None, "Planet teeth (Table 1, gear 2)", [];
    ZRing = 111, "z_ring", integer(111, 1, None), Parameter, Fixed, None,
        "Ring teeth (Table 1, gear 2'); must exceed z_planet", [];
    ZSun = 112, "z_sun", integer(23, 1, None), Parameter, Fixed, None, "Sun teeth (Table 1, gear 3)", [];
    Z4 = 113, "z_4", integer(99, 1, None), Parameter, Fixed, None, "Stage-2 wheel teeth (Table 1, gear 4)", [];
    Z4p = 114, "z_4p", integer(23, 1, None), Parameter, Fixed, None, "Stage-2 pinion teeth (Table 1, gear 4')", [];
    Z5 = 115, "z_5", integer(104, 1, None), Parameter, Fixed, None, "Stage-3 wheel teeth (Table 1, gear 5)", [];
    Z5p = 116, "z_5p", integer(27, 1, None), Parameter, Fixed, None, "Stage-3 pinion teeth (Table 1, gear 5')", [];
    NPlanets = 117, "n_planets", integer(3, 1, None), Parameter, Fixed, None, "Number of planets", [];
    MPlanetary = 120, "m_planetary", real(0.012, "m", POS, None), Parameter, Fixed, None,
        "Module of the planetary stage (Table 1)", [];
    M4 = 121, "m_4", real(0.010, "m", POS, None), Parameter, Fixed, None, "Module of stage 2 (Table 1)", [];
    M5 = 122, "m_5", real(0.006, "m", POS, None), Parameter, Fixed, None, "Module of stage 3 (Table 1)", [];
    JRotor = 130, "J_rotor", real(2.95e6, "kg.m2", POS, None), Parameter, Fixed, None,
        "Rotor inertia with hub and main shaft (NREL WindPACT 1.5 MW)", [];
    JCarrier = 131, "J_carrier", real(255.134, "kg.m2", POS, None), Parameter, Fixed, None,
        "Planet-carrier inertia (without the orbiting planets)", [];
    JPlanet = 132, "J_planet", real(14.5177, "kg.m2", POS, None), Parameter, Fixed, None,
        "Inertia of one planet about its own axis", [];
    JSun = 133, "J_sun", real(1.31849, "kg.m2", POS, None), Parameter, Fixed, None, "Sun-gear inertia", [];
    J4 = 134, "J_4", real(185.076, "kg.m2", POS, None), Parameter, Fixed, None,
        "Stage-2 wheel inertia (far end of the sun shaft)", [];
    JInt = 135, "J_int", real(19.2558, "kg.m2", POS, None), Parameter, Fixed, None,
        "Intermediate-shaft inertia (pinion 4' with wheel 5)", [];
    J5p = 136, "J_5p", real(0.326009, "kg.m2", POS, None), Parameter, Fixed, None,
        "High-speed pinion 5' inertia", [];
    JGen = 137, "J_gen", real(56.0, "kg.m2", POS, None), Parameter, Fixed, None,
        "Generator rotor inertia (NREL WindPACT 1.5 MW)", [];
    MPlanet = 138, "m_planet", real(326.005, "kg", POS, None), Parameter, Fixed, None,
        "Mass of one planet (orbits on the carrier arm)", [];
    KLss = 140, "k_lss", real(2.04666e9, "N.m/rad", POS, None), Parameter, Fixed, None,
        "Low-speed shaft stiffness, rotor to carrier", [];
    KS = 141, "k_s", real(1.1e9, "N.m/rad", POS, None), Parameter, Fixed, None,
        "Sun-shaft stiffness (the paper's k_s1); ignored when k_s_from_geometry", [];
    KHss = 142, "k_hss", real(2.0e6, "N.m/rad", POS, None), Parameter, Fixed, None,
        "High-speed shaft / coupling stiffness, pinion 5' to generator", [];
    KSp = 143, "k_sp", real(5.33529e9, "N/m", POS, None), Parameter, Fixed, None,
        "Sun-planet mesh stiffness, per mesh, along the line of action", [];
    KRp = 144, "k_rp", real(5.33529e9, "N/m", POS, None), Parameter, Fixed, None,
        "Ring-planet mesh stiffness, per mesh, along the line of action", [];
    K4 = 145, "k_4", real(4.44607e9, "N/m", POS, None), Parameter, Fixed, None,
        "Stage-2 mesh stiffness along the line of action", [];
    K5 = 146, "k_5", real(2.84549e9, "N/m", POS, None), Parameter, Fixed, None,
        "Stage-3 mesh stiffness along the line of action", [];
    OmegaRotorStart = 150, "omega_rotor_start", real(0.0, "rad/s", None, None), Parameter, Fixed, None,
        "Initial rotor speed; every shaft starts at its rigid kinematic speed", [];
    Preload = 151, "preload", boolean(false), Parameter, Fixed, None,
        "Start from the quasi-static deflection under the inputs set before initialization ends", [];
    KSFromGeometry = 160, "k_s_from_geometry", boolean(false), Parameter, Fixed, None,
        "Compute the sun-shaft stiffness from G, D, D1, D2, l1, l2 (eq. 2) instead of k_s", [];
    G = 161, "G", real(80e9, "Pa", POS, None), Parameter, Fixed, None, "Shear modulus of the sun shaft", [];
    D = 162, "D", real(0.10, "m", POS, None), Parameter, Fixed, None, "Bore (inner diameter) of the sun shaft", [];
    D1 = 163, "D1", real(0.35, "m", POS, None), Parameter, Fixed, None,
        "Outer diameter of sun-shaft segment 1; must exceed D", [];
    D2 = 164, "D2", real(0.40, "m", POS, None), Parameter, Fixed, None,
        "Outer diameter of sun-shaft segment 2; must exceed D", [];
    L1 = 165, "l1", real(0.08, "m", POS, None), Parameter, Fixed, None, "Length of sun-shaft segment 1", [];
    L2 = 166, "l2", real(0.06, "m", POS, None), Parameter, Fixed, None, "Length of sun-shaft segment 2", [];

    IP = 200, "i_p", ratio(), CalculatedParameter, Fixed, CALC,
        "Planetary ratio 1 + z_ring/z_sun, carrier to sun (eq. 10)", [];
    I2 = 201, "i_2", ratio(), CalculatedParameter, Fixed, CALC, "Stage-2 ratio z_4/z_4p (eq. 11)", [];
    I3 = 202, "i_3", ratio(), CalculatedParameter, Fixed, CALC, "Stage-3 ratio z_5/z_5p (eq. 11)", [];
    N = 203, "N", ratio(), CalculatedParameter, Fixed, CALC, "Total ratio i_p*i_2*i_3, rotor to generator", [];
    KSEffective = 204, "k_s_effective", calculated("N.m/rad", POS), CalculatedParameter, Fixed, CALC,
        "Sun-shaft stiffness in use: k_s, or eq. 2 of the geometry when k_s_from_geometry", [];
    F1 = 210, "f[1]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 1 (eq. 25): the rigid-body mode, 0", [];
    F2 = 211, "f[2]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 2 (eq. 25); the sun-shaft mode of the two-mass model", [];
    F3 = 212, "f[3]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 3 (eq. 25); 0 for the two-mass model", [];
    F4 = 213, "f[4]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 4 (eq. 25); 0 for the two-mass model", [];
    F5 = 214, "f[5]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 5 (eq. 25); 0 for the two-mass model", [];
    F6 = 215, "f[6]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 6 (eq. 25); 0 for the two-mass model", [];
    F7 = 216, "f[7]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 7 (eq. 25); 0 for the two-mass model", [];
    F8 = 217, "f[8]", calculated("Hz", POS), CalculatedParameter, Fixed, CALC,
        "Natural frequency 8 (eq. 25); 0 for the two-mass model", [];

    // Model Exchange: the continuous states x = [theta_rotor, d_1..d_7, omega_rotor, d_1'..d_7']
    // (rigid-relative coordinates, docs/model.md); the two-mass model uses x[1], x[2], x[9], x[10].
    X1 = 300, "x[1]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 1: rotor angle theta_rotor", [];
    X2 = 301, "x[2]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 2: deflection d_1 of chain body 2 from its rigid position s_1*theta_rotor (two-mass model: x[2] only; the others stay 0)", [];
    X3 = 302, "x[3]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 3: deflection d_2 of chain body 3 from its rigid position s_2*theta_rotor (two-mass model: x[2] only; the others stay 0)", [];
    X4 = 303, "x[4]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 4: deflection d_3 of chain body 4 from its rigid position s_3*theta_rotor (two-mass model: x[2] only; the others stay 0)", [];
    X5 = 304, "x[5]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 5: deflection d_4 of chain body 5 from its rigid position s_4*theta_rotor (two-mass model: x[2] only; the others stay 0)", [];
    X6 = 305, "x[6]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 6: deflection d_5 of chain body 6 from its rigid position s_5*theta_rotor (two-mass model: x[2] only; the others stay 0)", [];
    X7 = 306, "x[7]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 7: deflection d_6 of chain body 7 from its rigid position s_6*theta_rotor (two-mass model: x[2] only; the others stay 0)", [];
    X8 = 307, "x[8]", calculated("rad", None), Local, Continuous, CALC,
        "Continuous state 8: deflection d_7 of chain body 8 from its rigid position s_7*theta_rotor (two-mass model: x[2] only; the others stay 0)", [];
    X9 = 308, "x[9]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 9: rotor speed omega_rotor", [];
    X10 = 309, "x[10]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 10: deflection rate d_1' of chain body 2 (two-mass model: x[10] only; the others stay 0)", [];
    X11 = 310, "x[11]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 11: deflection rate d_2' of chain body 3 (two-mass model: x[10] only; the others stay 0)", [];
    X12 = 311, "x[12]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 12: deflection rate d_3' of chain body 4 (two-mass model: x[10] only; the others stay 0)", [];
    X13 = 312, "x[13]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 13: deflection rate d_4' of chain body 5 (two-mass model: x[10] only; the others stay 0)", [];
    X14 = 313, "x[14]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 14: deflection rate d_5' of chain body 6 (two-mass model: x[10] only; the others stay 0)", [];
    X15 = 314, "x[15]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 15: deflection rate d_6' of chain body 7 (two-mass model: x[10] only; the others stay 0)", [];
    X16 = 315, "x[16]", calculated("rad/s", None), Local, Continuous, CALC,
        "Continuous state 16: deflection rate d_7' of chain body 8 (two-mass model: x[10] only; the others stay 0)", [];
    DX1 = 320, "der(x[1])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[1]", [X9];
    DX2 = 321, "der(x[2])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[2]", [X10];
    DX3 = 322, "der(x[3])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[3]", [X11];
    DX4 = 323, "der(x[4])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[4]", [X12];
    DX5 = 324, "der(x[5])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[5]", [X13];
    DX6 = 325, "der(x[6])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[6]", [X14];
    DX7 = 326, "der(x[7])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[7]", [X15];
    DX8 = 327, "der(x[8])", calculated("rad/s", None), Local, Continuous, CALC,
        "Time derivative of x[8]", [X16];
    DX9 = 328, "der(x[9])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[9]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    DX10 = 329, "der(x[10])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[10]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    DX11 = 330, "der(x[11])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[11]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    DX12 = 331, "der(x[12])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[12]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    DX13 = 332, "der(x[13])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[13]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    DX14 = 333, "der(x[14])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[14]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    DX15 = 334, "der(x[15])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[15]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
    DX16 = 335, "der(x[16])", calculated("rad/s2", None), Local, Continuous, CALC,
        "Time derivative of x[16]", [Q1, Q2, X2, X3, X4, X5, X6, X7, X8, X10, X11, X12, X13, X14, X15, X16];
}

/// The units the table uses, with their SI base-unit exponents.
pub static UNITS: &[UnitDefinition] = &[
    UnitDefinition::si("1", 0, 0, 0, 0),
    UnitDefinition::si("N.m", 1, 2, -2, 0),
    UnitDefinition::si("rad", 0, 0, 0, 1),
    UnitDefinition::si("rad/s", 0, 0, -1, 1),
    UnitDefinition::si("rad/s2", 0, 0, -2, 1),
    UnitDefinition::si("s", 0, 0, 1, 0),
    UnitDefinition::si("m", 0, 1, 0, 0),
    UnitDefinition::si("kg", 1, 0, 0, 0),
    UnitDefinition::si("kg.m2", 1, 2, 0, 0),
    UnitDefinition::si("N.m/rad", 1, 2, -2, -1),
    UnitDefinition::si("N/m", 1, 0, -2, 0),
    UnitDefinition::si("Pa", 1, -1, -2, 0),
    UnitDefinition::si("Hz", 0, 0, -1, 0),
];

/// The variable table as a Markdown table (name, causality, type, start, unit, min, max,
/// description), for
/// the README; a test keeps the README's copy equal to it.
pub fn markdown() -> String {
    use std::fmt::Write;
    let mut out = String::from(
        "| name | causality | type | start | unit | min | max | description |\n|---|---|---|---|---|---|---|---|\n",
    );
    for v in VARIABLES {
        let text = |x: Option<String>| x.unwrap_or_else(|| "–".into());
        let num = |x: f64| {
            if x != 0.0 && x.abs() >= 1e6 {
                format!("{x:e}")
            } else {
                format!("{x}")
            }
        };
        let (ty, start, unit, min, max) = match v.kind {
            Kind::Real {
                start,
                unit,
                min,
                max,
            } => ("Real", start.map(num), unit, min.map(num), max.map(num)),
            Kind::Integer { start, min, max } => (
                "Integer",
                start.map(|s| s.to_string()),
                None,
                min.map(|m| m.to_string()),
                max.map(|m| m.to_string()),
            ),
            Kind::Boolean { start } => ("Boolean", start.map(|s| s.to_string()), None, None, None),
            Kind::String { start } => (
                "String",
                start.map(|s| format!("\"{s}\"")),
                None,
                None,
                None,
            ),
        };
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        };
        let _ = writeln!(
            out,
            "| `{}` | {causality} | {ty} | {} | {} | {} | {} | {} |",
            v.name,
            text(start),
            unit.unwrap_or("–"),
            text(min),
            text(max),
            markdown_escape(v.description)
        );
    }
    out
}

/// `text` with the characters Markdown would read as emphasis, code, links, HTML or a cell
/// boundary backslash-escaped, so that a description such as `i_p*i_2*i_3` renders as written.
fn markdown_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if matches!(c, '\\' | '*' | '_' | '`' | '|' | '<' | '[' | ']') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}
