//! SSP 1.0 (System Structure and Parameterization) files of the loop: written for FMPy's
//! `simulate_ssp`, libcosim, fmucontainer, OMSimulator and other SSP tools, and read back by our
//! master.
//!
//! The `.ssd` lists the components (`resources/<model>.fmu`), their connectors, the connections and,
//! per component, inline parameter values (`ssd:ParameterBindings/ssd:ParameterValues/ssv:ParameterSet`).
//! What keeps the file portable:
//! - A start value on a state output (`theta_x`) is bound to the FMU's initial-state parameter
//!   of that name (`theta_x_0`) where the FMU has one: SSP tools apply parameter values to
//!   parameters and inputs only (libcosim warns about and drops any other binding).
//! - A component with start values runs a copy of its FMU that carries them
//!   (`resources/start_values.ssv`, applied by fmi2Instantiate, and as `start` in its
//!   modelDescription.xml, GUID unchanged) for tools that apply no parameter binding, such as
//!   FMPy's `simulate_ssp` (see [`write_ssp`]).
//! - Every connection names its start and end element. Loop inputs that no FMU drives
//!   (references) stay at their start values unless asked for as system connectors
//!   ([`write_ssp`]'s `system_inputs`): a connection from a system connector has no
//!   `startElement`, which SSP 1.0 allows and FMPy, OMSimulator and fmucontainer read, but
//!   libcosim refuses the whole file.
//! - How the loop was run: a component integrated by the master is
//!   `implementation="ModelExchange"` (SSP 1.0's attribute for it), and the base step and the
//!   recording interval are an annotation of the DefaultExperiment ([`MASTER_ANNOTATION`]), since
//!   SSP 1.0 has no attribute for a step size.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::import::{Kind, LoadedFmu};
use crate::run::{ComponentSpec, Connection, SystemSpec};
use fmi::schema::fmi2::Causality;

const SSD_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The annotation of the DefaultExperiment that records the master's settings: SSP 1.0 keeps step
/// sizes out of DefaultExperiment (they belong to a master algorithm) and leaves them to
/// annotations (SSP 1.0, section 5.1 "Default Experiment"). `ballbot ssp` reads it back; other
/// tools ignore it.
const MASTER_ANNOTATION: &str = "ballbot-fmu.master";
/// Its one element: `stepSize` (the base step, s) and `outputInterval` (s between recorded rows).
const MASTER_ELEMENT: &str = "MasterAlgorithm";

fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

fn type_elem(kind: Kind) -> &'static str {
    match kind {
        Kind::Integer => "<ssc:Integer/>",
        Kind::Boolean => "<ssc:Boolean/>",
        _ => "<ssc:Real/>",
    }
}

/// An input no FMU drives: (component, input, type).
type OpenInput = (String, String, Kind);

/// The connections that name wiring gives for these components (input <- the one output of that
/// name in another component), plus the inputs left open.
fn name_wiring(fmus: &[(String, LoadedFmu)]) -> Result<(Vec<Connection>, Vec<OpenInput>), String> {
    let mut conns = Vec::new();
    let mut open = Vec::new();
    for (ci, (cname, f)) in fmus.iter().enumerate() {
        for input in f.names_with(Causality::Input) {
            let sources: Vec<&String> = fmus
                .iter()
                .enumerate()
                .filter(|(o, (_, g))| {
                    *o != ci
                        && g.variables
                            .get(&input)
                            .is_some_and(|v| v.causality == Causality::Output)
                })
                .map(|(_, (n, _))| n)
                .collect();
            match sources.as_slice() {
                [] => open.push((cname.clone(), input.clone(), f.var(&input)?.kind)),
                [s] => conns.push(Connection {
                    from: ((*s).clone(), input.clone()),
                    to: (cname.clone(), input.clone()),
                }),
                _ => return Err(format!("input {cname}.{input} has several sources")),
            }
        }
    }
    Ok((conns, open))
}

