//! What third-party importers rely on, checked for every FMU of the registry from the
//! modelDescription.xml inside its zip (not from our declarations):
//! - every output and InitialUnknown read in Initialization Mode equals what it reads right after
//!   fmi2ExitInitializationMode, and reflects the start values set before (docs/FMI.md);
//! - every ModelStructure entry carries `dependencies` (a missing attribute means "depends on all
//!   knowns" and makes importers see algebraic loops), a state output depends on itself only,
//!   and the declared dependencies cover every non-zero partial derivative.

use crate::common;

use common::md::{ModelDescription, Variable};
use common::raw::{Api, Raw};
use common::{fmu_path, library, per_fmu};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::*;

fn load(f: &Fmu) -> Result<(Api, ModelDescription), String> {
    let md = ModelDescription::from_fmu(&fmu_path(f)?)?;
    Ok((Api::load(&library(f)?)?, md))
}

fn interfaces(f: &Fmu) -> Vec<bool> {
    [false, true]
        .into_iter()
        .filter(|&cs| {
            if cs {
                f.info.co_simulation
            } else {
                f.info.model_exchange
            }
        })
        .collect()
}

fn kind(cs: bool) -> &'static str {
    if cs {
        "CS"
    } else {
        "ME"
    }
}

/// Reads one variable of any type as f64 (Integer and Boolean exactly).
fn read(r: &Raw, v: &Variable) -> Result<f64, String> {
    let vr = [v.vr];
    // SAFETY: a live instance and one-element arrays.
    let (status, x) = unsafe {
        match v.ty.as_str() {
            "Real" => {
                let mut x = [0.0];
                (
                    (r.api.fmi2GetReal)(r.c, vr.as_ptr(), 1, x.as_mut_ptr()),
                    x[0],
                )
            }
            "Integer" => {
                let mut x = [0];
                (
                    (r.api.fmi2GetInteger)(r.c, vr.as_ptr(), 1, x.as_mut_ptr()),
                    x[0] as f64,
                )
            }
            "Boolean" => {
                let mut x = [0];
                (
                    (r.api.fmi2GetBoolean)(r.c, vr.as_ptr(), 1, x.as_mut_ptr()),
                    x[0] as f64,
                )
            }
            t => return Err(format!("{}: unexpected type {t}", v.name)),
        }
    };
    if status != fmi2Status::fmi2OK {
        return Err(format!(
            "reading {} gave {status:?}: {}",
            v.name,
            r.last_message()
        ));
    }
    Ok(x)
}

/// A start value for an exact Real output (a state the user initializes) that differs from its
/// default and lies inside its range: 0.0349 (2 deg) times its position among them.
fn perturbed(v: &Variable, k: usize) -> f64 {
    let x = 0.0349 * (k + 1) as f64;
    let x = v.max.map_or(x, |m| x.min(m));
    v.min.map_or(x, |m| x.max(m))
}

