//! fmi3GetAdjointDerivative and fmi3GetDirectionalDerivative through every FMU's FMI 3.0 archive:
//! an fmi3OK answer never carries a non-finite sensitivity (seeds at the edge of the f64 range
//! overflow the weighted sums, which are refused naming the known and the unknown), every value
//! reference is checked even when the other list is empty, and an FMU that declares
//! providesAdjointDerivatives="false" refuses the call outright (docs/FMI.md, "FMI 3.0").

use crate::common;
use crate::common::fmi3 as common3;

use common::per_fmu;
use common3::{Api3, LogLine3, Raw3};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi3::ffi::*;
use fmu_export::{Causality, VarType, Variability};

const OK: fmi3Status = fmi3Status::fmi3OK;
const ERR: fmi3Status = fmi3Status::fmi3Error;

/// A value reference no FMU has (the one of the report that first found the gap).
const UNKNOWN: u32 = 4294967280;

/// The interfaces `f` declares: `true` is Co-Simulation.
fn kinds(f: &Fmu) -> Vec<bool> {
    [(true, f.info.co_simulation), (false, f.info.model_exchange)]
        .into_iter()
        .filter_map(|(cs, has)| has.then_some(cs))
        .collect()
}

#[derive(Clone, Copy)]
enum Kind {
    Directional,
    Adjoint,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Directional => "fmi3GetDirectionalDerivative",
            Kind::Adjoint => "fmi3GetAdjointDerivative",
        }
    }
}

/// One derivative call with arrays of exactly the lengths FMI 3.0 asks for: the seed has one
/// entry per known (directional) or per unknown (adjoint), the sensitivity the other count.
fn derivative(
    r: &Raw3,
    kind: Kind,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
) -> (fmi3Status, Vec<f64>) {
    let n_out = match kind {
        Kind::Directional => unknowns.len(),
        Kind::Adjoint => knowns.len(),
    };
    let mut out = vec![f64::NAN; n_out];
    let f = match kind {
        Kind::Directional => r.api.fmi3GetDirectionalDerivative,
        Kind::Adjoint => r.api.fmi3GetAdjointDerivative,
    };
    // SAFETY: a live instance and arrays of the lengths passed (NULL only with length 0 is not
    // used: empty Vecs give dangling, non-NULL pointers that are never read).
    let s = unsafe {
        f(
            r.inst,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            seed.len(),
            out.as_mut_ptr(),
            out.len(),
        )
    };
    (s, out)
}

/// The error lines logged since the last look.
fn errors(r: &Raw3) -> Vec<LogLine3> {
    r.log().into_iter().filter(|l| l.status == ERR).collect()
}

/// The unknowns the FMUs differentiate (derivatives and continuous Float64 outputs) and the
/// knowns (continuous states and Float64 inputs).
fn unknowns_and_knowns(f: &Fmu) -> (Vec<u32>, Vec<u32>) {
    let vars = f.info.variables;
    let states: Vec<usize> = vars.iter().filter_map(|v| v.derivative_of).collect();
    let unknowns = (0..vars.len())
        .filter(|&i| {
            let v = &vars[i];
            v.ty == VarType::Real
                && v.variability == Variability::Continuous
                && (v.derivative_of.is_some() || v.causality == Causality::Output)
        })
        .map(|i| i as u32)
        .collect();
    let knowns = (0..vars.len())
        .filter(|&i| {
            states.contains(&i)
                || (vars[i].causality == Causality::Input && vars[i].ty == VarType::Real)
        })
        .map(|i| i as u32)
        .collect();
    (unknowns, knowns)
}

fn fresh<'a>(api: &'a Api3, f: &'a Fmu, cs: bool) -> Result<Raw3<'a>, String> {
    let r = Raw3::new(api, f, cs)?;
    let s = r.init(f.info.default_experiment.start);
    if s != OK {
        return Err(format!("init: {s:?} {:?}", r.log()));
    }
    r.log();
    Ok(r)
}

per_fmu!(
    adjoint_sums_that_overflow_are_refused_naming_known_and_unknown,
    |f| {
        if !f.info.directional_derivatives {
            return Ok(());
        }
        let api = Api3::load(f)?;
        let vars = f.info.variables;
        let (unknowns, knowns) = unknowns_and_knowns(f);
        for cs in kinds(f) {
            let mut refusals = 0;
            for &known in &knowns {
                for big in [f64::MAX, -f64::MAX, 1e308] {
                    let r = fresh(&api, f, cs)?;
                    let seed = vec![big; unknowns.len()];
                    let (s, out) = derivative(&r, Kind::Adjoint, &unknowns, &[known], &seed);
                    let name = vars[known as usize].name;
                    let what = format!("adjoint, seeds {big:e}, known {name} (cs = {cs})");
                    match s {
                        OK if out.iter().all(|x| x.is_finite()) => {}
                        OK => return Err(format!("{what}: fmi3OK with {out:?}")),
                        ERR => {
                            refusals += 1;
                            let log = errors(&r);
                            let named = log.iter().any(|l| {
                                l.message.contains(Kind::Adjoint.name())
                                    && l.message.contains(&format!("\"{name}\""))
                                    && unknowns
                                        .iter()
                                        .any(|&u| l.message.contains(vars[u as usize].name))
                            });
                            if !named {
                                return Err(format!(
                                "{what}: the refusal names neither the known nor an unknown: {log:?}"
                            ));
                            }
                        }
                        s => return Err(format!("{what}: {s:?}")),
                    }
                    // The directional derivative with the same extreme seed is refused or finite.
                    let r = fresh(&api, f, cs)?;
                    let (s, out) = derivative(&r, Kind::Directional, &unknowns, &[known], &[big]);
                    if s == OK && out.iter().any(|x| !x.is_finite()) {
                        return Err(format!("directional, seed {big:e}, known {name}: {out:?}"));
                    }
                }
            }
            // Every FMU with derivatives has a partial larger than 1 in magnitude, so seeds at the
            // edge of the range must have overflowed somewhere: the check above was exercised.
            if refusals == 0 {
                return Err(format!("no adjoint call overflowed (cs = {cs})"));
            }
        }
        Ok(())
    }
);

