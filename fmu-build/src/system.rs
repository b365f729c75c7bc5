//! The co-simulation systems Rotor ↔ Gearbox ↔ Generator (↔ Controller), each named once.
//!
//! A [`System`] is the single source of a coupled system: its components (instance name and
//! FMU), the connections between them, the system input (the wind), the outputs every master
//! records and the default parameter values. [`SYSTEMS`] lists two:
//!
//! - [`SYSTEM`], `Drivetrain`: the turbine with its controller (ROSCO in `Controller.fmu`),
//!   which sets the generator torque and the blade pitch;
//! - [`OPEN_LOOP`], `DrivetrainOpenLoop`: no controller, the generator on its own
//!   variable-speed law, the pitch fixed (the system of the drive-train studies below rated).
//!
//! From each `fmu-build` writes
//!
//! - `target/fmu/<osp_file>`, the Open Simulation Platform system structure (libcosim:
//!   `CosimExecution.from_osp_config_file`), FMU paths relative to the file;
//! - `target/fmu/<name>.ssp`, an SSP 1.0 archive (`SystemStructure.ssd` + `resources/*.fmu`)
//!   for `fmpy.ssp.simulation.simulate_ssp`, the wind a system input connector;
//!
//! checks every name against the FMUs' variable tables before writing, and reads both files
//! back afterwards. See `docs/cosimulation.md`.

use std::io::{Read, Write};
use std::path::Path;

use fmi_layer::table::{Causality, Kind, VarType, Variable};
use fmi_layer::Model;

type Result<T = ()> = std::result::Result<T, String>;

/// A parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// `fmi2Real`.
    Real(f64),
    /// `fmi2Integer`.
    Integer(i32),
    /// `fmi2Boolean`.
    Boolean(bool),
}

impl Value {
    fn var_type(self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
        }
    }
    /// (type element name, value literal) as both OSP and SSP spell them.
    fn xml(self) -> (&'static str, String) {
        match self {
            Value::Real(x) => ("Real", format!("{x:?}")),
            Value::Integer(i) => ("Integer", i.to_string()),
            Value::Boolean(b) => ("Boolean", b.to_string()),
        }
    }
}

/// `(component, variable)`.
pub type Endpoint = (&'static str, &'static str);

/// One FMU instance of the system.
pub struct Component {
    /// Instance name, used in connections and in the masters' variable paths.
    pub name: &'static str,
    /// `modelIdentifier` of the FMU: the file is `<fmu>.fmu`.
    pub fmu: &'static str,
    /// Default parameter values of the system (start values set before initialization), and
    /// start values of inputs that nothing drives.
    pub parameters: &'static [(&'static str, Value)],
    /// Outputs exposed as SSP connectors (recorded by fmpy) besides the connected ones.
    pub recorded: &'static [&'static str],
}

/// The system.
pub struct System {
    /// SSD system name and SSP file stem.
    pub name: &'static str,
    /// File name of the OSP system structure.
    pub osp_file: &'static str,
    /// One line of description.
    pub description: &'static str,
    /// Components, in the order the masters instantiate them.
    pub components: &'static [Component],
    /// `(from component, output) → (to component, input)`.
    pub connections: &'static [(Endpoint, Endpoint)],
    /// System inputs: `(connector name, unit, component, input)`. In the SSP each name is one
    /// system input connector, connected to every component input listed with it; in OSP
    /// (which has no system inputs) the inputs stay unconnected and the master sets them
    /// through a manipulator.
    pub inputs: &'static [(&'static str, &'static str, &'static str, &'static str)],
    /// Fixed communication step size of the masters, in s.
    pub step_size: f64,
    /// Default stop time, in s.
    pub stop_time: f64,
}

