//! What the co-simulation master costs beyond the FMUs, and how its cost scales.
//!
//! Two contenders run the same balance scenario (BalanceController -> SpeedLoops -> BallbotPlant,
//! Gauss-Seidel, 1 ms base step, controller every 8 ms) in one process, one after the other in
//! rounds:
//! - `System`: our master (`System::run_with`, recording every 8 ms into memory), timed from the
//!   first step to the end of the run (loading and initialization excluded);
//! - bare: the same fmi2SetReal / fmi2DoStep / fmi2GetReal calls on the same FMUs, made by a
//!   loop of fixed arrays with no wiring logic, no checks and no recording: the FMUs' own time.
//!
//! The master's overhead per base step is the difference. Both end in bit-identical outputs,
//! which each round checks. The scaling rows run the master alone: stop times 10, 60 and 600 s,
//! and 1, 2 and 8 copies of the loop in one system (explicit connections within each copy).
//!
//! `cargo run --release -q -p fmu-build && cargo bench --bench master_loop` (`ROUNDS=n`, default
//! 5). Results: BENCHMARKS.md.

#[path = "support/rounds.rs"]
mod support;
use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;
use support::{median, rounds};

use ballbot_fmu::master::fmu_cache;
use ballbot_fmu::master::read_plan::{self, Feed};
use ballbot_fmu::master::scenarios::{self, FmuSet, RunOptions};
use ballbot_fmu::master::{Connection, System, SystemSpec};
use ballbot_fmu::master::{FmuImport, Kind, LoadedFmu};
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::schema::fmi2::Causality;
use fmi::traits::FmiInstance;

fn balance(stop: f64) -> SystemSpec {
    let mut s = scenarios::by_name("balance").expect("scenario balance");
    s.stop_time = stop;
    let dir = fmu_build::fmu_dir();
    let spec = scenarios::system_spec(&s, &FmuSet::in_dir(&dir), &RunOptions::default());
    assert!(
        spec.signals.is_empty(),
        "the bench's bare loop sets no signals"
    );
    spec
}

/// `copies` independent loops in one system, each wired within itself by matching names.
fn copies(spec: &SystemSpec, copies: usize) -> SystemSpec {
    let loaded: Vec<Arc<LoadedFmu>> = spec
        .components
        .iter()
        .map(|c| fmu_cache::shared(&c.fmu).expect("load FMU"))
        .collect();
    let mut components = Vec::new();
    let mut connections = Vec::new();
    for k in 0..copies {
        let name = |i: usize| format!("{}{k}", spec.components[i].name);
        for (i, c) in spec.components.iter().enumerate() {
            let mut c = c.clone();
            c.name = name(i);
            components.push(c);
            for input in loaded[i].names_with(Causality::Input) {
                let from = (0..loaded.len()).find(|&o| {
                    o != i
                        && loaded[o]
                            .variables
                            .get(&input)
                            .is_some_and(|v| v.causality == Causality::Output)
                });
                if let Some(o) = from {
                    connections.push(Connection {
                        from: (name(o), input.clone()),
                        to: (name(i), input),
                    });
                }
            }
        }
    }
    SystemSpec {
        components,
        connections: Some(connections),
        ..spec.clone()
    }
}

/// One FMU of the bare loop: its instance and fixed arrays.
struct BareFmu {
    inst: InstanceCS,
    every: usize,
    in_vrs: Vec<u32>,
    /// Per input: (component, index in its outputs).
    in_from: Vec<(usize, usize)>,
    in_vals: Vec<f64>,
    out_vrs: Vec<u32>,
    out: Vec<f64>,
    /// Per phase of the read plan (read_plan.rs), the outputs read after a step no recorded row
    /// follows (positions in `out`, their value references, a buffer), as the master reads them.
    reads: Vec<(Vec<usize>, Vec<u32>, Vec<f64>)>,
}

