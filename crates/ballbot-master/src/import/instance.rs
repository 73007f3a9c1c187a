//! One FMU loaded through the `fmi` crate: its variables by name and a CS or ME instance.
//!
//! FMI 2.0 and FMI 3.0 archives load alike (docs/INTEROP.md): the version is read from
//! modelDescription.xml, the same pre-load checks run on the functions of that version, and the
//! master sees one variable table (FMI 3.0 Float64/Int32/Boolean as Real/Integer/Boolean) and one
//! instance type with the same calls.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS, InstanceME, ModelExchange};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::{InstanceCS as Instance3CS, InstanceME as Instance3ME};
use fmi::fmi3::{CoSimulation as _, Fmi3Model as _, GetSet as _};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::schema::fmi3::{
    AbstractVariableTrait, Causality as Causality3, Fmi3ModelDescription,
    InitializableVariableTrait, Variable,
};
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::{FmiImport, FmiInstance};

use super::archive::Archive;
use super::fmu_log;
use fmi::schema::fmi2::Fmi2ModelDescription;
use std::str::FromStr;

/// Scalar type of a variable as the master needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Other,
}

impl Kind {
    /// The type's name in messages (FMI 2.0's; FMI 3.0 Float64 and Int32 are Real and Integer).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::Other => "of another type (not Real, Integer or Boolean)",
        }
    }
}

/// Boolean values as the master keeps them (C booleans, 0 or 1, FMI 2.0's fmi2Boolean), with the
/// buffer FMI 3.0's `bool` arrays need, so that reading and setting them allocates nothing.
#[derive(Clone, Debug, Default)]
pub struct Booleans {
    pub values: Vec<i32>,
    flags: Vec<bool>,
}

impl Booleans {
    pub fn new(n: usize) -> Booleans {
        Booleans {
            values: vec![0; n],
            flags: vec![false; n],
        }
    }
}

/// What the master knows of one model variable.
#[derive(Clone, Debug)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub causality: Causality,
    pub kind: Kind,
    pub start: Option<f64>,
}

/// An FMU archive, unpacked, with its variable table.
pub struct LoadedFmu {
    pub path: PathBuf,
    pub import: FmuImport,
    pub model_name: String,
    pub variables: BTreeMap<String, VarInfo>,
    /// The FMU's libraries, opened to check their symbols and kept open for the instances.
    _libraries: Vec<libloading::Library>,
}

/// The `fmi` crate's import of an FMI 2.0 or an FMI 3.0 FMU.
pub enum FmuImport {
    V2(Fmi2Import),
    V3(Fmi3Import),
}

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

/// The fmi2 functions every FMU exports (FMI 2.0, section 2.1).
const COMMON_SYMBOLS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
];

/// The functions of the Co-Simulation interface (FMI 2.0, section 4.2).
const CS_SYMBOLS: &[&str] = &[
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The functions of the Model Exchange interface (FMI 2.0, section 3.2).
const ME_SYMBOLS: &[&str] = &[
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// The fmi3 functions every FMU exports (FMI 3.0, section 2.2: an FMU provides all functions of
/// the interfaces it declares, the unsupported ones returning an error).
const COMMON3_SYMBOLS: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
];

/// The functions of the FMI 3.0 Co-Simulation interface (section 4.2).
const CS3_SYMBOLS: &[&str] = &[
    "fmi3InstantiateCoSimulation",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
];

/// The functions of the FMI 3.0 Model Exchange interface (section 3.2).
const ME3_SYMBOLS: &[&str] = &[
    "fmi3InstantiateModelExchange",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
];

/// Whether `s` is a C identifier (`[A-Za-z_][A-Za-z0-9_]*`), as FMI requires of a
/// modelIdentifier: it names the library `binaries/<platform>/<modelIdentifier>.so`, so anything
/// else (a path, `..`) could load a library from outside the FMU.
pub fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The `fmiVersion` attribute of the root element of a modelDescription.xml.
fn fmi_version(xml: &str) -> Result<Option<String>, String> {
    let mut r = quick_xml::Reader::from_str(xml);
    loop {
        match r.read_event().map_err(|e| e.to_string())? {
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                for a in e.attributes() {
                    let a = a.map_err(|e| e.to_string())?;
                    if a.key.local_name().as_ref() == b"fmiVersion" {
                        let v = a.unescape_value().map_err(|e| e.to_string())?;
                        return Ok(Some(v.trim().to_string()));
                    }
                }
                return Ok(None);
            }
            quick_xml::events::Event::Eof => return Ok(None),
            _ => {}
        }
    }
}

