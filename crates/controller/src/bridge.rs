//! A sampled turbine controller behind the DISCON interface: the first call (status 0) with
//! the real turbine state, later calls (status 1) every controller time step, demands held
//! between calls (zero-order hold).
//!
//! The final call (status −1) ends the run: [`Controller::finish`], or, if it was not made,
//! the controller's drop while the library is live (the first call succeeded and no call
//! failed since). ROSCO 2.10 on status −1 reads the array and runs its signal filters but
//! computes no demand (its `DISCON.F90` skips the control calculations), and its debug
//! routine closes the `.RO.dbg` files it writes with `LoggingLevel > 0`; without the final
//! call they stay open until the process ends. OpenFAST's ServoDyn and the toolbox's `Sim`
//! make the same final call.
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

/// Where a controller is in its life: calls allowed, or why not.
#[derive(Debug, Clone, PartialEq)]
enum Life {
    /// The last call succeeded: further calls and the final call are due.
    Live,
    /// The final call (status −1) was made at this time.
    Finished(f64),
    /// A call failed with this message: the library's state is undefined, no call is made.
    Failed(String),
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
    /// Time (s) and measurements of the last call: the final call at drop repeats them.
    last_time: f64,
    last: Measurements,
    life: Life,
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
            last_time: time,
            last: *m,
            life: Life::Live,
        };
        // A failed first call leaves `life` Failed: the drop makes no final call.
        c.call_with_status(0, time, m)?;
        Ok(c)
    }

    /// The final call (status −1) at `time` with the measured state, once: `Ok(true)` when it
    /// was made, `Ok(false)` when none is due (it was made already, or an earlier call failed
    /// and the library's state is undefined). An error flag or message from the controller is
    /// the `Err`, the controller is finished all the same. The demands stay those of the last
    /// regular call (ROSCO computes none at its final call).
    pub fn finish(&mut self, time: f64, m: &Measurements) -> Result<bool, String> {
        if self.life != Life::Live {
            return Ok(false);
        }
        let demands = self.demands;
        let r = self.call_with_status(-1, time, m);
        self.demands = demands;
        self.life = Life::Finished(time);
        r.map(|_| true)
    }

    /// Whether the final call has been made.
    pub fn finished(&self) -> bool {
        matches!(self.life, Life::Finished(_))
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
        match &self.life {
            Life::Live => {}
            Life::Finished(t) => {
                return Err(format!(
                    "{} (DISCON): no call at t = {time} s, the controller made its final call at t = {t} s",
                    self.discon.path().display()
                ))
            }
            Life::Failed(e) => {
                return Err(format!(
                    "{} (DISCON): no call at t = {time} s after an earlier failure: {e}",
                    self.discon.path().display()
                ))
            }
        }
        let r = self.call_checked(status, time, m);
        if let Err(e) = &r {
            self.life = Life::Failed(e.clone());
        }
        r
    }

    fn call_checked(
        &mut self,
        status: i32,
        time: f64,
        m: &Measurements,
    ) -> Result<Demands, String> {
        self.swap.write_call(status, time, self.dt, m);
        self.last_time = time;
        self.last = *m;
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

impl Drop for Controller {
    /// The final call if it is still due, with the time and measurements of the last call.
    /// A drop has no caller to return an error to, so a failing final call is reported on
    /// standard error (the channel ROSCO itself prints its errors on).
    fn drop(&mut self) {
        let (time, m) = (self.last_time, self.last);
        if let Err(e) = self.finish(time, &m) {
            eprintln!("final controller call at drop: {e}");
        }
    }
}
