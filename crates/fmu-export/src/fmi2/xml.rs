//! modelDescription.xml from a [`ModelInfo`], with quick-xml and serde, and the GUID derived
//! from it. Elements follow the order of the FMI 2.0 schema; empty lists are left out; there is
//! no generationDateAndTime, so a build is reproducible.

use crate::core::access::{
    causality_name, check_declaration, continuous_states, effective_initial, initial_name,
    variability_name,
};
use crate::core::logging::{Category, LOG_ALL};
use crate::core::units;
use crate::model::{Causality, Initial, ModelInfo, Var, VarType};
use serde::Serialize;

/// The namespace of the name-based (v5) UUIDs of this layer's FMUs.
pub const GENERATION_TOOL: &str = concat!("fmu-export ", env!("CARGO_PKG_VERSION"));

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
pub(crate) struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    base: Option<BaseUnitXml>,
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    display: Vec<DisplayUnit>,
}

#[derive(Serialize)]
struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    k: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    factor: Option<String>,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct DisplayUnit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@factor")]
    factor: String,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<LogCategory>,
}

#[derive(Serialize)]
struct LogCategory {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: String,
}

#[derive(Serialize)]
struct DefaultExperimentElement {
    #[serde(rename = "@startTime")]
    start: String,
    #[serde(rename = "@stopTime")]
    stop: String,
    #[serde(rename = "@tolerance")]
    tolerance: String,
    #[serde(rename = "@stepSize")]
    step: String,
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
pub(crate) struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    pub(crate) outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives", skip_serializing_if = "Option::is_none")]
    pub(crate) derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    pub(crate) initial_unknowns: Option<Unknowns>,
}

