//! `modelDescription.xml` from the table: serde structs mirroring the FMI 2.0 schema,
//! serialized with quick-xml. The output is deterministic (no generation date).

use serde::Serialize;

use crate::xml::{self, real};

use crate::guid::guid;
use crate::structure;
use crate::table::{causality_name, variability_name};
use crate::table::{Kind, Variable};
use crate::Model;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct FmiModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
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
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: u32,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    model_exchange: Option<ModelExchange>,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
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

#[derive(Serialize)]
struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_integrator_step_not_needed: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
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
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<RealType>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<IntegerType>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<BooleanType>,
    #[serde(rename = "String", skip_serializing_if = "Option::is_none")]
    string: Option<StringType>,
}

#[derive(Serialize)]
struct RealType {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<usize>,
    #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
    nominal: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}

#[derive(Serialize)]
struct IntegerType {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct BooleanType {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<bool>,
}

/// `<String start="..."/>`; the serializer escapes the attribute (`&`, `<`, `>`, `"`, `'`).
#[derive(Serialize)]
struct StringType {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<&'static str>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives", skip_serializing_if = "Option::is_none")]
    derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    initial_unknowns: Option<Unknowns>,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    dependencies_kind: Option<String>,
}

fn scalar_variable<M: Model>(v: &Variable) -> ScalarVariable {
    let mut sv = ScalarVariable {
        name: v.name,
        value_reference: v.value_reference,
        description: v.description,
        causality: causality_name(v.causality),
        variability: variability_name(v.variability),
        initial: xml::initial_attribute(v),
        real: None,
        integer: None,
        boolean: None,
        string: None,
    };
    match v.kind {
        Kind::Real {
            start,
            unit,
            min,
            max,
        } => {
            let derivative = structure::derivative_of::<M>(v.value_reference).and_then(|s| {
                M::variables()
                    .iter()
                    .position(|w| w.value_reference == s)
                    .map(|i| i + 1)
            });
            sv.real = Some(RealType {
                unit,
                derivative,
                nominal: structure::nominal_of::<M>(v.value_reference).map(real),
                min: min.map(real),
                max: max.map(real),
                start: start.map(real),
            })
        }
        Kind::Integer { start, min, max } => sv.integer = Some(IntegerType { min, max, start }),
        Kind::Boolean { start } => sv.boolean = Some(BooleanType { start }),
        Kind::String { start } => sv.string = Some(StringType { start }),
    }
    sv
}

/// The `<Unknown>` entries of `<Outputs>`: every output in table order, with the 1-based
/// indices of the inputs it depends on directly (`dependencies=""` when none).
/// `<Unknown>` elements of the FMI 2.0 ModelStructure: value references become 1-based indices
/// into ModelVariables.
fn unknowns<M: Model>(list: Vec<structure::Unknown>) -> Vec<Unknown> {
    let index_of = |vr: u32| {
        M::variables()
            .iter()
            .position(|w| w.value_reference == vr)
            .map(|i| i + 1)
    };
    list.into_iter()
        .filter_map(|u| {
            let deps: Vec<usize> = u.dependencies.iter().filter_map(|&d| index_of(d)).collect();
            let dependencies = deps
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(" ");
            let kinds = vec![u.kind; deps.len()].join(" ");
            Some(Unknown {
                index: index_of(u.vr)?,
                dependencies: Some(dependencies),
                dependencies_kind: (!deps.is_empty()).then_some(kinds),
            })
        })
        .collect()
}

fn initial_unknowns<M: Model>() -> Vec<Unknown> {
    structure::initial_unknowns::<M>()
        .into_iter()
        .filter_map(|vr| {
            let i = M::variables()
                .iter()
                .position(|w| w.value_reference == vr)?;
            Some(Unknown {
                index: i + 1,
                dependencies: None,
                dependencies_kind: None,
            })
        })
        .collect()
}

fn description<M: Model>() -> FmiModelDescription {
    let info = M::info();
    let vars = M::variables();
    let outs = unknowns::<M>(structure::outputs::<M>());
    let ders = unknowns::<M>(structure::derivatives::<M>());
    let inits = initial_unknowns::<M>();
    FmiModelDescription {
        fmi_version: "2.0",
        model_name: info.model_name,
        guid: guid::<M>(),
        description: info.description,
        author: info.author,
        version: info.version,
        generation_tool: "fmi-layer",
        variable_naming_convention: "structured",
        number_of_event_indicators: 0,
        model_exchange: info.model_exchange.then_some(ModelExchange {
            model_identifier: info.model_identifier,
            needs_execution_tool: false,
            completed_integrator_step_not_needed: true,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: info.provides_directional_derivative,
        }),
        co_simulation: CoSimulation {
            model_identifier: info.model_identifier,
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: info.can_interpolate_inputs,
            max_output_derivative_order: info.max_output_derivative_order,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: info.provides_directional_derivative,
        },
        unit_definitions: xml::unit_definitions::<M>(),
        log_categories: xml::log_categories(),
        default_experiment: xml::default_experiment::<M>(),
        model_variables: ModelVariables {
            variables: vars.iter().map(scalar_variable::<M>).collect(),
        },
        model_structure: ModelStructure {
            outputs: (!outs.is_empty()).then_some(Unknowns { unknowns: outs }),
            derivatives: (!ders.is_empty()).then_some(Unknowns { unknowns: ders }),
            initial_unknowns: (!inits.is_empty()).then_some(Unknowns { unknowns: inits }),
        },
    }
}

/// The complete `modelDescription.xml` of `M` (UTF-8, indented, ending with a newline).
/// Deterministic: the same table always gives the same bytes.
pub fn model_description_xml<M: Model>() -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut ser = quick_xml::se::Serializer::new(&mut out);
    ser.indent(' ', 2);
    // Serializing plain structs of strings and numbers into a String cannot fail; should the
    // serializer still report an error, it is written into the document so that validation
    // fails loudly instead of the program panicking.
    if let Err(e) = description::<M>().serialize(ser) {
        out.push_str(&format!("<!-- serialization error: {e} -->"));
    }
    out.push('\n');
    out
}
