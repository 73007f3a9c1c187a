//! The modelDescription.xml as an importer reads it: well-formed, every declared variable with
//! its value reference, the GUID fmi2Instantiate compares; and `check_model` refusing broken
//! declarations built from the public `Var`/`ModelInfo` API, which fmi2Instantiate then refuses
//! too (docs/FMI.md).

use crate::harness::{instantiate_raw, LogSink2};
use fmu_export::example::{self as osc, Oscillator};
use fmu_export::tooling::check_model;
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::tooling::guid;
use fmu_export::tooling::{causality_name, type_name, variability_name};
use fmu_export::{Causality, FmuModel, Initial, ModelInfo, ModelResult, Values, Var};
use quick_xml::events::{BytesStart, Event};

/// One element of the document: the names from the root down to it, and its attributes.
#[derive(Debug)]
struct Element {
    path: Vec<String>,
    attrs: Vec<(String, String)>,
}

impl Element {
    fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn is(&self, path: &str) -> bool {
        self.path.join("/") == path
    }
}

fn element(path: &[String], e: &BytesStart) -> Element {
    let mut path = path.to_vec();
    path.push(String::from_utf8(e.name().as_ref().to_vec()).unwrap());
    let attrs = e
        .attributes()
        .map(|a| {
            let a = a.expect("well-formed attribute");
            (
                String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                a.unescape_value().expect("valid escapes").into_owned(),
            )
        })
        .collect();
    Element { path, attrs }
}

/// Every element in document order; panics on anything that is not well-formed XML.
fn parse(xml: &str) -> Vec<Element> {
    let mut reader = quick_xml::Reader::from_str(xml);
    reader.config_mut().check_end_names = true;
    let (mut open, mut out) = (Vec::<String>::new(), Vec::new());
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                let el = element(&open, &e);
                open = el.path.clone();
                out.push(el);
            }
            Event::Empty(e) => out.push(element(&open, &e)),
            Event::End(_) => {
                open.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(open.is_empty(), "unclosed elements {open:?}");
    out
}

/// 1-based indices as the XML writes them.
fn indices(vrs: impl IntoIterator<Item = usize>) -> Vec<String> {
    vrs.into_iter().map(|i| (i + 1).to_string()).collect()
}

#[test]
fn the_model_description_lists_every_variable_and_carries_the_instantiate_guid() {
    let xml = fmu_export::tooling::fmi2::xml::model_description(&Oscillator::INFO).unwrap();
    assert_eq!(
        xml,
        fmu_export::tooling::fmi2::xml::model_description(&Oscillator::INFO).unwrap(),
        "rendering is deterministic"
    );
    let doc = parse(&xml);
    let root = &doc[0];
    assert!(root.is("fmiModelDescription"), "{root:?}");
    assert_eq!(root.attr("fmiVersion"), Some("2.0"));
    assert_eq!(root.attr("modelName"), Some("Oscillator"));
    assert_eq!(root.attr("guid"), Some(guid::<Oscillator>().unwrap()));
    assert_eq!(root.attr("numberOfEventIndicators"), Some("1"));
    for iface in ["ModelExchange", "CoSimulation"] {
        let e = doc
            .iter()
            .find(|e| e.is(&format!("fmiModelDescription/{iface}")))
            .unwrap_or_else(|| panic!("no {iface}"));
        assert_eq!(e.attr("modelIdentifier"), Some("Oscillator"));
        assert_eq!(e.attr("canGetAndSetFMUstate"), Some("true"));
    }

    let vars: Vec<&Element> = doc
        .iter()
        .filter(|e| e.is("fmiModelDescription/ModelVariables/ScalarVariable"))
        .collect();
    assert_eq!(vars.len(), osc::VARS.len());
    for (vr, (e, v)) in vars.iter().zip(osc::VARS).enumerate() {
        assert_eq!(e.attr("name"), Some(v.name));
        assert_eq!(
            e.attr("valueReference"),
            Some(vr.to_string().as_str()),
            "{}",
            v.name
        );
        assert_eq!(e.attr("causality"), Some(causality_name(v.causality)));
        assert_eq!(e.attr("variability"), Some(variability_name(v.variability)));
        // Its one type element follows it, named by the type.
        let pos = doc.iter().position(|x| std::ptr::eq(x, *e)).unwrap();
        let ty = &doc[pos + 1];
        assert_eq!(ty.path.len(), 4, "{} has no type element", v.name);
        assert_eq!(ty.path[3], type_name(v.ty), "{}", v.name);
        if let Some(start) = ty.attr("start") {
            let x = match start {
                "true" => 1.0,
                "false" => 0.0,
                s => s.parse::<f64>().unwrap(),
            };
            assert_eq!(x, v.start, "start of {}", v.name);
        }
        assert_eq!(
            ty.attr("derivative"),
            v.derivative_of.map(|s| (s + 1).to_string()).as_deref(),
            "{}",
            v.name
        );
    }

    let unknowns = |list: &str| -> Vec<&Element> {
        doc.iter()
            .filter(|e| {
                e.is(&format!(
                    "fmiModelDescription/ModelStructure/{list}/Unknown"
                ))
            })
            .collect()
    };
    let outputs: Vec<usize> = (0..osc::VARS.len())
        .filter(|&i| osc::VARS[i].causality == Causality::Output)
        .collect();
    let listed: Vec<String> = unknowns("Outputs")
        .iter()
        .map(|e| e.attr("index").unwrap().to_string())
        .collect();
    assert_eq!(listed, indices(outputs));
    let theta = unknowns("Outputs")
        .into_iter()
        .find(|e| e.attr("index") == Some(&(osc::THETA + 1).to_string()))
        .unwrap();
    assert_eq!(
        theta.attr("dependencies"),
        Some(indices([osc::X]).join(" ").as_str())
    );
    let derivatives: Vec<String> = unknowns("Derivatives")
        .iter()
        .map(|e| e.attr("index").unwrap().to_string())
        .collect();
    assert_eq!(derivatives, indices([osc::DER_X, osc::DER_V]));
}