/// Attributes of FMI 3.0 `<Float32>`/`<Float64>` variables that the `fmi` crate's schema (0.8)
/// does not know and refuses the whole modelDescription for, although the standard allows them
/// (FMI 3.0, section 2.4.7.4). The master uses none of them.
const FLOAT_ATTRS_UNKNOWN_TO_SCHEMA: &[&[u8]] = &[
    b"quantity",
    b"unit",
    b"displayUnit",
    b"relativeQuantity",
    b"nominal",
    b"unbounded",
];

/// `xml` (an FMI 3.0 modelDescription) without the attributes of
/// [`FLOAT_ATTRS_UNKNOWN_TO_SCHEMA`] on Float32/Float64 variables, for the `fmi` crate's parser.
fn for_fmi3_schema(xml: &str) -> Result<String, String> {
    use quick_xml::events::{BytesStart, Event};
    let mut r = quick_xml::Reader::from_str(xml);
    let mut w = quick_xml::Writer::new(Vec::new());
    let strip = |e: &BytesStart| -> Result<BytesStart<'static>, String> {
        let mut out = BytesStart::new(String::from_utf8_lossy(e.name().as_ref()).into_owned());
        for a in e.attributes() {
            let a = a.map_err(|e| e.to_string())?;
            if !FLOAT_ATTRS_UNKNOWN_TO_SCHEMA.contains(&a.key.as_ref()) {
                out.push_attribute(a);
            }
        }
        Ok(out)
    };
    loop {
        let event = r.read_event().map_err(|e| e.to_string())?;
        let float = |e: &BytesStart| matches!(e.name().as_ref(), b"Float64" | b"Float32");
        let event = match event {
            Event::Eof => break,
            Event::Start(e) if float(&e) => Event::Start(strip(&e)?),
            Event::Empty(e) if float(&e) => Event::Empty(strip(&e)?),
            other => other,
        };
        w.write_event(event).map_err(|e| e.to_string())?;
    }
    String::from_utf8(w.into_inner()).map_err(|e| e.to_string())
}

