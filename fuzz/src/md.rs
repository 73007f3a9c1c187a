//! What the fuzzer needs from modelDescription.xml: GUID, interfaces and their capabilities, and
//! every ScalarVariable with value reference, causality, variability, type, start, min and max.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub causality: Causality,
    pub variability: Variability,
    /// `initial` as written; None when absent.
    pub initial: Option<String>,
    pub ty: VarType,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `derivative` attribute (1-based index of the state variable) of a Real.
    pub derivative: Option<usize>,
}

impl Variable {
    /// The declared range, missing bounds as infinities.
    pub fn range(&self) -> (f64, f64) {
        (
            self.min.unwrap_or(f64::NEG_INFINITY),
            self.max.unwrap_or(f64::INFINITY),
        )
    }

    /// `initial` with the FMI 2.0 default for the causality/variability combination.
    pub fn initial(&self) -> &str {
        if let Some(i) = &self.initial {
            return i;
        }
        match (self.causality, self.variability) {
            (Causality::Parameter, _) | (_, Variability::Constant) => "exact",
            (Causality::CalculatedParameter, _) => "calculated",
            (Causality::Output, _) | (Causality::Local, _) => "calculated",
            _ => "",
        }
    }
}

/// One interface (ModelExchange or CoSimulation element).
#[derive(Clone, Debug)]
pub struct Interface {
    pub model_identifier: String,
    pub can_get_and_set_state: bool,
    pub can_serialize_state: bool,
    pub directional_derivative: bool,
    /// Co-Simulation only.
    pub variable_step: bool,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub model_name: String,
    pub guid: String,
    pub event_indicators: usize,
    pub me: Option<Interface>,
    pub cs: Option<Interface>,
    pub variables: Vec<Variable>,
    pub default_step: Option<f64>,
}

fn attr(e: &BytesStart, key: &str) -> Result<Option<String>, String> {
    for a in e.attributes() {
        let a = a.map_err(|err| format!("bad attribute: {err}"))?;
        if a.key.as_ref() == key.as_bytes() {
            let v = a
                .unescape_value()
                .map_err(|err| format!("attribute {key}: {err}"))?;
            return Ok(Some(v.into_owned()));
        }
    }
    Ok(None)
}

fn num(e: &BytesStart, key: &str) -> Result<Option<f64>, String> {
    match attr(e, key)? {
        None => Ok(None),
        Some(s) => s
            .trim()
            .parse::<f64>()
            .map(Some)
            .map_err(|_| format!("attribute {key}=\"{s}\" is not a number")),
    }
}

fn flag(e: &BytesStart, key: &str) -> Result<bool, String> {
    Ok(attr(e, key)?.is_some_and(|v| v == "true" || v == "1"))
}

fn interface(e: &BytesStart) -> Result<Interface, String> {
    Ok(Interface {
        model_identifier: attr(e, "modelIdentifier")?
            .ok_or("interface element without modelIdentifier")?,
        can_get_and_set_state: flag(e, "canGetAndSetFMUstate")?,
        can_serialize_state: flag(e, "canSerializeFMUstate")?,
        directional_derivative: flag(e, "providesDirectionalDerivative")?,
        variable_step: flag(e, "canHandleVariableCommunicationStepSize")?,
    })
}

