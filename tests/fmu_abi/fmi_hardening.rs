//! Hardening of the C entry points against what a fuzzer found (docs/FMI.md, "Limits"): every
//! call does bounded work, times are finite and within stopTime, restored states pass the same
//! checks as set values, no NaN comes back with fmi2OK, outputs with direct feedthrough follow
//! their inputs, and impossible array lengths are refused before anything is read.

use crate::common;

use common::raw::{instantiate, Api, LogSink2, Raw};
use common::{library, per_fmu};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::VarType;
use std::ptr::null_mut;
use std::sync::mpsc;
use std::time::Duration;

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERR: fmi2Status = fmi2Status::fmi2Error;

/// The library of `f`, loaded once and kept for the life of the test process (so a call that
/// would hang can run on a thread the test gives up on).
fn api(f: &Fmu) -> Result<&'static Api, String> {
    Ok(Box::leak(Box::new(Api::load(&library(f)?)?)))
}

use common::named as fmu;

/// Moves an instance to the thread of [`bounded`] and back.
struct Moved<T>(T);

// SAFETY: an FMU instance may be called from any thread as long as one thread calls it at a time
// (FMI 2.0 section 2.1.4); `bounded` hands it over and waits, so calls never overlap (a hung call
// keeps it on its thread for good).
unsafe impl<T> Send for Moved<T> {}

/// Runs `body` on `r` on its own thread and fails if it does not return within 10 s.
fn bounded<R: 'static, T: 'static>(
    what: &str,
    r: R,
    body: impl FnOnce(&R) -> T + Send + 'static,
) -> Result<(T, R), String> {
    let (tx, rx) = mpsc::channel();
    let moved = Moved(r);
    std::thread::spawn(move || {
        let moved = moved;
        let t = body(&moved.0);
        let _ = tx.send(Moved((t, moved.0)));
    });
    rx.recv_timeout(Duration::from_secs(10))
        .map(|m| m.0)
        .map_err(|_| format!("{what}: no answer within 10 s (unbounded work)"))
}

/// `status` is fmi2Error and the last message contains every word.
fn refused(what: &str, r: &Raw, status: fmi2Status, words: &[&str]) -> Result<(), String> {
    let msg = r.last_message();
    if status != ERR {
        return Err(format!(
            "{what}: got {status:?} ({msg}), expected fmi2Error"
        ));
    }
    if !words.iter().all(|w| msg.contains(w)) {
        return Err(format!("{what}: message {msg:?} should mention {words:?}"));
    }
    Ok(())
}

fn event_info() -> fmi2EventInfo {
    fmi2EventInfo {
        newDiscreteStatesNeeded: fmi2False,
        terminateSimulation: fmi2False,
        nominalsOfContinuousStatesChanged: fmi2False,
        valuesOfContinuousStatesChanged: fmi2False,
        nextEventTimeDefined: fmi2False,
        nextEventTime: 0.0,
    }
}

fn setup(r: &Raw, t0: f64, stop: Option<f64>) -> fmi2Status {
    // SAFETY: a live instance.
    unsafe {
        (r.api.fmi2SetupExperiment)(
            r.c,
            fmi2False,
            0.0,
            t0,
            stop.is_some() as fmi2Boolean,
            stop.unwrap_or(0.0),
        )
    }
}

fn init_with_stop(r: &Raw, stop: Option<f64>) -> Result<(), String> {
    // SAFETY: a live instance.
    let ok = setup(r, 0.0, stop) == OK
        && unsafe { (r.api.fmi2EnterInitializationMode)(r.c) } == OK
        && unsafe { (r.api.fmi2ExitInitializationMode)(r.c) } == OK;
    ok.then_some(()).ok_or_else(|| r.last_message())
}

per_fmu!(non_finite_times_are_refused_everywhere, |f| {
    let api = api(f)?;
    for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        let r = Raw::new(api, f, f.info.co_simulation);
        refused("startTime", &r, setup(&r, bad, None), &["startTime"])?;
        let r = Raw::new(api, f, f.info.co_simulation);
        refused("stopTime", &r, setup(&r, 0.0, Some(bad)), &["stopTime"])?;
        if f.info.co_simulation {
            let r = Raw::new(api, fmu(f.info.name), true);
            init_with_stop(&r, None)?;
            let (s, r) = bounded("doStep(inf)", r, move |r| r.do_step(bad, 1e-3))?;
            refused(&format!("doStep(t = {bad})"), &r, s, &["not finite"])?;
        }
        if f.info.model_exchange {
            let r = Raw::new(api, f, false);
            init_with_stop(&r, None)?;
            // SAFETY: a live instance.
            let s = unsafe { (api.fmi2SetTime)(r.c, bad) };
            refused("setTime", &r, s, &["not finite"])?;
        }
    }
    Ok(())
});