/// The model description of the FMU at `path` (read from the archive without unpacking it),
/// after the checks that come before any of its code is loaded: a readable archive within the
/// limits of [`archive`], FMI 2.0 or 3.0, and C-identifier model identifiers.
pub fn read_description(path: &Path) -> Result<(Archive, String, Description), String> {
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

/// Opens the library of `model_identifier` (at `rel` inside the unpacked FMU in `dir`) and checks
/// that it exports `symbols`, the functions FMI `version` requires of its interfaces.
fn check_library(
    fmu: &Path,
    dir: &Path,
    rel: &Path,
    version: &str,
    symbols: &[&[&str]],
) -> Result<libloading::Library, String> {
    let lib_path = dir.join(rel);
    if !lib_path.is_file() {
        return Err(format!(
            "{}: no library {} for this platform in the FMU",
            fmu.display(),
            rel.display()
        ));
    }
    // SAFETY: loading a library runs its initializers. This one comes from inside the FMU (its
    // name is a checked C identifier under binaries/<platform>/), which is the code the user asked
    // to run; the `fmi` crate loads the same file right after.
    let lib = unsafe { libloading::Library::new(&lib_path) }
        .map_err(|e| format!("{}: cannot load {}: {e}", fmu.display(), rel.display()))?;
    let missing: Vec<&str> = symbols
        .iter()
        .flat_map(|s| s.iter())
        .copied()
        .filter(|name| {
            // SAFETY: the symbol is only looked up, never called, through this untyped pointer.
            unsafe { lib.get::<*const std::ffi::c_void>(name.as_bytes()) }.is_err()
        })
        .collect();
    let prefix = if version == "3.0" { "fmi3" } else { "fmi2" };
    match missing.as_slice() {
        [] => Ok(lib),
        [one] => Err(format!(
            "{}: {} does not export {one}, which FMI {version} requires",
            fmu.display(),
            rel.display()
        )),
        [first, rest @ ..] => Err(format!(
            "{}: {} does not export {first} nor {} more {prefix} functions ({}{}), which FMI \
             {version} requires",
            fmu.display(),
            rel.display(),
            rest.len(),
            rest[..rest.len().min(4)].join(", "),
            if rest.len() > 4 { ", ..." } else { "" }
        )),
    }
}

/// Checks the libraries of the interfaces `cs` and `me` (their modelIdentifiers) declare; one
/// library when both name the same.
fn check_libraries(
    fmu: &Path,
    dir: &Path,
    lib_of: impl Fn(&str) -> Result<PathBuf, fmi::Error>,
    version: &str,
    (common, cs_symbols, me_symbols): (&[&str], &[&str], &[&str]),
    cs: Option<&str>,
    me: Option<&str>,
) -> Result<Vec<libloading::Library>, String> {
    let check = |id: &str, symbols: &[&[&str]]| {
        let rel = lib_of(id).map_err(|e| format!("{}: {e}", fmu.display()))?;
        check_library(fmu, dir, &rel, version, symbols)
    };
    let mut libraries = Vec::new();
    match (cs, me) {
        (Some(c), Some(m)) if c == m => {
            libraries.push(check(c, &[common, cs_symbols, me_symbols])?)
        }
        _ => {
            if let Some(c) = cs {
                libraries.push(check(c, &[common, cs_symbols])?);
            }
            if let Some(m) = me {
                libraries.push(check(m, &[common, me_symbols])?);
            }
        }
    }
    Ok(libraries)
}

/// The FMI 2.0 causality the master's tables use for an FMI 3.0 one: a structural parameter is a
/// parameter to the master (it sets none in Configuration Mode), a dependent variable a local.
fn causality_of(c: Causality3) -> Causality {
    match c {
        Causality3::Parameter | Causality3::StructuralParameter => Causality::Parameter,
        Causality3::CalculatedParameter => Causality::CalculatedParameter,
        Causality3::Input => Causality::Input,
        Causality3::Output => Causality::Output,
        Causality3::Independent => Causality::Independent,
        Causality3::Local | Causality3::Dependent => Causality::Local,
    }
}

/// The master's table of an FMI 3.0 variable: Float64, Int32 and Boolean scalars as Real,
/// Integer and Boolean; every other type (and an array's start beyond its first value) as
/// [`Kind::Other`], which the master neither sets nor records.
fn var_info3(v: &Variable) -> Option<VarInfo> {
    fn info(v: &dyn AbstractVariableTrait, kind: Kind, start: Option<f64>) -> VarInfo {
        VarInfo {
            name: v.name().to_string(),
            vr: v.value_reference(),
            causality: causality_of(v.causality()),
            kind,
            start,
        }
    }
    let first = |s: Option<&[f64]>| s.and_then(|s| s.first().copied());
    Some(match v {
        Variable::Float64(f) => info(f, Kind::Real, first(f.start())),
        Variable::Int32(i) => info(
            i,
            Kind::Integer,
            i.start().and_then(|s| s.first()).map(|&x| f64::from(x)),
        ),
        Variable::Boolean(b) => info(
            b,
            Kind::Boolean,
            b.start()
                .and_then(|s| s.first())
                .map(|&x| if x { 1.0 } else { 0.0 }),
        ),
        Variable::Float32(x) => info(x, Kind::Other, None),
        Variable::Int8(x) => info(x, Kind::Other, None),
        Variable::UInt8(x) => info(x, Kind::Other, None),
        Variable::Int16(x) => info(x, Kind::Other, None),
        Variable::UInt16(x) => info(x, Kind::Other, None),
        Variable::UInt32(x) => info(x, Kind::Other, None),
        Variable::Int64(x) => info(x, Kind::Other, None),
        Variable::UInt64(x) => info(x, Kind::Other, None),
        Variable::String(x) => info(x, Kind::Other, None),
        Variable::Binary(x) => info(x, Kind::Other, None),
        Variable::Clock(x) => info(x, Kind::Other, None),
    })
}

impl LoadedFmu {
    /// Unpacks and checks the FMU at `path`: the archive and its model description as
    /// [`read_description`] checks them, then the library of each interface it declares, which
    /// must export every function of that interface in the FMU's FMI version.
    pub fn load(path: &Path) -> Result<LoadedFmu, String> {
        fmu_log::install();
        let (mut zip, xml, md) = read_description(path)?;
        let dir = zip.extract("ballbot-fmu")?;
        let load_err = |e: fmi::Error| format!("cannot load FMU {}: {e}", path.display());
        let variables = md.variables();
        let (import, libraries, model_name) = match &md {
            Description::V2(md) => {
                let import = <Fmi2Import as FmiImport>::new(dir, &xml).map_err(load_err)?;
                let libraries = check_libraries(
                    path,
                    import.archive_path(),
                    |id| import.shared_lib_path(id),
                    "2.0",
                    (COMMON_SYMBOLS, CS_SYMBOLS, ME_SYMBOLS),
                    md.co_simulation
                        .as_ref()
                        .map(|c| c.model_identifier.as_str()),
                    md.model_exchange
                        .as_ref()
                        .map(|m| m.model_identifier.as_str()),
                )?;
                (FmuImport::V2(import), libraries, md.model_name.clone())
            }
            Description::V3(md) => {
                let import = <Fmi3Import as FmiImport>::new(dir, &xml).map_err(load_err)?;
                let libraries = check_libraries(
                    path,
                    import.archive_path(),
                    |id| import.shared_lib_path(id),
                    "3.0",
                    (COMMON3_SYMBOLS, CS3_SYMBOLS, ME3_SYMBOLS),
                    md.co_simulation
                        .as_ref()
                        .map(|c| c.model_identifier.as_str()),
                    md.model_exchange
                        .as_ref()
                        .map(|m| m.model_identifier.as_str()),
                )?;
                (FmuImport::V3(import), libraries, md.model_name.clone())
            }
        };
        Ok(LoadedFmu {
            path: path.to_path_buf(),
            model_name,
            import,
            variables,
            _libraries: libraries,
        })
    }

    pub fn var(&self, name: &str) -> Result<&VarInfo, String> {
        self.variables
            .get(name)
            .ok_or_else(|| format!("{} has no variable named {name:?}", self.model_name))
    }

    pub fn names_with(&self, causality: Causality) -> Vec<String> {
        self.variables
            .values()
            .filter(|v| v.causality == causality)
            .map(|v| v.name.clone())
            .collect()
    }

    /// The token the library checks at instantiation: FMI 2.0's `guid`, FMI 3.0's
    /// `instantiationToken`.
    pub fn instantiation_token(&self) -> &str {
        match &self.import {
            FmuImport::V2(i) => &i.model_description().guid,
            FmuImport::V3(i) => &i.model_description().instantiation_token,
        }
    }

    /// The directory the FMU is unpacked in (removed when the FMU is dropped).
    pub fn import_dir(&self) -> &Path {
        match &self.import {
            FmuImport::V2(i) => i.archive_path(),
            FmuImport::V3(i) => i.archive_path(),
        }
    }

    /// The FMI version of the FMU: "2.0" or "3.0".
    pub fn fmi_version(&self) -> &'static str {
        match &self.import {
            FmuImport::V2(_) => "2.0",
            FmuImport::V3(_) => "3.0",
        }
    }

    pub fn supports_me(&self) -> bool {
        match &self.import {
            FmuImport::V2(i) => i.model_description().model_exchange.is_some(),
            FmuImport::V3(i) => i.model_description().model_exchange.is_some(),
        }
    }

    pub fn supports_cs(&self) -> bool {
        match &self.import {
            FmuImport::V2(i) => i.model_description().co_simulation.is_some(),
            FmuImport::V3(i) => i.model_description().co_simulation.is_some(),
        }
    }

    /// Number of continuous states (derivative entries in ModelStructure).
    pub fn n_states(&self) -> usize {
        match &self.import {
            FmuImport::V2(i) => i
                .model_description()
                .model_structure
                .derivatives
                .unknowns
                .len(),
            FmuImport::V3(i) => i
                .model_description()
                .model_structure
                .continuous_state_derivatives()
                .count(),
        }
    }

    pub fn instantiate(&self, name: &str, me: bool) -> Result<ImportedInstance, String> {
        let err = |e: fmi::Error| {
            let why = fmu_log::take(name).map_or(String::new(), |s| format!(" ({s})"));
            format!("cannot instantiate {}: {e}{why}", self.model_name)
        };
        // The library's symbols were checked in `load`; should the `fmi` crate still panic on
        // this FMU, the panic becomes an error naming it.
        let made = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            match (&self.import, me) {
                (FmuImport::V2(i), true) => i
                    .instantiate_me(name, false, LOGGING_ON)
                    .map(ImportedInstance::Me),
                (FmuImport::V2(i), false) => i
                    .instantiate_cs(name, false, LOGGING_ON)
                    .map(ImportedInstance::Cs),
                (FmuImport::V3(i), true) => i
                    .instantiate_me(name, false, LOGGING_ON)
                    .map(ImportedInstance::Me3),
                // No event mode, no early return, no intermediate variables: the master steps
                // FMI 3.0 Co-Simulation exactly as FMI 2.0 (docs/INTEROP.md).
                (FmuImport::V3(i), false) => i
                    .instantiate_cs(name, false, LOGGING_ON, false, false, &[])
                    .map(ImportedInstance::Cs3),
            }
        }));
        match made {
            Ok(r) => r.map_err(err),
            Err(panic) => {
                let why = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown cause".into());
                Err(format!(
                    "cannot instantiate {} ({}): the FMU importer failed: {why}",
                    self.model_name,
                    self.path.display()
                ))
            }
        }
    }
}

