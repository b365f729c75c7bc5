//! The variable table of `Rotor.fmu`: one row per variable, the single source of value
//! references, get/set dispatch, `modelDescription.xml` and the FMU's documentation.
#![forbid(unsafe_code)]

use fmi_layer::table::{boolean, calculated, integer, real, Initial, Kind, UnitDefinition};

const POS: Option<f64> = Some(0.0);
const CALC: Option<Initial> = Some(Initial::Calculated);
const DEG: f64 = std::f64::consts::PI / 180.0;
const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

fmi_layer::variable_table! {
    V = 1, "v", real(crate::aero::RATED_WIND_SPEED, "m/s", POS, None), Input, Continuous, None,
        "Free-stream wind speed at the hub", [];
    Omega = 2, "omega", real(crate::aero::RATED_OMEGA, "rad/s", None, None), Input, Continuous, None,
        "Rotor speed (positive in the direction the aerodynamic torque drives)", [];
    Pitch = 3, "pitch", real(0.0, "rad", Some(-HALF_PI), Some(HALF_PI)), Input, Continuous, None,
        "Collective blade pitch, positive towards feather (lowers the angle of attack)", [];

    Q1 = 10, "Q1", calculated("N.m", None), Output, Continuous, CALC,
        "Aerodynamic torque on the rotor shaft, positive driving (sum of eq. 9, corrected)", [V, Omega, Pitch];
    PAero = 11, "P_aero", calculated("W", None), Output, Continuous, CALC,
        "Aerodynamic power Q1*omega", [V, Omega, Pitch];
    Thrust = 12, "thrust", calculated("N", None), Output, Continuous, CALC,
        "Rotor thrust along the shaft", [V, Omega, Pitch];
    Tsr = 13, "tsr", calculated("1", None), Output, Continuous, CALC,
        "Tip-speed ratio omega*R/v (0 when v = 0, where it is undefined)", [V, Omega, Pitch];
    BemConverged = 14, "bem_converged", Kind::Boolean { start: None }, Output, Discrete, CALC,
        "False when some element has no BEM solution (no sign change of Ning's residual on any of its brackets: that element then uses the inflow without induction) or hit bem_max_iterations (best estimate used); a warning, not an error. True without induction", [V, Omega, Pitch];
    BemIterationsMax = 15, "bem_iterations_max", Kind::Integer { start: None, min: Some(0), max: None }, Output, Discrete, CALC,
        "Largest number of BEM residual evaluations (bracket ends and Brent steps) over the span elements at the present inputs (0 without induction)", [V, Omega, Pitch];
    BemEvaluations = 16, "bem_evaluations", Kind::Integer { start: None, min: Some(0), max: None }, Output, Discrete, CALC,
        "BEM residual evaluations summed over the span elements at the present inputs (0 without induction)", [V, Omega, Pitch];

    Radius = 100, "R", real(38.5, "m", POS, None), Parameter, Fixed, None,
        "Tip radius (77 m diameter, 1.5 MW class); must be > 0", [];
    HubRadius = 101, "hub_radius", real(1.5, "m", POS, None), Parameter, Fixed, None,
        "Hub radius where the blade span starts; must be < R", [];
    Blades = 102, "B", integer(3, 1, None), Parameter, Fixed, None, "Number of blades", [];
    Rho = 103, "rho", real(1.225, "kg/m3", POS, None), Parameter, Fixed, None,
        "Air density (ISA sea level, 15 degC); must be > 0", [];
    NElements = 104, "n_elements", integer(40, 1, Some(100_000)), Parameter, Fixed, None,
        "Number of span elements per blade (midpoint rule)", [];
    ChordRoot = 105, "chord_root", real(3.0, "m", POS, None), Parameter, Fixed, None,
        "Chord at the hub radius before chord_scale (linear taper); must be > 0", [];
    ChordTip = 106, "chord_tip", real(1.0, "m", POS, None), Parameter, Fixed, None,
        "Chord at the tip before chord_scale (linear taper); must be > 0", [];
    ChordScale = 107, "chord_scale", real(crate::aero::DEFAULT_CHORD_SCALE, "1", POS, None), Parameter, Fixed, None,
        "Factor on the chord distribution, tuned so that Q1 = 768.7 kN.m at v = 11.5 m/s, omega = 1.95 rad/s, pitch 0 with induction", [];
    TsrDesign = 108, "tsr_design", real(7.0, "1", POS, None), Parameter, Fixed, None,
        "Design tip-speed ratio of the twist: theta(r) = 2/3 atan(R/(tsr_design r)) - alpha_design", [];
    AlphaDesign = 109, "alpha_design", real(6.0 * DEG, "rad", Some(-HALF_PI), Some(HALF_PI)), Parameter, Fixed, None,
        "Design angle of attack of the twist (6 deg); must be below alpha_stall in magnitude", [];
    Cd0 = 110, "cd0", real(0.008, "1", POS, None), Parameter, Fixed, None,
        "Zero-lift drag coefficient of C_D = cd0 + k_drag alpha^2", [];
    KDrag = 111, "k_drag", real(0.5, "1/rad2", POS, None), Parameter, Fixed, None,
        "Quadratic drag factor of C_D = cd0 + k_drag alpha^2", [];
    AlphaStall = 112, "alpha_stall", real(12.0 * DEG, "rad", POS, Some(std::f64::consts::FRAC_PI_4)), Parameter, Fixed, None,
        "Stall angle: C_L = 2 pi alpha up to it, flat plate from alpha_stall + 8 deg, linear blend between", [];
    Induction = 113, "induction", boolean(true), Parameter, Fixed, None,
        "Solve axial and tangential induction by BEM, Ning's guaranteed-convergence method with Buhl's high-induction correction (false: inflow from v and omega r directly)", [];
    BemTolerance = 114, "bem_tolerance", real(1e-6, "rad", POS, None), Parameter, Fixed, None,
        "Tolerance of Brent's method on the inflow angle phi of each element (the root is bracketed to this width); the default 1e-6 rad keeps the error it causes below 21 N.m of Q1 on the operating range, 1 % of the 0.5 % of rated torque the rotor is checked against CCBlade with; must be > 0", [];
    BemMaxIterations = 115, "bem_max_iterations", integer(500, 1, None), Parameter, Fixed, None,
        "Cap on the BEM residual evaluations per element (bracket ends and Brent steps)", [];
    TipLoss = 116, "tip_loss", boolean(true), Parameter, Fixed, None,
        "Prandtl tip loss in the BEM residual", [];
    HubLoss = 117, "hub_loss", boolean(false), Parameter, Fixed, None,
        "Prandtl hub loss in the BEM residual", [];
    WarmStart = 118, "warm_start", boolean(true), Parameter, Fixed, None,
        "Start each BEM solve from the previous solve's inflow angles: the same bracket and root as a cold solve, to bem_tolerance, at fewer residual evaluations (the warm start is part of the FMU state); false: every solve cold, a pure function of parameters and inputs", [];

    Area = 200, "area", calculated("m2", POS), CalculatedParameter, Fixed, CALC,
        "Swept area pi R^2", [];
}

/// The units the table uses, with their SI base-unit exponents.
pub static UNITS: &[UnitDefinition] = &[
    UnitDefinition::si("1", 0, 0, 0, 0),
    UnitDefinition::si("m/s", 0, 1, -1, 0),
    UnitDefinition::si("rad/s", 0, 0, -1, 1),
    UnitDefinition::si("rad", 0, 0, 0, 1),
    UnitDefinition::si("N.m", 1, 2, -2, 0),
    UnitDefinition::si("W", 1, 2, -3, 0),
    UnitDefinition::si("N", 1, 1, -2, 0),
    UnitDefinition::si("m", 0, 1, 0, 0),
    UnitDefinition::si("m2", 0, 2, 0, 0),
    UnitDefinition::si("kg/m3", 1, -3, 0, 0),
    UnitDefinition::si("1/rad2", 0, 0, 0, -2),
];
