//! The variable table of `Generator.fmu`: one row per variable, the single source of value
//! references, get/set dispatch, `modelDescription.xml` and the FMU's documentation.
#![forbid(unsafe_code)]

use fmi_layer::table::{calculated, real, Initial, Kind, UnitDefinition};

use crate::torque::{K_OPT, N_RATED, OMEGA_RATED, P_RATED, Q2_MAX};

const POS: Option<f64> = Some(0.0);
const CALC: Option<Initial> = Some(Initial::Calculated);

fmi_layer::variable_table! {
    OmegaGen = 1, "omega_gen", real(OMEGA_RATED, "rad/s", None, None), Input, Continuous, None,
        "Generator-shaft speed (Gearbox.fmu output omega_gen)", [];
    Q2Demand = 2, "Q2_demand", real(crate::torque::T_RATED, "N.m", None, None), Input, Continuous, None,
        "Generator torque demanded by a turbine controller (Controller.fmu output Q_gen_demand); used in mode 3 only", [];

    Q2 = 10, "Q2", calculated("N.m", None), Output, Continuous, CALC,
        "Electromagnetic torque on the generator shaft, positive braking. Direct feed-through from omega_gen without lag; with tau > 0 it depends only on the lag state (the declared dependency is then a superset). In mode 3 the torque demand Q2_demand takes the law's place", [OmegaGen, Q2Demand, QLag];
    PEl = 11, "P_el", calculated("W", None), Output, Continuous, CALC,
        "Electrical power efficiency*Q2*omega_gen", [OmegaGen, Q2Demand, QLag];

    Mode = 100, "mode", Kind::Integer { start: Some(1), min: Some(1), max: Some(3) }, Parameter, Fixed, None,
        "Torque law: 1 = rated torque, eq. 8 (T = 60000/(2 pi) P/n); 2 = k_opt omega^2 below rated speed, P_rated/omega above, capped at Q2_max, 0 below omega_min; 3 = follow the input Q2_demand (a controller's), through the lag tau", [];
    PRated = 101, "P_rated", real(P_RATED, "W", POS, None), Parameter, Fixed, None,
        "Rated power; must be > 0", [];
    NRated = 102, "n_rated", real(N_RATED, "rpm", POS, None), Parameter, Fixed, None,
        "Rated (design) generator speed; must be > 0", [];
    KOpt = 103, "k_opt", real(K_OPT, "N.m.s2/rad2", POS, None), Parameter, Fixed, None,
        "Gain of the variable-speed law Q2 = k_opt omega^2; default P_rated/omega_rated^3, continuous at rated speed", [];
    Q2Max = 104, "Q2_max", real(Q2_MAX, "N.m", POS, None), Parameter, Fixed, None,
        "Torque cap of the variable-speed law (default 1.2 times rated torque)", [];
    OmegaMin = 105, "omega_min", real(0.0, "rad/s", POS, None), Parameter, Fixed, None,
        "Cut-in speed of the variable-speed law: zero torque below it", [];
    Tau = 106, "tau", real(0.0, "s", POS, None), Parameter, Fixed, None,
        "Time constant of the first-order torque lag (0 = no lag)", [];
    Efficiency = 107, "efficiency", Kind::Real { start: Some(1.0), unit: Some("1"), min: Some(0.0), max: Some(1.0) }, Parameter, Fixed, None,
        "Electrical efficiency in P_el = efficiency*Q2*omega_gen (1: losses neglected); must be > 0", [];

    TRated = 200, "T_rated", calculated("N.m", None), CalculatedParameter, Fixed, CALC,
        "Rated torque P_rated/omega_rated (eq. 8 with the exact constant)", [];
    OmegaRated = 201, "omega_rated", calculated("rad/s", None), CalculatedParameter, Fixed, CALC,
        "Rated speed n_rated*2 pi/60", [];

    // Model Exchange: the torque lag as the continuous state.
    QLag = 300, "q_lag", calculated("N.m", None), Local, Continuous, CALC,
        "Continuous state: the lagged torque (equals Q2 when tau > 0; unused, with derivative 0, when tau = 0)", [];
    DQLag = 301, "der(q_lag)", calculated("N.m/s", None), Local, Continuous, CALC,
        "Time derivative of q_lag, (target - q_lag)/tau", [OmegaGen, Q2Demand, QLag];
}

/// The units the table uses, with their SI base-unit exponents.
pub static UNITS: &[UnitDefinition] = &[
    UnitDefinition::si("1", 0, 0, 0, 0),
    UnitDefinition::si("rad/s", 0, 0, -1, 1),
    UnitDefinition::new("rpm", 0, 0, -1, 1, std::f64::consts::PI / 30.0),
    UnitDefinition::si("N.m", 1, 2, -2, 0),
    UnitDefinition::si("N.m.s2/rad2", 1, 2, 0, -2),
    UnitDefinition::si("W", 1, 2, -3, 0),
    UnitDefinition::si("N.m/s", 1, 2, -3, 0),
    UnitDefinition::si("s", 0, 0, 1, 0),
];
