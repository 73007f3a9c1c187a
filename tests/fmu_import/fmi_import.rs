//! Every FMU of the registry loaded and simulated through the `fmi` crate, Co-Simulation and
//! Model Exchange, against the model simulated directly in Rust (the registry's reference).

use crate::common;

use ballbot_fmu::sim::Rk4;
use common::{fmu_path, oscillator, per_fmu};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, ModelExchange};
use fmi::traits::{FmiEventHandler, FmiInstance};
use fmu_build::registry::{Fmu, Table};
use fmu_export::{Causality, VarType};
use std::sync::Mutex;

fn err<E: std::fmt::Debug>(what: &'static str) -> impl Fn(E) -> String {
    move |e| format!("{what}: {e:?}")
}

fn import(f: &Fmu) -> Result<Fmi2Import, String> {
    fmi::import::from_path(fmu_path(f)?).map_err(|e| format!("fmi crate cannot load the FMU: {e}"))
}

/// Start values by name, each with the setter of its type.
fn set_start_values<I: Common>(f: &Fmu, i: &mut I) -> Result<(), String> {
    for (name, x) in f.test.start_values {
        let vr = f.info.vr_of(name)? as u32;
        match f.info.variables[vr as usize].ty {
            VarType::Real => i.set_real(&[vr], &[*x]).map(|_| ()),
            VarType::Integer => i.set_integer(&[vr], &[*x as i32]).map(|_| ()),
            VarType::Boolean => i.set_boolean(&[vr], &[(*x != 0.0) as i32]).map(|_| ()),
        }
        .map_err(|e| format!("start value of {name}: {e:?}"))?;
    }
    Ok(())
}

fn set_inputs<I: Common>(f: &Fmu, i: &mut I, t: f64) -> Result<(), String> {
    for (name, s) in f.test.inputs {
        let vr = f.info.vr_of(name)? as u32;
        i.set_real(&[vr], &[s.at(t)])
            .map_err(|e| format!("input {name}: {e:?}"))?;
    }
    Ok(())
}

fn outputs(f: &Fmu) -> Vec<u32> {
    (0..f.info.variables.len())
        .filter(|&i| f.info.variables[i].causality == Causality::Output)
        .map(|i| i as u32)
        .collect()
}

/// Read the outputs as f64 whatever their type.
fn read<I: Common>(f: &Fmu, i: &mut I, vrs: &[u32]) -> Result<Vec<f64>, String> {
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
        .map_err(err("get"))
}

/// Largest deviation of each compared column, relative to max(1, the column's range).
fn compare(
    f: &Fmu,
    got: &[Vec<f64>],
    reference: &Table,
    tol: f64,
    skip: &[&str],
) -> Result<(), String> {
    if got.len() != reference.rows.len() {
        return Err(format!(
            "{} rows, reference has {}",
            got.len(),
            reference.rows.len()
        ));
    }
    for (j, name) in reference.names.iter().enumerate() {
        if skip.contains(&name.as_str()) {
            continue;
        }
        let col: Vec<f64> = reference.rows.iter().map(|r| r[j]).collect();
        let range = col.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - col.iter().cloned().fold(f64::INFINITY, f64::min);
        let scale = range.max(1.0);
        let (k, dev) = got
            .iter()
            .zip(&col)
            .map(|(g, r)| (g[j] - r).abs() / scale)
            .enumerate()
            .fold((0, 0.0), |a, (k, d)| if d > a.1 { (k, d) } else { a });
        if dev.is_nan() || dev > tol {
            return Err(format!(
                "{}: output {name} deviates by {dev:.3e} (> {tol:.1e}) at t = {} (got {}, reference {})",
                f.info.name, reference.time[k], got[k][j], col[k]
            ));
        }
    }
    Ok(())
}

per_fmu!(co_simulation_through_the_fmi_crate_matches_rust, |f| {
    if !f.info.co_simulation {
        return Ok(());
    }
    let reference = (f.reference)(&f.test)?;
    let imp = import(f)?;
    let mut i = imp
        .instantiate_cs("cs", false, true)
        .map_err(err("instantiate"))?;
    let (t0, h) = (f.info.default_experiment.start, f.test.step);
    set_start_values(f, &mut i)?;
    FmiInstance::enter_initialization_mode(&mut i, None, t0, Some(f.test.stop_time))
        .map_err(err("init"))?;
    set_inputs(f, &mut i, t0)?;
    FmiInstance::exit_initialization_mode(&mut i).map_err(err("exit init"))?;
    let outs = outputs(f);
    let mut got = vec![read(f, &mut i, &outs)?];
    for k in 0..reference.rows.len() - 1 {
        let t = t0 + k as f64 * h;
        set_inputs(f, &mut i, t)?;
        i.do_step(t, h, true).map_err(err("doStep"))?;
        got.push(read(f, &mut i, &outs)?);
    }
    let last = i.last_successful_time().map_err(err("fmi2GetRealStatus"))?;
    if (last - reference.time[reference.time.len() - 1]).abs() > 1e-9 {
        return Err(format!("fmi2LastSuccessfulTime {last}"));
    }
    FmiInstance::terminate(&mut i).map_err(err("terminate"))?;
    // Same code, same steps: only rounding may differ.
    compare(f, &got, &reference, 1e-12, &[])
});

