//! What the fuzzer needs from modelDescription.xml, of FMI 2.0 or FMI 3.0: GUID or
//! instantiationToken, interfaces and their capabilities, and every variable with value
//! reference, causality, variability, type, start, min and max (FMI 3.0's Float64, Int32 and
//! Boolean read as FMI 2.0's Real, Integer and Boolean; other FMI 3.0 types are left out, the
//! fuzzer has no calls for them).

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
    /// For a state derivative: the value reference of its state (FMI 2.0 writes a 1-based
    /// index of the state, FMI 3.0 its value reference).
    pub derivative_of: Option<u32>,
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
    /// FMI 3.0 only.
    pub adjoint_derivative: bool,
    /// Co-Simulation only.
    pub variable_step: bool,
    /// FMI 3.0 Co-Simulation only.
    pub has_event_mode: bool,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    /// `fmiVersion` starts with 3.
    pub fmi3: bool,
    pub model_name: String,
    /// The GUID (FMI 2.0) or instantiationToken (FMI 3.0).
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

fn interface(e: &BytesStart, fmi3: bool) -> Result<Interface, String> {
    // FMI 3.0 spells the capabilities with a capital S and a plural.
    let (get_set, serialize, directional) = if fmi3 {
        (
            "canGetAndSetFMUState",
            "canSerializeFMUState",
            "providesDirectionalDerivatives",
        )
    } else {
        (
            "canGetAndSetFMUstate",
            "canSerializeFMUstate",
            "providesDirectionalDerivative",
        )
    };
    Ok(Interface {
        model_identifier: attr(e, "modelIdentifier")?
            .ok_or("interface element without modelIdentifier")?,
        can_get_and_set_state: flag(e, get_set)?,
        can_serialize_state: flag(e, serialize)?,
        directional_derivative: flag(e, directional)?,
        adjoint_derivative: fmi3 && flag(e, "providesAdjointDerivatives")?,
        variable_step: flag(e, "canHandleVariableCommunicationStepSize")?,
        has_event_mode: fmi3 && flag(e, "hasEventMode")?,
    })
}

fn causality(name: &str, c: Option<&str>) -> Result<Causality, String> {
    Ok(match c.unwrap_or("local") {
        "parameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        c => return Err(format!("variable {name}: unknown causality {c}")),
    })
}

fn variability(name: &str, v: Option<&str>, default: &str) -> Result<Variability, String> {
    Ok(match v.unwrap_or(default) {
        "constant" => Variability::Constant,
        "fixed" => Variability::Fixed,
        "tunable" => Variability::Tunable,
        "discrete" => Variability::Discrete,
        "continuous" => Variability::Continuous,
        c => return Err(format!("variable {name}: unknown variability {c}")),
    })
}

/// start/min/max of a variable of type `ty` from the element carrying them.
fn values(v: &mut Variable, e: &BytesStart) -> Result<(), String> {
    v.min = num(e, "min")?;
    v.max = num(e, "max")?;
    v.start = match attr(e, "start")? {
        Some(s) if v.ty == VarType::Boolean => {
            Some(if s == "true" || s == "1" { 1.0 } else { 0.0 })
        }
        Some(_) if v.ty == VarType::String => None,
        Some(s) => Some(
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("variable {}: start=\"{s}\" is not a number", v.name))?,
        ),
        None => None,
    };
    Ok(())
}

