//! The `avrSWAP` array of the Bladed-style DISCON interface: the records this bridge writes
//! and reads, numbered from 1 as in the Bladed documentation, OpenFAST ServoDyn
//! (`BladedInterface.f90`) and ROSCO (`ReadWrite_Fcns.f90`, `ReadAvrSWAP`). ROSCO's Python
//! interface (`rosco/toolbox/control_interface.py`) indexes the same array from 0.
//!
//! The array holds 32-bit floats; the bridge converts each f64 value to the nearest f32, as
//! the Python interface does (`numpy.astype(np.float32)`).
#![forbid(unsafe_code)]

/// Number of records in the array, as in ROSCO's Python interface (`avr_size = 500`).
pub const SIZE: usize = 500;
/// Capacity of the `avcMSG` buffer in bytes (ROSCO's Python interface allocates 1000).
pub const MSG_CAPACITY: usize = 1000;
/// Characters the controller may write into `avcMSG` (record 49; the Python interface sends 500).
pub const MSG_MAX_CHARS: f32 = 500.0;

/// Record 1: status, 0 = first call, 1 = later calls, −1 = final call.
pub const STATUS: usize = 1;
/// Record 2: current time in s.
pub const TIME: usize = 2;
/// Record 3: communication interval (the controller's time step) in s.
pub const DT: usize = 3;
/// Record 4: measured pitch of blade 1 in rad.
pub const PITCH_BLADE_1: usize = 4;
/// Record 10: pitch override: 0 = pitch position actuator (must be 0 here).
pub const PITCH_ACTUATOR: usize = 10;
/// Record 15: measured electrical power in W.
pub const POWER: usize = 15;
/// Record 20: measured generator speed in rad/s.
pub const GEN_SPEED: usize = 20;
/// Record 21: measured rotor speed in rad/s.
pub const ROTOR_SPEED: usize = 21;
/// Record 23: measured generator torque in N·m.
pub const GEN_TORQUE: usize = 23;
/// Record 24: measured yaw error in rad.
pub const YAW_ERROR: usize = 24;
/// Record 27: hub-height wind speed in m/s.
pub const WIND_SPEED: usize = 27;
/// Record 28: pitch control: 0 = collective, 1 = individual (the Python interface sends 1).
pub const PITCH_CONTROL: usize = 28;
/// Record 33: measured pitch of blade 2 in rad.
pub const PITCH_BLADE_2: usize = 33;
/// Record 34: measured pitch of blade 3 in rad.
pub const PITCH_BLADE_3: usize = 34;
/// Record 37: nacelle yaw from north in rad.
pub const YAW_FROM_NORTH: usize = 37;
/// Record 42: demanded pitch of blade 1 in rad (output).
pub const PITCH_DEMAND_BLADE_1: usize = 42;
/// Record 47: demanded generator torque in N·m (output).
pub const TORQUE_DEMAND: usize = 47;
/// Record 48: demanded nacelle yaw rate in rad/s (output).
pub const YAW_RATE_DEMAND: usize = 48;
/// Record 49: maximum number of characters in `avcMSG`.
pub const MSG_CHARS: usize = 49;
/// Record 50: number of characters in `accINFILE` (the DISCON.IN path).
pub const INFILE_CHARS: usize = 50;
/// Record 51: number of characters in `avcOUTNAME`.
pub const OUTNAME_CHARS: usize = 51;
/// Record 52: sent as in ROSCO's Python interface (its `char_buffer`, 500).
pub const RECORD_52: usize = 52;
/// Record 53: tower-top fore-aft acceleration in m/s².
pub const TOWER_TOP_ACC: usize = 53;
/// Record 61: number of blades.
pub const BLADES: usize = 61;
/// Record 83: nacelle angular acceleration (IMU) in rad/s².
pub const NACELLE_IMU: usize = 83;

/// The avrSWAP array, indexed by record number (1-based).
#[derive(Debug, Clone, PartialEq)]
pub struct Swap(pub Vec<f32>);

impl Default for Swap {
    fn default() -> Self {
        Self(vec![0.0; SIZE])
    }
}

impl Swap {
    /// Record `n` (1-based).
    pub fn get(&self, n: usize) -> f32 {
        self.0[n - 1]
    }
    /// Set record `n` (1-based) to `x` rounded to f32.
    pub fn set(&mut self, n: usize, x: f64) {
        self.0[n - 1] = x as f32;
    }
}

/// The turbine's measured state at one controller call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurements {
    /// Generator speed in rad/s.
    pub gen_speed: f64,
    /// Rotor speed in rad/s.
    pub rotor_speed: f64,
    /// Generator torque in N·m.
    pub gen_torque: f64,
    /// Electrical power in W.
    pub power: f64,
    /// Collective blade pitch in rad.
    pub pitch: f64,
    /// Hub-height wind speed in m/s.
    pub wind_speed: f64,
}

/// What the controller demands after a call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Demands {
    /// Generator torque in N·m (record 47).
    pub gen_torque: f64,
    /// Collective blade pitch in rad (record 42, blade 1).
    pub pitch: f64,
}

impl Swap {
    /// The constant records of every call, as ROSCO's Python interface sets them at its first
    /// call: number of blades, pitch control flag, string lengths; record 10 stays 0 (pitch
    /// position actuator).
    pub fn constants(&mut self, infile_chars: usize, outname_chars: usize) {
        self.set(BLADES, 3.0);
        self.set(PITCH_CONTROL, 1.0);
        self.set(PITCH_ACTUATOR, 0.0);
        self.0[MSG_CHARS - 1] = MSG_MAX_CHARS;
        self.set(INFILE_CHARS, infile_chars as f64);
        self.set(OUTNAME_CHARS, outname_chars as f64);
        self.0[RECORD_52 - 1] = MSG_MAX_CHARS;
    }

    /// The records of one call: status, time, time step and the measurements (all three blades
    /// at the collective pitch; yaw, tower and nacelle records 0), as
    /// `ControllerInterface.call_controller` writes them.
    pub fn write_call(&mut self, status: i32, time: f64, dt: f64, m: &Measurements) {
        self.set(STATUS, f64::from(status));
        self.set(TIME, time);
        self.set(DT, dt);
        for r in [PITCH_BLADE_1, PITCH_BLADE_2, PITCH_BLADE_3] {
            self.set(r, m.pitch);
        }
        self.set(POWER, m.power);
        self.set(GEN_TORQUE, m.gen_torque);
        self.set(GEN_SPEED, m.gen_speed);
        self.set(ROTOR_SPEED, m.rotor_speed);
        self.set(YAW_ERROR, 0.0);
        self.set(WIND_SPEED, m.wind_speed);
        self.set(YAW_FROM_NORTH, 0.0);
        self.set(NACELLE_IMU, 0.0);
        self.set(TOWER_TOP_ACC, 0.0);
    }

    /// The demands the controller wrote.
    pub fn demands(&self) -> Demands {
        Demands {
            gen_torque: f64::from(self.get(TORQUE_DEMAND)),
            pitch: f64::from(self.get(PITCH_DEMAND_BLADE_1)),
        }
    }
}
