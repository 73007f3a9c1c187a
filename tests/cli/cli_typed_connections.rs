//! `ballbot ssp` with Integer and Boolean connections, as FMI and SSP allow them: two instances of
//! a small test FMU (tests/c/counter.c, Integer, Boolean and Real inputs and outputs), FMI 2.0,
//! FMI 3.0 and mixed, chained A -> B in an SSP file, through the built binary. The values that
//! reach B and the recorded columns are checked against the counter's rule; a connection between
//! variables of different types is refused, naming both.

use crate::common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::cli::*;

const TOKEN: &str = "{c0a1e7e2-counter-test}";

/// The counter's variables in an FMI 2.0 model description.
const MD2: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Counter" guid="{c0a1e7e2-counter-test}" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Counter" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="n_in" valueReference="0" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="b_in" valueReference="1" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="x_in" valueReference="2" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n_out" valueReference="3" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="b_out" valueReference="4" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <ScalarVariable name="x_out" valueReference="5" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="offset" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Integer start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="4"/><Unknown index="5"/><Unknown index="6"/></Outputs>
    <InitialUnknowns><Unknown index="4"/><Unknown index="5"/><Unknown index="6"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

/// The same in FMI 3.0.
const MD3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Counter" instantiationToken="{c0a1e7e2-counter-test}" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Counter" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <Float64 name="time" valueReference="100" causality="independent" variability="continuous"/>
    <Int32 name="n_in" valueReference="0" causality="input" variability="discrete" start="0"/>
    <Boolean name="b_in" valueReference="1" causality="input" variability="discrete" start="false"/>
    <Float64 name="x_in" valueReference="2" causality="input" variability="continuous" start="0"/>
    <Int32 name="n_out" valueReference="3" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="b_out" valueReference="4" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="x_out" valueReference="5" causality="output" variability="continuous" initial="calculated"/>
    <Int32 name="offset" valueReference="6" causality="parameter" variability="fixed" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3"/><Output valueReference="4"/><Output valueReference="5"/>
    <InitialUnknown valueReference="3"/><InitialUnknown valueReference="4"/><InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>
"#;

/// Compiles tests/c/counter.c into `work`.
fn counter_library(work: &Work) -> PathBuf {
    let so = work.path("Counter.so");
    let out = Command::new("cc")
        .args(["-shared", "-fPIC", "-O1", "-o"])
        .arg(&so)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/counter.c"))
        .output()
        .expect("a C compiler `cc` on PATH");
    assert!(
        out.status.success(),
        "cc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    so
}

/// A zip of `entries` at `path`.
fn zip_file(path: &Path, entries: &[(&str, &[u8])]) {
    let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    for (name, bytes) in entries {
        z.start_file(*name, opts).unwrap();
        z.write_all(bytes).unwrap();
    }
    z.finish().unwrap();
}

/// The counter FMU of FMI version 2 or 3.
fn counter_fmu(work: &Work, version: u8) -> Vec<u8> {
    let lib = std::fs::read(counter_library(work)).unwrap();
    let (md, platform) = match version {
        2 => (MD2, "linux64"),
        _ => (MD3, "x86_64-linux"),
    };
    assert!(md.contains(TOKEN));
    let path = work.path(&format!("Counter{version}.fmu"));
    zip_file(
        &path,
        &[
            ("modelDescription.xml", md.as_bytes()),
            (&format!("binaries/{platform}/Counter.so"), &lib),
        ],
    );
    std::fs::read(path).unwrap()
}

/// An SSP file with counters A (FMI `va`) and B (FMI `vb`, offset 3), A's outputs connected to
/// B's inputs as `connections` (from, to) says.
fn counter_ssp(
    work: &Work,
    name: &str,
    (va, vb): (u8, u8),
    connections: &[(&str, &str)],
) -> PathBuf {
    let conns: String = connections
        .iter()
        .map(|(from, to)| {
            format!(
                "<ssd:Connection startElement=\"A\" startConnector=\"{from}\" endElement=\"B\" endConnector=\"{to}\"/>\n"
            )
        })
        .collect();
    let ssd = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="Counters">
 <ssd:System name="Counters"><ssd:Elements>
  <ssd:Component name="A" source="resources/A.fmu"/>
  <ssd:Component name="B" source="resources/B.fmu"><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
   <ssv:ParameterSet version="1.0" name="B"><ssv:Parameters>
    <ssv:Parameter name="offset"><ssv:Integer value="3"/></ssv:Parameter>
   </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>
 </ssd:Elements><ssd:Connections>
{conns} </ssd:Connections></ssd:System>
 <ssd:DefaultExperiment startTime="0" stopTime="0.01"/>
</ssd:SystemStructureDescription>
"#
    );
    let (a, b) = (counter_fmu(work, va), counter_fmu(work, vb));
    let path = work.path(name);
    zip_file(
        &path,
        &[
            ("SystemStructure.ssd", ssd.as_bytes()),
            ("resources/A.fmu", &a),
            ("resources/B.fmu", &b),
        ],
    );
    path
}

