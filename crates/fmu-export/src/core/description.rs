//! What the modelDescription.xml of both FMI versions share, written once: the numbers' text,
//! the unit definitions, the log categories, the default experiment, the model structure (which
//! unknown depends on which known, as value references; each version writes its own references:
//! FMI 2.0 1-based indices, FMI 3.0 value references) and the rendering with quick-xml. The
//! versions' documents are fmi2/xml.rs and fmi3/xml.rs.

use super::access::{continuous_states, effective_initial};
use super::errors::XmlError;
use super::logging::{Category, LOG_ALL};
use super::units;
use super::version::Version;
use crate::model::{Causality, Initial, ModelInfo, Var};
use serde::Serialize;

/// The generationTool attribute.
pub const GENERATION_TOOL: &str = concat!("fmu-export ", env!("CARGO_PKG_VERSION"));

/// A number as xs:double text: Rust's shortest round-trip form.
pub(crate) fn num(x: f64) -> String {
    format!("{x}")
}

/// A finite number as text; `None` (the attribute left out) otherwise.
pub(crate) fn finite(x: Option<f64>) -> Option<String> {
    x.filter(|v| v.is_finite()).map(num)
}

/// `<UnitDefinitions>` (the same element in both versions).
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

/// One `<Unit>` per unit string of the declaration, with its BaseUnit exponents when every
/// symbol is known and its display units; `None` when no variable has a unit.
pub(crate) fn unit_definitions(info: &ModelInfo) -> Result<Option<UnitDefinitions>, XmlError> {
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
            .collect::<Result<Vec<_>, _>>()
            .map_err(XmlError::Unrepresentable)?;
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

/// `<LogCategories>`: every category with its description in `version`'s words, then logAll.
#[derive(Serialize)]
pub(crate) struct LogCategories {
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

pub(crate) fn log_categories(version: &Version) -> LogCategories {
    let mut categories: Vec<LogCategory> = Category::ALL
        .iter()
        .map(|c| LogCategory {
            name: c.name().to_str().unwrap_or("?"),
            description: c.description(version),
        })
        .collect();
    categories.push(LogCategory {
        name: LOG_ALL,
        description: "All of the categories above".into(),
    });
    LogCategories { categories }
}

/// `<DefaultExperiment>`.
#[derive(Serialize)]
pub(crate) struct DefaultExperimentElement {
    #[serde(rename = "@startTime")]
    start: String,
    #[serde(rename = "@stopTime")]
    stop: String,
    #[serde(rename = "@tolerance")]
    tolerance: String,
    #[serde(rename = "@stepSize")]
    step: String,
}

pub(crate) fn default_experiment(info: &ModelInfo) -> DefaultExperimentElement {
    let e = info.default_experiment;
    DefaultExperimentElement {
        start: num(e.start),
        stop: num(e.stop),
        tolerance: num(e.tolerance),
        step: num(e.step),
    }
}

/// One entry of the model structure: the unknown's value reference and the value references it
/// depends on, ascending, without repeats.
pub(crate) struct Dependent {
    pub(crate) vr: usize,
    pub(crate) on: Vec<usize>,
}

/// The model structure of a declaration: outputs, state derivatives and initial unknowns, each
/// in value-reference order.
pub(crate) struct Structure {
    pub(crate) outputs: Vec<Dependent>,
    pub(crate) derivatives: Vec<Dependent>,
    pub(crate) initial_unknowns: Vec<Dependent>,
}

fn dependent(vr: usize, mut on: Vec<usize>) -> Dependent {
    on.sort_unstable();
    on.dedup();
    Dependent { vr, on }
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

pub(crate) fn structure(info: &ModelInfo) -> Structure {
    let vars = info.variables;
    let outputs = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| dependent(i, runtime_dependencies(info, i)))
        .collect();
    let states = continuous_states(info);
    let derivatives = states
        .iter()
        .map(|&(_, d)| dependent(d, runtime_dependencies(info, d)))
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
    // behind any unknown among those (followed through; a state calculated at initialization on
    // what its `.depends(..)` lists), and on every parameter.
    let initial_unknowns = init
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
                } else if vars.iter().any(|w| w.derivative_of == Some(d)) {
                    // A state calculated at initialization: what it is calculated from.
                    todo.extend(vars[d].depends_on.unwrap_or(&[]));
                } else {
                    todo.extend(runtime_dependencies(info, d));
                }
            }
            dependent(i, deps)
        })
        .collect();
    Structure {
        outputs,
        derivatives,
        initial_unknowns,
    }
}

/// A modelDescription document (FMI 2.0 or 3.0) as text: XML declaration, two-space indent.
pub(crate) fn render_document(md: &impl Serialize, what: &str) -> Result<String, XmlError> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    md.serialize(ser)
        .map_err(|e| XmlError::Write(format!("cannot write {what}: {e}")))?;
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"
    ))
}