/// The loop of `spec` (name-wired, Co-Simulation) as fixed arrays, initialized as the master
/// initializes it.
fn bare(spec: &SystemSpec, fmus: &[Arc<LoadedFmu>]) -> Vec<BareFmu> {
    let h = spec.base_step;
    let outputs = |f: &LoadedFmu| -> Vec<(String, u32)> {
        f.variables
            .values()
            .filter(|v| v.causality == Causality::Output && v.kind == Kind::Real)
            .map(|v| (v.name.clone(), v.vr))
            .collect()
    };
    let mut comps = Vec::new();
    for (i, (c, f)) in spec.components.iter().zip(fmus).enumerate() {
        let FmuImport::V2(import) = &f.import else {
            panic!("the bench runs FMI 2.0 FMUs")
        };
        let mut inst = import
            .instantiate_cs(&format!("bare{i}"), false, false)
            .expect("fmi2Instantiate");
        FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, Some(spec.stop_time))
            .expect("init");
        for (name, &x) in &c.start {
            let v = f.var(name).unwrap();
            match v.kind {
                Kind::Real => inst.set_real(&[v.vr], &[x]).map(|_| ()),
                Kind::Integer => inst.set_integer(&[v.vr], &[x as i32]).map(|_| ()),
                _ => inst.set_boolean(&[v.vr], &[(x != 0.0) as i32]).map(|_| ()),
            }
            .expect("set start value");
        }
        let period = f
            .variables
            .get("sample_period")
            .and_then(|v| c.start.get("sample_period").copied().or(v.start));
        let every = period.map_or(1, |p| (p / h).round() as usize);
        let mut in_vrs = Vec::new();
        let mut in_from = Vec::new();
        for input in f.names_with(Causality::Input) {
            let from = fmus.iter().enumerate().find_map(|(o, g)| {
                (o != i)
                    .then(|| outputs(g).iter().position(|(n, _)| *n == input))
                    .flatten()
                    .map(|k| (o, k))
            });
            if let Some(src) = from {
                in_vrs.push(f.var(&input).unwrap().vr);
                in_from.push(src);
            }
        }
        let out_vrs: Vec<u32> = outputs(f).iter().map(|o| o.1).collect();
        comps.push(BareFmu {
            inst,
            every,
            in_vals: vec![0.0; in_vrs.len()],
            in_vrs,
            in_from,
            out: vec![0.0; out_vrs.len()],
            out_vrs,
            reads: Vec::new(),
        });
    }
    let feeds: Vec<Feed> = comps
        .iter()
        .enumerate()
        .flat_map(|(to, c)| {
            c.in_from
                .iter()
                .map(move |&(from, output)| Feed { from, output, to })
        })
        .collect();
    let every: Vec<usize> = comps.iter().map(|c| c.every).collect();
    let plan = read_plan::plan(&every, &feeds, true);
    for (c, by_phase) in comps.iter_mut().zip(plan.reads) {
        c.reads = by_phase
            .into_iter()
            .map(|at| {
                let vrs = at.iter().map(|&k| c.out_vrs[k]).collect();
                let n = at.len();
                (at, vrs, vec![0.0; n])
            })
            .collect();
    }
    for i in 0..comps.len() {
        gather(&mut comps, i);
        let c = &mut comps[i];
        c.inst.set_real(&c.in_vrs, &c.in_vals).unwrap();
        FmiInstance::exit_initialization_mode(&mut c.inst).expect("exit init");
        c.inst.get_real(&c.out_vrs, &mut c.out).unwrap();
    }
    comps
}

fn gather(comps: &mut [BareFmu], i: usize) {
    for k in 0..comps[i].in_from.len() {
        let (o, j) = comps[i].in_from[k];
        comps[i].in_vals[k] = comps[o].out[j];
    }
}

