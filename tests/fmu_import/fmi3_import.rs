//! Every FMU's FMI 3.0 archive (target/fmu/fmi3/<id>.fmu) loaded and simulated through the `fmi`
//! crate's FMI 3.0 import, Co-Simulation and Model Exchange as it declares, against the same run
//! of its FMI 2.0 archive through the crate's FMI 2.0 import: one library serves both standards,
//! so the numbers must agree to rounding (docs/FMI.md, "Validation tests").

use crate::common;
use crate::common::fmi3 as common3;

use common::{fmu_path, per_fmu};
use common3::fmu3_path;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as Common3, Fmi3Model, GetSet, ModelExchange as _};
use fmi::traits::FmiInstance;
use fmu_build::registry::Fmu;
use fmu_export::{Causality, VarType};

fn err<E: std::fmt::Debug>(what: &'static str) -> impl Fn(E) -> String {
    move |e| format!("{what}: {e:?}")
}

/// The attributes of a `<Float64>` model variable that the standard allows
/// (fmi3ModelDescription.xsd's fmi3RealBaseAttributes and fmi3RealVariableAttributes) but the
/// `fmi` crate's FMI 3.0 schema (0.8) does not know: it refuses the whole modelDescription.xml.
const UNKNOWN_TO_THE_FMI_CRATE: &[&str] = &[
    "quantity",
    "unit",
    "displayUnit",
    "relativeQuantity",
    "unbounded",
    "nominal",
];

/// `xml` without the attributes [`UNKNOWN_TO_THE_FMI_CRATE`] of its `<Float64 ...>` elements
/// (the type definitions, `<Float64Type>`, keep theirs: the crate reads those).
fn without_unknown_attributes(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(at) = rest.find("<Float64 ") {
        out.push_str(&rest[..at]);
        let end = at + rest[at..].find('>').expect("unterminated <Float64");
        let mut tag = rest[at..end].to_string();
        for a in UNKNOWN_TO_THE_FMI_CRATE {
            let key = format!(" {a}=\"");
            if let Some(i) = tag.find(&key) {
                let close = i + key.len() + tag[i + key.len()..].find('"').unwrap();
                tag.replace_range(i..=close, "");
            }
        }
        out.push_str(&tag);
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// `f`'s FMI 3.0 archive, with its modelDescription.xml read through
/// [`without_unknown_attributes`] and every other entry (the library) unchanged.
fn importable_archive(f: &Fmu) -> Result<Vec<u8>, String> {
    use std::io::{Read, Write};
    let path = fmu3_path(f)?;
    let file = std::fs::File::open(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zin = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zout = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for k in 0..zin.len() {
        let mut e = zin.by_index(k).map_err(|e| e.to_string())?;
        if e.is_dir() {
            continue;
        }
        let name = e.name().map_err(|e| e.to_string())?.into_owned();
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes)
            .map_err(|e| format!("{name}: {e}"))?;
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).map_err(|e| format!("{name}: {e}"))?;
            bytes = without_unknown_attributes(&xml).into_bytes();
        }
        zout.start_file(name.as_str(), opts)
            .map_err(|e| e.to_string())?;
        zout.write_all(&bytes).map_err(|e| e.to_string())?;
    }
    let out = zout.finish().map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// The fmi crate's FMI 3.0 import of `f` (of [`importable_archive`]).
fn import3(f: &Fmu) -> Result<Fmi3Import, String> {
    fmi::import::new(std::io::Cursor::new(importable_archive(f)?))
        .map_err(|e| format!("fmi crate cannot load the FMI 3.0 FMU: {e}"))
}

fn import2(f: &Fmu) -> Result<Fmi2Import, String> {
    fmi::import::from_path(fmu_path(f)?)
        .map_err(|e| format!("fmi crate cannot load the FMI 2.0 FMU: {e}"))
}

fn output_names(f: &Fmu) -> Vec<&'static str> {
    outputs(f)
        .iter()
        .map(|&v| f.info.variables[v as usize].name)
        .collect()
}

/// The continuous states in the order of the state vector (their derivatives' declaration order).
fn state_names(f: &Fmu) -> Vec<&'static str> {
    f.info
        .variables
        .iter()
        .filter_map(|v| v.derivative_of.map(|s| f.info.variables[s].name))
        .collect()
}