per_fmu!(
    initialization_mode_reads_equal_the_reads_right_after_exit,
    |f| {
        let (api, md) = load(f)?;
        for cs in interfaces(f) {
            let r = Raw::new(&api, f, cs);
            let exact: Vec<&Variable> = md
                .variables
                .iter()
                .filter(|v| {
                    v.causality == "output"
                        && v.initial.as_deref() == Some("exact")
                        && v.ty == "Real"
                })
                .collect();
            let set: Vec<(u32, f64)> = exact
                .iter()
                .enumerate()
                .map(|(k, v)| (v.vr, perturbed(v, k)))
                .collect();
            let (vrs, vals): (Vec<u32>, Vec<f64>) = set.iter().copied().unzip();
            if r.set_real(&vrs, &vals) != fmi2Status::fmi2OK {
                return Err(format!(
                    "{}: setting start values: {}",
                    kind(cs),
                    r.last_message()
                ));
            }
            // SAFETY: a live instance.
            unsafe {
                (api.fmi2SetupExperiment)(r.c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
                (api.fmi2EnterInitializationMode)(r.c);
            }
            let mut watched: Vec<usize> = md.outputs.iter().map(|u| u.index).collect();
            watched.extend(md.initial_unknowns.iter().map(|u| u.index));
            watched.sort_unstable();
            watched.dedup();
            let during = watched
                .iter()
                .map(|&i| read(&r, md.at(i)))
                .collect::<Result<Vec<f64>, String>>()?;
            for (&(vr, x), v) in set.iter().zip(&exact) {
                let i = md.variables.iter().position(|w| w.vr == vr).unwrap() + 1;
                let got = during[watched.iter().position(|&w| w == i).unwrap()];
                if got != x {
                    return Err(format!(
                        "{}: {} was set to {x} but reads {got} in Initialization Mode",
                        kind(cs),
                        v.name
                    ));
                }
            }
            // SAFETY: a live instance.
            let s = unsafe { (api.fmi2ExitInitializationMode)(r.c) };
            if s != fmi2Status::fmi2OK {
                return Err(format!("{}: exit: {}", kind(cs), r.last_message()));
            }
            let mut differ = Vec::new();
            for (&i, &before) in watched.iter().zip(&during) {
                let after = read(&r, md.at(i))?;
                if after.to_bits() != before.to_bits() {
                    differ.push(format!("{} {before} -> {after}", md.at(i).name));
                }
            }
            if !differ.is_empty() {
                return Err(format!(
                    "{}: values changed across fmi2ExitInitializationMode: {}",
                    kind(cs),
                    differ.join(", ")
                ));
            }
        }
        Ok(())
    }
);

per_fmu!(every_model_structure_entry_declares_its_dependencies, |f| {
    let md = ModelDescription::from_fmu(&fmu_path(f)?)?;
    let states = md.states();
    let lists = [
        ("Outputs", &md.outputs),
        ("Derivatives", &md.derivatives),
        ("InitialUnknowns", &md.initial_unknowns),
    ];
    for (list, unknowns) in lists {
        for u in unknowns {
            let name = &md.at(u.index).name;
            let Some(deps) = ModelDescription::dependencies(u) else {
                return Err(format!("{list}: {name} has no dependencies attribute"));
            };
            if list == "Outputs" && states.contains(&u.index) && deps != vec![u.index] {
                return Err(format!(
                    "{list}: state output {name} must depend on itself only, not {deps:?}"
                ));
            }
        }
    }
    let outputs: Vec<usize> = (1..=md.variables.len())
        .filter(|&i| md.at(i).causality == "output")
        .collect();
    let listed: Vec<usize> = md.outputs.iter().map(|u| u.index).collect();
    if outputs != listed {
        return Err(format!(
            "Outputs lists {listed:?}, the outputs are {outputs:?}"
        ));
    }
    Ok(())
});

// For FMUs with directional derivatives: at a point away from equilibrium, the partial
// derivative of each output and derivative with respect to each input and state it does not
// declare as a dependency is exactly zero.
per_fmu!(
    declared_dependencies_cover_every_nonzero_partial_derivative,
    |f| {
        if !f.info.directional_derivatives {
            return Ok(());
        }
        let (api, md) = load(f)?;
        let states = md.states();
        let inputs: Vec<usize> = (1..=md.variables.len())
            .filter(|&i| md.at(i).causality == "input" && md.at(i).ty == "Real")
            .collect();
        let r = Raw::new(&api, f, !f.info.model_exchange);
        // States and inputs at distinct non-zero values, so no partial vanishes by accident.
        for (k, &i) in states.iter().chain(&inputs).enumerate() {
            let v = md.at(i);
            let x = 0.05 + 0.013 * k as f64;
            let target = if v.causality == "input" || v.initial.as_deref() == Some("exact") {
                v.vr
            } else {
                continue;
            };
            if r.set_real(&[target], &[x]) != fmi2Status::fmi2OK {
                return Err(format!("setting {}: {}", v.name, r.last_message()));
            }
        }
        if r.init(0.0) != fmi2Status::fmi2OK {
            return Err(r.last_message());
        }
        let knowns: Vec<usize> = states.iter().chain(&inputs).copied().collect();
        for u in md.outputs.iter().chain(&md.derivatives) {
            let unknown = md.at(u.index);
            // Discrete outputs change only at events; their partials are not defined.
            if unknown.ty != "Real" || unknown.variability != "continuous" {
                continue;
            }
            let deps = ModelDescription::dependencies(u).unwrap_or_default();
            for &k in knowns.iter().filter(|k| !deps.contains(k)) {
                let (uv, kv, seed) = ([unknown.vr], [md.at(k).vr], [1.0]);
                let mut out = [f64::NAN];
                // SAFETY: a live instance and one-element arrays.
                let s = unsafe {
                    (api.fmi2GetDirectionalDerivative)(
                        r.c,
                        uv.as_ptr(),
                        1,
                        kv.as_ptr(),
                        1,
                        seed.as_ptr(),
                        out.as_mut_ptr(),
                    )
                };
                if s != fmi2Status::fmi2OK {
                    return Err(format!(
                        "d {}/d {}: {s:?} {}",
                        unknown.name,
                        md.at(k).name,
                        r.last_message()
                    ));
                }
                if out[0] != 0.0 {
                    return Err(format!(
                        "d {}/d {} = {} but {} does not declare {} as a dependency",
                        unknown.name,
                        md.at(k).name,
                        out[0],
                        unknown.name,
                        md.at(k).name
                    ));
                }
            }
        }
        Ok(())
    }
);

/// A copy of an FMU can carry other start values in `resources/start_values.ssv`; fmi2Instantiate
/// applies them (and refuses a file naming an unknown variable, saying which).
#[test]
fn start_values_shipped_in_the_resources_are_applied() {
    let f = common::named("BallbotPlant");
    let api = Api::load(&library(f).unwrap()).unwrap();
    let guid = fmu_export::tooling::fmi2::xml::guid(f.info).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let ssv = |body: &str| {
        let text = format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="start">
<ssv:Parameters>{body}</ssv:Parameters></ssv:ParameterSet>"#
        );
        std::fs::write(dir.path().join("start_values.ssv"), text).unwrap();
    };
    let uri = format!("file://{}", dir.path().display());
    ssv(r#"<ssv:Parameter name="theta_x_0"><ssv:Real value="0.0349"/></ssv:Parameter>"#);
    let sink = common::raw::LogSink2::default();
    let c = common::raw::instantiate(&api, "p", fmi2CoSimulation, &guid, Some(&uri), &sink);
    assert!(!c.is_null(), "{:?}", sink.take());
    let r = Raw {
        api: &api,
        c,
        sink: Box::new(common::raw::LogSink2::default()),
        fmu: f,
    };
    assert_eq!(r.init(0.0), fmi2Status::fmi2OK);
    assert_eq!(r.get_real(&[r.vr("theta_x")]).1[0], 0.0349);
    ssv(r#"<ssv:Parameter name="theta_q"><ssv:Real value="1"/></ssv:Parameter>"#);
    let c = common::raw::instantiate(&api, "p", fmi2CoSimulation, &guid, Some(&uri), &sink);
    assert!(c.is_null());
    let log = sink.take();
    assert!(
        log.iter()
            .any(|l| l.message.contains("start_values.ssv") && l.message.contains("theta_q")),
        "{log:?}"
    );
}
