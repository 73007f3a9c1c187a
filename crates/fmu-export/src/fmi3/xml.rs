//! The FMI 3.0 modelDescription.xml of a [`ModelInfo`], from the same declaration the FMI 2.0
//! XML (fmi2/xml.rs) is written from, in the elements and order of the FMI 3.0 schema. The
//! module doc of fmi3/mod.rs lists what FMI 3.0 needs that the declaration lacks and how it is
//! mapped. What both versions' XML share is core/description.rs. No generationDateAndTime, so a
//! build is reproducible.

use super::FMI3;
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

/// The value reference of the added `time` variable: far above any declared one (declared value
/// references are indices into the declaration), so adding variables never moves it.
pub const TIME_VR: u32 = 1_000_000_000;

/// The value reference of the first added event-indicator variable; the k-th is this + k - 1.
pub const EVENT_INDICATOR_VR: u32 = TIME_VR + 1;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Fmi3ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    token: String,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    description: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    me: Option<Fmi3Interface>,
    #[serde(rename = "CoSimulation", skip_serializing_if = "Option::is_none")]
    cs: Option<Fmi3Interface>,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    units: Option<UnitDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperimentElement,
    #[serde(rename = "ModelVariables")]
    variables: Fmi3ModelVariables,
    #[serde(rename = "ModelStructure")]
    structure: Fmi3ModelStructure,
}

/// The attributes of `<ModelExchange>` or `<CoSimulation>` (fmi3InterfaceType.xsd).
#[derive(Serialize)]
struct Fmi3Interface {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@canGetAndSetFMUState")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional_derivatives: bool,
    /// Computed from the directional derivatives (one per known), so offered with them.
    #[serde(rename = "@providesAdjointDerivatives")]
    adjoint_derivatives: bool,
    /// ME only: FMI 2.0's completedIntegratorStepNotNeeded="true", turned around.
    #[serde(
        rename = "@needsCompletedIntegratorStep",
        skip_serializing_if = "Option::is_none"
    )]
    needs_completed_integrator_step: Option<bool>,
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none"
    )]
    variable_step: Option<bool>,
    /// CS only: the FMI 2.0 layer has no event mode in Co-Simulation.
    #[serde(rename = "@hasEventMode", skip_serializing_if = "Option::is_none")]
    event_mode: Option<bool>,
}

#[derive(Serialize)]
struct Fmi3ModelVariables {
    #[serde(rename = "$value")]
    variables: Vec<Fmi3Variable>,
}

/// One variable element; its name is the FMI 3.0 type.
#[derive(Serialize)]
enum Fmi3Variable {
    Float64(Fmi3VariableAttrs),
    Int32(Fmi3VariableAttrs),
    Boolean(Fmi3VariableAttrs),
}

/// The attributes of a variable; the type-specific ones are `None` where they do not apply.
#[derive(Serialize)]
struct Fmi3VariableAttrs {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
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
    /// The value reference (FMI 2.0: the index) of the state this is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<u32>,
}

#[derive(Serialize)]
struct Fmi3ModelStructure {
    #[serde(rename = "Output", skip_serializing_if = "Vec::is_empty")]
    outputs: Vec<Fmi3Unknown>,
    #[serde(
        rename = "ContinuousStateDerivative",
        skip_serializing_if = "Vec::is_empty"
    )]
    derivatives: Vec<Fmi3Unknown>,
    #[serde(rename = "InitialUnknown", skip_serializing_if = "Vec::is_empty")]
    initial_unknowns: Vec<Fmi3Unknown>,
    #[serde(rename = "EventIndicator", skip_serializing_if = "Vec::is_empty")]
    event_indicators: Vec<Fmi3Unknown>,
}

#[derive(Serialize)]
struct Fmi3Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    /// `None` (omitted) means "depends on all knowns": the declaration says nothing about what
    /// an event indicator depends on.
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

/// A declared variable's value reference (its index), as FMI 3.0's unsigned 32-bit number.
fn vr(index: usize) -> Result<u32, XmlError> {
    u32::try_from(index)
        .ok()
        .filter(|&v| v < TIME_VR)
        .ok_or_else(|| {
            XmlError::Unrepresentable(format!(
                "value reference {index} collides with the FMI 3.0 time variable"
            ))
        })
}

/// An Int32 attribute from the f64 the declaration stores it in, refused if out of range.
fn int32(who: &str, what: &str, x: f64) -> Result<String, XmlError> {
    if x.fract() != 0.0 || x < i32::MIN as f64 || x > i32::MAX as f64 {
        return Err(XmlError::Unrepresentable(format!(
            "{who}: {what} {x} is not an Int32"
        )));
    }
    Ok((x as i32).to_string())
}