/// The master instantiates every FMU with debug logging off: FMUs then report what goes wrong
/// (errors always; warnings too in ours, docs/FMI.md), which `fmu_log` keeps for the failure
/// message, and no call pays for formatting messages of categories nobody reads.
const LOGGING_ON: bool = false;

/// A CS or ME instance, FMI 2.0 or 3.0, with the calls the master makes on any of them.
pub enum ImportedInstance {
    Cs(InstanceCS),
    Me(InstanceME),
    Cs3(Instance3CS),
    Me3(Instance3ME),
}

/// The status of a failed call as the `fmi` crate names it ("Error", "Discard", ...).
fn dbg<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

/// `r`, or an error naming the call and what the FMU logged about it (its reason).
fn check<T, E: std::fmt::Debug>(instance: &str, what: &str, r: Result<T, E>) -> Result<T, String> {
    r.map_err(|e| match fmu_log::take(instance) {
        Some(said) => format!("{what} failed: {e:?}: {said}"),
        None => format!("{what} failed: {e:?}"),
    })
}

/// The name of call `fmi2X` in the FMU's version (`fmi3X` where `v3`).
fn call(v3: bool, fmi2: &'static str, fmi3: &'static str) -> &'static str {
    if v3 {
        fmi3
    } else {
        fmi2
    }
}