/// The parameter bindings of one component: its start values, with a start value on an output
/// moved to the FMU's parameter `<name>_0` where it has one (the initial-state parameters of
/// BallbotPlant), so that tools that set only parameters and inputs apply it.
fn bindings(
    comp: &str,
    f: &LoadedFmu,
    start: &BTreeMap<String, f64>,
) -> Result<Vec<(String, f64)>, String> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for (name, &value) in start {
        let v = f.var(name).map_err(|e| format!("{comp}: {e}"))?;
        let target = match v.causality {
            Causality::Parameter | Causality::Input => name.clone(),
            _ => {
                let p = format!("{name}_0");
                match f.variables.get(&p) {
                    Some(pv) if pv.causality == Causality::Parameter => p,
                    _ => name.clone(),
                }
            }
        };
        match out.iter().find(|(n, _)| *n == target) {
            Some((_, w)) if *w == value => {}
            Some((_, w)) => {
                return Err(format!(
                    "{comp}: start values {name} = {value} and {target} = {w} differ (both set the \
                     initial value of {target})"
                ))
            }
            None => out.push((target, value)),
        }
    }
    Ok(out)
}

/// A start value as the file writes it: (variable, SSP type element `Real`/`Integer`/`Boolean`,
/// value text, the same in modelDescription.xml's `start`).
type TypedValue = (String, &'static str, String);

fn typed_value(comp: &str, name: String, kind: Kind, value: f64) -> Result<TypedValue, String> {
    Ok(match kind {
        Kind::Integer if value.fract() != 0.0 || value.abs() > i32::MAX as f64 => {
            return Err(format!(
                "{comp}: start value {name} = {value} is not a value of this Integer variable"
            ))
        }
        Kind::Integer => (name, "Integer", format!("{}", value as i64)),
        Kind::Boolean => (name, "Boolean", format!("{}", value != 0.0)),
        _ => (name, "Real", format!("{value:?}")),
    })
}

/// An `ssv:ParameterSet` named `name` holding `values`, each line starting with `indent`;
/// `xmlns` goes into the start tag (empty inside an .ssd, which declares the namespace).
fn parameter_set(name: &str, values: &[TypedValue], indent: &str, xmlns: &str) -> String {
    let mut x = format!(
        "{indent}<ssv:ParameterSet{xmlns} version=\"1.0\" name=\"{}\">\n{indent}  <ssv:Parameters>\n",
        esc(name)
    );
    for (n, ty, v) in values {
        x.push_str(&format!(
            "{indent}    <ssv:Parameter name=\"{}\"><ssv:{ty} value=\"{}\"/></ssv:Parameter>\n",
            esc(n),
            esc(v)
        ));
    }
    x.push_str(&format!(
        "{indent}  </ssv:Parameters>\n{indent}</ssv:ParameterSet>\n"
    ));
    x
}

/// The text of `modelDescription.xml` with the `start` attribute of each variable named in
/// `values` set to its value text, and the names it changed. Everything else is kept as it was,
/// byte for byte (the `guid` attribute in particular: the FMU's library checks the GUID that
/// importers read from it). A variable declared without `start` is left alone (it cannot be
/// given a start value, FMI 2.0 section 2.2.7).
fn patch_starts(xml: &str, values: &[TypedValue]) -> Result<(String, Vec<String>), String> {
    use quick_xml::events::attributes::Attribute;
    use quick_xml::events::BytesStart;
    let bad = |e: &dyn std::fmt::Display| format!("modelDescription.xml: {e}");
    let mut r = Reader::from_str(xml);
    let mut w = quick_xml::Writer::new(Vec::new());
    let mut current: Option<String> = None;
    let mut done = Vec::new();
    loop {
        let ev = r.read_event().map_err(|e| bad(&e))?;
        let out = match ev {
            Event::Eof => break,
            Event::Start(ref e) | Event::Empty(ref e) => {
                let local = e.local_name();
                let local = local.as_ref();
                if local == b"ScalarVariable" {
                    current = if matches!(ev, Event::Start(_)) {
                        attr(e, "name")?
                    } else {
                        None
                    };
                    ev
                } else if let Some((n, _, v)) = current
                    .take()
                    .filter(|_| matches!(local, b"Real" | b"Integer" | b"Boolean"))
                    .and_then(|cur| values.iter().find(|(n, _, _)| *n == cur))
                    .filter(|_| attr(e, "start").ok().flatten().is_some())
                {
                    let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                    let mut patched = BytesStart::new(tag);
                    for a in e.attributes() {
                        let a = a.map_err(|e| bad(&e))?;
                        if a.key.local_name().as_ref() == b"start" {
                            patched.push_attribute(Attribute::from(("start", v.as_str())));
                        } else {
                            patched.push_attribute(a);
                        }
                    }
                    done.push(n.clone());
                    match ev {
                        Event::Start(_) => Event::Start(patched),
                        _ => Event::Empty(patched),
                    }
                } else {
                    ev
                }
            }
            Event::End(ref e) if e.local_name().as_ref() == b"ScalarVariable" => {
                current = None;
                ev
            }
            other => other,
        };
        w.write_event(out).map_err(|e| bad(&e))?;
    }
    let text = String::from_utf8(w.into_inner()).map_err(|e| bad(&e))?;
    Ok((text, done))
}

/// Where an FMU copy keeps its start values (read by fmi2Instantiate, docs/FMI.md).
const START_VALUES_ENTRY: &str = "resources/start_values.ssv";

/// The FMU `src` of component `comp` with `values` as its start values: `modelDescription.xml`
/// with those `start` attributes (see [`patch_starts`]) and `resources/start_values.ssv` holding
/// them, every other entry copied unchanged (compressed bytes, timestamps and modes as they were,
/// so the copy is as reproducible as the original). `None` if no value applies (no variable of
/// those names is declared with a start).
fn fmu_copy(src: &Path, comp: &str, values: &[TypedValue]) -> Result<Option<Vec<u8>>, String> {
    let who = src.display();
    // The limits and name checks of every archive we open.
    let mut checked = crate::import::archive::Archive::open(src)?;
    let md = checked.read_text(
        "modelDescription.xml",
        crate::import::archive::MAX_ENTRY_BYTES,
    )?;
    let (md, done) = patch_starts(&md, values).map_err(|e| format!("{who}: {e}"))?;
    if done.is_empty() {
        return Ok(None);
    }
    let applied: Vec<TypedValue> = values
        .iter()
        .filter(|(n, _, _)| done.contains(n))
        .cloned()
        .collect();
    let ssv = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{}",
        parameter_set(comp, &applied, "", &format!(" xmlns:ssv=\"{SSV_NS}\""))
    );
    let err = |e: &dyn std::fmt::Display| format!("{who}: {e}");
    let file = std::fs::File::open(src).map_err(|e| err(&e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| err(&e))?;
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(|e| err(&e))?;
        let name = entry.name().map_err(|e| err(&e))?.into_owned();
        match name.as_str() {
            START_VALUES_ENTRY => {
                return Err(format!(
                    "{who} already carries {START_VALUES_ENTRY} (a copy written by export-ssp?): \
                     export from the original FMU, whose start values the .ssp then sets"
                ))
            }
            "modelDescription.xml" => {
                drop(entry);
                out.start_file("modelDescription.xml", opts)
                    .map_err(|e| err(&e))?;
                out.write_all(md.as_bytes()).map_err(|e| err(&e))?;
            }
            _ => out.raw_copy_file(entry).map_err(|e| err(&e))?,
        }
    }
    out.start_file(START_VALUES_ENTRY, opts)
        .map_err(|e| err(&e))?;
    out.write_all(ssv.as_bytes()).map_err(|e| err(&e))?;
    Ok(Some(out.finish().map_err(|e| err(&e))?.into_inner()))
}