/// A model declared by `$info`; its equations are never reached (the declaration is refused).
macro_rules! broken_model {
    ($ty:ident, $info:expr) => {
        #[derive(Clone)]
        struct $ty;
        impl FmuModel for $ty {
            const INFO: ModelInfo = $info;
            fn initialize(_: &mut Values, _: f64) -> ModelResult<Self> {
                Ok($ty)
            }
            type Evolving = ();
            fn evolving(&self) {}
            fn restore(_: &Values, _: f64, (): ()) -> ModelResult<Self> {
                Ok($ty)
            }
            fn evaluate(&mut self, _: &mut Values, _: f64) {}
        }
    };
}

static TWICE: &[Var] = &[
    Var::parameter("k", 1.0, "N/m", "stiffness"),
    Var::parameter("k", 2.0, "N/m", "stiffness again"),
];
broken_model!(
    NameTwice,
    ModelInfo {
        name: "NameTwice",
        variables: TWICE,
        ..osc::INFO
    }
);

static NO_DEPENDS: &[Var] = &[
    Var::input("u", "N", "force"),
    Var::output("y", "N", "force out"),
];
broken_model!(
    NoDepends,
    ModelInfo {
        name: "NoDepends",
        event_indicators: 0,
        variables: NO_DEPENDS,
        ..osc::INFO
    }
);

static ON_A_PARAMETER: &[Var] = &[
    Var::parameter("k", 1.0, "N/m", "stiffness"),
    Var::output("y", "N", "force out").depends(&[0]),
];
broken_model!(
    OnAParameter,
    ModelInfo {
        name: "OnAParameter",
        event_indicators: 0,
        variables: ON_A_PARAMETER,
        ..osc::INFO
    }
);

static OUT_OF_RANGE: &[Var] = &[Var::parameter("m", 0.0, "kg", "mass").min(1e-9)];
broken_model!(
    OutOfRange,
    ModelInfo {
        name: "OutOfRange",
        event_indicators: 0,
        variables: OUT_OF_RANGE,
        ..osc::INFO
    }
);

static FINE: &[Var] = &[Var::parameter("k", 1.0, "N/m", "stiffness")];
broken_model!(
    BadName,
    ModelInfo {
        name: "not a C name",
        event_indicators: 0,
        variables: FINE,
        ..osc::INFO
    }
);

static NO_INITIAL_DEPENDS: &[Var] = &[
    Var::output("a", "m", "angle")
        .initial(Initial::Exact)
        .depends(&[1]),
    Var::local("x", "m", "a state calculated at initialization"),
    Var::derivative("der(x)", 1, "m/s", "its rate").depends(&[1]),
];
broken_model!(
    NoInitialDepends,
    ModelInfo {
        name: "NoInitialDepends",
        event_indicators: 0,
        variables: NO_INITIAL_DEPENDS,
        ..osc::INFO
    }
);

