//! Writing an `.ssp` of a system (see the module documentation of [`super`]).

use crate::MasterError;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use quick_xml::events::Event;
use quick_xml::Reader;

use super::{attr, MASTER_ANNOTATION, MASTER_ELEMENT, SSC_NS, SSD_NS, SSV_NS};
use crate::import::{Kind, LoadedFmu};
use crate::run::{Connection, SystemSpec};
use fmi::schema::fmi2::Causality;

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
pub(super) fn patch_starts(
    xml: &str,
    values: &[TypedValue],
) -> Result<(String, Vec<String>), String> {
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
pub fn write_ssp(
    spec: &SystemSpec,
    system_inputs: &[&str],
    path: &Path,
) -> Result<(), MasterError> {
    write_ssp_text(spec, system_inputs, path).map_err(MasterError::Output)
}

/// [`write_ssp`] with its message as text.
fn write_ssp_text(spec: &SystemSpec, system_inputs: &[&str], path: &Path) -> Result<(), String> {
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
