//! The one patch an FMI 3.0 modelDescription.xml needs before the `fmi` crate parses it.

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
pub(super) fn for_fmi3_schema(xml: &str) -> Result<String, String> {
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
}