/// What goes into the archive besides the .ssd: per component its `source`, and the files (name,
/// bytes) in the order written.
struct Entries {
    source: Vec<String>,
    files: Vec<(String, Vec<u8>)>,
}

/// The FMUs of the archive. A component with start values gets a copy of its FMU that carries
/// them (see [`fmu_copy`]), for importers that apply no parameter binding (FMPy's `simulate_ssp`):
/// `resources/<model>.fmu` when it is the only component of that model, else
/// `resources/<model>_<component>.fmu`. Components without start values share the unchanged
/// `resources/<model>.fmu`.
fn archive_entries(
    spec: &SystemSpec,
    fmus: &[(String, LoadedFmu)],
    typed: &[Vec<TypedValue>],
) -> Result<Entries, String> {
    let safe = |s: &str| -> String {
        s.chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect()
    };
    let mut e = Entries {
        source: Vec::new(),
        files: Vec::new(),
    };
    // Entry name -> what it holds: the original FMU of a model (None) or component i's copy.
    let mut held: BTreeMap<String, Option<usize>> = BTreeMap::new();
    for (i, (c, (_, f))) in spec.components.iter().zip(fmus).enumerate() {
        let copy = if typed[i].is_empty() {
            None
        } else {
            fmu_copy(&c.fmu, &c.name, &typed[i])?
        };
        let shared = fmus
            .iter()
            .filter(|(_, g)| g.model_name == f.model_name)
            .count()
            > 1;
        let stem = match (&copy, shared) {
            (Some(_), true) => format!("{}_{}", f.model_name, safe(&c.name)),
            _ => f.model_name.clone(),
        };
        let key = copy.as_ref().map(|_| i);
        let mut name = format!("resources/{stem}.fmu");
        let mut n = 2;
        while held.get(&name).is_some_and(|k| *k != key || key.is_some()) {
            name = format!("resources/{stem}_{n}.fmu");
            n += 1;
        }
        if !held.contains_key(&name) {
            let bytes = match copy {
                Some(b) => b,
                None => std::fs::read(&c.fmu)
                    .map_err(|e| format!("cannot read {}: {e}", c.fmu.display()))?,
            };
            held.insert(name.clone(), key);
            e.files.push((name.clone(), bytes));
        }
        e.source.push(name);
    }
    Ok(e)
}