fn declared_variable(index: usize, v: &Var) -> Result<Fmi3Variable, XmlError> {
    let who = format!("variable \"{}\" (value reference {index})", v.name);
    let has_start =
        effective_initial(v) != Some(Initial::Calculated) && v.causality != Causality::Independent;
    let mut a = Fmi3VariableAttrs {
        name: v.name.to_string(),
        value_reference: vr(index)?,
        description: v.description,
        causality: causality_name(v.causality),
        variability: variability_name(v.variability),
        initial: v.initial.map(initial_name),
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        nominal: None,
        start: None,
        derivative: None,
    };
    Ok(match v.ty {
        VarType::Real => {
            a.unit = v.unit;
            a.display_unit = v.display_unit;
            a.min = finite(v.min);
            a.max = finite(v.max);
            a.nominal = finite(v.nominal);
            a.start = has_start.then(|| num(v.start));
            a.derivative = v.derivative_of.map(vr).transpose()?;
            Fmi3Variable::Float64(a)
        }
        VarType::Integer => {
            a.min = v.min.map(|x| int32(&who, "min", x)).transpose()?;
            a.max = v.max.map(|x| int32(&who, "max", x)).transpose()?;
            a.start = has_start
                .then(|| int32(&who, "start", v.start))
                .transpose()?;
            Fmi3Variable::Int32(a)
        }
        VarType::Boolean => {
            a.start = has_start.then(|| (v.start != 0.0).to_string());
            Fmi3Variable::Boolean(a)
        }
    })
}

/// The added variables of FMI 3.0: `time` (unless the model declares an independent variable)
/// and one per event indicator.
fn added_variables(info: &ModelInfo) -> Result<(Vec<Fmi3Variable>, Vec<u32>), XmlError> {
    let plain =
        |name: String, value_reference, description, causality, variability| Fmi3VariableAttrs {
            name,
            value_reference,
            description,
            causality,
            variability,
            initial: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            nominal: None,
            start: None,
            derivative: None,
        };
    let taken = |name: &str| info.variables.iter().any(|v| v.name == name);
    let mut out = Vec::new();
    if !info
        .variables
        .iter()
        .any(|v| v.causality == Causality::Independent)
    {
        if taken("time") {
            return Err(XmlError::Unrepresentable(
                "a declared variable is named \"time\" but is not independent: FMI 3.0 needs an \
                 independent variable and this layer adds it under that name"
                    .into(),
            ));
        }
        let mut t = plain(
            "time".to_string(),
            TIME_VR,
            "Simulation time",
            "independent",
            "continuous",
        );
        t.unit = info
            .variables
            .iter()
            .any(|v| v.unit == Some("s"))
            .then_some("s");
        out.push(Fmi3Variable::Float64(t));
    }
    let n = u32::try_from(info.event_indicators)
        .ok()
        .filter(|n| n.checked_add(EVENT_INDICATOR_VR).is_some())
        .ok_or_else(|| {
            XmlError::Unrepresentable(format!(
                "{} event indicators are too many",
                info.event_indicators
            ))
        })?;
    let mut indicators = Vec::new();
    for k in 0..n {
        let name = format!("eventIndicator{}", k + 1);
        if taken(&name) {
            return Err(XmlError::Unrepresentable(format!(
                "a declared variable is named \"{name}\", the name of FMI 3.0 event indicator {}",
                k + 1
            )));
        }
        let value_reference = EVENT_INDICATOR_VR + k;
        out.push(Fmi3Variable::Float64(plain(
            name,
            value_reference,
            "Event indicator (its zero crossings are state events)",
            "local",
            "continuous",
        )));
        indicators.push(value_reference);
    }
    Ok((out, indicators))
}

/// Model-structure entries in FMI 3.0's references: value references, in the element and in
/// its dependencies.
fn unknowns(list: Vec<Dependent>) -> Result<Vec<Fmi3Unknown>, XmlError> {
    list.into_iter()
        .map(|d| {
            let deps =
                d.on.iter()
                    .map(|&i| vr(i).map(|v| v.to_string()))
                    .collect::<Result<Vec<_>, _>>()?;
            Ok(Fmi3Unknown {
                value_reference: vr(d.vr)?,
                dependencies: Some(deps.join(" ")),
            })
        })
        .collect()
}