const ALL: [(&str, &str); 3] = [("n_out", "n_in"), ("b_out", "b_in"), ("x_out", "x_in")];

#[test]
fn integer_and_boolean_connections_carry_their_values() {
    let work = Work::new();
    let out = work.path("out");
    for versions in [(2, 2), (3, 3), (2, 3), (3, 2)] {
        let name = format!("counters{}{}.ssp", versions.0, versions.1);
        let ssp = counter_ssp(&work, &name, versions, &ALL);
        succeeded(
            &work,
            &[
                "ssp",
                ssp.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--output-interval",
                "0.001",
            ],
            Duration::from_secs(30),
        );
        let csv = out.join(name.replace(".ssp", ".csv"));
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|s| s.trim_matches('"'))
            .collect();
        let col = |n: &str| {
            header
                .iter()
                .position(|h| *h == n)
                .unwrap_or_else(|| panic!("{versions:?}: no column {n} in {header:?}"))
        };
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(
            rows.len(),
            11,
            "{versions:?}: 10 steps of 1 ms and the start"
        );
        for (k, r) in rows.iter().enumerate() {
            let odd = if k % 2 == 1 { 1.0 } else { 0.0 };
            let at = format!("{versions:?}, step {k}");
            // A: open inputs (0, false, 0), offset 1.
            assert_eq!(r[col("A.n_out")], k as f64, "{at}");
            assert_eq!(r[col("A.b_out")], odd, "{at}");
            assert_eq!(r[col("A.x_out")], 0.5, "{at}");
            // B: A's outputs of the same step (Gauss-Seidel), offset 3 from its binding.
            assert_eq!(r[col("B.n_out")], 4.0 * k as f64, "{at}");
            assert_eq!(r[col("B.b_out")], 0.0, "{at}: A.b_out XOR (k odd)");
            assert_eq!(r[col("B.x_out")], 1.0, "{at}");
        }
    }
    assert!(work.leftovers().is_empty(), "{:?}", work.leftovers());
}

#[test]
fn a_connection_between_different_types_is_refused_naming_both() {
    let work = Work::new();
    let out = work.path("out");
    for (from, to, types) in [
        ("n_out", "x_in", "A.n_out is Integer, B.x_in is Real"),
        ("b_out", "n_in", "A.b_out is Boolean, B.n_in is Integer"),
        ("x_out", "b_in", "A.x_out is Real, B.b_in is Boolean"),
    ] {
        let ssp = counter_ssp(&work, &format!("{from}_{to}.ssp"), (2, 3), &[(from, to)]);
        work.refused(
            &["ssp", ssp.to_str().unwrap(), "--out", out.to_str().unwrap()],
            &[&format!("connection A.{from} -> B.{to}"), types],
            Duration::from_secs(30),
        );
    }
    assert!(!out.exists(), "a refused run wrote output");
}
