//! Start values shipped inside an FMU: `resources/start_values.ssv`, an SSP parameter-values
//! file (SystemStructureParameterValues, `ssv:Parameter` with `ssv:Real`, `ssv:Integer` or
//! `ssv:Boolean`). fmi2Instantiate applies them as the start values of that instance, so a copy
//! of an FMU can carry other defaults (an initial state, a parameter set) to importers that set
//! nothing themselves, such as FMPy's `simulate_ssp` (docs/FMI.md, "Start values in the resources").

use super::access::{check_settable, check_value};
use super::state::State;
use super::version::Version;
use crate::model::{ModelInfo, VarType};
use quick_xml::events::Event;
use std::io::Read;
use std::path::Path;

/// The file name inside the resources folder.
pub const FILE: &str = "start_values.ssv";

/// The largest file read (a start-value file of a few hundred parameters is a few kB).
const MAX_BYTES: u64 = 1 << 20;

/// The (value reference, value) pairs of `<resources>/start_values.ssv`, checked against the
/// declaration: every name known, settable before initialization, of the right type, finite and
/// within min/max. No file: no pairs. Any problem: a message naming the file and the parameter.
/// Only a regular file (or a link to one) is read, and at most 1 MiB of it: a FIFO would
/// block instantiation and a device such as /dev/zero never ends.
pub fn load(
    info: &ModelInfo,
    resources: &Path,
    version: &Version,
) -> Result<Vec<(usize, f64)>, String> {
    let path = resources.join(FILE);
    let who = path.display();
    let file = match open(&path) {
        Ok(f) => f,
        // No file, or the resources "folder" is none: nothing to apply.
        Err(e)
            if matches!(
                e.kind(),
                std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
            ) =>
        {
            return Ok(Vec::new())
        }
        Err(e) => return Err(format!("{who}: {e}")),
    };
    // The opened file is judged, not the path: it cannot change in between.
    let kind = file
        .metadata()
        .map_err(|e| format!("{who}: {e}"))?
        .file_type();
    if !kind.is_file() {
        return Err(format!(
            "{who}: not a regular file (a {}); start values must be in a regular file",
            kind_name(&kind)
        ));
    }
    let mut bytes = Vec::new();
    file.take(MAX_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{who}: {e}"))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(format!("{who}: larger than {MAX_BYTES} bytes"));
    }
    let text = String::from_utf8(bytes).map_err(|_| format!("{who}: not UTF-8 text"))?;
    parse(info, &text, version).map_err(|e| format!("{who}: {e}"))
}

/// Open for reading without blocking: opening a FIFO nobody writes to would wait for a writer.
#[cfg(unix)]
fn open(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
}

#[cfg(not(unix))]
fn open(path: &Path) -> std::io::Result<std::fs::File> {
    std::fs::File::open(path)
}

/// What a file that is not a regular one is, for the message.
fn kind_name(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "FIFO";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "device";
        }
        if kind.is_socket() {
            return "socket";
        }
    }
    if kind.is_dir() {
        "directory"
    } else {
        "special file"
    }
}

/// Parse and check the text of a start-value file (see [`load`]).
pub fn parse(info: &ModelInfo, text: &str, version: &Version) -> Result<Vec<(usize, f64)>, String> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut out = Vec::new();
    let mut name: Option<String> = None;
    loop {
        let ev = reader
            .read_event()
            .map_err(|e| format!("not well-formed XML: {e}"))?;
        let e = match &ev {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => e,
            _ => continue,
        };
        let local = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
        let attr = |key: &str| -> Option<String> {
            e.attributes()
                .filter_map(|a| a.ok())
                .find(|a| a.key.local_name().as_ref() == key.as_bytes())
                .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
        };
        match local.as_str() {
            "Parameter" => name = attr("name"),
            "Real" | "Integer" | "Boolean" => {
                let Some(n) = name.take() else {
                    return Err(format!("<{local}> outside an <ssv:Parameter name=\"...\">"));
                };
                let raw = attr("value").ok_or_else(|| format!("parameter {n}: no value"))?;
                out.push(checked(info, &n, &local, &raw, version)?);
            }
            _ => {}
        }
    }
    Ok(out)
}