#[derive(Serialize)]
pub(crate) struct Unknowns {
    #[serde(rename = "Unknown")]
    pub(crate) unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
pub(crate) struct Unknown {
    #[serde(rename = "@index")]
    pub(crate) index: usize,
    /// Always written: a missing attribute would mean "depends on all knowns" to an importer.
    #[serde(rename = "@dependencies")]
    pub(crate) dependencies: String,
}

/// A number as xs:double text: Rust's shortest round-trip form.
pub(crate) fn num(x: f64) -> String {
    format!("{x}")
}

pub(crate) fn finite(x: Option<f64>) -> Option<String> {
    x.filter(|v| v.is_finite()).map(num)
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

pub(crate) fn unit_definitions(info: &ModelInfo) -> Result<Option<UnitDefinitions>, String> {
    let mut names: Vec<&str> = info.variables.iter().filter_map(|v| v.unit).collect();
    names.sort_unstable();
    names.dedup();
    let mut out = Vec::new();
    for name in names {
        let mut display: Vec<&str> = info
            .variables
            .iter()
            .filter(|v| v.unit == Some(name))
            .filter_map(|v| v.display_unit)
            .collect();
        display.sort_unstable();
        display.dedup();
        let display = display
            .into_iter()
            .map(|d| {
                units::display_factor(name, d).map(|f| DisplayUnit {
                    name: d.to_string(),
                    factor: num(f),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let base = units::parse(name).map(|b| BaseUnitXml {
            kg: b.exp[0],
            m: b.exp[1],
            s: b.exp[2],
            a: b.exp[3],
            k: b.exp[4],
            mol: b.exp[5],
            cd: b.exp[6],
            rad: b.exp[7],
            factor: (b.factor != 1.0).then(|| num(b.factor)),
        });
        out.push(Unit {
            name: name.to_string(),
            base,
            display,
        });
    }
    Ok((!out.is_empty()).then_some(UnitDefinitions { units: out }))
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

/// What an output or derivative depends on at run time: a continuous state output on itself,
/// anything else on what it declares (check_declaration makes sure it declares something).
fn runtime_dependencies(info: &ModelInfo, i: usize) -> Vec<usize> {
    let vars = info.variables;
    if vars.iter().any(|w| w.derivative_of == Some(i)) {
        return vec![i];
    }
    vars[i].depends_on.unwrap_or(&[]).to_vec()
}

pub(crate) fn structure(info: &ModelInfo) -> ModelStructure {
    let vars = info.variables;
    let outputs: Vec<Unknown> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| Unknown {
            index: i + 1,
            dependencies: index_list(&runtime_dependencies(info, i)),
        })
        .collect();
    let states = continuous_states(info);
    let derivatives: Vec<Unknown> = states
        .iter()
        .map(|&(_, d)| Unknown {
            index: d + 1,
            dependencies: index_list(&runtime_dependencies(info, d)),
        })
        .collect();
    // The set FMI 2.0.4 (and FMPy's validation) expects: outputs, calculated parameters, and the
    // states and derivatives whose initial is approx or calculated.
    let unknown_at_init = |v: &Var| {
        matches!(
            effective_initial(v),
            Some(Initial::Approx | Initial::Calculated)
        )
    };
    let mut init: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output && unknown_at_init(v))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, _)| i)
        .collect();
    for &(s, d) in &states {
        for i in [s, d] {
            if unknown_at_init(&vars[i]) {
                init.push(i);
            }
        }
    }
    init.sort_unstable();
    init.dedup();
    // Knowns at initialization: inputs and everything with an exact start (parameters, exact states).
    let known_at_init = |i: usize| {
        vars[i].causality == Causality::Input || effective_initial(&vars[i]) == Some(Initial::Exact)
    };
    let parameters: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Parameter && known_at_init(i))
        .collect();
    // At initialization an unknown depends on the knowns it depends on at run time, on the knowns
    // behind any unknown among those (followed through), and on every parameter.
    let initial_unknowns: Vec<Unknown> = init
        .into_iter()
        .map(|i| {
            let mut deps = parameters.clone();
            let mut todo = runtime_dependencies(info, i);
            let mut seen = vec![false; vars.len()];
            while let Some(d) = todo.pop() {
                if std::mem::replace(&mut seen[d], true) {
                    continue;
                }
                if known_at_init(d) {
                    deps.push(d);
                } else {
                    todo.extend(runtime_dependencies(info, d));
                }
            }
            Unknown {
                index: i + 1,
                dependencies: index_list(&deps),
            }
        })
        .collect();
    let list = |u: Vec<Unknown>| (!u.is_empty()).then_some(Unknowns { unknowns: u });
    ModelStructure {
        outputs: list(outputs),
        derivatives: list(derivatives),
        initial_unknowns: list(initial_unknowns),
    }
}

fn document(info: &ModelInfo, guid: String) -> Result<Md, String> {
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
    let e = info.default_experiment;
    let mut categories: Vec<LogCategory> = Category::ALL
        .iter()
        .map(|c| LogCategory {
            name: c.name().to_str().unwrap_or("?"),
            description: c.description(&super::FMI2),
        })
        .collect();
    categories.push(LogCategory {
        name: LOG_ALL,
        description: "All of the categories above".into(),
    });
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
        log_categories: LogCategories { categories },
        default_experiment: DefaultExperimentElement {
            start: num(e.start),
            stop: num(e.stop),
            tolerance: num(e.tolerance),
            step: num(e.step),
        },
        variables: ModelVariables {
            variables: info
                .variables
                .iter()
                .enumerate()
                .map(|(i, v)| scalar_variable(i, v))
                .collect(),
        },
        structure: structure(info),
    })
}

fn render(md: &Md) -> Result<String, String> {
    render_document(md, "modelDescription.xml")
}

/// A modelDescription document (FMI 2.0 or 3.0) as text: XML declaration, two-space indent.
pub(crate) fn render_document(md: &impl Serialize, what: &str) -> Result<String, String> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    md.serialize(ser)
        .map_err(|e| format!("cannot write {what}: {e}"))?;
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"
    ))
}

/// The GUID: the hash of the declaration (guid.rs), after the checks the XML needs.
pub fn guid(info: &ModelInfo) -> Result<String, String> {
    check_declaration(info)?;
    Ok(crate::guid::token(info, crate::guid::Standard::Fmi2))
}

/// The XML without its guid and generationTool: what the GUID has to change with (guid.rs).
#[cfg(test)]
pub(crate) fn canonical(info: &ModelInfo) -> Result<String, String> {
    let mut doc = document(info, String::new())?;
    doc.generation_tool = "";
    render(&doc)
}

/// The complete modelDescription.xml.
pub fn model_description(info: &ModelInfo) -> Result<String, String> {
    let g = guid(info)?;
    render(&document(info, g)?)
}
