//! The FMU glue of `Controller.fmu`: a DISCON controller library (NREL's ROSCO by default) as
//! an `fmi_layer::Model`, which the layer exports for FMI 2.0 and FMI 3.0 Co-Simulation (a
//! sampled controller has no Model Exchange).
//!
//! [`table`] holds the variable table; [`ControllerFmu`] implements [`fmi_layer::Model`] over
//! [`crate::bridge::Controller`].
//!
//! # Timing
//! The first DISCON call (status 0) is made when initialization ends, at `start_time`, with the
//! inputs present then. Call `k ≥ 1` is made at `start_time + k·dt` during the `fmi2DoStep`
//! whose interval `[t, t + h)` contains that instant, with the inputs of that step (those set
//! at `t`); with `dt < h` several calls fall into one step and see the same inputs. The demands
//! are held between calls and are outputs from the end of the step that made the call.
//!
//! # Library and parameter file
//! Two String parameters (fixed) choose them: `discon_library` (the DISCON shared library) and
//! `discon_infile` (its parameter file, passed as `accINFILE`). For each file the first of
//! these that is given wins:
//! 1. from Rust, [`ControllerFmu::set_files`];
//! 2. the parameter, when not empty;
//! 3. the environment variable, [`ENV_LIBRARY`] or [`ENV_INFILE`], when set and not empty;
//! 4. the copy bundled in the FMU's `resources/`: `rosco/lib/libdiscon.so` (ROSCO's build from
//!    its PyPI wheel, with its runtime libraries in `rosco.libs/` and ROSCO's licence) and
//!    `DISCON.IN` (tuned for this turbine by `controller/tune.py`). The `resources/` folder is
//!    the one the importer names at instantiation (`fmuResourceLocation`, `resourcePath`) when
//!    it exists, else the one beside this binary's `binaries/<platform>/` folder.
//!
//! A parameter beats the environment because it belongs to one instance, while an environment
//! variable holds for the whole process: two instances in one process can then run different
//! controllers. A relative path (parameter or environment variable) is taken from the current
//! working directory when initialization ends. The files are looked at only then
//! (`fmi2ExitInitializationMode`): a path that does not exist, a library that does not load or
//! a parameter file the controller refuses is an `fmi2Error` whose message names the path and
//! where it came from.
//!
//! # FMU state
//! The library keeps its state in its own memory, which cannot be saved. A serialized state
//! taken after initialization is refused by `fmi2DeSerializeFMUstate`; an in-memory state
//! (`fmi2GetFMUstate`) may be set back only while the controller has not been called since it
//! was taken: a step after restoring an older state is refused with an error that says so.
//! A state holds the parameters and inputs, the String parameters `discon_library` and
//! `discon_infile` included as they were set (relative paths are resolved only when
//! initialization ends; a choice made by [`ControllerFmu::set_files`] is not part of it).
#![forbid(unsafe_code)]

pub mod table;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use fmi_layer::bytes::{Reader, Writer};
use fmi_layer::table::{DefaultExperiment, ModelInfo, Variable};
use fmi_layer::{Model, ModelError, ModelResult};

use crate::bridge::{Controller, ControllerConfig};
use crate::swap::{Demands, Measurements};
use table::Var;

/// Environment variable naming the DISCON library to load instead of the bundled ROSCO.
pub const ENV_LIBRARY: &str = "CONTROLLER_DISCON_LIBRARY";
/// Environment variable naming the controller parameter file instead of the bundled DISCON.IN.
pub const ENV_INFILE: &str = "CONTROLLER_DISCON_INFILE";
/// The bundled library, relative to the FMU's `resources/`.
pub const BUNDLED_LIBRARY: &str = "rosco/lib/libdiscon.so";
/// The bundled parameter file, relative to the FMU's `resources/`.
pub const BUNDLED_INFILE: &str = "DISCON.IN";

/// Static description of `Controller.fmu`.
pub static INFO: ModelInfo = ModelInfo {
    model_name: "Controller",
    model_identifier: "Controller",
    description:
        "A wind-turbine controller library with the Bladed-style DISCON interface (avrSWAP \
                  array), by default NREL's ROSCO tuned for the 1.5 MW Rotor-Gearbox-Generator \
                  turbine: measured generator and rotor speed, generator torque, electrical power, \
                  pitch and wind speed in; generator torque and blade pitch demands out.",
    author: "Gearbox developers",
    version: env!("CARGO_PKG_VERSION"),
    units: table::UNITS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 60.0,
        step_size: 0.01,
    },
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    documentation_html: include_str!("documentation.html"),
    model_exchange: false,
    continuous_states: &[],
    provides_directional_derivative: false,
    linear: false,
};