fn checked(
    info: &ModelInfo,
    name: &str,
    ty: &str,
    raw: &str,
    version: &Version,
) -> Result<(usize, f64), String> {
    let Some(vr) = info.variables.iter().position(|v| v.name == name) else {
        return Err(format!(
            "parameter {name}: {} has no such variable",
            info.name
        ));
    };
    let v = &info.variables[vr];
    let (want, x) = match ty {
        "Boolean" => (
            VarType::Boolean,
            match raw.trim() {
                "true" | "1" => 1.0,
                "false" | "0" => 0.0,
                _ => return Err(format!("parameter {name}: \"{raw}\" is not a Boolean")),
            },
        ),
        "Integer" => (
            VarType::Integer,
            raw.trim()
                .parse::<i32>()
                .map(f64::from)
                .map_err(|_| format!("parameter {name}: \"{raw}\" is not an Integer"))?,
        ),
        _ => (
            VarType::Real,
            raw.trim()
                .parse::<f64>()
                .map_err(|_| format!("parameter {name}: \"{raw}\" is not a number"))?,
        ),
    };
    if v.ty != want {
        return Err(format!(
            "parameter {name}: given as {ty}, declared otherwise"
        ));
    }
    // Before initialization being a continuous state changes nothing.
    check_settable(v, false, State::Instantiated, version)
        .map_err(|why| format!("parameter {name}: cannot be given a start value: {why}"))?;
    check_value(v, x, version).map_err(|why| format!("parameter {name}: {x} {why}"))?;
    Ok((vr, x))
}

#[cfg(test)]
mod tests {
    use crate::fmi2::FMI2;
    use crate::model::example::INFO;

    fn parse(info: &crate::ModelInfo, text: &str) -> Result<Vec<(usize, f64)>, String> {
        super::parse(info, text, &FMI2)
    }

    const HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="start">
<ssv:Parameters>"#;
    const TAIL: &str = "</ssv:Parameters></ssv:ParameterSet>";

    fn file(body: &str) -> String {
        format!("{HEAD}{body}{TAIL}")
    }

    #[test]
    fn reads_reals_integers_and_booleans() {
        let got = parse(
            &INFO,
            &file(
                r#"<ssv:Parameter name="x"><ssv:Real value="0.25"/></ssv:Parameter>
                   <ssv:Parameter name="substeps"><ssv:Integer value="20"/></ssv:Parameter>
                   <ssv:Parameter name="damped"><ssv:Boolean value="false"/></ssv:Parameter>"#,
            ),
        )
        .unwrap();
        assert_eq!(got, vec![(8, 0.25), (4, 20.0), (3, 0.0)]);
    }

    #[test]
    fn refuses_unknown_calculated_mistyped_and_out_of_range_names() {
        let one = |name: &str, elem: &str| {
            parse(
                &INFO,
                &file(&format!(
                    r#"<ssv:Parameter name="{name}">{elem}</ssv:Parameter>"#
                )),
            )
            .unwrap_err()
        };
        assert!(one("nope", r#"<ssv:Real value="1"/>"#).contains("no such variable"));
        assert!(one("a", r#"<ssv:Real value="1"/>"#).contains("cannot be given a start value"));
        assert!(one("substeps", r#"<ssv:Real value="1"/>"#).contains("declared otherwise"));
        assert!(one("m", r#"<ssv:Real value="nan"/>"#).contains("not finite"));
        assert!(one("substeps", r#"<ssv:Integer value="0"/>"#).contains("outside"));
        assert!(parse(&INFO, "<ssv:Parameter").is_err());
    }
}