/// Rotor ↔ Gearbox ↔ Generator with the turbine controller: ROSCO in `Controller.fmu`
/// demands the generator torque (Generator.fmu in mode 3 follows it with a 20 ms lag) and the
/// blade pitch (the Rotor's `pitch`, no actuator model).
///
/// The controller measures the speeds from the Gearbox, the torque and electrical power from
/// the Generator and the wind (the same system input as the Rotor's). Its `pitch` input, which
/// ROSCO reads only at its first call, stays at the initial pitch: the fine pitch 0 of the
/// tuning (`controller/DISCON.IN`, `PC_FinePit`), the Rotor's design pitch. The gearbox starts at the steady
/// below-rated point at 8 m/s: the tuned optimal tip-speed ratio 9 gives
/// `omega_rotor_start = 9 · 8 / 38.5 = 1.870 rad/s`; `preload` and `beta` as in [`OPEN_LOOP`].
pub static SYSTEM: System = System {
    name: "Drivetrain",
    osp_file: "OspSystemStructure.xml",
    description: "Rotor (BEM aerodynamics) driving the flexible drive train (Gearbox) braked by the generator, under ROSCO (Controller) setting generator torque and blade pitch",
    components: &[
        Component {
            name: "rotor",
            fmu: "Rotor",
            parameters: &[],
            recorded: &["P_aero", "tsr", "thrust"],
        },
        Component {
            name: "gearbox",
            fmu: "Gearbox",
            parameters: &[
                ("preload", Value::Boolean(true)),
                ("omega_rotor_start", Value::Real(1.870)),
                ("beta", Value::Real(1e-3)),
            ],
            recorded: &["M", "delta", "delta_sync", "delta_vib"],
        },
        Component {
            name: "generator",
            fmu: "Generator",
            parameters: &[("mode", Value::Integer(3)), ("tau", Value::Real(0.02))],
            recorded: &[],
        },
        Component {
            name: "controller",
            fmu: "Controller",
            parameters: &[("dt", Value::Real(0.01)), ("pitch", Value::Real(FINE_PITCH))],
            recorded: &[],
        },
    ],
    connections: &[
        (("rotor", "Q1"), ("gearbox", "Q1")),
        (("generator", "Q2"), ("gearbox", "Q2")),
        (("gearbox", "omega_rotor"), ("rotor", "omega")),
        (("gearbox", "omega_gen"), ("generator", "omega_gen")),
        (("gearbox", "omega_gen"), ("controller", "omega_gen")),
        (("gearbox", "omega_rotor"), ("controller", "omega_rotor")),
        (("generator", "Q2"), ("controller", "Q_gen")),
        (("generator", "P_el"), ("controller", "P_el")),
        (("controller", "Q_gen_demand"), ("generator", "Q2_demand")),
        (("controller", "pitch_demand"), ("rotor", "pitch")),
    ],
    inputs: &[
        ("v_wind", "m/s", "rotor", "v"),
        ("v_wind", "m/s", "controller", "v_wind"),
    ],
    step_size: 0.01,
    stop_time: 60.0,
};

/// The fine pitch of the tuned controller in rad (`PC_FinePit` of `controller/DISCON.IN`).
pub const FINE_PITCH: f64 = 0.0;

/// Both systems, the controlled one first.
pub static SYSTEMS: &[&System] = &[&SYSTEM, &OPEN_LOOP];

/// Rotor ↔ Gearbox ↔ Generator without a controller.
///
/// Defaults: the generator follows the variable-speed law (`mode = 2`); the gearbox starts at
/// the steady operating point at 8 m/s (`omega_rotor_start = 1.357 rad/s`, where the rotor
/// torque equals N times the k·ω² generator torque; `preload`: deflected under the initial
/// torques) with light stiffness-proportional damping `beta = 1e-3 s` (2.6 % of critical at the
/// 8.2 Hz first elastic mode), so that a run settles in seconds instead of ringing undamped.
pub static OPEN_LOOP: System = System {
    name: "DrivetrainOpenLoop",
    osp_file: "OspSystemStructure_OpenLoop.xml",
    description: "Rotor (BEM aerodynamics) driving the flexible drive train (Gearbox) braked by the generator torque law",
    components: &[
        Component {
            name: "rotor",
            fmu: "Rotor",
            parameters: &[],
            recorded: &["P_aero", "tsr", "thrust"],
        },
        Component {
            name: "gearbox",
            fmu: "Gearbox",
            parameters: &[
                ("preload", Value::Boolean(true)),
                ("omega_rotor_start", Value::Real(1.357)),
                ("beta", Value::Real(1e-3)),
            ],
            recorded: &["M", "delta", "delta_sync", "delta_vib"],
        },
        Component {
            name: "generator",
            fmu: "Generator",
            parameters: &[("mode", Value::Integer(2))],
            recorded: &["P_el"],
        },
    ],
    connections: &[
        (("rotor", "Q1"), ("gearbox", "Q1")),
        (("generator", "Q2"), ("gearbox", "Q2")),
        (("gearbox", "omega_rotor"), ("rotor", "omega")),
        (("gearbox", "omega_gen"), ("generator", "omega_gen")),
    ],
    inputs: &[("v_wind", "m/s", "rotor", "v")],
    step_size: 0.01,
    stop_time: 60.0,
};