/// Classic RK4 on the FMU's continuous states over [t, t + dt] (time and states set per stage).
fn rk4<I: ModelExchange>(i: &mut I, t: f64, dt: f64, x: &mut [f64]) -> Result<(), String> {
    let eval = |tt: f64, xx: &[f64], out: &mut [f64]| -> Result<(), String> {
        i.set_time(tt).map_err(err("setTime"))?;
        i.set_continuous_states(xx)
            .map_err(err("setContinuousStates"))?;
        i.get_derivatives(out)
            .map_err(err("getDerivatives"))
            .map(|_| ())
    };
    Rk4::new(x.len()).step(eval, t, x, dt)?;
    i.set_time(t + dt).map_err(err("setTime"))?;
    i.set_continuous_states(x)
        .map_err(err("setContinuousStates"))
        .map(|_| ())
}

/// Event mode until the discrete states settle; returns the next time event.
fn settle<I: ModelExchange + FmiEventHandler>(i: &mut I) -> Result<Option<f64>, String> {
    let mut flags = fmi::EventFlags::default();
    loop {
        flags.reset();
        ModelExchange::new_discrete_states(i, &mut flags).map_err(err("newDiscreteStates"))?;
        if flags.terminate_simulation {
            return Err("the FMU asked to terminate".into());
        }
        if !flags.discrete_states_need_update {
            return Ok(flags.next_event_time);
        }
    }
}

per_fmu!(model_exchange_through_the_fmi_crate_matches_rust, |f| {
    if !f.info.model_exchange {
        return Ok(());
    }
    let reference = (f.reference)(&f.test)?;
    let imp = import(f)?;
    let mut i = imp
        .instantiate_me("me", false, true)
        .map_err(err("instantiate"))?;
    let (t0, h) = (f.info.default_experiment.start, f.test.step);
    set_start_values(f, &mut i)?;
    FmiInstance::enter_initialization_mode(&mut i, None, t0, Some(f.test.stop_time))
        .map_err(err("init"))?;
    set_inputs(f, &mut i, t0)?;
    FmiInstance::exit_initialization_mode(&mut i).map_err(err("exit init"))?;
    let mut next = settle(&mut i)?;
    ModelExchange::enter_continuous_time_mode(&mut i).map_err(err("enterContinuousTimeMode"))?;
    let nx = f
        .info
        .variables
        .iter()
        .filter(|v| v.derivative_of.is_some())
        .count();
    let mut x = vec![0.0; nx];
    ModelExchange::get_continuous_states(&mut i, &mut x).map_err(err("getContinuousStates"))?;
    let mut nominal = vec![0.0; nx];
    ModelExchange::get_nominals_of_continuous_states(&mut i, &mut nominal)
        .map_err(err("nominals"))?;
    if nominal.iter().any(|&n| n.is_nan() || n <= 0.0) {
        return Err(format!("nominals {nominal:?}"));
    }
    let mut z = vec![0.0; f.info.event_indicators];
    let outs = outputs(f);
    let mut got = vec![read(f, &mut i, &outs)?];
    let eps = 1e-12;
    // Inputs are held over each communication interval, as the reference does; the
    // interval is integrated in RK4 sub-steps that stop at time events.
    for k in 0..reference.rows.len() - 1 {
        let t_end = t0 + (k + 1) as f64 * h;
        let mut t = t0 + k as f64 * h;
        while t < t_end - eps {
            let stop = match next {
                Some(te) if te > t + eps && te < t_end - eps => te,
                _ => t_end,
            };
            let pieces = ((stop - t) / (h / 20.0)).ceil().max(1.0) as usize;
            let dt = (stop - t) / pieces as f64;
            for _ in 0..pieces {
                rk4(&mut i, t, dt, &mut x)?;
                t += dt;
                let (mut enter, mut term) = (false, false);
                ModelExchange::completed_integrator_step(&mut i, true, &mut enter, &mut term)
                    .map_err(err("completedIntegratorStep"))?;
                if term {
                    return Err("the FMU asked to terminate".into());
                }
                ModelExchange::get_event_indicators(&mut i, &mut z)
                    .map_err(err("getEventIndicators"))?;
            }
            t = stop;
            let due = next.is_some_and(|te| te <= t + eps * t.abs().max(1.0) * 1e3);
            if due || t == t_end {
                ModelExchange::enter_event_mode(&mut i).map_err(err("enterEventMode"))?;
                if t == t_end {
                    // The reference's outputs at a communication point: after the model's
                    // own events there, before the new input value.
                    if due {
                        settle(&mut i)?;
                    }
                    got.push(read(f, &mut i, &outs)?);
                    set_inputs(f, &mut i, t)?;
                }
                next = settle(&mut i)?;
                ModelExchange::enter_continuous_time_mode(&mut i)
                    .map_err(err("enterContinuousTimeMode"))?;
                ModelExchange::get_continuous_states(&mut i, &mut x)
                    .map_err(err("getContinuousStates"))?;
            }
        }
    }
    FmiInstance::terminate(&mut i).map_err(err("terminate"))?;
    compare(f, &got, &reference, f.test.me_tolerance, f.test.me_skip)
});