fn outputs(f: &Fmu) -> Vec<u32> {
    (0..f.info.variables.len())
        .filter(|&i| f.info.variables[i].causality == Causality::Output)
        .map(|i| i as u32)
        .collect()
}

/// The FMI 3.0 side: start values, inputs and outputs of every type, read as f64.
fn set_start3<I: GetSet>(f: &Fmu, i: &mut I) -> Result<(), String> {
    for (name, x) in f.test.start_values {
        let vr = f.info.vr_of(name)? as u32;
        match f.info.variables[vr as usize].ty {
            VarType::Real => i.set_float64(&[vr], &[*x]).map(|_| ()),
            VarType::Integer => i.set_int32(&[vr], &[*x as i32]).map(|_| ()),
            VarType::Boolean => i.set_boolean(&[vr], &[*x != 0.0]).map(|_| ()),
        }
        .map_err(|e| format!("FMI 3.0 start value of {name}: {e:?}"))?;
    }
    Ok(())
}

fn set_inputs3<I: GetSet>(f: &Fmu, i: &mut I, t: f64) -> Result<(), String> {
    for (name, s) in f.test.inputs {
        let vr = f.info.vr_of(name)? as u32;
        i.set_float64(&[vr], &[s.at(t)])
            .map_err(|e| format!("FMI 3.0 input {name}: {e:?}"))?;
    }
    Ok(())
}

fn read3<I: GetSet>(f: &Fmu, i: &mut I, vrs: &[u32]) -> Result<Vec<f64>, String> {
    vrs.iter()
        .map(|&vr| match f.info.variables[vr as usize].ty {
            VarType::Real => {
                let mut x = [0.0];
                i.get_float64(&[vr], &mut x).map(|_| x[0])
            }
            VarType::Integer => {
                let mut x = [0];
                i.get_int32(&[vr], &mut x).map(|_| x[0] as f64)
            }
            VarType::Boolean => {
                let mut x = [false];
                i.get_boolean(&[vr], &mut x).map(|_| x[0] as u8 as f64)
            }
        })
        .collect::<Result<_, _>>()
        .map_err(err("FMI 3.0 get"))
}

/// The FMI 2.0 side, the same calls.
fn set_start2<I: fmi::fmi2::instance::Common>(f: &Fmu, i: &mut I) -> Result<(), String> {
    for (name, x) in f.test.start_values {
        let vr = f.info.vr_of(name)? as u32;
        match f.info.variables[vr as usize].ty {
            VarType::Real => i.set_real(&[vr], &[*x]).map(|_| ()),
            VarType::Integer => i.set_integer(&[vr], &[*x as i32]).map(|_| ()),
            VarType::Boolean => i.set_boolean(&[vr], &[(*x != 0.0) as i32]).map(|_| ()),
        }
        .map_err(|e| format!("FMI 2.0 start value of {name}: {e:?}"))?;
    }
    Ok(())
}

fn set_inputs2<I: fmi::fmi2::instance::Common>(f: &Fmu, i: &mut I, t: f64) -> Result<(), String> {
    for (name, s) in f.test.inputs {
        let vr = f.info.vr_of(name)? as u32;
        i.set_real(&[vr], &[s.at(t)])
            .map_err(|e| format!("FMI 2.0 input {name}: {e:?}"))?;
    }
    Ok(())
}

fn read2<I: fmi::fmi2::instance::Common>(
    f: &Fmu,
    i: &mut I,
    vrs: &[u32],
) -> Result<Vec<f64>, String> {
    vrs.iter()
        .map(|&vr| match f.info.variables[vr as usize].ty {
            VarType::Real => {
                let mut x = [0.0];
                i.get_real(&[vr], &mut x).map(|_| x[0])
            }
            VarType::Integer => {
                let mut x = [0];
                i.get_integer(&[vr], &mut x).map(|_| x[0] as f64)
            }
            VarType::Boolean => {
                let mut x = [0];
                i.get_boolean(&[vr], &mut x).map(|_| x[0] as f64)
            }
        })
        .collect::<Result<_, _>>()
        .map_err(err("FMI 2.0 get"))
}