/// Version of the serialized state layout of [`ControllerFmu`] (2: with the file parameters).
pub const STATE_VERSION: u32 = 2;

/// The running controller shared by an instance and its in-memory FMU states.
#[derive(Debug)]
struct Running {
    controller: Controller,
    /// Set when a call failed: the library's state is then ahead of every model copy.
    failure: Option<String>,
}

/// The Controller FMU instance.
#[derive(Debug, Clone)]
pub struct ControllerFmu {
    dt: f64,
    inputs: Measurements,
    /// The `discon_library` parameter ("" for the default).
    library: String,
    /// The `discon_infile` parameter ("" for the default).
    infile: String,
    files: Option<(PathBuf, PathBuf)>,
    /// The FMU's resources directory as the importer named it at instantiation.
    resources: Option<PathBuf>,
    run: Option<Arc<Mutex<Running>>>,
    /// Demands of the last call.
    demands: Demands,
    /// Calls made (the library's count when this copy was made).
    calls: u64,
    /// Start time (sample 0).
    start_time: f64,
    /// Index of the next sample.
    next_sample: u64,
    /// The instance time in s: the start time, then the end of the last step.
    time: f64,
}

fn unknown(vr: u32, what: &str) -> ModelError {
    ModelError::error(format!(
        "value reference {vr} is not a {what} variable of Controller"
    ))
}

/// `<fmu>/resources` for the FMU whose binary is `so` (`<fmu>/binaries/<platform>/X.so`).
fn resources_of(so: &Path) -> Option<PathBuf> {
    let dir = so.parent()?.parent()?.parent()?.join("resources");
    dir.is_dir().then_some(dir)
}

/// A file chosen for the controller, with where the choice came from (for messages).
#[derive(Debug, Clone, PartialEq)]
struct Chosen {
    path: PathBuf,
    source: String,
}

/// `p` as an absolute path: a relative one is taken from the current working directory.
fn absolute(p: &Path) -> PathBuf {
    if p.is_absolute() {
        return p.to_path_buf();
    }
    std::env::current_dir()
        .map(|d| d.join(p))
        .unwrap_or_else(|_| p.to_path_buf())
}

impl ControllerFmu {
    /// Use `library` and `infile`, before the parameters, the environment variables and the
    /// bundled files.
    pub fn set_files(&mut self, library: impl Into<PathBuf>, infile: impl Into<PathBuf>) {
        self.files = Some((library.into(), infile.into()));
    }

    /// The library and parameter file initialization will use: [`ControllerFmu::set_files`],
    /// else the parameters `discon_library` / `discon_infile` when not empty, else
    /// [`ENV_LIBRARY`] / [`ENV_INFILE`] when set and not empty, else the bundled files in the
    /// FMU's resources. Relative paths are made absolute from the current directory.
    pub fn files(&self) -> Result<(PathBuf, PathBuf), String> {
        let (lib, infile) = self.choose()?;
        Ok((lib.path, infile.path))
    }

    fn choose(&self) -> Result<(Chosen, Chosen), String> {
        if let Some((lib, infile)) = &self.files {
            let rust = |p: &PathBuf| Chosen {
                path: p.clone(),
                source: "ControllerFmu::set_files".into(),
            };
            return Ok((rust(lib), rust(infile)));
        }
        // The FMU's resources as the importer named them; else found from this binary's path
        // (`<fmu>/binaries/<platform>/X.so`), for importers that name none.
        let so = crate::discon::this_object_file();
        let resources = match self.resources.as_ref().filter(|d| d.is_dir()) {
            Some(d) => Some((d.clone(), "the importer's fmuResourceLocation/resourcePath")),
            None => so
                .as_deref()
                .and_then(resources_of)
                .map(|d| (d, "this binary's path")),
        };
        let pick = |param: &str, name: &str, env: &str, rel: &str| -> Result<Chosen, String> {
            if !param.is_empty() {
                return Ok(Chosen {
                    path: absolute(Path::new(param)),
                    source: format!("parameter {name} = \"{param}\""),
                });
            }
            if let Some(v) = std::env::var_os(env).filter(|v| !v.is_empty()) {
                return Ok(Chosen {
                    path: absolute(Path::new(&v)),
                    source: format!("environment variable {env} = \"{}\"", v.to_string_lossy()),
                });
            }
            match &resources {
                Some((r, from)) => Ok(Chosen {
                    path: r.join(rel),
                    source: format!(
                        "the copy bundled in the FMU's resources ({}, from {from})",
                        r.display()
                    ),
                }),
                None => Err(format!(
                    "no controller file: parameter {name} is empty, {env} is not set, the importer named no resources directory{} and {} is not inside an FMU with a resources/ folder (expected resources/{rel})",
                    self.resources.as_ref().map(|d| format!(" that exists ({} does not)", d.display())).unwrap_or_default(),
                    so.as_deref().map(|p| p.display().to_string()).unwrap_or_else(|| "this binary".into())
                )),
            }
        };
        let lib = pick(
            &self.library,
            "discon_library",
            ENV_LIBRARY,
            BUNDLED_LIBRARY,
        )?;
        let infile = pick(&self.infile, "discon_infile", ENV_INFILE, BUNDLED_INFILE)?;
        Ok((lib, infile))
    }