impl ModelDescription {
    pub fn parse(text: &str) -> Result<ModelDescription, String> {
        let mut r = Reader::from_str(text);
        let mut md = ModelDescription {
            model_name: String::new(),
            guid: String::new(),
            event_indicators: 0,
            me: None,
            cs: None,
            variables: Vec::new(),
            default_step: None,
        };
        let mut current: Option<Variable> = None;
        loop {
            let ev = r
                .read_event()
                .map_err(|e| format!("XML error at byte {}: {e}", r.error_position()))?;
            let (e, empty) = match &ev {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    if e.name().as_ref() == b"ScalarVariable" {
                        let v = current.take().ok_or("</ScalarVariable> without start")?;
                        md.variables.push(v);
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            match e.name().as_ref() {
                b"fmiModelDescription" => {
                    md.model_name = attr(e, "modelName")?.unwrap_or_default();
                    md.guid = attr(e, "guid")?.ok_or("fmiModelDescription without guid")?;
                    md.event_indicators =
                        num(e, "numberOfEventIndicators")?.unwrap_or(0.0) as usize;
                }
                b"ModelExchange" => md.me = Some(interface(e)?),
                b"CoSimulation" => md.cs = Some(interface(e)?),
                b"DefaultExperiment" => md.default_step = num(e, "stepSize")?,
                b"ScalarVariable" => {
                    let name = attr(e, "name")?.ok_or("ScalarVariable without name")?;
                    let vr = attr(e, "valueReference")?
                        .ok_or_else(|| format!("variable {name} without valueReference"))?
                        .parse::<u32>()
                        .map_err(|_| format!("variable {name}: bad valueReference"))?;
                    let causality = match attr(e, "causality")?.as_deref().unwrap_or("local") {
                        "parameter" => Causality::Parameter,
                        "calculatedParameter" => Causality::CalculatedParameter,
                        "input" => Causality::Input,
                        "output" => Causality::Output,
                        "local" => Causality::Local,
                        "independent" => Causality::Independent,
                        c => return Err(format!("variable {name}: unknown causality {c}")),
                    };
                    let variability =
                        match attr(e, "variability")?.as_deref().unwrap_or("continuous") {
                            "constant" => Variability::Constant,
                            "fixed" => Variability::Fixed,
                            "tunable" => Variability::Tunable,
                            "discrete" => Variability::Discrete,
                            "continuous" => Variability::Continuous,
                            c => return Err(format!("variable {name}: unknown variability {c}")),
                        };
                    let v = Variable {
                        name,
                        vr,
                        causality,
                        variability,
                        initial: attr(e, "initial")?,
                        ty: VarType::Real,
                        start: None,
                        min: None,
                        max: None,
                        derivative: None,
                    };
                    if empty {
                        return Err(format!("variable {} has no type element", v.name));
                    }
                    current = Some(v);
                }
                tag @ (b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration") => {
                    if let Some(v) = current.as_mut() {
                        v.ty = match tag {
                            b"Real" => VarType::Real,
                            b"Integer" => VarType::Integer,
                            b"Boolean" => VarType::Boolean,
                            b"String" => VarType::String,
                            _ => VarType::Enumeration,
                        };
                        v.min = num(e, "min")?;
                        v.max = num(e, "max")?;
                        v.start = match attr(e, "start")? {
                            Some(s) if v.ty == VarType::Boolean => {
                                Some(if s == "true" || s == "1" { 1.0 } else { 0.0 })
                            }
                            Some(s) if v.ty == VarType::String => {
                                let _ = s;
                                None
                            }
                            Some(s) => Some(s.trim().parse::<f64>().map_err(|_| {
                                format!("variable {}: start=\"{s}\" is not a number", v.name)
                            })?),
                            None => None,
                        };
                        v.derivative = num(e, "derivative")?.map(|d| d as usize);
                    }
                }
                _ => {}
            }
        }
        if md.me.is_none() && md.cs.is_none() {
            return Err("neither ModelExchange nor CoSimulation is declared".into());
        }
        Ok(md)
    }

    pub fn by_vr(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.vr == vr)
    }

    /// The name of a value reference for call lists (the number if unknown).
    pub fn name(&self, vr: u32) -> String {
        match self.by_vr(vr) {
            Some(v) => v.name.clone(),
            None => format!("vr{vr}"),
        }
    }

    /// Number of continuous states (Real variables with a `derivative` attribute).
    pub fn states(&self) -> usize {
        self.variables
            .iter()
            .filter(|v| v.derivative.is_some())
            .count()
    }

    pub fn vrs(&self, ty: VarType, pick: impl Fn(&Variable) -> bool) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.ty == ty && pick(v))
            .map(|v| v.vr)
            .collect()
    }

    pub fn real_outputs(&self) -> Vec<u32> {
        self.vrs(VarType::Real, |v| v.causality == Causality::Output)
    }

    /// A value reference no variable has.
    pub fn unknown_vr(&self) -> u32 {
        self.variables
            .iter()
            .map(|v| v.vr)
            .max()
            .map_or(0, |m| m + 1000)
    }
}
