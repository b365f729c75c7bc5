//! The variable table: the single source of truth for an FMU's interface.
//!
//! Every variable an FMU exposes is one [`Variable`] row. Value-reference dispatch, causality and
//! variability checks, `modelDescription.xml`, the HTML documentation and the GUID all derive from
//! the table, so they cannot drift apart.

/// FMI 2.0 causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the importer before initialization (or during simulation when tunable).
    Parameter,
    /// Computed from parameters during initialization; read-only.
    CalculatedParameter,
    /// Set by the importer at communication points.
    Input,
    /// Read by the importer at communication points.
    Output,
    /// Internal, readable only.
    Local,
}

/// FMI 2.0 variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// May change at communication points when set by the importer.
    Tunable,
    /// Changes only at discrete instants.
    Discrete,
    /// May change continuously.
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value at initialization.
    Exact,
    /// The start value is a guess, the FMU may change it.
    Approx,
    /// Computed by the FMU during initialization; no start value.
    Calculated,
}

/// Type-specific attributes of a variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// An `fmi2Real`.
    Real {
        /// Start value (`None` for `initial = calculated`).
        start: Option<f64>,
        /// Unit name, one of the model's [`UnitDefinition`]s (`None` for dimensionless).
        unit: Option<&'static str>,
        /// Inclusive lower bound.
        min: Option<f64>,
        /// Inclusive upper bound.
        max: Option<f64>,
    },
    /// An `fmi2Integer`.
    Integer {
        /// Start value.
        start: Option<i32>,
        /// Inclusive lower bound.
        min: Option<i32>,
        /// Inclusive upper bound.
        max: Option<i32>,
    },
    /// An `fmi2Boolean`.
    Boolean {
        /// Start value.
        start: Option<bool>,
    },
    /// An `fmi2String` / `fmi3String`: UTF-8 text without NUL bytes, at most
    /// [`STRING_MAX_BYTES`] bytes long.
    String {
        /// Start value.
        start: Option<&'static str>,
    },
}

/// The longest String value the layer accepts from an importer or hands to one, in bytes
/// (without the terminating NUL): the longest path Linux accepts (`PATH_MAX`), so that a file
/// name always fits and a runaway unterminated buffer is refused with a message.
pub const STRING_MAX_BYTES: usize = 4096;

/// A Real with a start value, a unit and optional inclusive bounds (for table rows).
pub const fn real(start: f64, unit: &'static str, min: Option<f64>, max: Option<f64>) -> Kind {
    Kind::Real {
        start: Some(start),
        unit: Some(unit),
        min,
        max,
    }
}

/// A Real without a start value (`initial = calculated`), with a unit and an optional lower bound.
pub const fn calculated(unit: &'static str, min: Option<f64>) -> Kind {
    Kind::Real {
        start: None,
        unit: Some(unit),
        min,
        max: None,
    }
}

/// An Integer with a start value, a lower and an optional upper bound.
pub const fn integer(start: i32, min: i32, max: Option<i32>) -> Kind {
    Kind::Integer {
        start: Some(start),
        min: Some(min),
        max,
    }
}

/// A Boolean with a start value.
pub const fn boolean(start: bool) -> Kind {
    Kind::Boolean { start: Some(start) }
}

/// A String with a start value.
pub const fn string(start: &'static str) -> Kind {
    Kind::String { start: Some(start) }
}

/// Base type of a variable, as FMI's get/set functions see it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `fmi2Real`
    Real,
    /// `fmi2Integer`
    Integer,
    /// `fmi2Boolean`
    Boolean,
    /// `fmi2String`
    String,
}

impl Kind {
    /// The base type of this kind.
    pub fn var_type(&self) -> VarType {
        match self {
            Kind::Real { .. } => VarType::Real,
            Kind::Integer { .. } => VarType::Integer,
            Kind::Boolean { .. } => VarType::Boolean,
            Kind::String { .. } => VarType::String,
        }
    }
}

