//! The variable table of `Controller.fmu`: one row per variable, the single source of value
//! references, get/set dispatch, `modelDescription.xml` and the FMU's documentation.
#![forbid(unsafe_code)]

use fmi_layer::table::{real, string, Initial, Kind, UnitDefinition};

const POS: Option<f64> = Some(0.0);
const CALC: Option<Initial> = Some(Initial::Calculated);
const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

/// Rated generator speed, 1800 rpm in rad/s: the start value of `omega_gen`.
pub const OMEGA_GEN_RATED: f64 = 1800.0 * std::f64::consts::PI / 30.0;
/// Rated rotor speed in rad/s (1800 rpm through the gearbox ratio 96.59).
pub const OMEGA_ROTOR_RATED: f64 = 1.9515;
/// Rated generator torque 1.5 MW / 188.5 rad/s in N.m.
pub const TORQUE_RATED: f64 = 1.5e6 / OMEGA_GEN_RATED;

fmi_layer::variable_table! {
    OmegaGen = 1, "omega_gen", real(OMEGA_GEN_RATED, "rad/s", None, None), Input, Continuous, None,
        "Measured generator speed (avrSWAP record 20); Gearbox.fmu output omega_gen", [];
    OmegaRotor = 2, "omega_rotor", real(OMEGA_ROTOR_RATED, "rad/s", None, None), Input, Continuous, None,
        "Measured rotor speed (avrSWAP record 21); Gearbox.fmu output omega_rotor", [];
    QGen = 3, "Q_gen", real(TORQUE_RATED, "N.m", None, None), Input, Continuous, None,
        "Measured generator torque (avrSWAP record 23); Generator.fmu output Q2", [];
    PEl = 4, "P_el", real(1.5e6, "W", None, None), Input, Continuous, None,
        "Measured electrical power (avrSWAP record 15); Generator.fmu output P_el", [];
    Pitch = 5, "pitch", real(0.0, "rad", Some(-HALF_PI), Some(HALF_PI)), Input, Continuous, None,
        "Measured collective blade pitch (avrSWAP records 4, 33, 34). ROSCO reads it only at its first call (to start its pitch integrator); without a pitch actuator model leave it at the initial pitch", [];
    VWind = 6, "v_wind", real(11.5, "m/s", POS, None), Input, Continuous, None,
        "Measured hub-height wind speed (avrSWAP record 27)", [];

    QGenDemand = 10, "Q_gen_demand", Kind::Real { start: None, unit: Some("N.m"), min: None, max: None }, Output, Discrete, CALC,
        "Demanded generator torque (avrSWAP record 47), held between controller calls; before initialization ends, the measured Q_gen", [];
    PitchDemand = 11, "pitch_demand", Kind::Real { start: None, unit: Some("rad"), min: None, max: None }, Output, Discrete, CALC,
        "Demanded collective blade pitch (avrSWAP record 42), held between controller calls; before initialization ends, the measured pitch", [];
    Calls = 12, "calls", Kind::Integer { start: None, min: Some(0), max: None }, Output, Discrete, CALC,
        "Number of DISCON calls made so far (the first at the end of initialization)", [];

    Dt = 100, "dt", real(0.01, "s", POS, None), Parameter, Fixed, None,
        "Controller time step (avrSWAP record 3): DISCON is called at start_time + k*dt, at the first communication point at or before each such instant; must be > 0", [];
    DisconLibrary = 101, "discon_library", string(""), Parameter, Fixed, None,
        "Path of the DISCON controller library (a Bladed-style shared library exporting DISCON). Empty: the environment variable CONTROLLER_DISCON_LIBRARY if set, else the FMU's bundled ROSCO (resources/rosco/lib/libdiscon.so). A relative path is taken from the current working directory. Loaded when initialization ends: a path that does not exist or a library that does not load is an error then, naming the path", [];
    DisconInfile = 102, "discon_infile", string(""), Parameter, Fixed, None,
        "Path of the controller's parameter file, passed to DISCON as accINFILE (ROSCO: DISCON.IN). Empty: the environment variable CONTROLLER_DISCON_INFILE if set, else the FMU's bundled DISCON.IN (resources/DISCON.IN, tuned for this turbine). A relative path is taken from the current working directory. Read by the controller's first call when initialization ends", [];
}

/// The units the table uses, with their SI base-unit exponents.
pub static UNITS: &[UnitDefinition] = &[
    UnitDefinition::si("rad/s", 0, 0, -1, 1),
    UnitDefinition::si("rad", 0, 0, 0, 1),
    UnitDefinition::si("N.m", 1, 2, -2, 0),
    UnitDefinition::si("W", 1, 2, -3, 0),
    UnitDefinition::si("m/s", 0, 1, -1, 0),
    UnitDefinition::si("s", 0, 0, 1, 0),
];