per_fmu!(steps_past_a_defined_stop_time_are_refused, |f| {
    let api = api(f)?;
    if f.info.co_simulation {
        let r = Raw::new(api, f, true);
        init_with_stop(&r, Some(0.01))?;
        for k in 0..10 {
            if r.do_step(k as f64 * 1e-3, 1e-3) != OK {
                return Err(format!("step {k} before stopTime: {}", r.last_message()));
            }
        }
        refused("11th step", &r, r.do_step(0.01, 1e-3), &["stopTime 0.01"])?;
    }
    if f.info.model_exchange {
        // Model Exchange may be evaluated past stopTime (integrators overshoot and
        // interpolate back): accepted.
        let r = Raw::new(api, f, false);
        init_with_stop(&r, Some(0.01))?;
        // SAFETY: a live instance.
        let s = unsafe { (api.fmi2SetTime)(r.c, 0.0101) };
        if s != OK {
            return Err(format!(
                "setTime just past stop refused: {}",
                r.last_message()
            ));
        }
    }
    Ok(())
});

per_fmu!(huge_steps_and_time_jumps_are_refused_in_bounded_time, |f| {
    let api = api(f)?;
    for h in [1e5, 1e12, f64::MAX] {
        if !f.info.co_simulation {
            break;
        }
        let r = Raw::new(api, fmu(f.info.name), true);
        init_with_stop(&r, None)?;
        let (s, r) = bounded(&format!("doStep(h = {h})"), r, move |r| r.do_step(0.0, h))?;
        refused(&format!("doStep(h = {h})"), &r, s, &["limit"])?;
    }
    if f.info.model_exchange && f.info.event_indicators == 0 {
        let r = Raw::new(api, fmu(f.info.name), false);
        init_with_stop(&r, None)?;
        let (s, r) = bounded("setTime(1e12) + event", r, move |r| {
            let mut info = event_info();
            // SAFETY: a live instance, a valid event info.
            unsafe {
                (api.fmi2NewDiscreteStates)(r.c, &mut info);
                (api.fmi2EnterContinuousTimeMode)(r.c);
                (api.fmi2SetTime)(r.c, 1e12);
                (api.fmi2EnterEventMode)(r.c);
                (api.fmi2NewDiscreteStates)(r.c, &mut info)
            }
        })?;
        if s != OK && s != ERR {
            return Err(format!("event after a jump to 1e12 gave {s:?}"));
        }
        if s == ERR && !r.last_message().contains("limit") {
            return Err(format!("unexpected refusal: {}", r.last_message()));
        }
    }
    Ok(())
});

#[test]
fn periods_and_sub_steps_below_the_declared_minimum_are_refused() {
    for (name, var) in [
        ("BallbotPlant", "cs_max_step"),
        ("SpeedLoops", "sample_period"),
        ("BalanceController", "sample_period"),
        ("Oscillator", "sample_period"),
    ] {
        let f = fmu(name);
        let api = api(f).unwrap();
        let r = Raw::new(api, f, true);
        let s = r.set_real(&[r.vr(var)], &[1e-12]);
        refused(name, &r, s, &[var, "outside its range"]).unwrap();
    }
}

/// The postcard payload of a serialized state holds each f64 as its 8 little-endian bytes: a
/// distinctive value set through the API can be found and replaced, and the CRC recomputed, as
/// an attacker would.
fn tampered(bytes: &[u8], find: f64, replace: f64) -> Option<Vec<u8>> {
    let needle = find.to_le_bytes();
    let at = bytes.windows(8).position(|w| w == needle)?;
    let mut out = bytes.to_vec();
    out[at..at + 8].copy_from_slice(&replace.to_le_bytes());
    let body = out.len() - 4;
    let crc = crc32fast::hash(&out[..body]);
    out[body..].copy_from_slice(&crc.to_le_bytes());
    Some(out)
}

