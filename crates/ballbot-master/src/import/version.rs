//! Which FMI version an FMU is, read from its modelDescription.xml before it is parsed.

/// The `fmiVersion` attribute of the root element of a modelDescription.xml.
pub(super) fn fmi_version(xml: &str) -> Result<Option<String>, String> {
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
