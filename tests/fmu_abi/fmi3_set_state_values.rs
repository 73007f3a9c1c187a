//! fmi3SetFloat64 of continuous states, through the FMI 3.0 archives of the FMUs that have them.
//! FMI 3.0.2 allows it in Event Mode ("State: Event Mode", Allowed Function Calls: continuous-time
//! states with reinit = false, the default these FMUs declare) and in Continuous-Time Mode ("State:
//! Continuous-Time Mode": continuous inputs and continuous-time states): the value set is the state
//! the FMU then computes with, exactly as fmi3SetContinuousStates would set it. Step Mode allows
//! only inputs and tunable parameters, and FMI 2.0 keeps its own rule (fmi2SetReal of a state only
//! before initialization). docs/FMI.md, "FMI 3.0".

use crate::common;
use crate::common::fmi3 as common3;

use common::raw::{Api, Raw};
use common3::{Api3, Raw3};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::fmi2Status;
use fmu_export::tooling::fmi3::ffi::*;

const OK: fmi3Status = fmi3Status::fmi3OK;
const ERR: fmi3Status = fmi3Status::fmi3Error;

/// (state, derivative) value references of `f`.
fn states(f: &Fmu) -> Vec<(u32, u32)> {
    f.info
        .variables
        .iter()
        .enumerate()
        .filter_map(|(d, v)| v.derivative_of.map(|s| (s as u32, d as u32)))
        .collect()
}

fn ok(what: &str, r: &Raw3, s: fmi3Status) {
    assert_eq!(s, OK, "{what}: {:?}", r.log());
}

fn me<'a>(api: &'a Api3, f: &'static Fmu) -> Raw3<'a> {
    let r = Raw3::new(api, f, false).unwrap();
    ok("init", &r, r.init(0.0));
    r
}

fn continuous_time(r: &Raw3) {
    // SAFETY: a live instance in Event Mode.
    let s = unsafe { (r.api.fmi3EnterContinuousTimeMode)(r.inst) };
    ok("fmi3EnterContinuousTimeMode", r, s);
}

fn vectors(r: &Raw3, n: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut x, mut dx) = (vec![f64::NAN; n], vec![f64::NAN; n]);
    // SAFETY: a live instance and arrays of n elements.
    unsafe {
        ok(
            "fmi3GetContinuousStates",
            r,
            (r.api.fmi3GetContinuousStates)(r.inst, x.as_mut_ptr(), n),
        );
        ok(
            "fmi3GetContinuousStateDerivatives",
            r,
            (r.api.fmi3GetContinuousStateDerivatives)(r.inst, dx.as_mut_ptr(), n),
        );
    }
    (x, dx)
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn continuous_states_are_set_by_value_in_event_and_continuous_time_mode() {
    for name in ["Oscillator", "BallbotPlant"] {
        let f = common::named(name);
        let api = Api3::load(f).unwrap();
        let xs = states(f);
        let n = xs.len();
        let vrs: Vec<u32> = xs.iter().map(|s| s.0).collect();
        // A state vector other than the start: each state moved by a distinct small amount.
        let (x0, _) = vectors(&me(&api, f), n);
        let target: Vec<f64> = x0
            .iter()
            .enumerate()
            .map(|(i, x)| x + 0.01 * (i as f64 + 1.0))
            .collect();
        // The reference: fmi3SetContinuousStates in Continuous-Time Mode.
        let reference = me(&api, f);
        continuous_time(&reference);
        // SAFETY: a live instance in Continuous-Time Mode and an array of n elements.
        let s = unsafe { (api.fmi3SetContinuousStates)(reference.inst, target.as_ptr(), n) };
        ok("fmi3SetContinuousStates", &reference, s);
        let want = vectors(&reference, n);
        // fmi3SetFloat64 of every state in Event Mode, then in Continuous-Time Mode.
        for ct in [false, true] {
            let r = me(&api, f);
            if ct {
                continuous_time(&r);
            }
            let mode = if ct {
                "Continuous-Time Mode"
            } else {
                "Event Mode"
            };
            let s = r.set_f64(&vrs, &target);
            assert_eq!(
                s,
                OK,
                "{name}: fmi3SetFloat64 of the states in {mode}: {:?}",
                r.log()
            );
            let (s, back) = r.get_f64(&vrs);
            assert_eq!((s, bits(&back)), (OK, bits(&target)), "{name} {mode}");
            let got = vectors(&r, n);
            assert_eq!(bits(&got.0), bits(&want.0), "{name} {mode}: states");
            assert_eq!(bits(&got.1), bits(&want.1), "{name} {mode}: derivatives");
            // A non-finite state is refused, naming it.
            let s = r.set_f64(&vrs[..1], &[f64::NAN]);
            assert_eq!(s, ERR, "{name} {mode}: NaN state accepted");
            let log = r.log();
            let state = f.info.variables[vrs[0] as usize].name;
            assert!(
                log.iter()
                    .any(|l| l.message.contains("fmi3SetFloat64") && l.message.contains(state)),
                "{log:?}"
            );
        }
    }
}

#[test]
fn step_mode_and_fmi2_keep_their_rules() {
    for name in ["Oscillator", "BallbotPlant"] {
        let f = common::named(name);
        let (state, _) = states(f)[0];
        let state_name = f.info.variables[state as usize].name;
        // FMI 3.0 Step Mode: only inputs and tunable parameters.
        let api = Api3::load(f).unwrap();
        let r = Raw3::new(&api, f, true).unwrap();
        ok("init", &r, r.init(0.0));
        assert_eq!(r.set_f64(&[state], &[0.5]), ERR, "{name}: Step Mode");
        let log = r.log();
        assert!(
            log.iter().any(|l| l.message.contains("fmi3SetFloat64")
                && l.message.contains(state_name)
                && l.message.contains("StepMode")),
            "{log:?}"
        );
        // FMI 2.0 Model Exchange after initialization: fmi2SetReal of a state is refused.
        let api2 = Api::load(&common::library(f).unwrap()).unwrap();
        for ct in [false, true] {
            let r = Raw::new(&api2, f, false);
            assert_eq!(r.init(0.0), fmi2Status::fmi2OK);
            if ct {
                // SAFETY: a live instance in Event Mode.
                let s = unsafe { (api2.fmi2EnterContinuousTimeMode)(r.c) };
                assert_eq!(s, fmi2Status::fmi2OK);
            }
            let s = r.set_real(&[state], &[0.5]);
            assert_eq!(s, fmi2Status::fmi2Error, "{name}: FMI 2.0, ct = {ct}");
            assert!(
                r.last_message().contains(state_name),
                "{}",
                r.last_message()
            );
        }
    }
}