fn serialized(r: &Raw) -> Result<Vec<u8>, String> {
    let mut st: fmi2FMUstate = null_mut();
    let mut size = 0usize;
    // SAFETY: a live instance and valid out pointers; the state is freed below.
    unsafe {
        if (r.api.fmi2GetFMUstate)(r.c, &mut st) != OK
            || (r.api.fmi2SerializedFMUstateSize)(r.c, st, &mut size) != OK
        {
            return Err(r.last_message());
        }
        let mut bytes = vec![0 as fmi2Byte; size];
        let s = (r.api.fmi2SerializeFMUstate)(r.c, st, bytes.as_mut_ptr(), size);
        (r.api.fmi2FreeFMUstate)(r.c, &mut st);
        if s != OK {
            return Err(r.last_message());
        }
        Ok(bytes.into_iter().map(|b| b as u8).collect())
    }
}

fn restore(r: &Raw, bytes: &[u8]) -> fmi2Status {
    let mut st: fmi2FMUstate = null_mut();
    // SAFETY: a live instance, a buffer of the given size, a valid out pointer.
    unsafe {
        let s = (r.api.fmi2DeSerializeFMUstate)(
            r.c,
            bytes.as_ptr() as *const fmi2Byte,
            bytes.len(),
            &mut st,
        );
        if s != OK {
            return s;
        }
        let s = (r.api.fmi2SetFMUstate)(r.c, st);
        (r.api.fmi2FreeFMUstate)(r.c, &mut st);
        s
    }
}

