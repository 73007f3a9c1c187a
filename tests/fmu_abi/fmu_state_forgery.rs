//! An FMU state carries only what evolves (the sample clock's count, integrator, filter and
//! estimator states, the values); whatever a model derives from its parameters is rebuilt from
//! them when a state is restored, so a forged copy of a parameter inside the model data cannot
//! exist (docs/FMI.md, "FMU state format"). Through the libraries of both FMI versions, for every
//! FMU (the controller in each of its modes), with every non-zero Real parameter at a distinctive
//! value: every 8-byte copy of a parameter, or of the wheel Jacobians the controller computes from
//! alpha and beta, that a serialized state holds outside its values array is forged (checksum
//! recomputed). The forged state must be refused or compute exactly what the honest state
//! computes in the next step; and after all no such copy is there.

use crate::common;
use crate::common::fmi3 as common3;

use ballbot_fmu::model::kinematics::{wheel_jacobian, wheel_jacobian_inv};
use common::per_fmu;
use common::raw::{Api, Raw};
use common::state_bytes::{find_f64, layout, recompute_checksum};
use common3::{Api3, Raw3};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::{fmi2Integer, fmi2Status};
use fmu_export::tooling::fmi3::ffi::fmi3Status;
use fmu_export::{Causality, VarType};

/// What the test does with an instance, in either FMI version.
trait Instance {
    fn set_reals(&self, vrs: &[u32], x: &[f64]) -> Result<(), String>;
    fn set_int(&self, vr: u32, x: i32) -> Result<(), String>;
    fn init(&self) -> Result<(), String>;
    fn step(&self, t: f64, h: f64) -> Result<(), String>;
    fn reals(&self, vrs: &[u32]) -> Result<Vec<f64>, String>;
    fn serialized(&self) -> Result<Vec<u8>, String>;
    /// Deserialize and set; `Ok(false)` when the FMU refused the state.
    fn restore(&self, bytes: &[u8]) -> Result<bool, String>;
}

impl Instance for Raw<'_> {
    fn set_reals(&self, vrs: &[u32], x: &[f64]) -> Result<(), String> {
        ok2(self.set_real(vrs, x), self)
    }
    fn set_int(&self, vr: u32, x: i32) -> Result<(), String> {
        let v: fmi2Integer = x;
        // SAFETY: a live instance and one-element arrays.
        ok2(
            unsafe { (self.api.fmi2SetInteger)(self.c, &vr, 1, &v) },
            self,
        )
    }
    fn init(&self) -> Result<(), String> {
        ok2(Raw::init(self, 0.0), self)
    }
    fn step(&self, t: f64, h: f64) -> Result<(), String> {
        ok2(self.do_step(t, h), self)
    }
    fn reals(&self, vrs: &[u32]) -> Result<Vec<f64>, String> {
        let (s, x) = self.get_real(vrs);
        ok2(s, self).map(|()| x)
    }
    fn serialized(&self) -> Result<Vec<u8>, String> {
        Raw::serialized(self)
    }
    fn restore(&self, bytes: &[u8]) -> Result<bool, String> {
        match Raw::restore(self, bytes) {
            fmi2Status::fmi2OK => Ok(true),
            fmi2Status::fmi2Error => Ok(false),
            s => Err(format!("restore answered {s:?}: {}", self.last_message())),
        }
    }
}

fn ok2(s: fmi2Status, r: &Raw) -> Result<(), String> {
    (s == fmi2Status::fmi2OK)
        .then_some(())
        .ok_or_else(|| format!("{s:?}: {}", r.last_message()))
}

