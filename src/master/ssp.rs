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
//! - Every connection names its start and end element. Loop inputs that no FMU drives
//!   (references) stay at their start values unless asked for as system connectors
//!   ([`write_ssp`]'s `system_inputs`): a connection from a system connector has no
//!   `startElement`, which SSP 1.0 allows and FMPy, OMSimulator and fmucontainer read, but
//!   libcosim refuses the whole file.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;

use super::fmu::{Kind, LoadedFmu};
use super::system::{ComponentSpec, Connection, SystemSpec};
use fmi::schema::fmi2::Causality;

const SSD_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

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

/// Writes `path` (.ssp): the components of `spec` wired by name, their start values as inline
/// parameter sets (see [`bindings`]), and system connectors for the open inputs listed in
/// `system_inputs` (none for a file that libcosim reads too).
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
    let (conns, open) = name_wiring(&fmus)?;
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
    for (c, (_, f)) in spec.components.iter().zip(&fmus) {
        x.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}.fmu\">\n",
            esc(&c.name),
            esc(&f.model_name)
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
        let binds = bindings(&c.name, f, &c.start)?;
        if !binds.is_empty() {
            x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            x.push_str(&format!("              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n", esc(&c.name)));
            for (name, value) in &binds {
                let v = f.var(name)?;
                let elem = match v.kind {
                    Kind::Integer if value.fract() != 0.0 || value.abs() > i32::MAX as f64 => {
                        return Err(format!(
                            "{}: start value {name} = {value} is not a value of this Integer variable",
                            c.name
                        ))
                    }
                    Kind::Integer => format!("<ssv:Integer value=\"{}\"/>", *value as i64),
                    Kind::Boolean => format!("<ssv:Boolean value=\"{}\"/>", *value != 0.0),
                    _ => format!("<ssv:Real value=\"{value:?}\"/>"),
                };
                x.push_str(&format!(
                    "                  <ssv:Parameter name=\"{}\">{elem}</ssv:Parameter>\n",
                    esc(name)
                ));
            }
            x.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n");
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
        "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{:?}\"/>\n</ssd:SystemStructureDescription>\n",
        spec.stop_time
    ));

    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| err(&e))?;
    }
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("SystemStructure.ssd", opts)
        .map_err(|e| err(&e))?;
    zip.write_all(x.as_bytes()).map_err(|e| err(&e))?;
    let mut written = Vec::new();
    for (c, (_, f)) in spec.components.iter().zip(&fmus) {
        if written.contains(&f.model_name) {
            continue;
        }
        let bytes =
            std::fs::read(&c.fmu).map_err(|e| format!("cannot read {}: {e}", c.fmu.display()))?;
        zip.start_file(format!("resources/{}.fmu", f.model_name), opts)
            .map_err(|e| err(&e))?;
        zip.write_all(&bytes).map_err(|e| err(&e))?;
        written.push(f.model_name.clone());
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
    loop {
        let ev = r
            .read_event()
            .map_err(|e| format!("SystemStructure.ssd: {e}"))?;
        let (e, _empty) = match &ev {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::Eof => break,
            _ => continue,
        };
        let local = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
        match local.as_str() {
            "Component" => {
                let name = attr(&e, "name")?.ok_or("ssd:Component without name")?;
                let source = attr(&e, "source")?
                    .ok_or_else(|| format!("ssd:Component {name} without source"))?;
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
    _dir: tempfile::TempDir,
}

/// Reads an `.ssp` into a system spec for our master (base step and recording left at defaults).
pub fn read_ssp(path: &Path, base_step: f64) -> Result<SspSystem, String> {
    // Size limits, unique names, paths inside the archive; removed on SIGINT/SIGTERM.
    let mut zip = super::archive::Archive::open(path)?;
    let dir = zip.extract("ballbot-ssp")?;
    let xml = zip.read_text("SystemStructure.ssd", super::archive::MAX_ENTRY_BYTES)?;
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
            Ok(ComponentSpec {
                name: name.clone(),
                fmu,
                model_exchange: false,
                start: start.clone(),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let spec = SystemSpec {
        components,
        connections: Some(ssd.connections),
        signals: BTreeMap::new(),
        base_step,
        stop_time: ssd.stop_time.unwrap_or(10.0),
        record_every: 8,
        me_substeps: 1,
        ordering: Default::default(),
    };
    Ok(SspSystem { spec, _dir: dir })
}

#[cfg(test)]
mod tests {
    use super::{parse_ssd, read_ssp};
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
            let e = read_ssp(&path, 1e-3).err().expect("refused");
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
  <ssd:Component name="b" source="resources/B.fmu"/>
 </ssd:Elements><ssd:Connections>
  <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
  <ssd:Connection startConnector="r" endElement="a" endConnector="r"/>
 </ssd:Connections></ssd:System>
 <ssd:DefaultExperiment startTime="0" stopTime="3.5"/>
</ssd:SystemStructureDescription>"#;
        let s = parse_ssd(xml).unwrap();
        assert_eq!(s.components.len(), 2);
        assert_eq!(s.components[0].2["k"], 2.5);
        assert_eq!(s.components[0].2["on"], 1.0);
        assert_eq!(s.connections.len(), 1);
        assert_eq!(s.connections[0].from, ("a".to_string(), "y".to_string()));
        assert_eq!(s.stop_time, Some(3.5));
    }

    #[test]
    fn rejects_a_parameter_without_value() {
        let xml = r#"<a:SystemStructureDescription xmlns:a="x"><a:Component name="c" source="s"/><a:Parameter name="k"><a:Real/></a:Parameter></a:SystemStructureDescription>"#;
        assert!(parse_ssd(xml)
            .unwrap_err()
            .contains("parameter k without value"));
    }
}
