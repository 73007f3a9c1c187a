//! An FMU archive unpacked to a temporary directory: its modelDescription and its libraries.

use crate::abi::Lib;
use crate::api::Api;
use crate::api3::Api3;
use crate::md::ModelDescription;
use std::ffi::CString;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::rc::Rc;

pub struct Fmu {
    pub path: PathBuf,
    pub md: ModelDescription,
    pub me: Option<Rc<Lib>>,
    pub cs: Option<Rc<Lib>>,
    /// The unpacked resources directory as the FMU's version passes it: a `file://` URI
    /// (FMI 2.0) or a path ending in `/` (FMI 3.0).
    pub resources: CString,
    /// Where the archive was unpacked (removed on drop).
    _dir: tempfile::TempDir,
}

/// The binaries directory of this platform inside an FMI 2.0 FMU.
pub const PLATFORM: &str = "linux64";

/// The same inside an FMI 3.0 FMU (its platform tuple).
pub const PLATFORM3: &str = "x86_64-linux";

fn entry(
    zip: &mut zip::ZipArchive<std::fs::File>,
    name: &str,
    fmu: &Path,
) -> Result<Vec<u8>, String> {
    let mut f = zip
        .by_name(name)
        .map_err(|e| format!("{}: no {name} in the archive ({e})", fmu.display()))?;
    let mut buf = Vec::new();
    f.read_to_end(&mut buf)
        .map_err(|e| format!("{}: cannot read {name}: {e}", fmu.display()))?;
    Ok(buf)
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
        && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

impl Fmu {
    pub fn open(path: &Path) -> Result<Fmu, String> {
        let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut zip = zip::ZipArchive::new(file)
            .map_err(|e| format!("{}: not a zip archive: {e}", path.display()))?;
        let xml = entry(&mut zip, "modelDescription.xml", path)?;
        let xml = String::from_utf8(xml)
            .map_err(|_| format!("{}: modelDescription.xml is not UTF-8", path.display()))?;
        let md = ModelDescription::parse(&xml)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
        let dir = tempfile::Builder::new()
            .prefix("fmi-fuzz-")
            .tempdir()
            .map_err(|e| format!("cannot create a temporary directory: {e}"))?;
        std::fs::create_dir_all(dir.path().join("resources"))
            .map_err(|e| format!("cannot create the resources directory: {e}"))?;
        // The resources, as an importer unpacks them (only plain relative names).
        let names: Vec<String> = zip
            .file_names()
            .filter_map(|n| n.ok().map(|n| n.into_owned()))
            .filter(|n| n.starts_with("resources/") && !n.ends_with('/'))
            .collect();
        for n in names {
            let rel = Path::new(&n);
            if rel
                .components()
                .any(|c| !matches!(c, std::path::Component::Normal(_)))
            {
                return Err(format!(
                    "{}: archive entry {n:?} is not a plain relative path",
                    path.display()
                ));
            }
            let bytes = entry(&mut zip, &n, path)?;
            let to = dir.path().join(rel);
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent)
                    .map_err(|e| format!("{}: {e}", parent.display()))?;
            }
            std::fs::write(&to, bytes).map_err(|e| format!("{}: {e}", to.display()))?;
        }
        let mut loaded: Vec<(String, Rc<Lib>)> = Vec::new();
        let fmi3 = md.fmi3;
        let mut load = |id: &str| -> Result<Rc<Lib>, String> {
            if let Some((_, a)) = loaded.iter().find(|(i, _)| i == id) {
                return Ok(a.clone());
            }
            if !is_identifier(id) {
                return Err(format!(
                    "{}: modelIdentifier {id:?} is not a C identifier",
                    path.display()
                ));
            }
            let folder = if fmi3 { PLATFORM3 } else { PLATFORM };
            let name = format!("binaries/{folder}/{id}.so");
            let bytes = entry(&mut zip, &name, path)?;
            let so = dir.path().join(format!("{id}.so"));
            std::fs::write(&so, bytes).map_err(|e| format!("{}: {e}", so.display()))?;
            let api = Rc::new(if fmi3 {
                Lib::V3(Box::new(Api3::load(&so)?))
            } else {
                Lib::V2(Box::new(Api::load(&so)?))
            });
            loaded.push((id.to_string(), api.clone()));
            Ok(api)
        };
        let me = match &md.me {
            Some(i) => Some(load(&i.model_identifier)?),
            None => None,
        };
        let cs = match &md.cs {
            Some(i) => Some(load(&i.model_identifier)?),
            None => None,
        };
        let resources = if md.fmi3 {
            format!("{}/resources/", dir.path().display())
        } else {
            format!("file://{}/resources/", dir.path().display())
        };
        let resources = CString::new(resources)
            .map_err(|_| "temporary directory path contains NUL".to_string())?;
        Ok(Fmu {
            path: path.to_path_buf(),
            md,
            me,
            cs,
            resources,
            _dir: dir,
        })
    }

    /// Every `*.fmu` in `dir`, sorted by name.
    pub fn list(dir: &Path) -> Result<Vec<PathBuf>, String> {
        let rd = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut out: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "fmu"))
            .collect();
        out.sort();
        Ok(out)
    }

    pub fn name(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.md.model_name.clone())
    }
}