    /// The demands now (held from the last call; before the first, the measured values).
    pub fn demands(&self) -> Demands {
        if self.run.is_some() {
            self.demands
        } else {
            Demands {
                gen_torque: self.inputs.gen_torque,
                pitch: self.inputs.pitch,
            }
        }
    }

    /// An identifier of the loaded library image (None before initialization).
    pub fn image_id(&self) -> Option<usize> {
        self.run.as_ref().map(|r| {
            r.lock()
                .unwrap_or_else(|p| p.into_inner())
                .controller
                .image_id()
        })
    }

    /// The controller's final call (status −1) at the instance time with the inputs present,
    /// once; nothing before initialization, after a failed call or when it was made already.
    /// The demands stay those of the last regular call. `Err` carries the controller's own
    /// message; the controller is finished either way, and a later step is refused.
    ///
    /// `fmi2Terminate`/`fmi3Terminate` make it ([`Model::terminate`]); an instance freed or
    /// reset without terminating makes it when the instance (and every FMU state taken from
    /// it) is dropped: the library is unloaded only after it.
    pub fn finish(&mut self) -> ModelResult<()> {
        let Some(run) = &self.run else {
            return Ok(());
        };
        let mut run = run.lock().unwrap_or_else(|p| p.into_inner());
        let r = run.controller.finish(self.time, &self.inputs);
        self.calls = run.controller.calls();
        r.map(|_| ()).map_err(ModelError::error)
    }

    /// Whether the controller has made its final call (false before initialization).
    pub fn finished(&self) -> bool {
        self.run.as_ref().is_some_and(|r| {
            r.lock()
                .unwrap_or_else(|p| p.into_inner())
                .controller
                .finished()
        })
    }

    fn input_field(&mut self, var: Var) -> Option<&mut f64> {
        let m = &mut self.inputs;
        Some(match var {
            Var::OmegaGen => &mut m.gen_speed,
            Var::OmegaRotor => &mut m.rotor_speed,
            Var::QGen => &mut m.gen_torque,
            Var::PEl => &mut m.power,
            Var::Pitch => &mut m.pitch,
            Var::VWind => &mut m.wind_speed,
            _ => return None,
        })
    }
}

