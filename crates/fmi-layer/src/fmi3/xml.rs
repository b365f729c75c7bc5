//! FMI 3.0 `modelDescription.xml` from the table: serde structs mirroring the FMI 3.0 schema
//! (`fmi3ModelDescription.xsd`), serialized with quick-xml. The same table, units, log
//! categories and model structure ([`crate::structure`]) as the FMI 2.0 writer; the differences
//! are the schema's: typed variable elements (`Float64`, `Int32`, `Boolean`) with the unit and
//! bounds as attributes, value references instead of indices in `<ModelStructure>`, and the
//! instantiation token in place of the GUID.

use serde::Serialize;

use crate::xml::{self, real};

use crate::check::effective_initial;
use crate::guid::guid;
use crate::structure;
use crate::table::{causality_name, variability_name};
use crate::table::{Initial, Kind, Variable};
use crate::Model;

fn list<T: ToString>(xs: &[T]) -> String {
    xs.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct FmiModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@author")]
    author: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    model_exchange: Option<Interface>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Interface,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    unit_definitions: Option<xml::UnitDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: xml::LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: xml::DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

/// The attributes of `<ModelExchange>` and `<CoSimulation>`; the Co-Simulation-only ones are
/// `None` for Model Exchange.
#[derive(Serialize)]
struct Interface {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    provides_directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    provides_adjoint_derivatives: bool,
    #[serde(
        rename = "@needsCompletedIntegratorStep",
        skip_serializing_if = "Option::is_none"
    )]
    needs_completed_integrator_step: Option<bool>,
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none"
    )]
    can_handle_variable_communication_step_size: Option<bool>,
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        skip_serializing_if = "Option::is_none"
    )]
    max_output_derivative_order: Option<u32>,
    #[serde(rename = "@hasEventMode", skip_serializing_if = "Option::is_none")]
    has_event_mode: Option<bool>,
    #[serde(
        rename = "@providesIntermediateUpdate",
        skip_serializing_if = "Option::is_none"
    )]
    provides_intermediate_update: Option<bool>,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "$value")]
    variables: Vec<ModelVariable>,
}

/// One variable element; the element name is the variant name.
#[derive(Serialize)]
enum ModelVariable {
    Float64(VariableAttrs),
    Int32(VariableAttrs),
    Boolean(VariableAttrs),
    String(StringAttrs),
}

/// A `<String>` variable: its start value is a child element, `<Start value="..."/>` (in the
/// FMI 3.0 schema String variables may be arrays, so each start value is an element of its
/// own); the serializer escapes the attribute.
#[derive(Serialize)]
struct StringAttrs {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "Start", skip_serializing_if = "Option::is_none")]
    start: Option<StringStart>,
}

#[derive(Serialize)]
struct StringStart {
    #[serde(rename = "@value")]
    value: &'static str,
}

#[derive(Serialize)]
struct VariableAttrs {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
    nominal: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<u32>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Output")]
    outputs: Vec<Unknown>,
    #[serde(rename = "ContinuousStateDerivative")]
    derivatives: Vec<Unknown>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    dependencies_kind: Option<String>,
}

fn variable<M: Model>(v: &Variable) -> ModelVariable {
    let mut a = VariableAttrs {
        name: v.name,
        value_reference: v.value_reference,
        description: v.description,
        causality: causality_name(v.causality),
        variability: variability_name(v.variability),
        initial: xml::initial_attribute(v),
        unit: None,
        min: None,
        max: None,
        nominal: structure::nominal_of::<M>(v.value_reference).map(real),
        start: None,
        derivative: structure::derivative_of::<M>(v.value_reference),
    };
    // A calculated variable has no start value (FMI 3.0 section 2.4.7.5).
    let with_start = !matches!(effective_initial(v), Some(Initial::Calculated));
    match v.kind {
        Kind::Real {
            start,
            unit,
            min,
            max,
        } => {
            a.unit = unit;
            a.min = min.map(real);
            a.max = max.map(real);
            a.start = start.filter(|_| with_start).map(real);
            ModelVariable::Float64(a)
        }
        Kind::Integer { start, min, max } => {
            a.min = min.map(|x| x.to_string());
            a.max = max.map(|x| x.to_string());
            a.start = start.filter(|_| with_start).map(|x| x.to_string());
            ModelVariable::Int32(a)
        }
        Kind::Boolean { start } => {
            a.start = start.filter(|_| with_start).map(|x| x.to_string());
            ModelVariable::Boolean(a)
        }
        Kind::String { start } => ModelVariable::String(StringAttrs {
            name: a.name,
            value_reference: a.value_reference,
            description: a.description,
            causality: a.causality,
            variability: a.variability,
            initial: a.initial,
            start: start
                .filter(|_| with_start)
                .map(|value| StringStart { value }),
        }),
    }
}