/// Writes `path` (.ssp): the components of `spec` wired by name, their start values as inline
/// parameter sets (a start value on a state output bound to its `<name>_0` parameter), and system
/// connectors for the open inputs listed in `system_inputs` (none for a file that libcosim reads
/// too). A component with start values gets a copy of its FMU carrying the same values in
/// `resources/start_values.ssv` and as `start` in its modelDescription.xml (GUID unchanged):
/// `resources/<model>.fmu` if it is the only component of that model, else
/// `resources/<model>_<component>.fmu`. The same input gives the same bytes.
pub fn write_ssp(spec: &SystemSpec, system_inputs: &[&str], path: &Path) -> Result<(), String> {
    let mut fmus = Vec::new();
    for c in &spec.components {
        fmus.push((c.name.clone(), LoadedFmu::load(&c.fmu)?));
    }
    for n in system_inputs {
        if !fmus.iter().any(|(_, f)| {
            f.variables
                .get(*n)
                .is_some_and(|v| v.causality == Causality::Input)
        }) {
            return Err(format!(
                "system input {n:?} names no input of any component"
            ));
        }
    }
    for (c, (_, f)) in spec.components.iter().zip(&fmus) {
        if c.model_exchange && !f.supports_me() {
            return Err(format!(
                "{} ({}) has no Model Exchange interface",
                c.name, f.model_name
            ));
        }
    }
    let (conns, open) = name_wiring(&fmus)?;
    let mut typed = Vec::new();
    for (c, (_, f)) in spec.components.iter().zip(&fmus) {
        crate::run::settable::check_starts(
            "start value",
            &c.name,
            &f.model_name,
            &f.variables,
            &c.start,
        )?;
        let mut t = Vec::new();
        for (name, value) in bindings(&c.name, f, &c.start)? {
            let kind = f.var(&name)?.kind;
            t.push(typed_value(&c.name, name, kind, value)?);
        }
        typed.push(t);
    }
    let entries = archive_entries(spec, &fmus, &typed)?;
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<ssd:SystemStructureDescription xmlns:ssc=\"{SSC_NS}\" xmlns:ssd=\"{SSD_NS}\" xmlns:ssv=\"{SSV_NS}\" version=\"1.0\" name=\"BallbotLoop\">\n"
    ));
    x.push_str("  <ssd:System name=\"BallbotLoop\">\n");
    let sys_in: Vec<&OpenInput> = open
        .iter()
        .filter(|(_, n, _)| system_inputs.contains(&n.as_str()))
        .collect();
    let mut sys_names: Vec<&str> = sys_in.iter().map(|(_, n, _)| n.as_str()).collect();
    sys_names.sort();
    sys_names.dedup();
    if !sys_names.is_empty() {
        x.push_str("    <ssd:Connectors>\n");
        for n in &sys_names {
            x.push_str(&format!(
                "      <ssd:Connector name=\"{}\" kind=\"input\"><ssc:Real/></ssd:Connector>\n",
                esc(n)
            ));
        }
        x.push_str("    </ssd:Connectors>\n");
    }
    x.push_str("    <ssd:Elements>\n");
    for (i, (c, (_, f))) in spec.components.iter().zip(&fmus).enumerate() {
        let implementation = if c.model_exchange {
            " implementation=\"ModelExchange\""
        } else {
            ""
        };
        x.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"{}\"{implementation}>\n",
            esc(&c.name),
            esc(&entries.source[i])
        ));
        x.push_str("        <ssd:Connectors>\n");
        for v in f.variables.values() {
            let kind = match v.causality {
                // Only the inputs that something drives: FMPy's simulate_ssp requires a
                // connection for every declared input connector (it fails, or silently reuses
                // the previous connector's source, on an open one).
                Causality::Input
                    if conns.iter().any(|k| k.to.0 == c.name && k.to.1 == v.name)
                        || sys_in
                            .iter()
                            .any(|(comp, n, _)| *comp == c.name && *n == v.name) =>
                {
                    "input"
                }
                Causality::Output => "output",
                _ => continue,
            };
            x.push_str(&format!(
                "          <ssd:Connector name=\"{}\" kind=\"{kind}\">{}</ssd:Connector>\n",
                esc(&v.name),
                type_elem(v.kind)
            ));
        }
        x.push_str("        </ssd:Connectors>\n");
        let binds = &typed[i];
        if !binds.is_empty() {
            x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            x.push_str(&parameter_set(&c.name, binds, "              ", ""));
            x.push_str("            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
        }
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for k in &conns {
        x.push_str(&format!(
            "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
            esc(&k.from.0),
            esc(&k.from.1),
            esc(&k.to.0),
            esc(&k.to.1)
        ));
    }
    for (comp, name, _) in &sys_in {
        x.push_str(&format!(
            "      <ssd:Connection startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
            esc(name),
            esc(comp),
            esc(name)
        ));
    }
    x.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    x.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{:?}\">\n    <ssd:Annotations>\n      \
         <ssc:Annotation type=\"{MASTER_ANNOTATION}\"><{MASTER_ELEMENT} stepSize=\"{:?}\" outputInterval=\"{:?}\"/></ssc:Annotation>\n    \
         </ssd:Annotations>\n  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n",
        spec.stop_time,
        spec.base_step,
        spec.record_every.max(1) as f64 * spec.base_step
    ));

    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| err(&e))?;
    }
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    // A fixed timestamp and mode keep the archive reproducible (same input, same bytes).
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    zip.start_file("SystemStructure.ssd", opts)
        .map_err(|e| err(&e))?;
    zip.write_all(x.as_bytes()).map_err(|e| err(&e))?;
    for (name, bytes) in &entries.files {
        zip.start_file(name.as_str(), opts).map_err(|e| err(&e))?;
        zip.write_all(bytes).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}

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

