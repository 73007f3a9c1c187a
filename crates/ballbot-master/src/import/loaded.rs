//! One FMU loaded through the `fmi` crate: unpacked, its libraries checked, its variables by name,
//! and instances of it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::Fmi3Model as _;
use fmi::schema::fmi2::Causality;
use fmi::traits::FmiImport;

use super::description::{read_description, Description};
use super::fmu_log;
use super::instance::ImportedInstance;
use super::symbols::{
    check_libraries, COMMON3_SYMBOLS, COMMON_SYMBOLS, CS3_SYMBOLS, CS_SYMBOLS, ME3_SYMBOLS,
    ME_SYMBOLS,
};
use super::variables::VarInfo;
use crate::MasterError;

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

impl LoadedFmu {
    /// Unpacks and checks the FMU at `path`: the archive and its model description as
    /// [`read_description`] checks them, then the library of each interface it declares, which
    /// must export every function of that interface in the FMU's FMI version.
    pub fn load(path: &Path) -> Result<LoadedFmu, MasterError> {
        Self::load_checked(path).map_err(MasterError::Fmu)
    }

    /// [`LoadedFmu::load`] with its message as text.
    fn load_checked(path: &Path) -> Result<LoadedFmu, String> {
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

    pub fn var(&self, name: &str) -> Result<&VarInfo, MasterError> {
        self.variables.get(name).ok_or_else(|| {
            MasterError::Input(format!(
                "{} has no variable named {name:?}",
                self.model_name
            ))
        })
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

    pub fn instantiate(&self, name: &str, me: bool) -> Result<ImportedInstance, MasterError> {
        let function = match (&self.import, me) {
            (FmuImport::V2(_), _) => "fmi2Instantiate",
            (FmuImport::V3(_), true) => "fmi3InstantiateModelExchange",
            (FmuImport::V3(_), false) => "fmi3InstantiateCoSimulation",
        };
        let err = |e: fmi::Error| {
            let why = fmu_log::take(name).map_or(String::new(), |s| format!(" ({s})"));
            let message = format!("cannot instantiate {}: {e}{why}", self.model_name);
            MasterError::call(function, e.to_string(), message)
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
                Err(MasterError::Fmu(format!(
                    "cannot instantiate {} ({}): the FMU importer failed: {why}",
                    self.model_name,
                    self.path.display()
                )))
            }
        }
    }
}

/// The master instantiates every FMU with debug logging off: FMUs then report what goes wrong
/// (errors always; warnings too in ours, docs/FMI.md), which `fmu_log` keeps for the failure
/// message, and no call pays for formatting messages of categories nobody reads.
const LOGGING_ON: bool = false;
