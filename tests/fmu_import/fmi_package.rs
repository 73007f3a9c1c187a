//! Every FMU of the registry as packaged by fmu-build: checked-in XML, archive layout, exported
//! symbols, value references, GUID, and the XML read back by the `fmi-schema` crate.

use crate::common;

use common::raw::{instantiate, Api, LogSink2};
use common::{fmu_path, library, per_fmu};
use fmu_export::tooling::fmi2::fsm::ALL_FUNCS;
use fmu_export::tooling::fmi2::xml;
use fmu_export::tooling::fmi3::fsm::ALL_FMI3_FUNCS;
use fmu_export::Causality;
use std::collections::BTreeSet;
use std::io::Read;
use std::str::FromStr;

per_fmu!(checked_in_model_descriptions_are_current, |f| {
    fmu_build::sync_checked_in_xml(f, true)
});

per_fmu!(declarations_pass_the_layer_checks, |f| {
    Ok(fmu_export::tooling::check_declaration(f.info)?)
});

per_fmu!(names_and_value_references_are_unique, |f| {
    let md = fmi_schema::fmi2::Fmi2ModelDescription::from_str(&xml::model_description(f.info)?)
        .map_err(|e| format!("fmi-schema cannot parse the XML: {e}"))?;
    let vrs: BTreeSet<u32> = md
        .model_variables
        .variables
        .iter()
        .map(|v| v.value_reference)
        .collect();
    let names: BTreeSet<&str> = md
        .model_variables
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    let n = md.model_variables.variables.len();
    if vrs.len() != n || names.len() != n {
        return Err(format!(
            "{n} variables, {} distinct value references, {} distinct names",
            vrs.len(),
            names.len()
        ));
    }
    Ok(())
});

per_fmu!(xml_reads_back_with_fmi_schema, |f| {
    let text = xml::model_description(f.info)?;
    let md = fmi_schema::fmi2::Fmi2ModelDescription::from_str(&text)
        .map_err(|e| format!("fmi-schema: {e}"))?;
    let info = f.info;
    let check = |ok: bool, what: &str| {
        if ok {
            Ok(())
        } else {
            Err(format!("read back: {what} differs"))
        }
    };
    check(md.fmi_version == "2.0", "fmiVersion")?;
    check(md.model_name == info.name, "modelName")?;
    check(md.guid == xml::guid(info)?, "guid")?;
    check(
        md.model_exchange.is_some() == info.model_exchange,
        "ModelExchange",
    )?;
    check(
        md.co_simulation.is_some() == info.co_simulation,
        "CoSimulation",
    )?;
    check(
        md.num_event_indicators() == info.event_indicators,
        "numberOfEventIndicators",
    )?;
    check(
        md.num_variables() == info.variables.len(),
        "number of variables",
    )?;
    let states = info
        .variables
        .iter()
        .filter(|v| v.derivative_of.is_some())
        .count();
    check(md.num_states() == states, "number of derivatives")?;
    let outputs = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .count();
    check(
        md.model_structure.outputs.unknowns.len() == outputs,
        "number of outputs",
    )?;
    for (i, sv) in md.model_variables.variables.iter().enumerate() {
        check(
            sv.name == info.variables[i].name && sv.value_reference as usize == i,
            "variable order",
        )?;
    }
    if let Some(u) = md
        .unit_definitions
        .as_ref()
        .and_then(|u| u.units.iter().find(|u| u.name == "rad"))
    {
        let deg = u
            .display_unit
            .iter()
            .find(|d| d.name == "deg")
            .ok_or("rad has no deg display unit")?;
        check(deg.factor == Some(57.29577951308232), "deg factor")?;
    }
    Ok(())
});

per_fmu!(archives_hold_xml_library_and_documentation, |f| {
    let path = fmu_path(f)?;
    let file = std::fs::File::open(&path).map_err(|e| e.to_string())?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
    let id = f.info.name;
    for name in [
        "modelDescription.xml",
        &format!("binaries/linux64/{id}.so"),
        "documentation/index.html",
    ] {
        zip.by_name(name)
            .map_err(|_| format!("{} lacks {name}", path.display()))?;
    }
    let mut text = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut text)
        .map_err(|e| e.to_string())?;
    if text != xml::model_description(f.info)? {
        return Err("the packaged modelDescription.xml is not the generated one".into());
    }
    let mut html = String::new();
    zip.by_name("documentation/index.html")
        .unwrap()
        .read_to_string(&mut html)
        .map_err(|e| e.to_string())?;
    for v in f.info.variables {
        if !html.contains(&format!("<code>{}</code>", v.name)) {
            return Err(format!("documentation/index.html does not list {}", v.name));
        }
    }
    Ok(())
});

// One library serves the FMI 2.0 and the FMI 3.0 archive: the 44 fmi2* and the 75 fmi3* functions.
per_fmu!(exactly_the_fmi2_and_fmi3_symbols_are_exported, |f| {
    let expected: BTreeSet<String> = ALL_FUNCS
        .iter()
        .map(|f| f.name().to_string())
        .chain(ALL_FMI3_FUNCS.iter().map(|f| f.name().to_string()))
        .collect();
    assert_eq!(expected.len(), 44 + 75);
    let lib = library(f)?;
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only", "--format=posix"])
        .arg(&lib)
        .output()
        .map_err(|e| format!("cannot run nm: {e}"))?;
    if !out.status.success() {
        return Err(format!("nm failed on {}", lib.display()));
    }
    let found: BTreeSet<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect();
    let missing: Vec<_> = expected.difference(&found).collect();
    let extra: Vec<_> = found.difference(&expected).collect();
    if !missing.is_empty() || !extra.is_empty() {
        return Err(format!(
            "{}: missing {missing:?}, extra exported symbols {extra:?}",
            lib.display()
        ));
    }
    Ok(())
});

per_fmu!(binary_accepts_exactly_the_guid_of_its_xml, |f| {
    let api = Api::load(&library(f)?)?;
    let md = fmi_schema::fmi2::Fmi2ModelDescription::from_str(&xml::model_description(f.info)?)
        .map_err(|e| e.to_string())?;
    let ty = if f.info.co_simulation { 1 } else { 0 };
    let sink = LogSink2::default();
    let c = instantiate(&api, "guid", ty, &md.guid, None, &sink);
    if c.is_null() {
        return Err(format!(
            "the XML's GUID {} was refused: {:?}",
            md.guid,
            sink.take()
        ));
    }
    // SAFETY: c is a live instance of this library.
    unsafe { (api.fmi2FreeInstance)(c) };
    let mut wrong = md.guid.clone().into_bytes();
    wrong[1] = if wrong[1] == b'0' { b'1' } else { b'0' };
    let wrong = String::from_utf8(wrong).unwrap();
    let c = instantiate(&api, "guid", ty, &wrong, None, &sink);
    if !c.is_null() {
        // SAFETY: as above.
        unsafe { (api.fmi2FreeInstance)(c) };
        return Err(format!("the wrong GUID {wrong} was accepted"));
    }
    let log = sink.take();
    if !log
        .iter()
        .any(|l| l.message.contains("does not match") && l.message.contains(&wrong))
    {
        return Err(format!(
            "the wrong GUID was refused without a log line naming it: {log:?}"
        ));
    }
    Ok(())
});
