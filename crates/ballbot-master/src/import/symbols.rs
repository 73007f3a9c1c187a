//! The functions an FMU's library must export for the interfaces it declares, checked before the
//! `fmi` crate loads it (a missing one would otherwise be a panic or a crash at its first call).

use std::path::{Path, PathBuf};

/// The fmi2 functions every FMU exports (FMI 2.0, section 2.1).
pub(super) const COMMON_SYMBOLS: &[&str] = &[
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
pub(super) const CS_SYMBOLS: &[&str] = &[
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
pub(super) const ME_SYMBOLS: &[&str] = &[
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
pub(super) const COMMON3_SYMBOLS: &[&str] = &[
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
pub(super) const CS3_SYMBOLS: &[&str] = &[
    "fmi3InstantiateCoSimulation",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
];

/// The functions of the FMI 3.0 Model Exchange interface (section 3.2).
pub(super) const ME3_SYMBOLS: &[&str] = &[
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
    let _probe = super::python_host::prepare(fmu, &lib_path)?;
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
pub(super) fn check_libraries(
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