fn document(info: &ModelInfo, token: String) -> Result<Fmi3ModelDescription, XmlError> {
    check_declaration(info)?;
    let iface = |cs: bool| Fmi3Interface {
        model_identifier: info.name,
        get_set_state: true,
        serialize_state: true,
        directional_derivatives: info.directional_derivatives,
        adjoint_derivatives: info.directional_derivatives,
        needs_completed_integrator_step: (!cs).then_some(false),
        variable_step: cs.then_some(info.variable_step),
        event_mode: cs.then_some(false),
    };
    let (added, indicators) = added_variables(info)?;
    let mut variables = Vec::with_capacity(info.variables.len() + added.len());
    // The independent variable first, as importers list it; event indicators last.
    let (time, rest): (Vec<_>, Vec<_>) = added
        .into_iter()
        .partition(|v| matches!(v, Fmi3Variable::Float64(a) if a.causality == "independent"));
    variables.extend(time);
    for (i, v) in info.variables.iter().enumerate() {
        variables.push(declared_variable(i, v)?);
    }
    variables.extend(rest);
    let s = structure(info);
    Ok(Fmi3ModelDescription {
        fmi_version: "3.0",
        model_name: info.name,
        token,
        description: info.description,
        version: info.version,
        generation_tool: GENERATION_TOOL,
        naming: "flat",
        me: info.model_exchange.then(|| iface(false)),
        cs: info.co_simulation.then(|| iface(true)),
        units: unit_definitions(info)?,
        log_categories: log_categories(&FMI3),
        default_experiment: default_experiment(info),
        variables: Fmi3ModelVariables { variables },
        structure: Fmi3ModelStructure {
            outputs: unknowns(s.outputs)?,
            derivatives: unknowns(s.derivatives)?,
            initial_unknowns: unknowns(s.initial_unknowns)?,
            event_indicators: indicators
                .into_iter()
                .map(|value_reference| Fmi3Unknown {
                    value_reference,
                    dependencies: None,
                })
                .collect(),
        },
    })
}

fn render(md: &Fmi3ModelDescription) -> Result<String, XmlError> {
    render_document(md, "the FMI 3.0 modelDescription.xml")
}

/// The instantiationToken: the hash of the declaration for FMI 3.0 (guid.rs), after the checks
/// the XML needs.
pub fn instantiation_token(info: &ModelInfo) -> Result<String, DeclarationError> {
    check_declaration(info)?;
    Ok(crate::core::guid::token(
        info,
        crate::core::guid::Standard::Fmi3,
    ))
}

/// The FMI 3.0 XML without its token and generationTool (guid.rs).
#[cfg(test)]
pub(crate) fn canonical(info: &ModelInfo) -> Result<String, XmlError> {
    let mut doc = document(info, String::new())?;
    doc.generation_tool = "";
    render(&doc)
}