fn ssp_file(sys: &System) -> String {
    format!("{}.ssp", sys.name)
}

/// The variable table of the FMU with `modelIdentifier` `id`.
fn variables_of(id: &str) -> Option<&'static [Variable]> {
    let tables: [(&str, &'static [Variable]); 4] = [
        (
            gearbox::fmu::GearboxFmu::info().model_identifier,
            gearbox::fmu::GearboxFmu::variables(),
        ),
        (
            rotor::fmu::RotorFmu::info().model_identifier,
            rotor::fmu::RotorFmu::variables(),
        ),
        (
            generator::fmu::GeneratorFmu::info().model_identifier,
            generator::fmu::GeneratorFmu::variables(),
        ),
        (
            controller::fmu::ControllerFmu::info().model_identifier,
            controller::fmu::ControllerFmu::variables(),
        ),
    ];
    tables.iter().find(|(i, _)| *i == id).map(|(_, v)| *v)
}

impl System {
    fn component(&self, name: &str) -> Result<&Component> {
        self.components
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| format!("system {}: no component named {name}", self.name))
    }

    fn variable(&self, comp: &str, var: &str) -> Result<&'static Variable> {
        let c = self.component(comp)?;
        let vars = variables_of(c.fmu)
            .ok_or_else(|| format!("component {comp}: no FMU with modelIdentifier {}", c.fmu))?;
        vars.iter()
            .find(|v| v.name == var)
            .ok_or_else(|| format!("{}.fmu has no variable {var} ({comp}.{var})", c.fmu))
    }

    /// Every name against the variable tables: connections run output → input of the same
    /// type, every input is driven exactly once, parameters exist with the right type and
    /// causality, recorded variables are outputs.
    pub fn check(&self) -> Result {
        let mut problems = Vec::new();
        let mut names: Vec<&str> = self.components.iter().map(|c| c.name).collect();
        names.sort_unstable();
        if names.windows(2).any(|w| w[0] == w[1]) {
            problems.push("duplicate component names".to_string());
        }
        let mut driven: Vec<(&str, &str)> = Vec::new();
        for &((fc, fv), (tc, tv)) in self.connections {
            match (self.variable(fc, fv), self.variable(tc, tv)) {
                (Ok(a), Ok(b)) => {
                    if a.causality != Causality::Output {
                        problems.push(format!("{fc}.{fv} is not an output"));
                    }
                    if b.causality != Causality::Input {
                        problems.push(format!("{tc}.{tv} is not an input"));
                    }
                    if a.kind.var_type() != b.kind.var_type() {
                        problems.push(format!("{fc}.{fv} → {tc}.{tv}: types differ"));
                    }
                }
                (a, b) => problems.extend(a.err().into_iter().chain(b.err())),
            }
            driven.push((tc, tv));
        }
        for &(name, _, c, v) in self.inputs {
            match self.variable(c, v) {
                Ok(var)
                    if var.causality == Causality::Input
                        && var.kind.var_type() == VarType::Real => {}
                Ok(_) => problems.push(format!("system input {name}: {c}.{v} is not a Real input")),
                Err(e) => problems.push(e),
            }
            driven.push((c, v));
        }
        let mut sorted = driven.clone();
        sorted.sort_unstable();
        for w in sorted.windows(2) {
            if w[0] == w[1] {
                problems.push(format!("{}.{} is driven twice", w[0].0, w[0].1));
            }
        }
        for c in self.components {
            for &(p, value) in c.parameters {
                match self.variable(c.name, p) {
                    Ok(var) => {
                        // Start values of parameters, or of inputs that no connection drives.
                        let driven_input =
                            var.causality == Causality::Input && driven.contains(&(c.name, p));
                        if !matches!(var.causality, Causality::Parameter | Causality::Input)
                            || driven_input
                        {
                            problems.push(format!(
                                "{}.{p} is neither a parameter nor an undriven input",
                                c.name
                            ));
                        }
                        if var.kind.var_type() != value.var_type() {
                            problems.push(format!("{}.{p}: value of the wrong type", c.name));
                        }
                        if let (Kind::Real { min, max, .. }, Value::Real(x)) = (var.kind, value) {
                            if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                                problems.push(format!("{}.{p} = {x} out of bounds", c.name));
                            }
                        }
                    }
                    Err(e) => problems.push(e),
                }
            }
            for &r in c.recorded {
                match self.variable(c.name, r) {
                    Ok(var) if var.causality == Causality::Output => {}
                    Ok(_) => problems.push(format!("{}.{r} is not an output", c.name)),
                    Err(e) => problems.push(e),
                }
            }
        }
        if !(self.step_size > 0.0 && self.stop_time > 0.0) {
            problems.push("step size and stop time must be > 0".into());
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "system {} is inconsistent:\n  {}",
                self.name,
                problems.join("\n  ")
            ))
        }
    }

    /// `OspSystemStructure.xml`, FMU sources relative to the file (same directory).
    pub fn osp_xml(&self) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        s.push_str("<!-- Generated by fmu-build from fmu-build/src/system.rs; do not edit. -->\n");
        s.push_str(
            "<OspSystemStructure xmlns=\"http://opensimulationplatform.com/MSMI/OSPSystemStructure\" version=\"0.1\">\n",
        );
        s.push_str("  <StartTime>0.0</StartTime>\n");
        s.push_str(&format!(
            "  <BaseStepSize>{:?}</BaseStepSize>\n",
            self.step_size
        ));
        s.push_str("  <Algorithm>fixedStep</Algorithm>\n");
        s.push_str("  <Simulators>\n");
        for c in self.components {
            s.push_str(&format!(
                "    <Simulator name=\"{}\" source=\"{}.fmu\" stepSize=\"{:?}\"",
                c.name, c.fmu, self.step_size
            ));
            if c.parameters.is_empty() {
                s.push_str("/>\n");
                continue;
            }
            s.push_str(">\n      <InitialValues>\n");
            for &(p, v) in c.parameters {
                let (ty, lit) = v.xml();
                s.push_str(&format!(
                    "        <InitialValue variable=\"{p}\"><{ty} value=\"{lit}\"/></InitialValue>\n"
                ));
            }
            s.push_str("      </InitialValues>\n    </Simulator>\n");
        }
        s.push_str("  </Simulators>\n  <Connections>\n");
        for &((fc, fv), (tc, tv)) in self.connections {
            s.push_str(&format!(
                "    <VariableConnection>\n      <Variable simulator=\"{fc}\" name=\"{fv}\"/>\n      <Variable simulator=\"{tc}\" name=\"{tv}\"/>\n    </VariableConnection>\n"
            ));
        }
        s.push_str("  </Connections>\n</OspSystemStructure>\n");
        s
    }

    /// Connectors of component `c` in the SSD: connected inputs and outputs, then recorded.
    fn connectors(&self, c: &Component) -> Vec<(&'static str, &'static str)> {
        let mut out: Vec<(&'static str, &'static str)> = Vec::new();
        let mut add = |name: &'static str, kind: &'static str| {
            if !out.iter().any(|(n, _)| *n == name) {
                out.push((name, kind));
            }
        };
        for &(_, _, comp, v) in self.inputs {
            if comp == c.name {
                add(v, "input");
            }
        }
        for &((fc, fv), (tc, tv)) in self.connections {
            if tc == c.name {
                add(tv, "input");
            }
            if fc == c.name {
                add(fv, "output");
            }
        }
        for &r in c.recorded {
            add(r, "output");
        }
        out
    }

    /// `SystemStructure.ssd` (SSP 1.0).
    pub fn ssd_xml(&self) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        s.push_str("<!-- Generated by fmu-build from fmu-build/src/system.rs; do not edit. -->\n");
        s.push_str(&format!(
            "<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
name=\"{}\" version=\"1.0\" generationTool=\"fmu-build\">\n",
            self.name
        ));
        s.push_str(&format!(
            "  <ssd:System name=\"{}\" description=\"{}\">\n",
            self.name, self.description
        ));
        s.push_str("    <ssd:Connectors>\n");
        let mut declared: Vec<&str> = Vec::new();
        for &(name, unit, _, _) in self.inputs {
            if declared.contains(&name) {
                continue;
            }
            declared.push(name);
            s.push_str(&format!(
                "      <ssd:Connector name=\"{name}\" kind=\"input\"><ssc:Real unit=\"{unit}\"/></ssd:Connector>\n"
            ));
        }
        s.push_str("    </ssd:Connectors>\n    <ssd:Elements>\n");
        for c in self.components {
            s.push_str(&format!(
                "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}.fmu\">\n        <ssd:Connectors>\n",
                c.name, c.fmu
            ));
            for (name, kind) in self.connectors(c) {
                s.push_str(&format!(
                    "          <ssd:Connector name=\"{name}\" kind=\"{kind}\"/>\n"
                ));
            }
            s.push_str("        </ssd:Connectors>\n");
            if !c.parameters.is_empty() {
                s.push_str(&format!(
                    "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n",
                    c.name
                ));
                for &(p, v) in c.parameters {
                    let (ty, lit) = v.xml();
                    s.push_str(&format!(
                        "                  <ssv:Parameter name=\"{p}\"><ssv:{ty} value=\"{lit}\"/></ssv:Parameter>\n"
                    ));
                }
                s.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
            }
            s.push_str("      </ssd:Component>\n");
        }
        s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
        for &(name, _, c, v) in self.inputs {
            s.push_str(&format!(
                "      <ssd:Connection startConnector=\"{name}\" endElement=\"{c}\" endConnector=\"{v}\"/>\n"
            ));
        }
        for &((fc, fv), (tc, tv)) in self.connections {
            s.push_str(&format!(
                "      <ssd:Connection startElement=\"{fc}\" startConnector=\"{fv}\" endElement=\"{tc}\" endConnector=\"{tv}\"/>\n"
            ));
        }
        s.push_str("    </ssd:Connections>\n  </ssd:System>\n");
        s.push_str(&format!(
            "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{:?}\"/>\n",
            self.stop_time
        ));
        s.push_str("</ssd:SystemStructureDescription>\n");
        s
    }

    /// The distinct FMU identifiers, in component order.
    fn fmus(&self) -> Vec<&'static str> {
        let mut v: Vec<&'static str> = Vec::new();
        for c in self.components {
            if !v.contains(&c.fmu) {
                v.push(c.fmu);
            }
        }
        v
    }
}