impl ModelDescription {
    pub fn parse(text: &str) -> Result<ModelDescription, String> {
        let mut r = Reader::from_str(text);
        let mut md = ModelDescription {
            fmi3: false,
            model_name: String::new(),
            guid: String::new(),
            event_indicators: 0,
            me: None,
            cs: None,
            variables: Vec::new(),
            default_step: None,
        };
        let mut current: Option<Variable> = None;
        // FMI 2.0 `derivative` indices, resolved to value references at the end.
        let mut index_of_state: Vec<(usize, Option<usize>)> = Vec::new();
        let mut in_structure = false;
        loop {
            let ev = r
                .read_event()
                .map_err(|e| format!("XML error at byte {}: {e}", r.error_position()))?;
            let (e, empty) = match &ev {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    match e.name().as_ref() {
                        b"ScalarVariable" => {
                            let v = current.take().ok_or("</ScalarVariable> without start")?;
                            md.variables.push(v);
                        }
                        b"ModelStructure" => in_structure = false,
                        _ => {}
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            match e.name().as_ref() {
                b"fmiModelDescription" => {
                    md.fmi3 = attr(e, "fmiVersion")?.is_some_and(|v| v.starts_with('3'));
                    md.model_name = attr(e, "modelName")?.unwrap_or_default();
                    let token = if md.fmi3 {
                        "instantiationToken"
                    } else {
                        "guid"
                    };
                    md.guid = attr(e, token)?
                        .ok_or_else(|| format!("fmiModelDescription without {token}"))?;
                    md.event_indicators =
                        num(e, "numberOfEventIndicators")?.unwrap_or(0.0) as usize;
                }
                b"ModelExchange" => md.me = Some(interface(e, md.fmi3)?),
                b"CoSimulation" => md.cs = Some(interface(e, md.fmi3)?),
                b"DefaultExperiment" => md.default_step = num(e, "stepSize")?,
                b"ModelStructure" => in_structure = !empty,
                b"EventIndicator" if md.fmi3 && in_structure => md.event_indicators += 1,
                b"ScalarVariable" => {
                    let name = attr(e, "name")?.ok_or("ScalarVariable without name")?;
                    let vr = attr(e, "valueReference")?
                        .ok_or_else(|| format!("variable {name} without valueReference"))?
                        .parse::<u32>()
                        .map_err(|_| format!("variable {name}: bad valueReference"))?;
                    let v = Variable {
                        causality: causality(&name, attr(e, "causality")?.as_deref())?,
                        variability: variability(
                            &name,
                            attr(e, "variability")?.as_deref(),
                            "continuous",
                        )?,
                        name,
                        vr,
                        initial: attr(e, "initial")?,
                        ty: VarType::Real,
                        start: None,
                        min: None,
                        max: None,
                        derivative_of: None,
                    };
                    if empty {
                        return Err(format!("variable {} has no type element", v.name));
                    }
                    current = Some(v);
                }
                tag @ (b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration")
                    if !md.fmi3 =>
                {
                    if let Some(v) = current.as_mut() {
                        v.ty = match tag {
                            b"Real" => VarType::Real,
                            b"Integer" => VarType::Integer,
                            b"Boolean" => VarType::Boolean,
                            b"String" => VarType::String,
                            _ => VarType::Enumeration,
                        };
                        values(v, e)?;
                        let d = num(e, "derivative")?.map(|d| d as usize);
                        index_of_state.push((md.variables.len(), d));
                    }
                }
                // FMI 3.0: the type element is the variable.
                tag @ (b"Float64" | b"Int32" | b"Boolean") if md.fmi3 && !in_structure => {
                    let name = attr(e, "name")?.ok_or("variable without name")?;
                    let vr = attr(e, "valueReference")?
                        .ok_or_else(|| format!("variable {name} without valueReference"))?
                        .parse::<u32>()
                        .map_err(|_| format!("variable {name}: bad valueReference"))?;
                    let ty = match tag {
                        b"Float64" => VarType::Real,
                        b"Int32" => VarType::Integer,
                        _ => VarType::Boolean,
                    };
                    let mut v = Variable {
                        causality: causality(&name, attr(e, "causality")?.as_deref())?,
                        variability: variability(
                            &name,
                            attr(e, "variability")?.as_deref(),
                            if ty == VarType::Real {
                                "continuous"
                            } else {
                                "discrete"
                            },
                        )?,
                        name,
                        vr,
                        initial: attr(e, "initial")?,
                        ty,
                        start: None,
                        min: None,
                        max: None,
                        derivative_of: None,
                    };
                    values(&mut v, e)?;
                    v.derivative_of = match attr(e, "derivative")? {
                        Some(d) => Some(d.trim().parse::<u32>().map_err(|_| {
                            format!(
                                "variable {}: derivative=\"{d}\" is no value reference",
                                v.name
                            )
                        })?),
                        None => None,
                    };
                    md.variables.push(v);
                }
                _ => {}
            }
        }
        for (i, d) in index_of_state {
            if let Some(d) = d {
                let state = md
                    .variables
                    .get(d.wrapping_sub(1))
                    .ok_or_else(|| format!("derivative=\"{d}\" names no variable"))?;
                md.variables[i].derivative_of = Some(state.vr);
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
            .filter(|v| v.derivative_of.is_some())
            .count()
    }

    /// Whether `vr` is a continuous state (a derivative names it).
    pub fn is_state(&self, vr: u32) -> bool {
        self.variables.iter().any(|v| v.derivative_of == Some(vr))
    }

    /// The name of an FMI function in this FMU's version: `fmi2` or `fmi3` before `rest` (which
    /// is the FMI 2.0 name without its prefix; see `fmi3_name` for those that differ).
    pub fn func(&self, rest: &str) -> String {
        if self.fmi3 {
            format!("fmi3{}", fmi3_name(rest))
        } else {
            format!("fmi2{rest}")
        }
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

/// The FMI 3.0 name (without prefix) of the FMI 2.0 function `rest` (without prefix).
pub fn fmi3_name(rest: &str) -> &str {
    match rest {
        "GetReal" => "GetFloat64",
        "SetReal" => "SetFloat64",
        "GetInteger" => "GetInt32",
        "SetInteger" => "SetInt32",
        "GetFMUstate" => "GetFMUState",
        "SetFMUstate" => "SetFMUState",
        "FreeFMUstate" => "FreeFMUState",
        "SerializedFMUstateSize" => "SerializedFMUStateSize",
        "SerializeFMUstate" => "SerializeFMUState",
        "DeSerializeFMUstate" => "DeserializeFMUState",
        "NewDiscreteStates" => "UpdateDiscreteStates",
        "GetDerivatives" => "GetContinuousStateDerivatives",
        "GetRealOutputDerivatives" => "GetOutputDerivatives",
        "SetupExperiment" => "EnterInitializationMode (its arguments)",
        r => r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMI3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
  <ModelExchange modelIdentifier="M" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true"/>
  <CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <DefaultExperiment stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="k" valueReference="0" causality="parameter" variability="fixed" start="2" min="0"/>
    <Int32 name="n" valueReference="1" causality="parameter" variability="fixed" start="3"/>
    <Boolean name="on" valueReference="2" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="x" valueReference="3" causality="output" initial="exact" start="1"/>
    <Float64 name="der(x)" valueReference="4" derivative="3"/>
    <Float64 name="time" valueReference="1000000000" causality="independent"/>
    <Float64 name="eventIndicator1" valueReference="1000000001"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3"/>
    <ContinuousStateDerivative valueReference="4"/>
    <EventIndicator valueReference="1000000001"/>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_an_fmi3_model_description() {
        let md = ModelDescription::parse(FMI3).unwrap();
        assert!(md.fmi3);
        assert_eq!(md.guid, "{t}");
        assert_eq!(md.event_indicators, 1);
        assert_eq!(md.variables.len(), 7);
        let me = md.me.as_ref().unwrap();
        assert!(me.can_get_and_set_state && me.adjoint_derivative && me.directional_derivative);
        let cs = md.cs.as_ref().unwrap();
        assert!(cs.variable_step && !cs.has_event_mode && !cs.can_get_and_set_state);
        let n = md.by_vr(1).unwrap();
        assert_eq!(
            (n.ty, n.variability, n.start),
            (VarType::Integer, Variability::Fixed, Some(3.0))
        );
        assert_eq!(md.by_vr(2).unwrap().start, Some(1.0));
        assert_eq!(md.by_vr(4).unwrap().derivative_of, Some(3));
        assert_eq!(md.states(), 1);
        assert!(md.is_state(3) && !md.is_state(4));
        assert_eq!(
            md.by_vr(1_000_000_000).unwrap().causality,
            Causality::Independent
        );
        assert_eq!(md.func("GetReal"), "fmi3GetFloat64");
        assert_eq!(md.func("DeSerializeFMUstate"), "fmi3DeserializeFMUState");
    }

    #[test]
    fn fmi2_derivative_indices_become_value_references() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="M" providesDirectionalDerivative="true"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="7" causality="output"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="9"><Real derivative="1"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;
        let md = ModelDescription::parse(xml).unwrap();
        assert!(!md.fmi3);
        assert_eq!(md.event_indicators, 2);
        assert_eq!(md.by_vr(9).unwrap().derivative_of, Some(7));
        assert!(md.me.as_ref().unwrap().directional_derivative);
        assert_eq!(md.func("GetReal"), "fmi2GetReal");
    }
}