/// Rows of the two runs equal to `tol` relative to max(1, |value|), naming the first difference.
/// `names` are the columns'.
fn same(
    names: &[&str],
    what: &str,
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    tol: f64,
) -> Result<(), String> {
    if a.len() != b.len() {
        return Err(format!("{what}: {} rows vs {}", a.len(), b.len()));
    }
    for (k, (ra, rb)) in a.iter().zip(b).enumerate() {
        for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
            if !x.is_finite() || (x - y).abs() > tol * x.abs().max(1.0) {
                let name = names.get(j).copied().unwrap_or("?");
                return Err(format!(
                    "{what}: row {k}, {name}: FMI 3.0 {x} vs FMI 2.0 {y} (tolerance {tol})"
                ));
            }
        }
    }
    Ok(())
}

/// Steps of the Co-Simulation runs: the registry's test run, at most this many.
const CS_STEPS: usize = 200;

fn cs_run3(f: &Fmu) -> Result<Vec<Vec<f64>>, String> {
    let imp = import3(f)?;
    let mut i = imp
        .instantiate_cs("cs3", false, true, false, false, &[])
        .map_err(err("FMI 3.0 instantiate CS"))?;
    let (t0, h) = (f.info.default_experiment.start, f.test.step);
    set_start3(f, &mut i)?;
    Common3::enter_initialization_mode(&mut i, None, t0, Some(f.test.stop_time))
        .map_err(err("FMI 3.0 init"))?;
    set_inputs3(f, &mut i, t0)?;
    Common3::exit_initialization_mode(&mut i).map_err(err("FMI 3.0 exit init"))?;
    let outs = outputs(f);
    let mut got = vec![read3(f, &mut i, &outs)?];
    let steps = (((f.test.stop_time - t0) / h).round() as usize).min(CS_STEPS);
    let mut last = f64::NAN;
    for k in 0..steps {
        let t = t0 + k as f64 * h;
        set_inputs3(f, &mut i, t)?;
        let (mut event, mut terminate, mut early) = (true, true, true);
        i.do_step(
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .map_err(err("FMI 3.0 doStep"))?;
        if event || terminate || early {
            return Err(format!(
                "fmi3DoStep at t = {t}: eventHandlingNeeded {event}, terminateSimulation \
                 {terminate}, earlyReturn {early}"
            ));
        }
        got.push(read3(f, &mut i, &outs)?);
    }
    let end = t0 + steps as f64 * h;
    if (last - end).abs() > 1e-9 * end.abs().max(1.0) {
        return Err(format!("lastSuccessfulTime {last}, expected {end}"));
    }
    Common3::terminate(&mut i).map_err(err("FMI 3.0 terminate"))?;
    Ok(got)
}

fn cs_run2(f: &Fmu) -> Result<Vec<Vec<f64>>, String> {
    use fmi::fmi2::instance::CoSimulation as _;
    let imp = import2(f)?;
    let mut i = imp
        .instantiate_cs("cs2", false, true)
        .map_err(err("FMI 2.0 instantiate CS"))?;
    let (t0, h) = (f.info.default_experiment.start, f.test.step);
    set_start2(f, &mut i)?;
    FmiInstance::enter_initialization_mode(&mut i, None, t0, Some(f.test.stop_time))
        .map_err(err("FMI 2.0 init"))?;
    set_inputs2(f, &mut i, t0)?;
    FmiInstance::exit_initialization_mode(&mut i).map_err(err("FMI 2.0 exit init"))?;
    let outs = outputs(f);
    let mut got = vec![read2(f, &mut i, &outs)?];
    let steps = (((f.test.stop_time - t0) / h).round() as usize).min(CS_STEPS);
    for k in 0..steps {
        let t = t0 + k as f64 * h;
        set_inputs2(f, &mut i, t)?;
        i.do_step(t, h, true).map_err(err("FMI 2.0 doStep"))?;
        got.push(read2(f, &mut i, &outs)?);
    }
    FmiInstance::terminate(&mut i).map_err(err("FMI 2.0 terminate"))?;
    Ok(got)
}

per_fmu!(co_simulation_through_the_fmi3_import_equals_fmi2, |f| {
    if !f.info.co_simulation {
        return Ok(());
    }
    let a = cs_run3(f)?;
    let b = cs_run2(f)?;
    if a.len() < 2 {
        return Err(format!("only {} rows", a.len()));
    }
    // Same library, same model code, same steps: only rounding may differ.
    same(&output_names(f), "Co-Simulation", &a, &b, 1e-12)
});

/// Explicit Euler sub-steps of the Model Exchange runs, inside the first communication interval
/// (and before the first time event), where no event handling is needed.
const ME_STEPS: usize = 5;

/// What a Model Exchange run gives: the states, the derivatives and the outputs after
/// initialization, then the outputs after each Euler step.
struct MeRun {
    x0: Vec<f64>,
    dx0: Vec<f64>,
    rows: Vec<Vec<f64>>,
}

fn me_run3(f: &Fmu) -> Result<MeRun, String> {
    let imp = import3(f)?;
    let mut i = imp
        .instantiate_me("me3", false, true)
        .map_err(err("FMI 3.0 instantiate ME"))?;
    let t0 = f.info.default_experiment.start;
    set_start3(f, &mut i)?;
    Common3::enter_initialization_mode(&mut i, None, t0, Some(f.test.stop_time))
        .map_err(err("FMI 3.0 init"))?;
    set_inputs3(f, &mut i, t0)?;
    Common3::exit_initialization_mode(&mut i).map_err(err("FMI 3.0 exit init"))?;
    let mut next = None;
    for _ in 0..100 {
        let mut flags = fmi::EventFlags::default();
        Common3::update_discrete_states(&mut i, &mut flags)
            .map_err(err("fmi3UpdateDiscreteStates"))?;
        if flags.terminate_simulation {
            return Err("the FMU asked to terminate".into());
        }
        next = flags.next_event_time;
        if !flags.discrete_states_need_update {
            break;
        }
    }
    // Asked in Event Mode: Continuous-Time Mode does not allow it (FMI 3.0, section 3.2.1).
    let nx = i
        .get_number_of_continuous_states()
        .map_err(err("fmi3GetNumberOfContinuousStates"))?;
    i.enter_continuous_time_mode()
        .map_err(err("fmi3EnterContinuousTimeMode"))?;
    let declared = f
        .info
        .variables
        .iter()
        .filter(|v| v.derivative_of.is_some())
        .count();
    if nx != declared {
        return Err(format!("{nx} continuous states, {declared} declared"));
    }
    let mut x = vec![0.0; nx];
    let mut dx = vec![0.0; nx];
    i.get_continuous_states(&mut x)
        .map_err(err("fmi3GetContinuousStates"))?;
    i.get_continuous_state_derivatives(&mut dx)
        .map_err(err("fmi3GetContinuousStateDerivatives"))?;
    let mut nominal = vec![0.0; nx];
    i.get_nominals_of_continuous_states(&mut nominal)
        .map_err(err("fmi3GetNominalsOfContinuousStates"))?;
    if nominal.iter().any(|&n| n.is_nan() || n <= 0.0) {
        return Err(format!("nominals {nominal:?}"));
    }
    let (x0, dx0) = (x.clone(), dx.clone());
    let outs = outputs(f);
    let mut rows = vec![read3(f, &mut i, &outs)?];
    let span = next.map_or(f.test.step, |te| (te - t0).min(f.test.step));
    let dt = span / (ME_STEPS + 1) as f64;
    let mut t = t0;
    for _ in 0..ME_STEPS {
        for (xj, dj) in x.iter_mut().zip(&dx) {
            *xj += dt * dj;
        }
        t += dt;
        i.set_time(t).map_err(err("fmi3SetTime"))?;
        i.set_continuous_states(&x)
            .map_err(err("fmi3SetContinuousStates"))?;
        let (mut enter, mut term) = (true, true);
        i.completed_integrator_step(true, &mut enter, &mut term)
            .map_err(err("fmi3CompletedIntegratorStep"))?;
        if term {
            return Err(format!("the FMU asked to terminate at t = {t}"));
        }
        i.get_continuous_state_derivatives(&mut dx)
            .map_err(err("fmi3GetContinuousStateDerivatives"))?;
        rows.push(read3(f, &mut i, &outs)?);
    }
    Common3::terminate(&mut i).map_err(err("FMI 3.0 terminate"))?;
    Ok(MeRun { x0, dx0, rows })
}

fn me_run2(f: &Fmu) -> Result<MeRun, String> {
    use fmi::fmi2::instance::ModelExchange;
    let imp = import2(f)?;
    let mut i = imp
        .instantiate_me("me2", false, true)
        .map_err(err("FMI 2.0 instantiate ME"))?;
    let t0 = f.info.default_experiment.start;
    set_start2(f, &mut i)?;
    FmiInstance::enter_initialization_mode(&mut i, None, t0, Some(f.test.stop_time))
        .map_err(err("FMI 2.0 init"))?;
    set_inputs2(f, &mut i, t0)?;
    FmiInstance::exit_initialization_mode(&mut i).map_err(err("FMI 2.0 exit init"))?;
    let mut next = None;
    for _ in 0..100 {
        let mut flags = fmi::EventFlags::default();
        ModelExchange::new_discrete_states(&mut i, &mut flags)
            .map_err(err("fmi2NewDiscreteStates"))?;
        next = flags.next_event_time;
        if !flags.discrete_states_need_update {
            break;
        }
    }
    ModelExchange::enter_continuous_time_mode(&mut i)
        .map_err(err("fmi2EnterContinuousTimeMode"))?;
    let nx = f
        .info
        .variables
        .iter()
        .filter(|v| v.derivative_of.is_some())
        .count();
    let mut x = vec![0.0; nx];
    let mut dx = vec![0.0; nx];
    ModelExchange::get_continuous_states(&mut i, &mut x).map_err(err("fmi2GetContinuousStates"))?;
    ModelExchange::get_derivatives(&mut i, &mut dx).map_err(err("fmi2GetDerivatives"))?;
    let (x0, dx0) = (x.clone(), dx.clone());
    let outs = outputs(f);
    let mut rows = vec![read2(f, &mut i, &outs)?];
    let span = next.map_or(f.test.step, |te| (te - t0).min(f.test.step));
    let dt = span / (ME_STEPS + 1) as f64;
    let mut t = t0;
    for _ in 0..ME_STEPS {
        for (xj, dj) in x.iter_mut().zip(&dx) {
            *xj += dt * dj;
        }
        t += dt;
        ModelExchange::set_time(&mut i, t).map_err(err("fmi2SetTime"))?;
        ModelExchange::set_continuous_states(&mut i, &x).map_err(err("fmi2SetContinuousStates"))?;
        let (mut enter, mut term) = (true, true);
        ModelExchange::completed_integrator_step(&mut i, true, &mut enter, &mut term)
            .map_err(err("fmi2CompletedIntegratorStep"))?;
        ModelExchange::get_derivatives(&mut i, &mut dx).map_err(err("fmi2GetDerivatives"))?;
        rows.push(read2(f, &mut i, &outs)?);
    }
    FmiInstance::terminate(&mut i).map_err(err("FMI 2.0 terminate"))?;
    Ok(MeRun { x0, dx0, rows })
}

per_fmu!(model_exchange_through_the_fmi3_import_equals_fmi2, |f| {
    if !f.info.model_exchange {
        return Ok(());
    }
    let a = me_run3(f)?;
    let b = me_run2(f)?;
    // The sampled controllers have no continuous states: then only their outputs compare.
    if a.x0.len() != state_names(f).len() || a.rows.len() != ME_STEPS + 1 {
        return Err(format!("{} states, {} rows", a.x0.len(), a.rows.len()));
    }
    same(&state_names(f), "initial states", &[a.x0], &[b.x0], 1e-12)?;
    same(
        &state_names(f),
        "initial derivatives",
        &[a.dx0],
        &[b.dx0],
        1e-12,
    )?;
    same(&output_names(f), "Euler steps", &a.rows, &b.rows, 1e-12)
});

per_fmu!(
    the_fmi_crate_refuses_the_unmodified_model_description,
    |f| {
        // The reason for `importable_archive`: once the fmi crate reads every attribute of the
        // standard, this fails, and the archive can be imported as it is.
        let e = match fmi::import::from_path::<Fmi3Import>(fmu3_path(f)?) {
            Ok(_) => {
                return Err(
                    "the fmi crate now reads the FMI 3.0 archive as it is: import it directly"
                        .into(),
                )
            }
            Err(e) => e.to_string(),
        };
        if !UNKNOWN_TO_THE_FMI_CRATE
            .iter()
            .any(|a| e.contains(&format!("\"{a}\"")))
        {
            return Err(format!("refused for another reason: {e}"));
        }
        Ok(())
    }
);

#[test]
fn only_the_unknown_attributes_of_float64_variables_are_dropped() {
    let xml = r#"<Float64Type name="A" unit="m"/><Float64 name="x" valueReference="1" unit="m" displayUnit="mm" start="1" nominal="2"/><Int32 name="n" valueReference="2"/>"#;
    assert_eq!(
        without_unknown_attributes(xml),
        r#"<Float64Type name="A" unit="m"/><Float64 name="x" valueReference="1" start="1"/><Int32 name="n" valueReference="2"/>"#
    );
}