/// Messages the fmi crate's logger (printf-formatted in C, then `log`) delivered.
static LOGGED: Mutex<Vec<String>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        LOGGED.lock().unwrap().push(record.args().to_string());
    }
    fn flush(&self) {}
}

#[test]
fn a_percent_in_a_message_reaches_the_importer_intact() {
    log::set_logger(&Capture).expect("no other logger in this test binary");
    log::set_max_level(log::LevelFilter::Trace);
    let f = oscillator();
    let imp = import(f).unwrap();
    let mut i = imp.instantiate_cs("pct", false, false).unwrap();
    assert!(FmiInstance::set_debug_logging(&mut i, true, &["100%s sure"]).is_err());
    let logged = LOGGED.lock().unwrap().clone();
    assert!(
        logged
            .iter()
            .any(|m| m.contains("unknown log category \"100%s sure\"")),
        "the importer's printf must print the '%' as it is: {logged:?}"
    );
}

#[test]
fn directional_derivatives_match_finite_differences() {
    let f = oscillator();
    let imp = import(f).unwrap();
    let mut i = imp.instantiate_me("dd", false, false).unwrap();
    let info = f.info;
    let vr = |n: &str| info.vr_of(n).unwrap() as u32;
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    i.set_real(&[vr("u")], &[0.3]).unwrap();
    FmiInstance::exit_initialization_mode(&mut i).unwrap();
    settle(&mut i).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut i).unwrap();
    let knowns = [vr("x"), vr("v"), vr("u")];
    // The fmi crate (0.8) asserts as many unknowns as knowns, so ask in sets of three.
    for unknowns in [
        [vr("der(x)"), vr("der(v)"), vr("a")],
        [vr("theta"), vr("a"), vr("der(x)")],
    ] {
        let mut base = [0.0; 3];
        i.get_real(&unknowns, &mut base).unwrap();
        for (j, &kv) in knowns.iter().enumerate() {
            let mut seed = [0.0; 3];
            seed[j] = 1.0;
            let mut dd = [0.0; 3];
            i.get_directional_derivative(&unknowns, &knowns, &seed, &mut dd)
                .unwrap();
            let eps = 1e-6;
            let nudge = |i: &mut fmi::fmi2::instance::InstanceME, by: f64| {
                if kv == vr("u") {
                    let mut u = [0.0];
                    i.get_real(&[kv], &mut u).unwrap();
                    i.set_real(&[kv], &[u[0] + by]).unwrap();
                } else {
                    let mut xs = [0.0; 2];
                    ModelExchange::get_continuous_states(i, &mut xs).unwrap();
                    xs[j] += by;
                    ModelExchange::set_continuous_states(i, &xs).unwrap();
                }
            };
            nudge(&mut i, eps);
            let mut y = [0.0; 3];
            i.get_real(&unknowns, &mut y).unwrap();
            nudge(&mut i, -eps);
            for m in 0..3 {
                let fd = (y[m] - base[m]) / eps;
                assert!(
                    (fd - dd[m]).abs() < 1e-5,
                    "d{}/d{}: directional {} vs finite difference {fd}",
                    info.variables[unknowns[m] as usize].name,
                    info.variables[kv as usize].name,
                    dd[m]
                );
            }
        }
    }
}

#[test]
fn tunable_parameter_is_validated_when_changed_during_simulation() {
    let f = oscillator();
    let imp = import(f).unwrap();
    let mut i = imp.instantiate_cs("tune", false, false).unwrap();
    let c = f.info.vr_of("c").unwrap() as u32;
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut i).unwrap();
    i.do_step(0.0, 0.1, true).unwrap();
    i.set_real(&[c], &[1.5])
        .expect("a tunable parameter may change between steps");
    i.do_step(0.1, 0.1, true).unwrap();
    assert!(
        i.set_real(&[c], &[-1.0]).is_err(),
        "min = 0 must be enforced"
    );
    let mut back = [0.0];
    i.get_real(&[c], &mut back).unwrap();
    assert_eq!(back[0], 1.5, "a refused value must not be stored");
}
