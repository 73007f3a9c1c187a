//! Reading an `.ssp` into a system for our master.

use crate::MasterError;
use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;

use super::{attr, MASTER_ANNOTATION, MASTER_ELEMENT};
use crate::run::{ComponentSpec, Connection, SystemSpec};

/// The parts of an `.ssd` our master uses.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ssd {
    /// (name, source, start values)
    pub components: Vec<(String, String, BTreeMap<String, f64>)>,
    /// Connections between components (system connectors are dropped: those inputs are signals).
    pub connections: Vec<Connection>,
    pub stop_time: Option<f64>,
    /// The components whose `implementation` is `ModelExchange`.
    pub model_exchange: Vec<String>,
    /// The base step and recording interval of the master annotation ([`MASTER_ANNOTATION`]).
    pub step_size: Option<f64>,
    pub output_interval: Option<f64>,
}

/// Parses the text of a SystemStructure.ssd.
pub fn parse_ssd(xml: &str) -> Result<Ssd, MasterError> {
    parse_ssd_text(xml).map_err(MasterError::Input)
}

/// [`parse_ssd`] with its message as text.
fn parse_ssd_text(xml: &str) -> Result<Ssd, String> {
    let mut r = Reader::from_str(xml);
    let mut ssd = Ssd::default();
    let mut param: Option<String> = None;
    // Inside an ssc:Annotation of type MASTER_ANNOTATION.
    let mut in_master = false;
    loop {
        let ev = r
            .read_event()
            .map_err(|e| format!("SystemStructure.ssd: {e}"))?;
        let (e, _empty) = match &ev {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(e) if e.local_name().as_ref() == b"Annotation" => {
                in_master = false;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let local = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
        match local.as_str() {
            "Component" => {
                let name = attr(&e, "name")?.ok_or("ssd:Component without name")?;
                let source = attr(&e, "source")?
                    .ok_or_else(|| format!("ssd:Component {name} without source"))?;
                match attr(&e, "implementation")?.as_deref() {
                    None | Some("any") | Some("CoSimulation") => {}
                    Some("ModelExchange") => ssd.model_exchange.push(name.clone()),
                    Some(other) => {
                        return Err(format!(
                            "ssd:Component {name}: implementation {other:?} is none of any, \
                             ModelExchange, CoSimulation"
                        ))
                    }
                }
                ssd.components.push((name, source, BTreeMap::new()));
            }
            "Parameter" => param = attr(&e, "name")?,
            "Real" | "Integer" | "Boolean" if param.is_some() => {
                let name = param.take().expect("checked");
                let raw =
                    attr(&e, "value")?.ok_or_else(|| format!("parameter {name} without value"))?;
                let value = match raw.as_str() {
                    "true" => 1.0,
                    "false" => 0.0,
                    s => s
                        .parse::<f64>()
                        .map_err(|e| format!("parameter {name} = {s:?}: {e}"))?,
                };
                let comp = ssd
                    .components
                    .last_mut()
                    .ok_or_else(|| format!("parameter {name} outside a component"))?;
                comp.2.insert(name, value);
            }
            "Connection" => {
                let start = attr(&e, "startElement")?;
                let end = attr(&e, "endElement")?;
                let sc =
                    attr(&e, "startConnector")?.ok_or("ssd:Connection without startConnector")?;
                let ec = attr(&e, "endConnector")?.ok_or("ssd:Connection without endConnector")?;
                if let (Some(s), Some(d)) = (start, end) {
                    ssd.connections.push(Connection {
                        from: (s, sc),
                        to: (d, ec),
                    });
                }
            }
            "Annotation" => {
                in_master = attr(&e, "type")?.as_deref() == Some(MASTER_ANNOTATION);
            }
            name if in_master && name == MASTER_ELEMENT => {
                let number = |key: &str| -> Result<Option<f64>, String> {
                    attr(&e, key)?
                        .map(|s| {
                            s.parse::<f64>()
                                .ok()
                                .filter(|v| v.is_finite() && *v > 0.0)
                                .ok_or_else(|| {
                                    format!(
                                        "{MASTER_ELEMENT} {key}={s:?}: not a positive number of seconds"
                                    )
                                })
                        })
                        .transpose()
                };
                ssd.step_size = number("stepSize")?;
                ssd.output_interval = number("outputInterval")?;
            }
            "DefaultExperiment" => {
                if let Some(s) = attr(&e, "stopTime")? {
                    ssd.stop_time = Some(s.parse().map_err(|e| format!("stopTime {s:?}: {e}"))?);
                }
            }
            _ => {}
        }
    }
    if ssd.components.is_empty() {
        return Err("SystemStructure.ssd has no components".into());
    }
    Ok(ssd)
}

/// An unpacked .ssp: the system spec (components in file order, explicit connections) and the
/// directory that holds its FMUs (kept alive as long as this value).
pub struct SspSystem {
    pub spec: SystemSpec,
    /// What of the run's settings the file gave.
    pub recorded: Recorded,
    _dir: tempfile::TempDir,
}

/// Which settings of a run an `.ssp` file gave (the others are defaults).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Recorded {
    /// A DefaultExperiment stopTime.
    pub stop_time: bool,
    /// A master annotation stepSize.
    pub step_size: bool,
    /// A master annotation outputInterval [s].
    pub output_interval: Option<f64>,
}

/// Reads an `.ssp` into a system spec for our master: components in file order (Model Exchange
/// where `implementation="ModelExchange"`), explicit connections, the stop time of its
/// DefaultExperiment (else 10 s), and the base step and recording interval of its master
/// annotation (else 1 ms and [`run_size::DEFAULT_OUTPUT_INTERVAL`], or every step where that
/// is no multiple of the step). [`SspSystem::recorded`] says which of these the file gave.
pub fn read_ssp(path: &Path) -> Result<SspSystem, MasterError> {
    read_ssp_text(path).map_err(MasterError::Input)
}

/// [`read_ssp`] with its message as text.
fn read_ssp_text(path: &Path) -> Result<SspSystem, String> {
    // Size limits, unique names, paths inside the archive; removed on SIGINT/SIGTERM.
    let mut zip = crate::import::archive::Archive::open(path)?;
    let dir = zip.extract("ballbot-ssp")?;
    let xml = zip.read_text(
        "SystemStructure.ssd",
        crate::import::archive::MAX_ENTRY_BYTES,
    )?;
    let ssd = parse_ssd(&xml)?;
    let components = ssd
        .components
        .iter()
        .map(|(name, source, start)| {
            // Only FMUs inside the archive: a source elsewhere would load (and run) a library
            // that the .ssp file does not carry.
            let rel = Path::new(source);
            if rel.is_absolute()
                || rel
                    .components()
                    .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
            {
                return Err(format!(
                    "{}: component {name} refers to {source}, outside the archive; only FMUs \
                     inside the .ssp are supported",
                    path.display()
                ));
            }
            let fmu: PathBuf = dir.path().join(source);
            if !fmu.is_file() {
                return Err(format!(
                    "{}: component {name} refers to missing {source}",
                    path.display()
                ));
            }
            // Every binding names a variable it may set, checked from the description before
            // any of the FMU's code is loaded.
            let (_, _, md) = crate::import::read_description(&fmu)?;
            crate::run::settable::check_starts(
                "parameter binding",
                name,
                md.model_name(),
                &md.variables(),
                start,
            )
            .map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(ComponentSpec {
                name: name.clone(),
                fmu,
                model_exchange: ssd.model_exchange.contains(name),
                start: start.clone(),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let base_step = ssd.step_size.unwrap_or(1e-3);
    let interval = ssd
        .output_interval
        .unwrap_or(crate::run::run_size::DEFAULT_OUTPUT_INTERVAL);
    let record_every = match crate::run::run_size::record_every(interval, base_step) {
        Ok(k) => k,
        Err(e) if ssd.output_interval.is_some() => {
            return Err(format!(
                "{}: the outputInterval of its {MASTER_ELEMENT} annotation: {e}",
                path.display()
            ))
        }
        Err(_) => 1,
    };
    let spec = SystemSpec {
        components,
        connections: Some(ssd.connections),
        signals: BTreeMap::new(),
        base_step,
        stop_time: ssd.stop_time.unwrap_or(10.0),
        record_every,
        me_substeps: 1,
        ordering: Default::default(),
    };
    Ok(SspSystem {
        spec,
        recorded: Recorded {
            stop_time: ssd.stop_time.is_some(),
            step_size: ssd.step_size.is_some(),
            output_interval: ssd.output_interval,
        },
        _dir: dir,
    })
}