impl Instance for Raw3<'_> {
    fn set_reals(&self, vrs: &[u32], x: &[f64]) -> Result<(), String> {
        ok3(self.set_f64(vrs, x), self)
    }
    fn set_int(&self, vr: u32, x: i32) -> Result<(), String> {
        // SAFETY: a live instance and one-element arrays.
        ok3(
            unsafe { (self.api.fmi3SetInt32)(self.inst, &vr, 1, &x, 1) },
            self,
        )
    }
    fn init(&self) -> Result<(), String> {
        ok3(Raw3::init(self, 0.0), self)
    }
    fn step(&self, t: f64, h: f64) -> Result<(), String> {
        ok3(self.do_step(t, h), self)
    }
    fn reals(&self, vrs: &[u32]) -> Result<Vec<f64>, String> {
        let (s, x) = self.get_f64(vrs);
        ok3(s, self).map(|()| x)
    }
    fn serialized(&self) -> Result<Vec<u8>, String> {
        Raw3::serialized(self)
    }
    fn restore(&self, bytes: &[u8]) -> Result<bool, String> {
        match Raw3::restore(self, bytes) {
            fmi3Status::fmi3OK => Ok(true),
            fmi3Status::fmi3Error => Ok(false),
            s => Err(format!("restore answered {s:?}: {:?}", self.log())),
        }
    }
}

fn ok3(s: fmi3Status, r: &Raw3) -> Result<(), String> {
    (s == fmi3Status::fmi3OK)
        .then_some(())
        .ok_or_else(|| format!("{s:?}: {:?}", r.log()))
}

/// The Real parameters with a non-zero start, each moved to a distinctive value inside its
/// range (a relative change of a few 1e-7, different for each), with their names.
fn marks(f: &Fmu) -> Vec<(u32, &'static str, f64)> {
    f.info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            v.causality == Causality::Parameter && v.ty == VarType::Real && v.start != 0.0
        })
        .map(|(i, v)| {
            let up = v.start * (1.0 + 3.1e-7 * (i as f64 + 1.0));
            let down = v.start * (1.0 - 2.9e-7 * (i as f64 + 1.0));
            let fits = |x: f64| v.min.is_none_or(|m| x >= m) && v.max.is_none_or(|m| x <= m);
            (i as u32, v.name, if fits(up) { up } else { down })
        })
        .collect()
}