fn write_ssp(sys: &System, path: &Path, fmu_dir: &Path) -> Result {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflate = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    zip.start_file("SystemStructure.ssd", deflate)
        .map_err(|e| err(&e))?;
    zip.write_all(sys.ssd_xml().as_bytes())
        .map_err(|e| err(&e))?;
    for id in sys.fmus() {
        let src = fmu_dir.join(format!("{id}.fmu"));
        let bytes = std::fs::read(&src).map_err(|e| format!("{}: {e}", src.display()))?;
        zip.start_file(format!("resources/{id}.fmu"), stored)
            .map_err(|e| err(&e))?;
        zip.write_all(&bytes).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}

/// Read the SSP back: exactly the SSD and one resource per FMU, the SSD equal to the table's,
/// each embedded FMU byte-equal to the one packaged next to it.
fn verify_ssp(sys: &System, path: &Path, fmu_dir: &Path) -> Result {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut names: Vec<String> = archive
        .file_names()
        .map(|n| {
            n.map(|n| n.to_string())
                .map_err(|e| format!("{}: {e}", path.display()))
        })
        .collect::<Result<_>>()?;
    names.sort();
    let mut expected: Vec<String> = std::iter::once("SystemStructure.ssd".to_string())
        .chain(sys.fmus().iter().map(|id| format!("resources/{id}.fmu")))
        .collect();
    expected.sort();
    if names != expected {
        return Err(format!(
            "{}: entries {names:?}, expected {expected:?}",
            path.display()
        ));
    }
    let mut read = |name: &str| -> Result<Vec<u8>> {
        let mut f = archive
            .by_name(name)
            .map_err(|e| format!("{}: entry {name}: {e}", path.display()))?;
        let mut v = Vec::new();
        f.read_to_end(&mut v)
            .map_err(|e| format!("{}: entry {name}: {e}", path.display()))?;
        Ok(v)
    };
    if read("SystemStructure.ssd")? != sys.ssd_xml().into_bytes() {
        return Err(format!(
            "{}: SystemStructure.ssd differs from the system table",
            path.display()
        ));
    }
    for id in sys.fmus() {
        let embedded = read(&format!("resources/{id}.fmu"))?;
        let src = fmu_dir.join(format!("{id}.fmu"));
        let packaged = std::fs::read(&src).map_err(|e| format!("{}: {e}", src.display()))?;
        if embedded != packaged {
            return Err(format!(
                "{}: resources/{id}.fmu differs from {}",
                path.display(),
                src.display()
            ));
        }
    }
    Ok(())
}

/// Read the OSP file back: equal to the table's, and every `source` names an FMU file next to it.
fn verify_osp(sys: &System, path: &Path) -> Result {
    let on_disk = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if on_disk != sys.osp_xml() {
        return Err(format!("{} differs from the system table", path.display()));
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    for part in on_disk.split("source=\"").skip(1) {
        let src = part.split('"').next().unwrap_or_default();
        if !dir.join(src).is_file() {
            return Err(format!(
                "{}: source {src} does not exist relative to the file",
                path.display()
            ));
        }
    }
    Ok(())
}

/// Write `OspSystemStructure.xml` and `<name>.ssp` into `fmu_dir` (where the FMUs are) and
/// verify them. Returns the two paths.
pub fn package(sys: &System, fmu_dir: &Path) -> Result<(std::path::PathBuf, std::path::PathBuf)> {
    sys.check()?;
    for id in sys.fmus() {
        let p = fmu_dir.join(format!("{id}.fmu"));
        if !p.is_file() {
            return Err(format!(
                "{} is missing: package every FMU first",
                p.display()
            ));
        }
    }
    let osp = fmu_dir.join(sys.osp_file);
    std::fs::write(&osp, sys.osp_xml()).map_err(|e| format!("{}: {e}", osp.display()))?;
    verify_osp(sys, &osp)?;
    let ssp = fmu_dir.join(ssp_file(sys));
    write_ssp(sys, &ssp, fmu_dir)?;
    verify_ssp(sys, &ssp, fmu_dir)?;
    Ok((osp, ssp))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_systems_are_consistent_with_the_variable_tables() {
        for sys in SYSTEMS {
            sys.check().unwrap();
        }
    }

    #[test]
    fn the_wind_is_one_system_connector_driving_rotor_and_controller() {
        let ssd = SYSTEM.ssd_xml();
        let declared = "<ssd:Connector name=\"v_wind\" kind=\"input\">";
        assert_eq!(ssd.matches(declared).count(), 1);
        assert!(ssd.contains("startConnector=\"v_wind\" endElement=\"rotor\" endConnector=\"v\""));
        assert!(ssd.contains(
            "startConnector=\"v_wind\" endElement=\"controller\" endConnector=\"v_wind\""
        ));
        assert_ne!(SYSTEM.osp_file, OPEN_LOOP.osp_file);
    }

    #[test]
    fn every_connection_appears_once_in_both_files() {
        for sys in SYSTEMS {
            let (osp, ssd) = (sys.osp_xml(), sys.ssd_xml());
            for &((fc, fv), (tc, tv)) in sys.connections {
                let o = format!("<Variable simulator=\"{fc}\" name=\"{fv}\"/>\n      <Variable simulator=\"{tc}\" name=\"{tv}\"/>");
                assert_eq!(osp.matches(&o).count(), 1, "{o}");
                let s = format!("startElement=\"{fc}\" startConnector=\"{fv}\" endElement=\"{tc}\" endConnector=\"{tv}\"");
                assert_eq!(ssd.matches(&s).count(), 1, "{s}");
            }
        }
    }

    #[test]
    fn a_bad_name_is_reported() {
        let bad = System {
            name: "Bad",
            osp_file: "Bad.xml",
            description: "",
            components: SYSTEM.components,
            connections: &[
                (("rotor", "Q1"), ("gearbox", "Q3")),
                (("gearbox", "Q1"), ("rotor", "v")),
            ],
            inputs: SYSTEM.inputs,
            step_size: 0.01,
            stop_time: 1.0,
        };
        let e = bad.check().unwrap_err();
        assert!(e.contains("no variable Q3"), "{e}");
        assert!(e.contains("gearbox.Q1 is not an output"), "{e}");
        assert!(e.contains("rotor.v is driven twice"), "{e}");
    }
}
