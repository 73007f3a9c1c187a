//! The unit of every variable of an FMU, read from its modelDescription.xml (FMI 2.0: the
//! `unit` of a ScalarVariable's `<Real>`; FMI 3.0: of a `<Float64>`), for `df.attrs["units"]`.

use std::collections::BTreeMap;
use std::path::Path;

use quick_xml::events::Event;

/// The largest modelDescription.xml read for its units.
const MAX_XML_BYTES: u64 = 64 << 20;

/// Variable name -> unit, for the variables that declare one.
pub fn of_fmu(path: &Path) -> Result<BTreeMap<String, String>, String> {
    let (mut zip, _, _) = ballbot_fmu::master::read_description(path)?;
    let xml = zip.read_text("modelDescription.xml", MAX_XML_BYTES)?;
    of_xml(&xml).map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))
}

fn of_xml(xml: &str) -> Result<BTreeMap<String, String>, String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut units = BTreeMap::new();
    let mut variable: Option<String> = None;
    loop {
        let event = reader.read_event().map_err(|e| e.to_string())?;
        let (e, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) if e.name().as_ref() == b"ScalarVariable" => {
                variable = None;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let attr = |key: &[u8]| -> Option<String> {
            e.attributes()
                .flatten()
                .find(|a| a.key.as_ref() == key)
                .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
        };
        match e.name().as_ref() {
            b"ScalarVariable" if !empty => variable = attr(b"name"),
            b"Real" => {
                if let (Some(name), Some(unit)) = (&variable, attr(b"unit")) {
                    units.insert(name.clone(), unit);
                }
            }
            b"Float64" | b"Float32" => {
                if let (Some(name), Some(unit)) = (attr(b"name"), attr(b"unit")) {
                    units.insert(name, unit);
                }
            }
            _ => {}
        }
    }
    Ok(units)
}