/// The values a model might keep derived from its parameters that a search can find: the
/// parameters themselves and, for the controller, the entries of J and J^-1 (eq. 8) it computes
/// from its alpha and beta.
fn derived(f: &Fmu, marks: &[(u32, &'static str, f64)]) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> = marks
        .iter()
        .map(|&(_, name, x)| (format!("parameter {name}"), x))
        .collect();
    if f.info.name == "BalanceController" {
        let of = |n: &str| marks.iter().find(|m| m.1 == n).map(|m| m.2).unwrap();
        let (alpha, beta) = (of("alpha"), of("beta"));
        for (what, m) in [
            ("J", wheel_jacobian(alpha, beta)),
            ("J^-1", wheel_jacobian_inv(alpha, beta)),
        ] {
            for (k, x) in m.iter().enumerate() {
                // Zeros and ones are everywhere in a state; they say nothing.
                if *x != 0.0 && x.abs() != 1.0 {
                    out.push((format!("{what}[{k}]"), *x));
                }
            }
        }
    }
    out
}

/// Bring a fresh instance to the point the state is taken at: marks (and the controller's
/// mode) set, initialized, inputs set to small distinct values, `steps` steps taken.
fn prepare(r: &dyn Instance, f: &Fmu, mode: Option<i32>, steps: usize) -> Result<f64, String> {
    let m = marks(f);
    let vrs: Vec<u32> = m.iter().map(|x| x.0).collect();
    let xs: Vec<f64> = m.iter().map(|x| x.2).collect();
    r.set_reals(&vrs, &xs)?;
    if let Some(mode) = mode {
        r.set_int(f.info.vr_of("mode")? as u32, mode)?;
    }
    r.init()?;
    let inputs: Vec<u32> = (0..f.info.variables.len())
        .filter(|&i| {
            let v = &f.info.variables[i];
            v.causality == Causality::Input && v.ty == VarType::Real
        })
        .map(|i| i as u32)
        .collect();
    let u: Vec<f64> = (0..inputs.len()).map(|k| 0.01 * (k as f64 + 1.0)).collect();
    r.set_reals(&inputs, &u)?;
    let h = f.test.step;
    let mut t = 0.0;
    for _ in 0..steps {
        r.step(t, h)?;
        t += h;
    }
    Ok(t)
}

/// The outputs after one more step from a restored state.
fn next_outputs(r: &dyn Instance, f: &Fmu, t: f64) -> Result<Vec<u64>, String> {
    r.step(t, f.test.step)?;
    let outs: Vec<u32> = (0..f.info.variables.len())
        .filter(|&i| {
            let v = &f.info.variables[i];
            v.causality == Causality::Output && v.ty == VarType::Real
        })
        .map(|i| i as u32)
        .collect();
    Ok(r.reals(&outs)?.iter().map(|x| x.to_bits()).collect())
}

/// The library of one FMI version.
#[derive(Clone, Copy)]
enum Library<'a> {
    Fmi2(&'a Api),
    Fmi3(&'a Api3),
}

impl<'a> Library<'a> {
    fn name(self) -> &'static str {
        match self {
            Library::Fmi2(_) => "FMI 2.0",
            Library::Fmi3(_) => "FMI 3.0",
        }
    }

    /// A fresh Co-Simulation instance.
    fn instance(self, f: &'a Fmu) -> Result<Box<dyn Instance + 'a>, String> {
        Ok(match self {
            Library::Fmi2(api) => Box::new(Raw::new(api, f, true)),
            Library::Fmi3(api) => Box::new(Raw3::new(api, f, true)?),
        })
    }
}

/// Forge every copy found; Err lists what a forged copy changed and which copies exist.
fn check(f: &Fmu, lib: Library, mode: Option<i32>) -> Result<(), String> {
    let new = || lib.instance(f);
    let version = lib.name();
    let steps = 5;
    let a = new()?;
    let t = prepare(&*a, f, mode, steps)?;
    let bytes = a.serialized()?;
    let l = layout(&bytes, f.info.variables.len())?;
    let honest = {
        let r = new()?;
        prepare(&*r, f, mode, 0)?;
        if !r.restore(&bytes)? {
            return Err(format!("{version}: the honest state was refused"));
        }
        next_outputs(&*r, f, t)?
    };
    let m = marks(f);
    let mut copies = Vec::new();
    let mut changed = Vec::new();
    for (what, x) in derived(f, &m) {
        let mut at = find_f64(&bytes, l.payload.start..l.values.start, x);
        at.extend(find_f64(&bytes, l.values.end..l.payload.end, x));
        for off in at {
            copies.push(format!("{what} at byte {off}"));
            let mut forged = bytes.clone();
            forged[off..off + 8].copy_from_slice(&(x * 1.37).to_le_bytes());
            recompute_checksum(&mut forged);
            let r = new()?;
            prepare(&*r, f, mode, 0)?;
            if !r.restore(&forged)? {
                continue;
            }
            if next_outputs(&*r, f, t)? != honest {
                changed.push(format!("{what} (byte {off})"));
            }
        }
    }
    let mode = mode.map_or(String::new(), |m| format!(", mode {m}"));
    if !changed.is_empty() {
        return Err(format!(
            "{version}{mode}: a forged copy was accepted and changed the next step: {}",
            changed.join(", ")
        ));
    }
    if !copies.is_empty() {
        return Err(format!(
            "{version}{mode}: the state holds copies of what the parameters give: {}",
            copies.join(", ")
        ));
    }
    Ok(())
}

per_fmu!(forged_copies_of_parameters_cannot_exist, |f| {
    let api2 = Api::load(&common::library(f)?)?;
    let api3 = Api3::load(f)?;
    let modes: &[Option<i32>] = if f.info.name == "BalanceController" {
        &[Some(1), Some(2), Some(3), Some(4)]
    } else {
        &[None]
    };
    let mut failures = Vec::new();
    for &mode in modes {
        for lib in [Library::Fmi2(&api2), Library::Fmi3(&api3)] {
            if let Err(e) = check(f, lib, mode) {
                failures.push(e);
            }
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n"))
    }
});