/// The complete FMI 3.0 modelDescription.xml.
pub fn model_description(info: &ModelInfo) -> Result<String, XmlError> {
    let token = instantiation_token(info)?;
    render(&document(info, token)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{DefaultExperiment, Var};

    static VARS: [Var; 6] = [
        Var::parameter("k", 4.0, "N/m", "stiffness"),
        Var::bool_parameter("on", true, "switch"),
        Var::int_parameter("n", 7, "count"),
        Var::input("u", "N", "force"),
        Var::state_output("x", "m", "position").start(1.0),
        Var::derivative("der(x)", 4, "m/s", "rate").depends(&[3, 4]),
    ];

    fn info(vars: &'static [Var], event_indicators: usize) -> ModelInfo {
        ModelInfo {
            name: "T",
            description: "test",
            version: "1",
            model_exchange: true,
            co_simulation: true,
            event_indicators,
            directional_derivatives: false,
            variable_step: true,
            default_experiment: DefaultExperiment {
                start: 0.0,
                stop: 1.0,
                tolerance: 1e-6,
                step: 0.01,
            },
            variables: vars,
        }
    }

    /// The start tags of the variable elements, in order.
    fn variable_tags(xml: &str) -> Vec<&str> {
        let body =
            &xml[xml.find("<ModelVariables>").unwrap()..xml.find("</ModelVariables>").unwrap()];
        body.lines()
            .map(str::trim)
            .filter(|l| {
                l.starts_with("<Float64") || l.starts_with("<Int32") || l.starts_with("<Boolean")
            })
            .collect()
    }

    #[test]
    fn types_value_references_and_added_variables() {
        let xml = model_description(&info(&VARS, 2)).unwrap();
        assert!(xml.contains("fmiVersion=\"3.0\""), "{xml}");
        let tags = variable_tags(&xml);
        // time + 6 declared + 2 event indicators.
        assert_eq!(tags.len(), 9, "{tags:#?}");
        assert!(tags[0].starts_with("<Float64 name=\"time\" valueReference=\"1000000000\""));
        assert!(tags[0].contains("causality=\"independent\"") && !tags[0].contains("start="));
        assert!(tags[1].starts_with("<Float64 name=\"k\" valueReference=\"0\""));
        assert!(tags[2].starts_with("<Boolean name=\"on\" valueReference=\"1\""));
        assert!(tags[2].contains("start=\"true\""));
        assert!(tags[3].starts_with("<Int32 name=\"n\" valueReference=\"2\""));
        assert!(tags[3].contains("start=\"7\""));
        assert!(tags[6].contains("derivative=\"4\""), "{}", tags[6]);
        assert!(
            tags[7].starts_with("<Float64 name=\"eventIndicator1\" valueReference=\"1000000001\"")
        );
        assert!(
            tags[8].starts_with("<Float64 name=\"eventIndicator2\" valueReference=\"1000000002\"")
        );
        // Value references in ModelStructure, not 1-based indices.
        assert!(
            xml.contains("<Output valueReference=\"4\" dependencies=\"4\"/>"),
            "{xml}"
        );
        assert!(
            xml.contains("<ContinuousStateDerivative valueReference=\"5\" dependencies=\"3 4\"/>")
        );
        assert!(xml.contains("<EventIndicator valueReference=\"1000000001\"/>"));
        assert!(!xml.contains("numberOfEventIndicators") && !xml.contains("guid="));
    }

    #[test]
    fn token_follows_the_declaration() {
        static CHANGED: [Var; 6] = [
            Var::parameter("k", 5.0, "N/m", "stiffness"),
            VARS[1],
            VARS[2],
            VARS[3],
            VARS[4],
            VARS[5],
        ];
        let a = instantiation_token(&info(&VARS, 0)).unwrap();
        assert_eq!(a, instantiation_token(&info(&VARS, 0)).unwrap());
        assert_ne!(a, instantiation_token(&info(&CHANGED, 0)).unwrap());
        assert_ne!(a, instantiation_token(&info(&VARS, 1)).unwrap());
        // Not the FMI 2.0 GUID: the texts differ.
        assert_ne!(a, crate::fmi2::xml::guid(&info(&VARS, 0)).unwrap());
        assert!(model_description(&info(&VARS, 0))
            .unwrap()
            .contains(&format!("instantiationToken=\"{a}\"")));
    }

    #[test]
    fn bad_declarations_are_refused_by_name() {
        static TIME: [Var; 1] = [Var::input("time", "s", "not independent")];
        let e = model_description(&info(&TIME, 0)).unwrap_err().to_string();
        assert!(e.contains("\"time\""), "{e}");
        static CLASH: [Var; 1] = [Var::input("eventIndicator1", "1", "clash")];
        let e = model_description(&info(&CLASH, 1)).unwrap_err().to_string();
        assert!(e.contains("eventIndicator1"), "{e}");
        static BIG: [Var; 1] = [Var::int_parameter("n", 0, "n").max(1e10)];
        let e = model_description(&info(&BIG, 0)).unwrap_err().to_string();
        assert!(e.contains("\"n\"") && e.contains("Int32"), "{e}");
    }

    #[test]
    fn a_declared_independent_variable_is_kept() {
        static T: [Var; 2] = [
            Var {
                causality: Causality::Independent,
                ..Var::input("t", "s", "declared time")
            },
            Var::input("u", "1", "input"),
        ];
        let xml = model_description(&info(&T, 0)).unwrap();
        let tags = variable_tags(&xml);
        assert_eq!(tags.len(), 2, "{tags:#?}");
        assert!(tags[0].starts_with("<Float64 name=\"t\" valueReference=\"0\""));
        assert!(tags[0].contains("causality=\"independent\"") && !tags[0].contains("start="));
        assert!(!xml.contains(&TIME_VR.to_string()));
    }

    #[test]
    fn example_capabilities() {
        let xml = model_description(&crate::model::example::INFO).unwrap();
        assert!(xml.contains("needsCompletedIntegratorStep=\"false\""));
        assert!(xml.contains("hasEventMode=\"false\""));
        assert!(xml.contains("canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\""));
        assert_eq!(
            variable_tags(&xml).len(),
            crate::model::example::INFO.variables.len()
                + 1
                + crate::model::example::INFO.event_indicators
        );
    }
}