/// One row of the variable table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Variable name, as it appears in `modelDescription.xml` (e.g. `f[3]`).
    pub name: &'static str,
    /// Value reference, unique across the whole table.
    pub value_reference: u32,
    /// Type and type-specific attributes.
    pub kind: Kind,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// FMI `initial` attribute (`None`: the standard's default for the causality/variability pair).
    pub initial: Option<Initial>,
    /// Human-readable description; never empty.
    pub description: &'static str,
    /// For outputs and calculated parameters: the value references of the inputs this variable
    /// depends on directly (feed-through). Empty: it depends only on the internal state and
    /// parameters.
    pub depends_on: &'static [u32],
}

/// A unit with its SI base-unit exponents, for `<UnitDefinitions>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDefinition {
    /// Unit name as used in [`Kind::Real::unit`], e.g. `"N.m"`.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of A.
    pub a: i32,
    /// Exponent of K.
    pub k: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Factor to the SI base units (1 for coherent SI units).
    pub factor: f64,
}

impl UnitDefinition {
    /// A unit `kg^kg · m^m · s^s · rad^rad` times `factor` (no A or K).
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> Self {
        Self {
            name,
            kg,
            m,
            s,
            a: 0,
            k: 0,
            rad,
            factor,
        }
    }

    /// A coherent SI unit `kg^kg · m^m · s^s · rad^rad` (factor 1).
    pub const fn si(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Self {
        Self::new(name, kg, m, s, rad, 1.0)
    }
}

/// `<DefaultExperiment>` of the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time in s.
    pub start_time: f64,
    /// Stop time in s.
    pub stop_time: f64,
    /// Suggested communication step size in s.
    pub step_size: f64,
}

/// Static description of a model: identity, units, capabilities.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: file name of the shared library without extension.
    pub model_identifier: &'static str,
    /// One-paragraph description.
    pub description: &'static str,
    /// Author.
    pub author: &'static str,
    /// Model version.
    pub version: &'static str,
    /// Units used by the table.
    pub units: &'static [UnitDefinition],
    /// Default experiment.
    pub default_experiment: DefaultExperiment,
    /// Whether the model implements [`crate::Model::set_input_derivative`] (order 1, ramped inputs).
    pub can_interpolate_inputs: bool,
    /// Highest order [`crate::Model::output_derivative`] supports (0: none).
    pub max_output_derivative_order: u32,
    /// Extra HTML (equations, a sketch of the model) placed in `documentation/index.html`
    /// after the generated variable table.
    pub documentation_html: &'static str,
    /// Whether the FMU offers Model Exchange. A model with a sampled (discrete-time) part, such as
    /// a controller called every `dt`, needs time events the layer does not generate, so it
    /// exports Co-Simulation only; the `<ModelExchange>` element is then absent and instantiating
    /// for Model Exchange is refused with a message.
    pub model_exchange: bool,
    /// Model Exchange: the continuous states, each a Real variable of the table with its
    /// derivative variable; empty for a model without states (it still exports Model Exchange).
    pub continuous_states: &'static [ContinuousState],
    /// Whether [`crate::Model::partial_derivative`] is implemented: `providesDirectionalDerivative`
    /// (FMI 2.0) / `providesDirectionalDerivatives` and `providesAdjointDerivatives` (FMI 3.0).
    pub provides_directional_derivative: bool,
    /// Whether outputs and state derivatives are linear in inputs and states with coefficients
    /// fixed after initialization (`dependenciesKind="fixed"`); otherwise `"dependent"`.
    pub linear: bool,
}

/// A continuous state of a Model Exchange FMU: the variables that hold x_i and dx_i/dt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousState {
    /// Value reference of the state variable.
    pub state: u32,
    /// Value reference of its derivative variable.
    pub derivative: u32,
    /// Nominal magnitude, for the importer's error control (`nominal` attribute and
    /// `fmi2GetNominalsOfContinuousStates`).
    pub nominal: f64,
}

/// The FMI name of a causality.
pub fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

/// The FMI name of a variability.
pub fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}