static ON_A_CALCULATED_OUTPUT: &[Var] = &[
    Var::output("y", "m", "twice x").depends(&[1]),
    Var::local("x", "m", "a state calculated at initialization").depends(&[0]),
    Var::derivative("der(x)", 1, "m/s", "its rate").depends(&[1]),
];
broken_model!(
    OnACalculatedOutput,
    ModelInfo {
        name: "OnACalculatedOutput",
        event_indicators: 0,
        variables: ON_A_CALCULATED_OUTPUT,
        ..osc::INFO
    }
);

/// A state calculated at initialization from an output with initial="exact" (as the 3-D plant's
/// quaternion from its angles): what it is calculated from is its InitialUnknowns entry.
static CALCULATED_STATE: &[Var] = &[
    Var::parameter("k", 1.0, "1/s", "rate"),
    Var::output("a", "m", "the angle the state starts from")
        .initial(Initial::Exact)
        .depends(&[2]),
    Var::local("x", "m", "a state calculated at initialization").depends(&[1]),
    Var::derivative("der(x)", 2, "m/s", "its rate").depends(&[2]),
    Var::output("y", "m", "twice x").depends(&[2]),
];
broken_model!(
    CalculatedState,
    ModelInfo {
        name: "CalculatedState",
        event_indicators: 0,
        variables: CALCULATED_STATE,
        ..osc::INFO
    }
);

#[test]
fn a_state_calculated_at_initialization_lists_what_it_is_calculated_from() {
    check_model::<CalculatedState>().unwrap();
    let xml = fmu_export::tooling::fmi2::xml::model_description(&CalculatedState::INFO).unwrap();
    let elements = parse(&xml);
    let unknowns = |list: &str| -> Vec<(String, String)> {
        elements
            .iter()
            .filter(|e| {
                e.is(&format!(
                    "fmiModelDescription/ModelStructure/{list}/Unknown"
                ))
            })
            .map(|e| {
                (
                    e.attr("index").unwrap().to_string(),
                    e.attr("dependencies").unwrap().to_string(),
                )
            })
            .collect()
    };
    // At run time the state depends on itself; a and y on the state.
    let outputs = unknowns("Outputs");
    assert_eq!(
        outputs,
        [("2".into(), "3".into()), ("5".into(), "3".into())]
    );
    // At initialization x, der(x) and y follow from k and a (a is known: initial="exact").
    let init = unknowns("InitialUnknowns");
    let want: Vec<(String, String)> = ["3", "4", "5"]
        .iter()
        .map(|i| (i.to_string(), "1 2".to_string()))
        .collect();
    assert_eq!(init, want);
    assert_broken::<NoInitialDepends>(&[
        "\"x\" (value reference 1)",
        "calculated at initialization",
    ]);
    assert_broken::<OnACalculatedOutput>(&["\"x\"", "\"y\"", "initial=\"exact\""]);
}

/// `check_model` refuses `M` with a message containing every part, the XML is not rendered, and
/// fmi2Instantiate answers NULL with a message saying the declaration is broken.
fn assert_broken<M: FmuModel>(parts: &[&str]) {
    let e = check_model::<M>().unwrap_err().to_string();
    for p in parts {
        assert!(e.contains(p), "{e:?} lacks {p:?}");
    }
    assert_eq!(
        fmu_export::tooling::fmi2::xml::model_description(&M::INFO)
            .unwrap_err()
            .to_string(),
        e
    );
    assert_eq!(guid::<M>().unwrap_err().to_string(), e);
    let sink = LogSink2::default();
    let c = instantiate_raw::<M>(&sink, Some(c"b"), fmi2CoSimulation, Some(c"{whatever}"));
    assert!(c.is_null());
    let logs = sink.take();
    assert_eq!(logs.len(), 1, "{logs:?}");
    assert!(
        logs[0].message.contains("the model declaration is broken"),
        "{logs:?}"
    );
    assert!(logs[0].message.contains(&e), "{logs:?}");
}

#[test]
fn check_model_refuses_broken_declarations_naming_the_variable() {
    check_model::<Oscillator>().unwrap();
    assert_broken::<NameTwice>(&["\"k\" (value reference 1)", "declared twice"]);
    assert_broken::<NoDepends>(&["\"y\" (value reference 1)", ".depends"]);
    assert_broken::<OnAParameter>(&["\"y\"", "\"k\"", "neither an input nor a continuous state"]);
    assert_broken::<OutOfRange>(&["\"m\" (value reference 0)", "outside [min, max]"]);
    assert_broken::<BadName>(&["\"not a C name\"", "C identifier"]);
}
