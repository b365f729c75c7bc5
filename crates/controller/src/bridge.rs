//! A sampled turbine controller behind the DISCON interface: the first call (status 0) with
//! the real turbine state, later calls (status 1) every controller time step, demands held
//! between calls (zero-order hold).
//!
//! Unlike ROSCO's Python `ControllerInterface`, whose first call sends fixed stand-ins
//! (1 rad/s generator and rotor speed, 10 m/s wind), the bridge sends the measured state at
//! every call, the first included: ROSCO initialises its filters and its pitch integrator from
//! the first call, so stand-ins there start the run away from the turbine's state.
#![forbid(unsafe_code)]

use std::path::PathBuf;

use crate::discon::Discon;
use crate::swap::{Demands, Measurements, Swap};

/// Where the controller library and its parameter file are, and its time step.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerConfig {
    /// The DISCON shared library (ROSCO: `libdiscon.so`).
    pub library: PathBuf,
    /// The controller's parameter file (ROSCO: `DISCON.IN`), passed as `accINFILE`.
    pub infile: PathBuf,
    /// Controller time step in s (record 3), > 0.
    pub dt: f64,
}

/// A running controller: its private library image, the avrSWAP array it keeps between calls
/// (as ROSCO's Python interface and ServoDyn keep theirs) and the call count.
#[derive(Debug)]
pub struct Controller {
    discon: Discon,
    swap: Swap,
    dt: f64,
    calls: u64,
    demands: Demands,
}

/// `avcOUTNAME`: the root name of any file the controller writes (ROSCO with LoggingLevel > 0
/// writes `<name>.RO.dbg`).
pub const OUTNAME: &str = "Controller";

impl Controller {
    /// Load the library and make the first call (status 0) at `time` with the measured state.
    pub fn start(
        config: &ControllerConfig,
        time: f64,
        m: &Measurements,
    ) -> Result<Controller, String> {
        if !(config.dt > 0.0 && config.dt.is_finite()) {
            return Err(format!("dt = {} must be > 0 s", config.dt));
        }
        let discon = Discon::load(&config.library, &config.infile, OUTNAME)?;
        let mut swap = Swap::default();
        swap.constants(config.infile.to_string_lossy().len(), OUTNAME.len());
        let mut c = Controller {
            discon,
            swap,
            dt: config.dt,
            calls: 0,
            demands: Demands::default(),
        };
        c.call_with_status(0, time, m)?;
        Ok(c)
    }

    /// A later call (status 1) at `time` with the measured state; returns the demands.
    pub fn call(&mut self, time: f64, m: &Measurements) -> Result<Demands, String> {
        self.call_with_status(1, time, m)
    }

    fn call_with_status(
        &mut self,
        status: i32,
        time: f64,
        m: &Measurements,
    ) -> Result<Demands, String> {
        self.swap.write_call(status, time, self.dt, m);
        let r = self.discon.call(&mut self.swap);
        self.calls += 1;
        if r.fail < 0 {
            return Err(format!(
                "{} (DISCON) failed at t = {time} s, call {}: aviFAIL = {}: {}",
                self.discon.path().display(),
                self.calls,
                r.fail,
                if r.message.is_empty() {
                    "(no message)"
                } else {
                    &r.message
                }
            ));
        }
        let d = self.swap.demands();
        if !(d.gen_torque.is_finite() && d.pitch.is_finite()) {
            return Err(format!(
                "{} (DISCON) at t = {time} s demanded generator torque {} N.m and pitch {} rad: not finite",
                self.discon.path().display(),
                d.gen_torque,
                d.pitch
            ));
        }
        self.demands = d;
        Ok(d)
    }

    /// The demands of the last call.
    pub fn demands(&self) -> Demands {
        self.demands
    }

    /// Number of calls made, the first included.
    pub fn calls(&self) -> u64 {
        self.calls
    }

    /// The controller time step in s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The avrSWAP array after the last call.
    pub fn swap(&self) -> &Swap {
        &self.swap
    }

    /// An identifier of the loaded image (distinct for distinct images).
    pub fn image_id(&self) -> usize {
        self.discon.image_id()
    }
}
