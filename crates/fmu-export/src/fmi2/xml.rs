//! The FMI 2.0 modelDescription.xml of a [`ModelInfo`], with quick-xml and serde, and the GUID
//! derived from the declaration. Elements follow the order of the FMI 2.0 schema; empty lists are
//! left out; there is no generationDateAndTime, so a build is reproducible. What both versions'
//! XML share is core/description.rs.

use super::FMI2;
use crate::core::access::{
    causality_name, check_declaration, effective_initial, initial_name, variability_name,
};
use crate::core::description::{
    default_experiment, finite, log_categories, num, render_document, structure, unit_definitions,
    DefaultExperimentElement, Dependent, LogCategories, UnitDefinitions, GENERATION_TOOL,
};
use crate::core::errors::{DeclarationError, XmlError};
use crate::model::{Causality, Initial, ModelInfo, Var, VarType};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Md {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    description: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: usize,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    me: Option<InterfaceElement>,
    #[serde(rename = "CoSimulation", skip_serializing_if = "Option::is_none")]
    cs: Option<InterfaceElement>,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    units: Option<UnitDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperimentElement,
    #[serde(rename = "ModelVariables")]
    variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    structure: ModelStructure,
}

/// The attributes of `<ModelExchange>` or `<CoSimulation>`.
#[derive(Serialize)]
struct InterfaceElement {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(
        rename = "@completedIntegratorStepNotNeeded",
        skip_serializing_if = "Option::is_none"
    )]
    completed_integrator_step_not_needed: Option<bool>,
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none"
    )]
    variable_step: Option<bool>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_management: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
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
    value_reference: usize,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    ty: TypeElement,
}

#[derive(Serialize)]
enum TypeElement {
    Real(RealAttrs),
    Integer(IntegerAttrs),
    Boolean(BooleanAttrs),
}

#[derive(Serialize)]
struct RealAttrs {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
    nominal: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<usize>,
}

#[derive(Serialize)]
struct IntegerAttrs {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i64>,
}

#[derive(Serialize)]
struct BooleanAttrs {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<bool>,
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
    /// Always written: a missing attribute would mean "depends on all knowns" to an importer.
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

/// 1-based ModelVariables indices, ascending, without repeats.
fn index_list(vrs: &[usize]) -> String {
    let mut v = vrs.to_vec();
    v.sort_unstable();
    v.dedup();
    v.iter()
        .map(|vr| (vr + 1).to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

fn scalar_variable(vr: usize, v: &Var) -> ScalarVariable {
    let init = effective_initial(v);
    let has_start = init != Some(Initial::Calculated) && v.causality != Causality::Independent;
    let ty = match v.ty {
        VarType::Real => TypeElement::Real(RealAttrs {
            unit: v.unit,
            display_unit: v.display_unit,
            min: finite(v.min),
            max: finite(v.max),
            nominal: finite(v.nominal),
            start: has_start.then(|| num(v.start)),
            derivative: v.derivative_of.map(|s| s + 1),
        }),
        VarType::Integer => TypeElement::Integer(IntegerAttrs {
            min: v.min.map(|x| x as i64),
            max: v.max.map(|x| x as i64),
            start: has_start.then_some(v.start as i64),
        }),
        VarType::Boolean => TypeElement::Boolean(BooleanAttrs {
            start: has_start.then_some(v.start != 0.0),
        }),
    };
    ScalarVariable {
        name: v.name,
        value_reference: vr,
        description: v.description,
        causality: causality_name(v.causality),
        variability: variability_name(v.variability),
        initial: v.initial.map(initial_name),
        ty,
    }
}

/// The model structure in FMI 2.0's references: 1-based indices into ModelVariables.
fn model_structure(info: &ModelInfo) -> ModelStructure {
    let s = structure(info);
    let list = |d: Vec<Dependent>| {
        let unknowns: Vec<Unknown> = d
            .into_iter()
            .map(|d| Unknown {
                index: d.vr + 1,
                dependencies: index_list(&d.on),
            })
            .collect();
        (!unknowns.is_empty()).then_some(Unknowns { unknowns })
    };
    ModelStructure {
        outputs: list(s.outputs),
        derivatives: list(s.derivatives),
        initial_unknowns: list(s.initial_unknowns),
    }
}

fn document(info: &ModelInfo, guid: String) -> Result<Md, XmlError> {
    check_declaration(info)?;
    let iface = |cs: bool| InterfaceElement {
        model_identifier: info.name,
        completed_integrator_step_not_needed: (!cs).then_some(true),
        variable_step: cs.then_some(info.variable_step),
        no_memory_management: true,
        get_set_state: true,
        serialize_state: true,
        directional_derivative: info.directional_derivatives,
    };
    Ok(Md {
        fmi_version: "2.0",
        model_name: info.name,
        guid,
        description: info.description,
        version: info.version,
        generation_tool: GENERATION_TOOL,
        naming: "flat",
        event_indicators: info.event_indicators,
        me: info.model_exchange.then(|| iface(false)),
        cs: info.co_simulation.then(|| iface(true)),
        units: unit_definitions(info)?,
        log_categories: log_categories(&FMI2),
        default_experiment: default_experiment(info),
        variables: ModelVariables {
            variables: info
                .variables
                .iter()
                .enumerate()
                .map(|(i, v)| scalar_variable(i, v))
                .collect(),
        },
        structure: model_structure(info),
    })
}

fn render(md: &Md) -> Result<String, XmlError> {
    render_document(md, "modelDescription.xml")
}

/// The GUID: the hash of the declaration (core/guid.rs), after the checks the XML needs.
pub fn guid(info: &ModelInfo) -> Result<String, DeclarationError> {
    check_declaration(info)?;
    Ok(crate::core::guid::token(
        info,
        crate::core::guid::Standard::Fmi2,
    ))
}

/// The XML without its guid and generationTool: what the GUID has to change with (guid.rs).
#[cfg(test)]
pub(crate) fn canonical(info: &ModelInfo) -> Result<String, XmlError> {
    let mut doc = document(info, String::new())?;
    doc.generation_tool = "";
    render(&doc)
}

/// The complete modelDescription.xml.
pub fn model_description(info: &ModelInfo) -> Result<String, XmlError> {
    let g = guid(info)?;
    render(&document(info, g)?)
}