#[test]
fn tampered_states_with_a_valid_checksum_are_refused() {
    // (FMU, variable set to a distinctive value before the state is taken, replacements)
    let cases: &[(&str, &str, f64, &[f64])] = &[
        (
            "BallbotPlant",
            "r_k",
            0.1150000001,
            &[f64::NAN, -1.0, 1e300],
        ),
        (
            "BallbotPlant",
            "theta_x",
            0.0123456789,
            &[f64::NAN, f64::INFINITY],
        ),
        (
            "SpeedLoops",
            "sample_period",
            0.0010000001,
            &[0.0, 1e-300, f64::NAN],
        ),
        (
            "BalanceController",
            "sample_period",
            0.0080000001,
            &[0.0, -1.0, f64::INFINITY],
        ),
        ("BalanceController", "beta", 2.0943951, &[1e-300, f64::NAN]),
        ("Oscillator", "sample_period", 0.1000000001, &[0.0, 1e-300]),
    ];
    let mut failures = Vec::new();
    for &(name, var, mark, replacements) in cases {
        let f = fmu(name);
        let api = api(f).unwrap();
        let r = Raw::new(api, f, true);
        assert_eq!(
            r.set_real(&[r.vr(var)], &[mark]),
            OK,
            "{}",
            r.last_message()
        );
        init_with_stop(&r, None).unwrap();
        assert_eq!(r.do_step(0.0, 1e-3), OK, "{}", r.last_message());
        let bytes = serialized(&r).unwrap();
        for &bad in replacements {
            let evil = tampered(&bytes, mark, bad)
                .unwrap_or_else(|| panic!("{name}: {var} = {mark} not found in the state"));
            let r2 = Raw::new(api, f, true);
            init_with_stop(&r2, None).unwrap();
            let s = bounded("restore", r2, move |r2| restore(r2, &evil));
            match s {
                Ok((s, r2)) if s == ERR => {
                    if !r2.last_message().contains("invalid") {
                        failures.push(format!("{name} {var} = {bad}: {}", r2.last_message()));
                    }
                }
                Ok((s, _)) => failures.push(format!("{name} {var} = {bad}: restored with {s:?}")),
                Err(e) => failures.push(format!("{name} {var} = {bad}: {e}")),
            }
        }
        // The time too (time = inf in a state taken at t = 1e-3).
        let evil = tampered(&bytes, 1e-3, f64::INFINITY).unwrap();
        let r2 = Raw::new(api, f, true);
        init_with_stop(&r2, None).unwrap();
        if restore(&r2, &evil) != ERR {
            failures.push(format!("{name}: a state with time = inf was restored"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// One ME step of explicit Euler (events at announced time events): Ok(false) when a call
/// refused, Err when a call answered fmi2OK with a non-finite value.
fn me_step(r: &Raw, nx: usize, t: f64, h: f64, next: &mut Option<f64>) -> Result<bool, String> {
    let api = r.api;
    let mut x = vec![0.0; nx];
    let mut dx = vec![0.0; nx];
    // SAFETY: a live instance and arrays of nx elements.
    unsafe {
        if next.is_some_and(|te| te <= t + 1e-12) {
            let mut info = event_info();
            if (api.fmi2EnterEventMode)(r.c) != OK
                || (api.fmi2NewDiscreteStates)(r.c, &mut info) != OK
            {
                return Ok(false);
            }
            *next = (info.nextEventTimeDefined != 0).then_some(info.nextEventTime);
            if (api.fmi2EnterContinuousTimeMode)(r.c) != OK {
                return Ok(false);
            }
        }
        if (api.fmi2GetContinuousStates)(r.c, x.as_mut_ptr(), nx) != OK
            || (api.fmi2GetDerivatives)(r.c, dx.as_mut_ptr(), nx) != OK
        {
            return Ok(false);
        }
        if x.iter().chain(&dx).any(|v| !v.is_finite()) {
            return Err("a state or derivative came back non-finite with fmi2OK".into());
        }
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += h * di;
        }
        if (api.fmi2SetTime)(r.c, t + h) != OK
            || (api.fmi2SetContinuousStates)(r.c, x.as_ptr(), nx) != OK
        {
            return Ok(false);
        }
    }
    Ok(true)
}

/// Hostile values: those the fuzzer found to give NaN with fmi2OK (1e-300, 1e300) and the edges
/// of the declared ranges. Each may be refused when set or at initialization; once accepted,
/// no later call answers fmi2OK with a non-finite Real, in ME (Euler) or CS.
#[test]
fn accepted_values_never_come_back_as_nan_with_ok() {
    let cases: &[(&str, &[(&str, f64)])] = &[
        ("BalanceController", &[("beta", 1e-300)]),
        ("BalanceController", &[("beta", 0.17453292519943295)]),
        ("BalanceController", &[("alpha", 0.017453292519943295)]),
        ("BallbotPlant", &[("alpha", 1e-300), ("theta_x", 0.5)]),
        ("BallbotPlant", &[("g", 1e300), ("theta_x", 0.5)]),
        ("BallbotPlant", &[("G_x", 1e300), ("psi_ddot_1", 1.0)]),
        ("BallbotPlant", &[("Q_z", 1e300), ("omega_z", 1.0)]),
        ("BallbotPlant", &[("B_vk", 1e300), ("v_y", 1.0)]),
        (
            "BallbotPlant",
            &[("d_k", 1e300), ("d_r", 1e300), ("v_y", 1.0)],
        ),
        (
            "BallbotPlant",
            &[("alpha", 0.017453292519943295), ("theta_x", 1.0)],
        ),
        (
            "BallbotPlant",
            &[
                ("G_x", 1e4),
                ("Q_z", 1e4),
                ("B_vk", 1e4),
                ("psi_ddot_1", 1e3),
            ],
        ),
        (
            "BallbotPlant",
            &[("M_b", 1e-6), ("J_b", 1e-6), ("l", 10.0), ("omega_x", 1e3)],
        ),
    ];
    let mut failures = Vec::new();
    for &(name, values) in cases {
        let f = fmu(name);
        let api = api(f).unwrap();
        let nx = f
            .info
            .variables
            .iter()
            .filter(|v| v.derivative_of.is_some())
            .count();
        let reals: Vec<u32> = (0..f.info.variables.len() as u32)
            .filter(|&i| f.info.variables[i as usize].ty == VarType::Real)
            .collect();
        for cs in [false, true] {
            let r = Raw::new(api, f, cs);
            let vrs: Vec<u32> = values.iter().map(|(n, _)| r.vr(n)).collect();
            let xs: Vec<f64> = values.iter().map(|(_, x)| *x).collect();
            if r.set_real(&vrs, &xs) != OK || init_with_stop(&r, None).is_err() {
                continue; // refused when set or at initialization: what the range is for
            }
            let mut next = Some(0.0);
            for k in 0..300 {
                let t = k as f64 * 1e-3;
                let went_on = if cs {
                    Ok(r.do_step(t, 1e-3) == OK)
                } else {
                    me_step(&r, nx, t, 1e-3, &mut next)
                };
                let kind = if cs { "CS" } else { "ME" };
                match went_on {
                    Ok(true) => {}
                    Ok(false) => break,
                    Err(e) => {
                        failures.push(format!("{name} {kind} {values:?} step {k}: {e}"));
                        break;
                    }
                }
                let (s, v) = r.get_real(&reals);
                if s == OK && v.iter().any(|x| !x.is_finite()) {
                    failures.push(format!(
                        "{name} {kind} {values:?}: fmi2GetReal OK with a non-finite value at step {k}"
                    ));
                    break;
                }
                if s != OK {
                    break;
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn outputs_with_direct_feedthrough_follow_inputs_set_between_steps() {
    let f = fmu("Oscillator");
    let api = api(f).unwrap();
    let r = Raw::new(api, f, true);
    init_with_stop(&r, None).unwrap();
    assert_eq!(r.do_step(0.0, 0.01), OK);
    let (u, a, x, v) = (r.vr("u"), r.vr("a"), r.vr("x"), r.vr("v"));
    let before = r.get_real(&[a]).1[0];
    assert_eq!(r.set_real(&[u], &[3.0]), OK);
    let (_, s) = r.get_real(&[a, x, v]);
    // a = (u - k x - c v) / m with the defaults m = 1, k = 4, c = 0.4.
    let want = 3.0 - 4.0 * s[1] - 0.4 * s[2];
    assert!(
        (s[0] - want).abs() < 1e-12,
        "a = {} after u = 3, want {want} (was {before})",
        s[0]
    );
}

#[test]
fn the_plant_provides_the_energy_derivative() {
    let f = fmu("BallbotPlant");
    let api = api(f).unwrap();
    let r = Raw::new(api, f, false);
    init_with_stop(&r, None).unwrap();
    let mut info = event_info();
    // SAFETY: a live instance.
    unsafe {
        (api.fmi2NewDiscreteStates)(r.c, &mut info);
        (api.fmi2EnterContinuousTimeMode)(r.c);
    }
    // The continuous states in model order: theta_x, omega_x, y_k, v_y, theta_y, ... omega_z.
    let x0: Vec<f64> = (0..10).map(|i| 0.1 + 0.05 * i as f64).collect();
    let set_states = |x: &[f64]| {
        assert_eq!(
            // SAFETY: a live instance and an array of the 10 states.
            unsafe { (api.fmi2SetContinuousStates)(r.c, x.as_ptr(), 10) },
            OK
        );
    };
    set_states(&x0);
    let e = [r.vr("energy")];
    let states = [
        "theta_x", "omega_x", "y_k", "v_y", "theta_y", "omega_y", "x_k", "v_x", "theta_z",
        "omega_z",
    ];
    for (i, name) in states.iter().enumerate() {
        let k = [r.vr(name)];
        let mut dd = [f64::NAN];
        // SAFETY: a live instance and one-element arrays.
        let s = unsafe {
            (api.fmi2GetDirectionalDerivative)(
                r.c,
                e.as_ptr(),
                1,
                k.as_ptr(),
                1,
                [1.0].as_ptr(),
                dd.as_mut_ptr(),
            )
        };
        assert_eq!(s, OK, "{}", r.last_message());
        let h = 1e-6;
        let energy_at = |xi: f64| {
            let mut x = x0.clone();
            x[i] = xi;
            set_states(&x);
            r.get_real(&e).1[0]
        };
        let fd = (energy_at(x0[i] + h) - energy_at(x0[i] - h)) / (2.0 * h);
        set_states(&x0);
        assert!(
            (dd[0] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
            "d energy/d {name}: {} vs {fd}",
            dd[0]
        );
    }
}

per_fmu!(blank_instance_names_are_refused, |f| {
    let api = api(f)?;
    let guid = fmu_export::tooling::fmi2::xml::guid(f.info)?;
    for name in ["   ", "\t\n", " \u{a0} "] {
        let sink = LogSink2::default();
        let c = instantiate(api, name, fmi2CoSimulation, &guid, None, &sink);
        if !c.is_null() {
            // SAFETY: the instance just made.
            unsafe { (api.fmi2FreeInstance)(c) };
            return Err(format!("instance name {name:?} accepted"));
        }
        if !sink
            .take()
            .iter()
            .any(|l| l.message.contains("instanceName"))
        {
            return Err(format!("no message for instance name {name:?}"));
        }
    }
    Ok(())
});

per_fmu!(
    impossible_array_lengths_are_refused_before_anything_is_read,
    |f| {
        let api = api(f)?;
        let r = Raw::new(api, f, f.info.co_simulation);
        let vr = [f.info.vr_of(f.info.variables[0].name).unwrap() as u32];
        let x = [f.info.variables[0].start];
        let n = 1usize << 40;
        // SAFETY: deliberately wrong lengths on one-element arrays: the FMU must refuse n before
        // it reads past the first element.
        let (s1, s2) = unsafe {
            (
                (api.fmi2SetReal)(r.c, vr.as_ptr(), n, x.as_ptr()),
                (api.fmi2GetReal)(r.c, vr.as_ptr(), n, [0.0].as_mut_ptr()),
            )
        };
        if s1 != ERR
            || !r
                .log()
                .iter()
                .any(|l| l.message.contains("impossibly large"))
        {
            return Err(format!("fmi2SetReal with nvr = 2^40 gave {s1:?}"));
        }
        let _ = s2;
        Ok(())
    }
);