impl ImportedInstance {
    /// The instance name given at instantiation (the FMU's log messages carry it).
    fn name(&self) -> &str {
        match self {
            ImportedInstance::Cs(i) => FmiInstance::name(i),
            ImportedInstance::Me(i) => FmiInstance::name(i),
            ImportedInstance::Cs3(i) => FmiInstance::name(i),
            ImportedInstance::Me3(i) => FmiInstance::name(i),
        }
    }

    fn is_v3(&self) -> bool {
        matches!(self, ImportedInstance::Cs3(_) | ImportedInstance::Me3(_))
    }

    /// Runs `r`, the result of a call, through [`check`] with the call's name in this version.
    #[inline]
    fn checked<T>(
        &self,
        fmi2: &'static str,
        fmi3: &'static str,
        r: Result<T, String>,
    ) -> Result<(), String> {
        match r {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(fmi2, fmi3, e)),
        }
    }

    /// The message of a failed call: which call, and what the FMU logged about it.
    #[cold]
    #[inline(never)]
    fn failed(&self, fmi2: &'static str, fmi3: &'static str, e: String) -> String {
        let what = call(self.is_v3(), fmi2, fmi3);
        match fmu_log::take(self.name()) {
            Some(said) => format!("{what} failed: {e}: {said}"),
            None => format!("{what} failed: {e}"),
        }
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => i.set_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_float64(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_float64(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetReal", "fmi3SetFloat64", r)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => i.set_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_int32(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_int32(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetInteger", "fmi3SetInt32", r)
    }

    /// Sets Boolean variables; `values` are C booleans (0 false, anything else true).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        let bools: Vec<bool> = values.iter().map(|&v| v != 0).collect();
        let r = match self {
            ImportedInstance::Cs(i) => i.set_boolean(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_boolean(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_boolean(vrs, &bools).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_boolean(vrs, &bools).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetBoolean", "fmi3SetBoolean", r)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => i.get_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.get_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.get_int32(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.get_int32(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2GetInteger", "fmi3GetInt32", r)
    }

    /// Reads Boolean variables into `values.values` (0 false, 1 true).
    pub fn get_booleans(&mut self, vrs: &[u32], values: &mut Booleans) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => i
                .get_boolean(vrs, &mut values.values)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me(i) => i
                .get_boolean(vrs, &mut values.values)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Cs3(i) => i
                .get_boolean(vrs, &mut values.flags)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me3(i) => i
                .get_boolean(vrs, &mut values.flags)
                .map(|_| ())
                .map_err(dbg),
        };
        let v3 = self.is_v3();
        for (c, f) in values.values.iter_mut().zip(&values.flags) {
            if v3 {
                *c = i32::from(*f);
            } else {
                *c = i32::from(*c != 0);
            }
        }
        self.checked("fmi2GetBoolean", "fmi3GetBoolean", r)
    }

    /// Sets Boolean variables from `values.values` (0 false, anything else true).
    pub fn set_booleans(&mut self, vrs: &[u32], values: &mut Booleans) -> Result<(), String> {
        for (f, c) in values.flags.iter_mut().zip(&values.values) {
            *f = *c != 0;
        }
        let r = match self {
            ImportedInstance::Cs(i) => i.set_boolean(vrs, &values.values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_boolean(vrs, &values.values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_boolean(vrs, &values.flags).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_boolean(vrs, &values.flags).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetBoolean", "fmi3SetBoolean", r)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => i.get_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.get_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.get_float64(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.get_float64(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2GetReal", "fmi3GetFloat64", r)
    }

    pub fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
            ImportedInstance::Me(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
            ImportedInstance::Cs3(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
            ImportedInstance::Me3(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
        };
        self.checked(
            "fmi2SetupExperiment/fmi2EnterInitializationMode",
            "fmi3EnterInitializationMode",
            r,
        )
    }

    pub fn exit_initialization(&mut self) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Cs3(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me3(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
        };
        self.checked(
            "fmi2ExitInitializationMode",
            "fmi3ExitInitializationMode",
            r.map(|_| ()),
        )
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        match self {
            ImportedInstance::Cs(i) => {
                let r = i.do_step(t, h, true);
                check(FmiInstance::name(i), "fmi2DoStep", r).map(|_| ())
            }
            ImportedInstance::Cs3(i) => {
                let (mut event, mut terminate, mut early, mut reached) = (false, false, false, t);
                let r = i.do_step(
                    t,
                    h,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut reached,
                );
                check(FmiInstance::name(i), "fmi3DoStep", r)?;
                if terminate {
                    return Err(format!(
                        "fmi3DoStep at t = {t}: the FMU requested termination"
                    ));
                }
                // Early return was not allowed at instantiation; an FMU that still stops short
                // would desynchronize the loop, so it is an error, not a shorter step.
                if early {
                    return Err(format!(
                        "fmi3DoStep at t = {t}: the FMU returned early at t = {reached}, which \
                         the master did not allow"
                    ));
                }
                Ok(())
            }
            ImportedInstance::Me(_) | ImportedInstance::Me3(_) => {
                Err("DoStep called on a Model Exchange instance".into())
            }
        }
    }

    /// The Model Exchange calls of an ME instance, whichever its FMI version.
    pub fn me(&mut self) -> Option<&mut dyn MeCalls> {
        match self {
            ImportedInstance::Me(i) => Some(i),
            ImportedInstance::Me3(i) => Some(i),
            ImportedInstance::Cs(_) | ImportedInstance::Cs3(_) => None,
        }
    }

    pub fn terminate(&mut self) -> Result<(), String> {
        let r = match self {
            ImportedInstance::Cs(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2Terminate", "fmi3Terminate", r)
    }
}

/// The Model Exchange calls the master makes, on an FMI 2.0 or FMI 3.0 instance; each error
/// names the call in the instance's version and what the FMU logged.
pub trait MeCalls {
    /// Event iteration step: fmi2NewDiscreteStates / fmi3UpdateDiscreteStates.
    fn update_discrete_states(&mut self, flags: &mut fmi::EventFlags) -> Result<(), String>;
    fn enter_continuous_time_mode(&mut self) -> Result<(), String>;
    fn enter_event_mode(&mut self) -> Result<(), String>;
    fn set_time(&mut self, t: f64) -> Result<(), String>;
    fn set_states(&mut self, x: &[f64]) -> Result<(), String>;
    fn get_states(&mut self, x: &mut [f64]) -> Result<(), String>;
    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), String>;
    /// fmi?CompletedIntegratorStep: (enter event mode, terminate simulation).
    fn completed_step(&mut self) -> Result<(bool, bool), String>;
}

impl MeCalls for InstanceME {
    fn update_discrete_states(&mut self, flags: &mut fmi::EventFlags) -> Result<(), String> {
        let r = self.new_discrete_states(flags);
        check(FmiInstance::name(self), "fmi2NewDiscreteStates", r).map(|_| ())
    }
    fn enter_continuous_time_mode(&mut self) -> Result<(), String> {
        let r = ModelExchange::enter_continuous_time_mode(self);
        check(FmiInstance::name(self), "fmi2EnterContinuousTimeMode", r).map(|_| ())
    }
    fn enter_event_mode(&mut self) -> Result<(), String> {
        let r = ModelExchange::enter_event_mode(self);
        check(FmiInstance::name(self), "fmi2EnterEventMode", r).map(|_| ())
    }
    fn set_time(&mut self, t: f64) -> Result<(), String> {
        let r = ModelExchange::set_time(self, t);
        check(FmiInstance::name(self), "fmi2SetTime", r).map(|_| ())
    }
    fn set_states(&mut self, x: &[f64]) -> Result<(), String> {
        let r = self.set_continuous_states(x);
        check(FmiInstance::name(self), "fmi2SetContinuousStates", r).map(|_| ())
    }
    fn get_states(&mut self, x: &mut [f64]) -> Result<(), String> {
        let r = self.get_continuous_states(x);
        check(FmiInstance::name(self), "fmi2GetContinuousStates", r).map(|_| ())
    }
    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), String> {
        let r = self.get_derivatives(dx);
        check(FmiInstance::name(self), "fmi2GetDerivatives", r).map(|_| ())
    }
    fn completed_step(&mut self) -> Result<(bool, bool), String> {
        let (mut enter, mut term) = (false, false);
        let r = ModelExchange::completed_integrator_step(self, true, &mut enter, &mut term);
        check(FmiInstance::name(self), "fmi2CompletedIntegratorStep", r)?;
        Ok((enter, term))
    }
}

impl MeCalls for Instance3ME {
    fn update_discrete_states(&mut self, flags: &mut fmi::EventFlags) -> Result<(), String> {
        let r = fmi::fmi3::Common::update_discrete_states(self, flags);
        check(FmiInstance::name(self), "fmi3UpdateDiscreteStates", r).map(|_| ())
    }
    fn enter_continuous_time_mode(&mut self) -> Result<(), String> {
        let r = fmi::fmi3::ModelExchange::enter_continuous_time_mode(self);
        check(FmiInstance::name(self), "fmi3EnterContinuousTimeMode", r).map(|_| ())
    }
    fn enter_event_mode(&mut self) -> Result<(), String> {
        let r = fmi::fmi3::Common::enter_event_mode(self);
        check(FmiInstance::name(self), "fmi3EnterEventMode", r).map(|_| ())
    }
    fn set_time(&mut self, t: f64) -> Result<(), String> {
        let r = fmi::fmi3::ModelExchange::set_time(self, t);
        check(FmiInstance::name(self), "fmi3SetTime", r).map(|_| ())
    }
    fn set_states(&mut self, x: &[f64]) -> Result<(), String> {
        let r = fmi::fmi3::ModelExchange::set_continuous_states(self, x);
        check(FmiInstance::name(self), "fmi3SetContinuousStates", r).map(|_| ())
    }
    fn get_states(&mut self, x: &mut [f64]) -> Result<(), String> {
        let r = fmi::fmi3::ModelExchange::get_continuous_states(self, x);
        check(FmiInstance::name(self), "fmi3GetContinuousStates", r).map(|_| ())
    }
    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), String> {
        let r = fmi::fmi3::ModelExchange::get_continuous_state_derivatives(self, dx);
        check(
            FmiInstance::name(self),
            "fmi3GetContinuousStateDerivatives",
            r,
        )
        .map(|_| ())
    }
    fn completed_step(&mut self) -> Result<(bool, bool), String> {
        let (mut enter, mut term) = (false, false);
        let r =
            fmi::fmi3::ModelExchange::completed_integrator_step(self, true, &mut enter, &mut term);
        check(FmiInstance::name(self), "fmi3CompletedIntegratorStep", r)?;
        Ok((enter, term))
    }
}

/// Event iteration of an ME instance that is in Event Mode (after initialization, or after
/// [`me_enter_event_mode`]) until the discrete states settle; leaves it in Continuous-Time Mode and
/// returns its next time event.
pub fn me_settle_events(i: &mut dyn MeCalls) -> Result<Option<f64>, String> {
    let mut flags = fmi::EventFlags::default();
    let next = loop {
        flags.reset();
        i.update_discrete_states(&mut flags)?;
        if flags.terminate_simulation {
            return Err("the FMU requested termination".into());
        }
        if !flags.discrete_states_need_update {
            break flags.next_event_time;
        }
    };
    i.enter_continuous_time_mode()?;
    Ok(next)
}

pub fn me_enter_event_mode(i: &mut dyn MeCalls) -> Result<(), String> {
    i.enter_event_mode()
}

pub fn me_set_time(i: &mut dyn MeCalls, t: f64) -> Result<(), String> {
    i.set_time(t)
}

pub fn me_set_states(i: &mut dyn MeCalls, x: &[f64]) -> Result<(), String> {
    i.set_states(x)
}

pub fn me_get_states(i: &mut dyn MeCalls, x: &mut [f64]) -> Result<(), String> {
    i.get_states(x)
}

pub fn me_derivatives(i: &mut dyn MeCalls, dx: &mut [f64]) -> Result<(), String> {
    i.derivatives(dx)
}

pub fn me_completed_step(i: &mut dyn MeCalls) -> Result<bool, String> {
    let (enter, term) = i.completed_step()?;
    if term {
        return Err("the FMU requested termination".into());
    }
    Ok(enter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float_attributes_the_schema_lacks_are_dropped_and_nothing_else() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0"><ModelVariables><Float64 name="x" valueReference="1" unit="m" displayUnit="mm" nominal="2" causality="output"/><Int32 name="n" valueReference="2" quantity="count"/><Float32 name="y" valueReference="3" unbounded="true" relativeQuantity="false" quantity="q"><Dimension start="2"/></Float32></ModelVariables></fmiModelDescription>"#;
        let out = for_fmi3_schema(xml).unwrap();
        assert_eq!(
            out,
            r#"<fmiModelDescription fmiVersion="3.0"><ModelVariables><Float64 name="x" valueReference="1" causality="output"/><Int32 name="n" valueReference="2" quantity="count"/><Float32 name="y" valueReference="3"><Dimension start="2"/></Float32></ModelVariables></fmiModelDescription>"#
        );
    }

    #[test]
    fn a_broken_description_is_an_error_not_a_panic() {
        assert!(for_fmi3_schema("<a><Float64 name=\"x></a>").is_err());
    }

    #[test]
    fn fmi3_causalities_map_onto_the_masters() {
        assert_eq!(
            causality_of(Causality3::StructuralParameter),
            Causality::Parameter
        );
        assert_eq!(causality_of(Causality3::Input), Causality::Input);
        assert_eq!(causality_of(Causality3::Output), Causality::Output);
        assert_eq!(causality_of(Causality3::Dependent), Causality::Local);
        assert_eq!(
            causality_of(Causality3::Independent),
            Causality::Independent
        );
    }
}
