//! A modelDescription.xml read from the archive before anything is unpacked, and the checks that
//! come before any of the FMU's code is loaded.

use std::collections::BTreeMap;
use std::path::Path;
use std::str::FromStr;

use fmi::schema::fmi2::{Causality, Fmi2ModelDescription, ScalarVariableElement};
use fmi::schema::fmi3::Fmi3ModelDescription;
use fmi::schema::traits::FmiModelDescription;

use super::archive::Archive;
use super::fmi3_schema::for_fmi3_schema;
use super::variables::{var_info3, Kind, VarInfo};
use super::version::fmi_version;
use crate::MasterError;

/// A model description as the FMU's version has it.
pub enum Description {
    V2(Box<Fmi2ModelDescription>),
    V3(Box<Fmi3ModelDescription>),
}

impl Description {
    /// The number of Real, Integer and Boolean outputs (FMI 3.0: Float64, Int32, Boolean), the
    /// columns a recording gets.
    pub fn recorded_output_count(&self) -> usize {
        self.variables()
            .values()
            .filter(|v| v.causality == Causality::Output && v.kind != Kind::Other)
            .count()
    }

    /// The variables as the master sees them, by name (FMI 3.0 types as [`var_info3`] maps them).
    pub fn variables(&self) -> BTreeMap<String, VarInfo> {
        match self {
            Description::V2(md) => md
                .model_variables
                .variables
                .iter()
                .map(|sv| {
                    let (kind, start) = match &sv.elem {
                        ScalarVariableElement::Real(r) => (Kind::Real, r.start),
                        ScalarVariableElement::Integer(i) => {
                            (Kind::Integer, i.start.map(f64::from))
                        }
                        ScalarVariableElement::Boolean(b) => {
                            (Kind::Boolean, b.start.map(|b| if b { 1.0 } else { 0.0 }))
                        }
                        _ => (Kind::Other, None),
                    };
                    let v = VarInfo {
                        name: sv.name.clone(),
                        vr: sv.value_reference,
                        causality: sv.causality.clone(),
                        kind,
                        start,
                    };
                    (v.name.clone(), v)
                })
                .collect(),
            Description::V3(md) => md
                .model_variables
                .variables
                .iter()
                .filter_map(var_info3)
                .map(|v| (v.name.clone(), v))
                .collect(),
        }
    }

    /// The `modelName` attribute.
    pub fn model_name(&self) -> &str {
        match self {
            Description::V2(md) => &md.model_name,
            Description::V3(md) => &md.model_name,
        }
    }

    /// (interface element, modelIdentifier) of the CS and of the ME interface, where declared.
    fn identifiers(&self) -> [Option<(&'static str, &str)>; 2] {
        match self {
            Description::V2(md) => [
                md.co_simulation
                    .as_ref()
                    .map(|c| ("CoSimulation", c.model_identifier.as_str())),
                md.model_exchange
                    .as_ref()
                    .map(|m| ("ModelExchange", m.model_identifier.as_str())),
            ],
            Description::V3(md) => [
                md.co_simulation
                    .as_ref()
                    .map(|c| ("CoSimulation", c.model_identifier.as_str())),
                md.model_exchange
                    .as_ref()
                    .map(|m| ("ModelExchange", m.model_identifier.as_str())),
            ],
        }
    }
}

/// Largest modelDescription.xml read: 64 MiB.
const MAX_DESCRIPTION_BYTES: u64 = 64 << 20;

/// Whether `s` is a C identifier (`[A-Za-z_][A-Za-z0-9_]*`), as FMI requires of a
/// modelIdentifier: it names the library `binaries/<platform>/<modelIdentifier>.so`, so anything
/// else (a path, `..`) could load a library from outside the FMU.
fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The model description of the FMU at `path` (read from the archive without unpacking it),
/// after the checks that come before any of its code is loaded: a readable archive within the
/// limits of [`Archive::open`], FMI 2.0 or 3.0, and C-identifier model identifiers.
pub fn read_description(path: &Path) -> Result<(Archive, String, Description), MasterError> {
    read_checked(path).map_err(MasterError::Fmu)
}

/// [`read_description`] with its message as text.
fn read_checked(path: &Path) -> Result<(Archive, String, Description), String> {
    let mut zip = Archive::open(path)?;
    let mut xml = zip.read_text("modelDescription.xml", MAX_DESCRIPTION_BYTES)?;
    let at = |what: String| format!("{}: {what}", path.display());
    let md = match fmi_version(&xml).map_err(|e| at(format!("modelDescription.xml: {e}")))? {
        Some(v) if v == "2.0" || v.starts_with("2.0.") => Description::V2(Box::new(
            Fmi2ModelDescription::from_str(&xml)
                .map_err(|e| at(format!("modelDescription.xml: {e}")))?,
        )),
        Some(v) if v == "3.0" || v.starts_with("3.0.") => {
            xml = for_fmi3_schema(&xml).map_err(|e| at(format!("modelDescription.xml: {e}")))?;
            Description::V3(Box::new(
                <Fmi3ModelDescription as FmiModelDescription>::deserialize(&xml).map_err(|e| {
                    at(format!(
                        "modelDescription.xml (fmiVersion=\"{v}\"): not a valid FMI 3.0 model \
                         description: {e}"
                    ))
                })?,
            ))
        }
        Some(v) => {
            return Err(at(format!(
                "fmiVersion=\"{v}\" is not supported (ballbot runs FMI 2.0 and FMI 3.0 FMUs)"
            )))
        }
        None => return Err(at("modelDescription.xml has no fmiVersion attribute".into())),
    };
    let ids = md.identifiers();
    if ids.iter().all(Option::is_none) {
        return Err(at(
            "modelDescription.xml declares neither CoSimulation nor ModelExchange".into(),
        ));
    }
    for (element, id) in ids.into_iter().flatten() {
        if !is_c_identifier(id) {
            return Err(at(format!(
                "<{element} modelIdentifier={id:?}>: a modelIdentifier must be a C identifier \
                 ([A-Za-z_][A-Za-z0-9_]*); refused before loading any library"
            )));
        }
    }
    Ok((zip, xml, md))
}