/// The independent variable every FMI 3.0 model description declares.
fn time_variable<M: Model>() -> ModelVariable {
    let has_seconds = M::info().units.iter().any(|u| u.name == "s");
    ModelVariable::Float64(VariableAttrs {
        name: "time",
        value_reference: structure::time_value_reference::<M>(),
        description: "Simulation time",
        causality: "independent",
        variability: "continuous",
        initial: None,
        unit: has_seconds.then_some("s"),
        min: None,
        max: None,
        nominal: None,
        start: None,
        derivative: None,
    })
}

fn unknowns(list: Vec<structure::Unknown>) -> Vec<Unknown> {
    list.into_iter()
        .map(|u| Unknown {
            value_reference: u.vr,
            dependencies: Some(list_of(&u.dependencies)),
            dependencies_kind: (!u.dependencies.is_empty())
                .then(|| vec![u.kind; u.dependencies.len()].join(" ")),
        })
        .collect()
}

fn list_of(vrs: &[u32]) -> String {
    list(vrs)
}

fn description<M: Model>() -> FmiModelDescription {
    let info = M::info();
    let vars = M::variables();
    let common = |cs: bool| Interface {
        model_identifier: info.model_identifier,
        needs_execution_tool: false,
        can_be_instantiated_only_once_per_process: false,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivatives: info.provides_directional_derivative,
        provides_adjoint_derivatives: info.provides_directional_derivative,
        needs_completed_integrator_step: (!cs).then_some(false),
        can_handle_variable_communication_step_size: cs.then_some(true),
        max_output_derivative_order: cs.then_some(info.max_output_derivative_order),
        // Event Mode works (with `eventModeUsed`, after initialization and on request), though
        // no event ever happens.
        has_event_mode: cs.then_some(true),
        provides_intermediate_update: cs.then_some(false),
    };
    FmiModelDescription {
        fmi_version: "3.0",
        model_name: info.model_name,
        instantiation_token: guid::<M>(),
        description: info.description,
        author: info.author,
        version: info.version,
        generation_tool: "fmi-layer",
        variable_naming_convention: "structured",
        model_exchange: info.model_exchange.then(|| common(false)),
        co_simulation: common(true),
        unit_definitions: xml::unit_definitions::<M>(),
        log_categories: xml::log_categories(),
        default_experiment: xml::default_experiment::<M>(),
        model_variables: ModelVariables {
            variables: std::iter::once(time_variable::<M>())
                .chain(vars.iter().map(variable::<M>))
                .collect(),
        },
        model_structure: ModelStructure {
            outputs: unknowns(structure::outputs::<M>()),
            derivatives: unknowns(structure::derivatives::<M>()),
            initial_unknowns: structure::initial_unknowns::<M>()
                .into_iter()
                .map(|vr| Unknown {
                    value_reference: vr,
                    dependencies: None,
                    dependencies_kind: None,
                })
                .collect(),
        },
    }
}

/// The complete FMI 3.0 `modelDescription.xml` of `M` (UTF-8, indented, ending with a newline).
/// Deterministic: the same table always gives the same bytes.
pub fn model_description_xml<M: Model>() -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut ser = quick_xml::se::Serializer::new(&mut out);
    ser.indent(' ', 2);
    // As in the FMI 2.0 writer: a serializer error is written into the document, so that
    // validation fails loudly instead of the program panicking.
    if let Err(e) = description::<M>().serialize(ser) {
        out.push_str(&format!("<!-- serialization error: {e} -->"));
    }
    out.push('\n');
    out
}
