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
//!
//! `write.rs` writes an `.ssp` of a system; `read.rs` reads one back into a system for our master.

mod read;
mod write;

pub use read::{parse_ssd, read_ssp, Recorded, Ssd, SspSystem};
pub use write::write_ssp;

pub(super) const SSD_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub(super) const SSC_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub(super) const SSV_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The annotation of the DefaultExperiment that records the master's settings: SSP 1.0 keeps step
/// sizes out of DefaultExperiment (they belong to a master algorithm) and leaves them to
/// annotations (SSP 1.0, section 5.1 "Default Experiment"). `ballbot ssp` reads it back; other
/// tools ignore it.
pub(super) const MASTER_ANNOTATION: &str = "ballbot-fmu.master";
/// Its one element: `stepSize` (the base step, s) and `outputInterval` (s between recorded rows).
pub(super) const MASTER_ELEMENT: &str = "MasterAlgorithm";

/// The value of attribute `key` (by local name) of element `e`, unescaped.
pub(super) fn attr(e: &quick_xml::events::BytesStart, key: &str) -> Result<Option<String>, String> {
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

#[cfg(test)]
mod tests {
    use super::read::{parse_ssd, read_ssp};
    use super::write::patch_starts;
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
            assert!(matches!(e, crate::MasterError::Input(_)), "{e:?}");
            let e = e.to_string();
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
        assert!(parse_ssd(&bad)
            .unwrap_err()
            .to_string()
            .contains("\"Both\""));
    }

    #[test]
    fn rejects_a_parameter_without_value() {
        let xml = r#"<a:SystemStructureDescription xmlns:a="x"><a:Component name="c" source="s"/><a:Parameter name="k"><a:Real/></a:Parameter></a:SystemStructureDescription>"#;
        assert!(parse_ssd(xml)
            .unwrap_err()
            .to_string()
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