/// The bare loop over `steps` base steps, all outputs read before each row the master records
/// every `record_every` steps and the planned ones otherwise; returns the outputs at the end.
fn run_bare(comps: &mut [BareFmu], steps: usize, h: f64, record_every: usize) -> Vec<f64> {
    let phases = comps.first().map_or(1, |c| c.reads.len());
    // Counters, as the master keeps them: n % every per FMU, n % phases, and the base steps to
    // the next recorded row.
    let mut since = vec![0usize; comps.len()];
    let (mut phase, mut to_row) = (0, record_every);
    for n in 0..steps {
        let t = n as f64 * h;
        for i in 0..comps.len() {
            if since[i] != 0 {
                continue;
            }
            gather(comps, i);
            let c = &mut comps[i];
            let hi = (c.every as f64 * h).min((steps - n) as f64 * h);
            c.inst.set_real(&c.in_vrs, &c.in_vals).unwrap();
            c.inst.do_step(t, hi, true).unwrap();
            if to_row <= c.every {
                c.inst.get_real(&c.out_vrs, &mut c.out).unwrap();
            } else {
                let (at, vrs, values) = &mut c.reads[phase];
                if !at.is_empty() {
                    c.inst.get_real(vrs, values).unwrap();
                    for (&k, &x) in at.iter().zip(values.iter()) {
                        c.out[k] = x;
                    }
                }
            }
        }
        to_row = if to_row == 1 {
            record_every
        } else {
            to_row - 1
        };
        for (s, c) in since.iter_mut().zip(comps.iter()) {
            *s = if *s + 1 == c.every { 0 } else { *s + 1 };
        }
        phase = if phase + 1 == phases { 0 } else { phase + 1 };
    }
    comps.iter().flat_map(|c| c.out.iter().copied()).collect()
}

/// Our master over `spec`: seconds of the run itself, and the last recorded row.
fn run_system(spec: &SystemSpec) -> (f64, Vec<f64>) {
    let mut sys = System::new(spec.clone()).expect("System::new");
    let mut rows = Vec::new();
    let t0 = Instant::now();
    sys.run_with(|row| {
        rows.push(row.to_vec());
        Ok(())
    })
    .expect("run");
    let dt = t0.elapsed().as_secs_f64();
    (dt, black_box(rows).pop().unwrap())
}

fn main() {
    let Some(rounds) = rounds(5) else {
        return;
    };
    let stop = 60.0;
    let spec = balance(stop);
    let h = spec.base_step;
    let steps = (stop / h).round() as usize;
    // Hold the FMUs loaded for the whole bench, as a sweep does.
    let fmus: Vec<Arc<LoadedFmu>> = spec
        .components
        .iter()
        .map(|c| fmu_cache::shared(&c.fmu).unwrap())
        .collect();
    let (mut master, mut plain) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        let (dt, last) = run_system(&spec);
        master.push(dt);
        let mut comps = bare(&spec, &fmus);
        let t0 = Instant::now();
        let out = run_bare(&mut comps, steps, h, spec.record_every.max(1));
        plain.push(t0.elapsed().as_secs_f64());
        assert_eq!(
            &last[1..],
            &out[..],
            "the master and the bare loop must compute the same"
        );
    }
    let per_step = |s: f64| s / steps as f64 * 1e9;
    let (m, b) = (median(&mut master.clone()), median(&mut plain.clone()));
    println!("balance scenario, {stop} s ({steps} base steps), {rounds} rounds, medians:");
    println!(
        "  System::run_with                         {:8.1} ns per base step",
        per_step(m)
    );
    println!(
        "  bare loop (the FMUs' own calls)          {:8.1} ns per base step",
        per_step(b)
    );
    println!(
        "  master overhead                          {:8.1} ns per base step ({:.0} % of the run)",
        per_step(m - b),
        100.0 * (m - b) / m
    );

    println!("master cost vs run length (one loop):");
    for stop in [10.0, 60.0, 600.0] {
        let spec = balance(stop);
        let n = (stop / h).round();
        let t = median(
            &mut (0..rounds.min(3))
                .map(|_| run_system(&spec).0)
                .collect::<Vec<_>>(),
        );
        println!(
            "  {stop:>5} s: {:8.1} ms  {:7.1} ns per base step",
            t * 1e3,
            t / n * 1e9
        );
    }
    println!("master cost vs loops in one system ({stop} s):");
    let mut one = 0.0;
    for k in [1usize, 2, 8] {
        let spec = copies(&balance(stop), k);
        let t = median(
            &mut (0..rounds.min(3))
                .map(|_| run_system(&spec).0)
                .collect::<Vec<_>>(),
        );
        if k == 1 {
            one = t;
        }
        println!(
            "  {k} loop(s): {:8.1} ms  {:7.1} ns per loop and base step  ({:.2} x one loop's per-loop cost)",
            t * 1e3,
            t / (k as f64 * steps as f64) * 1e9,
            t / k as f64 / one
        );
    }
}