impl Model for ControllerFmu {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable] {
        table::VARIABLES
    }

    fn new() -> Self {
        Self {
            dt: 0.01,
            inputs: Measurements {
                gen_speed: table::OMEGA_GEN_RATED,
                rotor_speed: table::OMEGA_ROTOR_RATED,
                gen_torque: table::TORQUE_RATED,
                power: 1.5e6,
                pitch: 0.0,
                wind_speed: 11.5,
            },
            library: String::new(),
            infile: String::new(),
            files: None,
            resources: None,
            run: None,
            demands: Demands::default(),
            calls: 0,
            start_time: 0.0,
            next_sample: 0,
            time: 0.0,
        }
    }

    fn get_real(&self, vr: u32) -> ModelResult<f64> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        let m = &self.inputs;
        Ok(match var {
            Var::OmegaGen => m.gen_speed,
            Var::OmegaRotor => m.rotor_speed,
            Var::QGen => m.gen_torque,
            Var::PEl => m.power,
            Var::Pitch => m.pitch,
            Var::VWind => m.wind_speed,
            Var::QGenDemand => self.demands().gen_torque,
            Var::PitchDemand => self.demands().pitch,
            Var::Dt => self.dt,
            _ => return Err(unknown(vr, "Real")),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        let var = Var::from_vr(vr).ok_or_else(|| unknown(vr, "Real"))?;
        if !value.is_finite() {
            return Err(ModelError::error(format!(
                "value reference {vr}: {value} must be finite"
            )));
        }
        if var == Var::Dt {
            if value <= 0.0 {
                return Err(ModelError::error(format!("dt = {value} must be > 0 s")));
            }
            self.dt = value;
            return Ok(());
        }
        let field = self
            .input_field(var)
            .ok_or_else(|| unknown(vr, "settable Real"))?;
        *field = value;
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> ModelResult<i32> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "Integer"))? {
            Var::Calls => Ok(i32::try_from(self.calls).unwrap_or(i32::MAX)),
            _ => Err(unknown(vr, "Integer")),
        }
    }

    fn get_string(&self, vr: u32) -> ModelResult<String> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "String"))? {
            Var::DisconLibrary => Ok(self.library.clone()),
            Var::DisconInfile => Ok(self.infile.clone()),
            _ => Err(unknown(vr, "String")),
        }
    }

    fn set_string(&mut self, vr: u32, value: &str) -> ModelResult<()> {
        match Var::from_vr(vr).ok_or_else(|| unknown(vr, "String"))? {
            Var::DisconLibrary => self.library = value.to_string(),
            Var::DisconInfile => self.infile = value.to_string(),
            _ => return Err(unknown(vr, "String")),
        }
        Ok(())
    }

    fn set_resources(&mut self, dir: Option<&Path>) {
        self.resources = dir.map(Path::to_path_buf);
    }

    fn terminate(&mut self) -> ModelResult<()> {
        self.finish()
    }

    fn initialize(&mut self, start_time: f64) -> ModelResult<()> {
        let (library, infile) = self.choose().map_err(ModelError::error)?;
        for (what, f) in [("library", &library), ("parameter file", &infile)] {
            if !f.path.is_file() {
                return Err(ModelError::error(format!(
                    "controller {what} {} does not exist or is not a file (from {})",
                    f.path.display(),
                    f.source
                )));
            }
        }
        let config = ControllerConfig {
            library: library.path,
            infile: infile.path,
            dt: self.dt,
        };
        let controller =
            Controller::start(&config, start_time, &self.inputs).map_err(ModelError::error)?;
        self.demands = controller.demands();
        self.calls = controller.calls();
        self.run = Some(Arc::new(Mutex::new(Running {
            controller,
            failure: None,
        })));
        self.start_time = start_time;
        self.next_sample = 1;
        self.time = start_time;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> ModelResult<()> {
        let run = self
            .run
            .as_ref()
            .ok_or_else(|| ModelError::error("the model is not initialized"))?;
        let mut run = run.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(f) = &run.failure {
            return Err(ModelError::error(format!(
                "the controller failed earlier and cannot go on: {f}"
            )));
        }
        if run.controller.calls() != self.calls {
            return Err(ModelError::error(format!(
                "the FMU state was set back to one taken after {} controller calls, but the controller library has made {} and its internal state cannot be set back",
                self.calls,
                run.controller.calls()
            )));
        }
        let end = t + h;
        let tol = 1e-9 * end.abs().max(1.0);
        let mut k = self.next_sample;
        let mut demands = self.demands;
        loop {
            let tk = self.start_time + k as f64 * self.dt;
            if tk >= end - tol {
                break;
            }
            match run.controller.call(tk, &self.inputs) {
                Ok(d) => demands = d,
                Err(e) => {
                    run.failure = Some(e.clone());
                    return Err(ModelError::error(e));
                }
            }
            k += 1;
        }
        self.next_sample = k;
        self.demands = demands;
        self.calls = run.controller.calls();
        self.time = end;
        Ok(())
    }

    fn serialize(&self) -> Vec<u8> {
        let m = &self.inputs;
        let mut w = Writer(Vec::with_capacity(128));
        w.u32(STATE_VERSION);
        for x in [
            self.dt,
            m.gen_speed,
            m.rotor_speed,
            m.gen_torque,
            m.power,
            m.pitch,
            m.wind_speed,
        ] {
            w.f64(x);
        }
        w.bool(self.run.is_some());
        w.str(&self.library);
        w.str(&self.infile);
        w.0
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        decode(bytes).map_err(|e| ModelError::error(format!("Controller FMU state: {e}")))
    }
}

fn decode(bytes: &[u8]) -> Result<ControllerFmu, String> {
    let mut r = Reader::new(bytes);
    let version = r.u32("layout version")?;
    if version != STATE_VERSION {
        return Err(format!("layout version {version} is not {STATE_VERSION}"));
    }
    let dt = r.f64("dt")?;
    let inputs = Measurements {
        gen_speed: r.f64("omega_gen")?,
        rotor_speed: r.f64("omega_rotor")?,
        gen_torque: r.f64("Q_gen")?,
        power: r.f64("P_el")?,
        pitch: r.f64("pitch")?,
        wind_speed: r.f64("v_wind")?,
    };
    let initialized = r.bool("initialized")?;
    let library = r.str("discon_library")?;
    let infile = r.str("discon_infile")?;
    r.finish()?;
    if initialized {
        return Err(
            "a state taken after initialization cannot be restored: the controller library keeps its state in its own memory".into(),
        );
    }
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(format!("dt = {dt} must be > 0 s"));
    }
    let mut fmu = ControllerFmu::new();
    fmu.dt = dt;
    fmu.inputs = inputs;
    fmu.library = library;
    fmu.infile = infile;
    Ok(fmu)
}