fn attr(e: &quick_xml::events::BytesStart, key: &str) -> Result<Option<String>, String> {
    for a in e.attributes() {
        let a = a.map_err(|e| format!("bad XML attribute: {e}"))?;
        if a.key.local_name().as_ref() == key.as_bytes() {
            return Ok(Some(
                a.unescape_value()
                    .map_err(|e| format!("bad XML attribute: {e}"))?
                    .into_owned(),
            ));
        }
    }
    Ok(None)
}

/// Parses the text of a SystemStructure.ssd.
pub fn parse_ssd(xml: &str) -> Result<Ssd, String> {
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
pub fn read_ssp(path: &Path) -> Result<SspSystem, String> {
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

#[cfg(test)]
mod tests {
    use super::{parse_ssd, patch_starts, read_ssp};
    use std::io::Write;

    #[test]
    fn components_outside_the_archive_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        for source in ["../../lib/evil.fmu", "/tmp/evil.fmu"] {
            let path = dir.path().join("s.ssp");
            let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
            zip.start_file(
                "SystemStructure.ssd",
                zip::write::SimpleFileOptions::default(),
            )
            .unwrap();
            write!(
                zip,
                r#"<ssd:SystemStructureDescription xmlns:ssd="x"><ssd:System name="S"><ssd:Elements><ssd:Component name="c" source="{source}"/></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#
            )
            .unwrap();
            zip.finish().unwrap();
            let e = read_ssp(&path).err().expect("refused");
            assert!(
                e.contains("outside the archive") && e.contains(source),
                "{e}"
            );
        }
    }

    #[test]
    fn parses_components_parameters_and_connections() {
        let xml = r#"<?xml version="1.0"?>
<ssd:SystemStructureDescription xmlns:ssd="x" xmlns:ssv="y" xmlns:ssc="z" version="1.0" name="S">
 <ssd:System name="S"><ssd:Elements>
  <ssd:Component name="a" source="resources/A.fmu"><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
   <ssv:ParameterSet version="1.0" name="a"><ssv:Parameters>
    <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
    <ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter>
   </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>
  <ssd:Component name="b" source="resources/B.fmu" implementation="ModelExchange"/>
 </ssd:Elements><ssd:Connections>
  <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
  <ssd:Connection startConnector="r" endElement="a" endConnector="r"/>
 </ssd:Connections></ssd:System>
 <ssd:DefaultExperiment startTime="0" stopTime="3.5"><ssd:Annotations>
  <ssc:Annotation type="other.tool"><MasterAlgorithm stepSize="9"/></ssc:Annotation>
  <ssc:Annotation type="ballbot-fmu.master"><MasterAlgorithm stepSize="0.0005" outputInterval="0.02"/></ssc:Annotation>
 </ssd:Annotations></ssd:DefaultExperiment>
</ssd:SystemStructureDescription>"#;
        let s = parse_ssd(xml).unwrap();
        assert_eq!(s.components.len(), 2);
        assert_eq!(s.components[0].2["k"], 2.5);
        assert_eq!(s.components[0].2["on"], 1.0);
        assert_eq!(s.connections.len(), 1);
        assert_eq!(s.connections[0].from, ("a".to_string(), "y".to_string()));
        assert_eq!(s.stop_time, Some(3.5));
        assert_eq!(s.model_exchange, ["b"]);
        assert_eq!((s.step_size, s.output_interval), (Some(0.0005), Some(0.02)));
        let bad = xml.replace(
            "implementation=\"ModelExchange\"",
            "implementation=\"Both\"",
        );
        assert!(parse_ssd(&bad).unwrap_err().contains("\"Both\""));
    }

    #[test]
    fn rejects_a_parameter_without_value() {
        let xml = r#"<a:SystemStructureDescription xmlns:a="x"><a:Component name="c" source="s"/><a:Parameter name="k"><a:Real/></a:Parameter></a:SystemStructureDescription>"#;
        assert!(parse_ssd(xml)
            .unwrap_err()
            .contains("parameter k without value"));
    }

    #[test]
    fn patches_only_the_named_starts_and_keeps_the_rest() {
        let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{abc}">
  <!-- kept -->
  <ModelVariables>
    <ScalarVariable name="k" valueReference="0" causality="parameter"><Real unit="N" start="4"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="parameter"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;
        let values = [
            ("k".to_string(), "Real", "2.5".to_string()),
            ("y".to_string(), "Real", "1.0".to_string()),
        ];
        let (out, done) = patch_starts(xml, &values).unwrap();
        assert_eq!(done, ["k"], "y has no start to patch");
        assert_eq!(
            out,
            xml.replace(r#"unit="N" start="4""#, r#"unit="N" start="2.5""#)
        );
        assert!(patch_starts("<a><b></a>", &values).is_err());
    }
}
