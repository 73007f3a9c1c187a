//! The modelDescription.xml of a packaged FMU read as an importer reads it (attributes kept as
//! written, so a missing attribute can be told from an empty one), for the tests that must check
//! the FMUs from their XML rather than from our declarations.
#![allow(dead_code)]

use quick_xml::events::Event;
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

/// One ScalarVariable.
#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    /// "Real", "Integer" or "Boolean".
    pub ty: String,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub start: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// 1-based index of the state this is the derivative of.
    pub derivative: Option<usize>,
}

/// One `<Unknown>` of ModelStructure: its 1-based index and the `dependencies` attribute as written.
#[derive(Clone, Debug)]
pub struct Unknown {
    pub index: usize,
    pub dependencies: Option<String>,
}

#[derive(Clone, Debug, Default)]
pub struct ModelDescription {
    pub guid: String,
    pub variables: Vec<Variable>,
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

impl ModelDescription {
    /// Read `modelDescription.xml` from a .fmu archive.
    pub fn from_fmu(fmu: &Path) -> Result<ModelDescription, String> {
        let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
        let mut text = String::new();
        zip.by_name("modelDescription.xml")
            .map_err(|e| e.to_string())?
            .read_to_string(&mut text)
            .map_err(|e| e.to_string())?;
        ModelDescription::parse(&text)
    }

    pub fn parse(text: &str) -> Result<ModelDescription, String> {
        let mut md = ModelDescription::default();
        let mut reader = quick_xml::Reader::from_str(text);
        let mut section = String::new();
        let mut current: Option<HashMap<String, String>> = None;
        loop {
            let ev = reader.read_event().map_err(|e| e.to_string())?;
            let (start, empty) = match &ev {
                Event::Start(e) => (Some(e.clone()), false),
                Event::Empty(e) => (Some(e.clone()), true),
                Event::End(e) => {
                    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                    if name == "ScalarVariable" {
                        current = None;
                    }
                    if matches!(name.as_str(), "Outputs" | "Derivatives" | "InitialUnknowns") {
                        section.clear();
                    }
                    (None, false)
                }
                Event::Eof => break,
                _ => (None, false),
            };
            let Some(e) = start else { continue };
            let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            let attrs: HashMap<String, String> = e
                .attributes()
                .filter_map(|a| a.ok())
                .map(|a| {
                    (
                        String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                        a.unescape_value()
                            .map(|v| v.into_owned())
                            .unwrap_or_default(),
                    )
                })
                .collect();
            match name.as_str() {
                "fmiModelDescription" => md.guid = attrs.get("guid").cloned().unwrap_or_default(),
                "ScalarVariable" => current = (!empty).then_some(attrs),
                "Real" | "Integer" | "Boolean" | "String" if current.is_some() => {
                    let sv = current.as_ref().unwrap();
                    let get = |k: &str| sv.get(k).cloned();
                    let num = |k: &str| attrs.get(k).and_then(|v| v.parse::<f64>().ok());
                    md.variables.push(Variable {
                        name: get("name").unwrap_or_default(),
                        vr: get("valueReference")
                            .and_then(|v| v.parse().ok())
                            .ok_or("ScalarVariable without valueReference")?,
                        ty: name.clone(),
                        causality: get("causality").unwrap_or_else(|| "local".into()),
                        variability: get("variability").unwrap_or_else(|| "continuous".into()),
                        initial: get("initial"),
                        start: attrs.get("start").cloned(),
                        min: num("min"),
                        max: num("max"),
                        derivative: attrs.get("derivative").and_then(|v| v.parse().ok()),
                    });
                }
                "Outputs" | "Derivatives" | "InitialUnknowns" if !empty => {
                    section = name.clone();
                }
                "Unknown" => {
                    let u = Unknown {
                        index: attrs
                            .get("index")
                            .and_then(|v| v.parse().ok())
                            .ok_or("Unknown without index")?,
                        dependencies: attrs.get("dependencies").cloned(),
                    };
                    match section.as_str() {
                        "Outputs" => md.outputs.push(u),
                        "Derivatives" => md.derivatives.push(u),
                        "InitialUnknowns" => md.initial_unknowns.push(u),
                        s => {
                            return Err(format!("<Unknown> outside a ModelStructure list ({s:?})"))
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(md)
    }

    /// The variable with 1-based ModelVariables index `i`.
    pub fn at(&self, i: usize) -> &Variable {
        &self.variables[i - 1]
    }

    /// 1-based indices of the continuous states (the targets of `derivative` attributes).
    pub fn states(&self) -> Vec<usize> {
        self.variables.iter().filter_map(|v| v.derivative).collect()
    }

    /// Parsed `dependencies` of an Unknown: 1-based indices (None if the attribute is missing).
    pub fn dependencies(u: &Unknown) -> Option<Vec<usize>> {
        u.dependencies.as_ref().map(|d| {
            d.split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect()
        })
    }
}