#[test]
fn the_oscillator_case_of_the_report_is_refused() {
    // After initialization, d[der(x), der(v)]/d[x] weighted with 1e308 each: 0 * 1e308 +
    // (-k/m = -4) * 1e308 = -inf, where the directional derivative with the same seed is refused.
    let f = common::named("Oscillator");
    let api = Api3::load(f).unwrap();
    for cs in [false, true] {
        let r = fresh(&api, f, cs).unwrap();
        let (dx, dv, x) = (r.vr("der(x)"), r.vr("der(v)"), r.vr("x"));
        let (s, out) = derivative(&r, Kind::Adjoint, &[dx, dv], &[x], &[1e308, 1e308]);
        assert_eq!(s, ERR, "cs = {cs}: answered {out:?}");
        let log = errors(&r);
        assert!(
            log.iter()
                .any(|l| l.message.contains("fmi3GetAdjointDerivative")
                    && l.message.contains("\"x\"")
                    && l.message.contains("der(v)")),
            "{log:?}"
        );
        // Finite seeds give the exact sensitivity: -4 * 2.
        let r = fresh(&api, f, cs).unwrap();
        let (s, out) = derivative(&r, Kind::Adjoint, &[dx, dv], &[x], &[1.0, 2.0]);
        assert_eq!((s, out), (OK, vec![-8.0]));
    }
}

per_fmu!(
    every_value_reference_is_checked_when_the_other_list_is_empty,
    |f| {
        let api = Api3::load(f)?;
        // A Float64 output as the unknown and a state or Float64 input as the known (an output
        // that is no state, as the 3-D plant's angles, is not a known).
        let real = f
            .info
            .variables
            .iter()
            .position(|v| v.ty == VarType::Real && v.causality == Causality::Output)
            .ok_or("no Float64 output")? as u32;
        let (_, knowns) = unknowns_and_knowns(f);
        let known = *knowns.first().ok_or("no state or Float64 input")?;
        for cs in kinds(f) {
            for kind in [Kind::Adjoint, Kind::Directional] {
                let provided = f.info.directional_derivatives;
                let flag = match kind {
                    Kind::Adjoint => "providesAdjointDerivatives",
                    Kind::Directional => "providesDirectionalDerivatives",
                };
                // (unknowns, knowns, seed) with an unknown value reference in the one non-empty list.
                let calls: [(&[u32], &[u32], &[f64]); 2] = match kind {
                    Kind::Adjoint => [(&[UNKNOWN], &[], &[1.0]), (&[], &[UNKNOWN], &[])],
                    Kind::Directional => [(&[UNKNOWN], &[], &[]), (&[], &[UNKNOWN], &[1.0])],
                };
                for (u, k, seed) in calls {
                    let r = fresh(&api, f, cs)?;
                    let (s, _) = derivative(&r, kind, u, k, seed);
                    let what = format!(
                        "{} with nUnknowns = {}, nKnowns = {} (cs = {cs})",
                        kind.name(),
                        u.len(),
                        k.len()
                    );
                    if s != ERR {
                        return Err(format!("{what}: {s:?} for value reference {UNKNOWN}"));
                    }
                    let want = if provided {
                        UNKNOWN.to_string()
                    } else {
                        flag.to_string()
                    };
                    let log = errors(&r);
                    if !log
                        .iter()
                        .any(|l| l.message.contains(kind.name()) && l.message.contains(&want))
                    {
                        return Err(format!("{what}: no error naming {want}: {log:?}"));
                    }
                }
                // Known value references: answered only where the FMU declares the capability.
                let r = fresh(&api, f, cs)?;
                let (s, out) = derivative(&r, kind, &[real], &[known], &[1.0]);
                match (provided, s) {
                    (true, OK) if out.iter().all(|x| x.is_finite()) => {}
                    (false, ERR) => {
                        let log = errors(&r);
                        if !log.iter().any(|l| {
                            l.message.contains(kind.name())
                                && l.message.contains(&format!("{flag}=\"false\""))
                        }) {
                            return Err(format!(
                                "{}: refusal does not cite {flag}: {log:?}",
                                kind.name()
                            ));
                        }
                    }
                    _ => {
                        return Err(format!(
                        "{} of a known output (cs = {cs}, declared {provided}): {s:?} {out:?} {:?}",
                        kind.name(),
                        r.log()
                    ))
                    }
                }
            }
        }
        Ok(())
    }
);
