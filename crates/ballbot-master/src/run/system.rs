//! The co-simulation master: FMUs wired by matching names (or by an SSP file), stepped at a fixed
//! base step with every FMU's own rate respected.
//!
//! Stepping is Gauss-Seidel in the order the components are listed: at a communication point `t`
//! each component that is due reads the newest outputs of the others, then steps over its own
//! period. Listing the controllers before the plant gives the sampled-data loop of the papers'
//! Simulink models (controller samples at `t`, zero-order hold until its next sample). A component
//! with a `sample_period` parameter steps with that period; the others step at the base step.
//! A Model Exchange component is integrated by the master with classic RK4 sub-steps between
//! communication points; its inputs change only at communication points, which are the
//! controllers' time events.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use ballbot_model::sim::Rk4;
use fmi::schema::fmi2::Causality;

use super::fmu_cache;
use super::read_plan::{self, Feed};
use super::settable;
use super::signal::Signal;
use crate::import::{Booleans, ImportedInstance, Kind, LoadedFmu};
use crate::output::Recording;
use crate::MasterError;

/// How one component of the system is set up.
#[derive(Clone, Debug)]
pub struct ComponentSpec {
    pub name: String,
    pub fmu: PathBuf,
    /// Run as Model Exchange (integrated by the master) instead of Co-Simulation.
    pub model_exchange: bool,
    /// Start values (parameters, initial states) by variable name.
    pub start: BTreeMap<String, f64>,
}

impl ComponentSpec {
    pub fn new(name: &str, fmu: PathBuf) -> ComponentSpec {
        ComponentSpec {
            name: name.into(),
            fmu,
            model_exchange: false,
            start: BTreeMap::new(),
        }
    }

    pub fn with(mut self, var: &str, value: f64) -> ComponentSpec {
        self.start.insert(var.into(), value);
        self
    }
}

/// An explicit connection `from_component.from_var -> to_component.to_var` (as in an SSP file).
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub from: (String, String),
    pub to: (String, String),
}

/// How components exchange values within a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ordering {
    /// In list order, each component sees the outputs of those stepped before it (no added delay).
    #[default]
    GaussSeidel,
    /// Every component steps at every base step on the outputs of the previous communication point
    /// (one base step of delay per connection); what the connections carry into the first step is
    /// the [`JacobiStart`].
    Jacobi(JacobiStart),
}

/// What a Jacobi master's connections carry into the first step, and when external signals reach
/// the inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JacobiStart {
    /// The FMUs' outputs after initialization: connections (and external signals) are applied
    /// before the components step, so the first step sees the initialized outputs and a signal's
    /// value at the communication point. The algorithm of libcosim's fixed-step master,
    /// OMSimulator and fmucontainer's parallel mode: a controller's sample at t = 0 sees the
    /// initial state.
    #[default]
    InitialOutputs,
    /// Every connection at 0 for the first step: connections are applied after the components
    /// stepped, as in FMPy's `simulate_ssp`. External signals count as connections too (in an SSP
    /// file they are system inputs, connected to the components): a component sees a signal's value
    /// of the previous step, and 0 in the first.
    Zero,
}

impl JacobiStart {
    /// Every start, with the name the command line and docs use for it.
    pub const NAMED: [(&'static str, JacobiStart); 2] = [
        ("initial-outputs", JacobiStart::InitialOutputs),
        ("zero", JacobiStart::Zero),
    ];
}

impl std::str::FromStr for JacobiStart {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        JacobiStart::NAMED
            .iter()
            .find(|(name, _)| *name == s)
            .map(|&(_, start)| start)
            .ok_or_else(|| format!("unknown Jacobi start '{s}' (initial-outputs or zero)"))
    }
}

impl Ordering {
    fn is_jacobi(self) -> bool {
        matches!(self, Ordering::Jacobi(_))
    }
}

/// The whole experiment: components, wiring, external signals and timing.
#[derive(Clone, Debug)]
pub struct SystemSpec {
    pub components: Vec<ComponentSpec>,
    /// `None`: wire by matching names (an input takes the one output of that name).
    pub connections: Option<Vec<Connection>>,
    /// Signals on unconnected inputs, by input name (applied to every component with that input).
    pub signals: BTreeMap<String, Signal>,
    pub base_step: f64,
    pub stop_time: f64,
    /// Record every n-th communication point.
    pub record_every: usize,
    /// RK4 sub-steps per base step for Model Exchange components.
    pub me_substeps: usize,
    pub ordering: Ordering,
}

struct Link {
    from: usize,
    /// Index of the source in the source component's `out_vrs` (a Real link), or in its
    /// `discrete` outputs of the link's type.
    from_idx: usize,
    to_vr: u32,
}

/// A link between Integer or Boolean variables.
struct DiscreteLink {
    kind: Kind,
    link: Link,
}

/// The Integer and Boolean outputs of a component (names, value references, values), all read
/// after each of its steps: the read plan (read_plan.rs) covers the Real outputs, which are all
/// the loop's FMUs have.
#[derive(Default)]
struct DiscreteOutputs {
    int_names: Vec<String>,
    int_vrs: Vec<u32>,
    ints: Vec<i32>,
    bool_names: Vec<String>,
    bool_vrs: Vec<u32>,
    bools: Booleans,
}

impl DiscreteOutputs {
    fn of(fmu: &LoadedFmu) -> DiscreteOutputs {
        let mut d = DiscreteOutputs::default();
        for v in fmu.variables.values() {
            match (v.causality == Causality::Output, v.kind) {
                (true, Kind::Integer) => {
                    d.int_names.push(v.name.clone());
                    d.int_vrs.push(v.vr);
                }
                (true, Kind::Boolean) => {
                    d.bool_names.push(v.name.clone());
                    d.bool_vrs.push(v.vr);
                }
                _ => {}
            }
        }
        d.ints = vec![0; d.int_vrs.len()];
        d.bools = Booleans::new(d.bool_vrs.len());
        d
    }

    /// The names in recording order: Integer outputs, then Boolean ones.
    fn names(&self) -> impl Iterator<Item = &String> {
        self.int_names.iter().chain(&self.bool_names)
    }

    /// Position of output `vr` of type `kind` in its list.
    fn position(&self, kind: Kind, vr: u32) -> Option<usize> {
        match kind {
            Kind::Integer => self.int_vrs.iter().position(|&v| v == vr),
            Kind::Boolean => self.bool_vrs.iter().position(|&v| v == vr),
            _ => None,
        }
    }

    fn read(&mut self, inst: &mut ImportedInstance) -> Result<(), MasterError> {
        if !self.int_vrs.is_empty() {
            inst.get_integer(&self.int_vrs, &mut self.ints)?;
        }
        if !self.bool_vrs.is_empty() {
            inst.get_booleans(&self.bool_vrs, &mut self.bools)?;
        }
        Ok(())
    }

    fn zero(&mut self) {
        self.ints.fill(0);
        self.bools.values.fill(0);
    }
}

/// The Integer and Boolean inputs a component's links set at every step, and their values.
#[derive(Default)]
struct DiscreteInputs {
    int_vrs: Vec<u32>,
    ints: Vec<i32>,
    bool_vrs: Vec<u32>,
    bools: Booleans,
}

/// Outputs read together: positions in the component's `out_vrs`, their value references and a
/// buffer for their values.
#[derive(Default)]
struct Reads {
    at: Vec<usize>,
    vrs: Vec<u32>,
    values: Vec<f64>,
}

struct Component {
    name: String,
    fmu: Arc<LoadedFmu>,
    inst: ImportedInstance,
    every: usize,
    links: Vec<Link>,
    /// Links between Integer or Boolean variables, and the inputs they set.
    discrete_links: Vec<DiscreteLink>,
    discrete_in: DiscreteInputs,
    externals: Vec<(u32, Signal)>,
    /// The Integer and Boolean outputs.
    discrete: DiscreteOutputs,
    /// The Real outputs: names, and value references (read after every step).
    out_names: Vec<String>,
    out_vrs: Vec<u32>,
    out_values: Vec<f64>,
    /// What a step no recorded row follows reads, by the phase `n % phases` of its base step
    /// (read_plan.rs): `reads[read_at[phase]]`.
    read_at: Vec<usize>,
    reads: Vec<Reads>,
    /// Inputs set at every step (links, then externals) and their values.
    in_vrs: Vec<u32>,
    in_vals: Vec<f64>,
    states: Vec<f64>,
    /// Model Exchange: the FMU's next time event.
    next_event: Option<f64>,
}

/// A loaded, wired and initialized system, ready to run.
pub struct System {
    comps: Vec<Component>,
    spec: SystemSpec,
    /// The period of the read plan, in base steps (read_plan.rs).
    phases: usize,
}

fn sample_period(fmu: &LoadedFmu, spec: &ComponentSpec) -> Option<f64> {
    let v = fmu.variables.get("sample_period")?;
    if v.causality != Causality::Parameter {
        return None;
    }
    spec.start.get("sample_period").copied().or(v.start)
}

impl System {
    /// Loads, wires and initializes every component.
    pub fn new(spec: SystemSpec) -> Result<System, MasterError> {
        if !(spec.base_step > 0.0 && spec.base_step.is_finite()) {
            return Err(MasterError::Input(format!(
                "base step {} must be positive",
                spec.base_step
            )));
        }
        if !(spec.stop_time > 0.0 && spec.stop_time.is_finite()) {
            return Err(MasterError::Input(format!(
                "stop time {} must be positive",
                spec.stop_time
            )));
        }
        let mut comps = Vec::new();
        let paths: Vec<&Path> = spec.components.iter().map(|c| c.fmu.as_path()).collect();
        let loaded = fmu_cache::shared_all(&paths);
        for (cs, fmu) in spec.components.iter().zip(loaded) {
            let fmu = fmu?;
            settable::check_starts(
                "start value",
                &cs.name,
                &fmu.model_name,
                &fmu.variables,
                &cs.start,
            )?;
            if cs.model_exchange && !fmu.supports_me() {
                return Err(MasterError::Input(format!(
                    "{} ({}) does not support Model Exchange",
                    cs.name, fmu.model_name
                )));
            }
            if !cs.model_exchange && !fmu.supports_cs() {
                return Err(MasterError::Input(format!(
                    "{} ({}) does not support Co-Simulation",
                    cs.name, fmu.model_name
                )));
            }
            let every = match sample_period(&fmu, cs) {
                Some(p) if !cs.model_exchange && !spec.ordering.is_jacobi() => {
                    let n = (p / spec.base_step).round();
                    if n < 1.0 || ((n * spec.base_step - p).abs() > 1e-9 * p.max(1.0)) {
                        return Err(MasterError::Input(format!(
                            "{}: sample_period {p} s is not a whole multiple of the base step {} s",
                            cs.name, spec.base_step
                        )));
                    }
                    n as usize
                }
                _ => 1,
            };
            let inst = fmu.instantiate(&cs.name, cs.model_exchange)?;
            let (out_names, out_vrs): (Vec<String>, Vec<u32>) = fmu
                .variables
                .values()
                .filter(|v| v.causality == Causality::Output && v.kind == Kind::Real)
                .map(|v| (v.name.clone(), v.vr))
                .unzip();
            let n_out = out_vrs.len();
            let n_states = if cs.model_exchange { fmu.n_states() } else { 0 };
            let discrete = DiscreteOutputs::of(&fmu);
            comps.push(Component {
                name: cs.name.clone(),
                fmu,
                inst,
                every,
                links: Vec::new(),
                discrete_links: Vec::new(),
                discrete_in: DiscreteInputs::default(),
                externals: Vec::new(),
                discrete,
                in_vrs: Vec::new(),
                in_vals: Vec::new(),
                out_names,
                out_vrs,
                out_values: vec![0.0; n_out],
                read_at: vec![0],
                reads: vec![Reads::default()],
                states: vec![0.0; n_states],
                next_event: None,
            });
        }
        let mut sys = System {
            comps,
            spec,
            phases: 1,
        };
        sys.wire()?;
        sys.initialize()?;
        Ok(sys)
    }

    /// The component that drives `component`'s input `input`, if a connection does (not a
    /// signal, not left at its start value).
    pub fn input_source(&self, component: &str, input: &str) -> Option<&str> {
        let c = self.comps.iter().find(|c| c.name == component)?;
        let vr = c.fmu.variables.get(input)?.vr;
        let l = c
            .links
            .iter()
            .chain(c.discrete_links.iter().map(|d| &d.link))
            .find(|l| l.to_vr == vr)?;
        Some(self.comps[l.from].name.as_str())
    }

    /// The inputs of `component` (empty for an unknown component).
    pub fn inputs(&self, component: &str) -> Vec<String> {
        self.comps
            .iter()
            .find(|c| c.name == component)
            .map_or_else(Vec::new, |c| c.fmu.names_with(Causality::Input))
    }

    /// The inputs of `component` that neither a connection nor a signal sets: they keep their
    /// start value through the run.
    pub fn unset_inputs(&self, component: &str) -> Vec<String> {
        let Some(c) = self.comps.iter().find(|c| c.name == component) else {
            return Vec::new();
        };
        let set: Vec<u32> = c
            .links
            .iter()
            .chain(c.discrete_links.iter().map(|d| &d.link))
            .map(|l| l.to_vr)
            .chain(c.externals.iter().map(|e| e.0))
            .collect();
        c.fmu
            .variables
            .values()
            .filter(|v| v.causality == Causality::Input && !set.contains(&v.vr))
            .map(|v| v.name.clone())
            .collect()
    }

    /// The output names of every component but `component`.
    pub fn outputs_except(&self, component: &str) -> Vec<String> {
        self.comps
            .iter()
            .filter(|c| c.name != component)
            .flat_map(|c| c.fmu.names_with(Causality::Output))
            .collect()
    }

    fn find(&self, name: &str) -> Result<usize, MasterError> {
        self.comps
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| MasterError::Input(format!("no component named {name:?}")))
    }

    /// Explicit connections must end on an input, one connection per input.
    fn check_connections(&self, conns: &[Connection]) -> Result<(), MasterError> {
        for (n, k) in conns.iter().enumerate() {
            let what = format!(
                "connection {}.{} -> {}.{}",
                k.from.0, k.from.1, k.to.0, k.to.1
            );
            let to = self
                .find(&k.to.0)
                .map_err(|e| e.context(|e| format!("{what}: {e}")))?;
            let v = self.comps[to]
                .fmu
                .var(&k.to.1)
                .map_err(|e| e.context(|e| format!("{what}: {e}")))?;
            if v.causality != Causality::Input {
                return Err(MasterError::Input(format!(
                    "{what}: {}.{} is not an input",
                    k.to.0, k.to.1
                )));
            }
            let from = self
                .find(&k.from.0)
                .map_err(|e| e.context(|e| format!("{what}: {e}")))?;
            let src = self.comps[from]
                .fmu
                .var(&k.from.1)
                .map_err(|e| e.context(|e| format!("{what}: {e}")))?;
            if src.causality != Causality::Output {
                return Err(MasterError::Input(format!(
                    "{what}: {}.{} is not an output",
                    k.from.0, k.from.1
                )));
            }
            if conns[..n].iter().any(|j| j.to == k.to) {
                return Err(MasterError::Input(format!(
                    "{what}: {}.{} already has a connection",
                    k.to.0, k.to.1
                )));
            }
        }
        Ok(())
    }

    fn wire(&mut self) -> Result<(), MasterError> {
        if let Some(conns) = &self.spec.connections {
            self.check_connections(conns)?;
        }
        let mut links: Vec<(usize, Link)> = Vec::new();
        let mut discrete_links: Vec<(usize, DiscreteLink)> = Vec::new();
        let mut externals: Vec<(usize, u32, Signal)> = Vec::new();
        for (ci, c) in self.comps.iter().enumerate() {
            for input in c.fmu.names_with(Causality::Input) {
                let to_vr = c.fmu.var(&input)?.vr;
                let source = match &self.spec.connections {
                    Some(conns) => match conns.iter().find(|k| k.to.0 == c.name && k.to.1 == input)
                    {
                        Some(k) => {
                            let from = self.find(&k.from.0)?;
                            Some((from, self.comps[from].fmu.var(&k.from.1)?.vr, &k.from.1))
                        }
                        None => None,
                    },
                    None => {
                        let sources: Vec<usize> = (0..self.comps.len())
                            .filter(|&o| {
                                o != ci
                                    && self.comps[o].fmu.variables.get(&input).is_some_and(|v| {
                                        v.causality == Causality::Output && v.kind != Kind::Other
                                    })
                            })
                            .collect();
                        match sources.as_slice() {
                            [] => None,
                            [o] => Some((*o, self.comps[*o].fmu.var(&input)?.vr, &input)),
                            many => {
                                let names: Vec<&str> =
                                    many.iter().map(|&o| self.comps[o].name.as_str()).collect();
                                return Err(MasterError::Input(format!(
                                    "input {}.{input} is ambiguous: outputs of that name in {}",
                                    c.name,
                                    names.join(", ")
                                )));
                            }
                        }
                    }
                };
                match source {
                    Some((from, from_vr, from_name)) => {
                        let src = &self.comps[from];
                        if self.spec.signals.contains_key(&input) {
                            return Err(MasterError::Input(format!(
                                "signal {input}: the connection {}.{from_name} -> {}.{input} \
                                 drives that input; a signal sets only inputs that no \
                                 connection drives",
                                src.name, c.name
                            )));
                        }
                        let what =
                            format!("connection {}.{from_name} -> {}.{input}", src.name, c.name);
                        let (out_kind, in_kind) =
                            (src.fmu.var(from_name)?.kind, c.fmu.var(&input)?.kind);
                        if out_kind != in_kind || in_kind == Kind::Other {
                            return Err(MasterError::Input(format!(
                                "{what}: {}.{from_name} is {}, {}.{input} is {}; a connection \
                                 joins two variables of one type (Real, Integer or Boolean)",
                                src.name,
                                out_kind.name(),
                                c.name,
                                in_kind.name()
                            )));
                        }
                        let from_idx = match in_kind {
                            Kind::Real => src.out_vrs.iter().position(|&vr| vr == from_vr),
                            kind => src.discrete.position(kind, from_vr),
                        }
                        .ok_or_else(|| {
                            MasterError::Input(format!(
                                "{what}: {}.{from_name} is not an output",
                                src.name
                            ))
                        })?;
                        let link = Link {
                            from,
                            from_idx,
                            to_vr,
                        };
                        match in_kind {
                            Kind::Real => links.push((ci, link)),
                            kind => discrete_links.push((ci, DiscreteLink { kind, link })),
                        }
                    }
                    None => {
                        if let Some(s) = self.spec.signals.get(&input) {
                            let kind = c.fmu.var(&input)?.kind;
                            if kind != Kind::Real {
                                return Err(MasterError::Input(format!(
                                    "signal {input}: {}.{input} is {}; signals set Real inputs \
                                     only",
                                    c.name,
                                    kind.name()
                                )));
                            }
                            externals.push((ci, to_vr, s.clone()));
                        }
                    }
                }
            }
        }
        for k in self.spec.signals.keys() {
            let used = self.comps.iter().any(|c| {
                c.fmu
                    .variables
                    .get(k)
                    .is_some_and(|v| v.causality == Causality::Input)
            });
            if !used {
                return Err(MasterError::Input(format!(
                    "signal {k:?} names no input of any component"
                )));
            }
        }
        let feeds: Vec<Feed> = links
            .iter()
            .map(|(ci, l)| Feed {
                from: l.from,
                output: l.from_idx,
                to: *ci,
            })
            .collect();
        for (ci, l) in links {
            self.comps[ci].links.push(l);
        }
        for (ci, l) in discrete_links {
            self.comps[ci].discrete_links.push(l);
        }
        let every: Vec<usize> = self.comps.iter().map(|c| c.every).collect();
        let plan = read_plan::plan(&every, &feeds, !self.spec.ordering.is_jacobi());
        self.phases = plan.phases;
        for (c, by_phase) in self.comps.iter_mut().zip(plan.reads) {
            c.reads.clear();
            c.read_at.clear();
            for at in by_phase {
                let k = match c.reads.iter().position(|r| r.at == at) {
                    Some(k) => k,
                    None => {
                        c.reads.push(Reads {
                            vrs: at.iter().map(|&k| c.out_vrs[k]).collect(),
                            values: vec![0.0; at.len()],
                            at,
                        });
                        c.reads.len() - 1
                    }
                };
                c.read_at.push(k);
            }
        }
        for (ci, vr, s) in externals {
            self.comps[ci].externals.push((vr, s));
        }
        // The value references every step sets, and a buffer for their values.
        for c in &mut self.comps {
            c.in_vrs = c
                .links
                .iter()
                .map(|l| l.to_vr)
                .chain(c.externals.iter().map(|e| e.0))
                .collect();
            c.in_vals = vec![0.0; c.in_vrs.len()];
            let of = |kind| {
                c.discrete_links
                    .iter()
                    .filter(move |d| d.kind == kind)
                    .map(|d| d.link.to_vr)
            };
            let int_vrs: Vec<u32> = of(Kind::Integer).collect();
            let bool_vrs: Vec<u32> = of(Kind::Boolean).collect();
            c.discrete_in = DiscreteInputs {
                ints: vec![0; int_vrs.len()],
                bools: Booleans::new(bool_vrs.len()),
                int_vrs,
                bool_vrs,
            };
        }
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), MasterError> {
        let stop = self.spec.stop_time;
        for (c, cs) in self.comps.iter_mut().zip(&self.spec.components) {
            c.inst
                .enter_initialization(0.0, stop)
                .map_err(|e| e.context(|e| format!("{}: {e}", c.name)))?;
            for (name, &value) in &cs.start {
                let v = c.fmu.var(name)?;
                let r = match v.kind {
                    Kind::Real => c.inst.set_real(&[v.vr], &[value]),
                    Kind::Integer if value.fract() == 0.0 && value.abs() <= i32::MAX as f64 => {
                        c.inst.set_integer(&[v.vr], &[value as i32])
                    }
                    Kind::Integer => Err(MasterError::Input(
                        "not a value of this Integer variable".into(),
                    )),
                    Kind::Boolean => c.inst.set_boolean(&[v.vr], &[(value != 0.0) as i32]),
                    Kind::Other => Err(MasterError::Input(format!(
                        "{name} has a type the master cannot set"
                    ))),
                };
                r.map_err(|e| e.context(|e| format!("{}: setting {name} = {value}: {e}", c.name)))?;
            }
        }
        // Inputs at t = 0 before leaving initialization: externals first, then one pass of links in
        // component order (the outputs of FMUs listed earlier are known once they exited init).
        for i in 0..self.comps.len() {
            self.apply_inputs(i, 0.0)?;
            let c = &mut self.comps[i];
            c.inst
                .exit_initialization()
                .map_err(|e| e.context(|e| format!("{}: {e}", c.name)))?;
            Self::read_outputs(c, None)?;
        }
        // ME components are now in Event Mode. Their event iteration at t = 0 (a sampled FMU's
        // first sample) runs once every component has its initial outputs, again in list order
        // with fresh inputs: the same values a CS component sees in its first step.
        for i in 0..self.comps.len() {
            if self.comps[i].inst.me().is_none() {
                continue;
            }
            self.apply_inputs(i, 0.0)?;
            let c = &mut self.comps[i];
            let me = c.inst.me().expect("checked");
            c.next_event = me
                .settle_events()
                .map_err(|e| e.context(|e| format!("{}: {e}", c.name)))?;
            me.get_states(&mut c.states)
                .map_err(|e| e.context(|e| format!("{}: {e}", c.name)))?;
            Self::read_outputs(c, None)?;
        }
        Ok(())
    }

    /// Reads the outputs after a step: all of them (`planned` None), or, when no row is
    /// recorded before the component's next step, those that an input takes before then
    /// (`planned`: the phase of the base step, read_plan.rs).
    fn read_outputs(c: &mut Component, planned: Option<usize>) -> Result<(), MasterError> {
        c.discrete
            .read(&mut c.inst)
            .map_err(|e| e.context(|e| format!("{}: {e}", c.name)))?;
        let r = &mut c.reads[c.read_at[planned.unwrap_or(0)]];
        let subset = planned.is_some() && r.at.len() < c.out_vrs.len();
        if subset && r.at.is_empty() {
            return Ok(());
        }
        let (vrs, values) = if subset {
            (&r.vrs, &mut r.values)
        } else {
            (&c.out_vrs, &mut c.out_values)
        };
        c.inst
            .get_real(vrs, values)
            .map_err(|e| e.context(|e| format!("{}: {e}", c.name)))?;
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let name = &c.out_names[if subset { r.at[k] } else { k }];
            let function = if c.inst.is_v3() {
                "fmi3GetFloat64"
            } else {
                "fmi2GetReal"
            };
            let message = format!("{}: output {name} is not finite ({})", c.name, values[k]);
            return Err(MasterError::call(function, "non-finite value", message));
        }
        if subset {
            for (&k, &x) in r.at.iter().zip(&r.values) {
                c.out_values[k] = x;
            }
        }
        Ok(())
    }

    fn apply_inputs(&mut self, i: usize, t: f64) -> Result<(), MasterError> {
        let mut vals = std::mem::take(&mut self.comps[i].in_vals);
        let c = &self.comps[i];
        for (v, l) in vals.iter_mut().zip(&c.links) {
            *v = self.comps[l.from].out_values[l.from_idx];
        }
        let h = self.spec.base_step;
        let delayed = self.spec.ordering == Ordering::Jacobi(JacobiStart::Zero);
        for (v, (_, s)) in vals[c.links.len()..].iter_mut().zip(&c.externals) {
            *v = match (delayed, t < 0.5 * h) {
                (false, _) => s.at(t),
                (true, true) => 0.0,
                (true, false) => s.at(t - h),
            };
        }
        let c = &mut self.comps[i];
        let r = if c.in_vrs.is_empty() {
            Ok(())
        } else {
            c.inst.set_real(&c.in_vrs, &vals)
        };
        c.in_vals = vals;
        r.map_err(|e| e.context(|e| format!("{} at t = {t}: {e}", c.name)))?;
        if self.comps[i].discrete_links.is_empty() {
            return Ok(());
        }
        let mut d = std::mem::take(&mut self.comps[i].discrete_in);
        let (mut ni, mut nb) = (0, 0);
        for l in &self.comps[i].discrete_links {
            let src = &self.comps[l.link.from].discrete;
            if l.kind == Kind::Integer {
                d.ints[ni] = src.ints[l.link.from_idx];
                ni += 1;
            } else {
                d.bools.values[nb] = src.bools.values[l.link.from_idx];
                nb += 1;
            }
        }
        let c = &mut self.comps[i];
        let r = (if d.int_vrs.is_empty() {
            Ok(())
        } else {
            c.inst.set_integer(&d.int_vrs, &d.ints)
        })
        .and_then(|()| {
            if d.bool_vrs.is_empty() {
                Ok(())
            } else {
                c.inst.set_booleans(&d.bool_vrs, &mut d.bools)
            }
        });
        c.discrete_in = d;
        r.map_err(|e| e.context(|e| format!("{} at t = {t}: {e}", c.name)))
    }

    /// Handles an ME component's time event due at `t` (its inputs are those of `t`), then
    /// integrates it from `t` over `h` with RK4 sub-steps (inputs held). Time events of the
    /// sampled FMUs fall on communication points, where the master handles them.
    fn me_step(c: &mut Component, t: f64, h: f64, substeps: usize) -> Result<(), MasterError> {
        let n = c.states.len();
        let me = c.inst.me().expect("ME component");
        if c.next_event.is_some_and(|te| te <= t + 1e-9 * h) {
            me.set_time(t)?;
            me.enter_event_mode()?;
            c.next_event = me.settle_events()?;
            if n > 0 {
                me.get_states(&mut c.states)?;
            }
            if let Some(te) = c.next_event.filter(|&te| te <= t + 1e-9 * h) {
                return Err(MasterError::call(
                    "UpdateDiscreteStates",
                    "nextEventTime not advanced",
                    format!("time event at {te} did not advance past t = {t}"),
                ));
            }
        }
        if let Some(te) = c.next_event.filter(|&te| te < t + h - 1e-9 * h) {
            return Err(MasterError::Input(format!("time event at {te} falls inside the communication step [{t}, {}]: use a base step that divides the sample period", t + h)));
        }
        if n == 0 {
            me.set_time(t + h)?;
            me.step_completed()?;
            return Ok(());
        }
        let dt = h / substeps as f64;
        let mut x = c.states.clone();
        let mut rk = Rk4::new(n);
        let mut f = |tt: f64, x: &[f64], dx: &mut [f64]| -> Result<(), MasterError> {
            me.set_time(tt)?;
            me.set_states(x)?;
            me.derivatives(dx)
        };
        for k in 0..substeps {
            rk.step(&mut f, t + k as f64 * dt, &mut x, dt)?;
        }
        me.set_time(t + h)?;
        me.set_states(&x)?;
        me.step_completed()?;
        c.states = x;
        Ok(())
    }

    /// Column names of the recording: each output once, prefixed by its component where two
    /// components have an output of the same name.
    pub fn columns(&self) -> Vec<String> {
        let mut count: BTreeMap<&str, usize> = BTreeMap::new();
        for c in &self.comps {
            for n in c.out_names.iter().chain(c.discrete.names()) {
                *count.entry(n).or_default() += 1;
            }
        }
        let mut cols = Vec::new();
        let name = |c: &Component, n: &String| {
            if count[n.as_str()] > 1 {
                format!("{}.{n}", c.name)
            } else {
                n.clone()
            }
        };
        for c in &self.comps {
            cols.extend(c.out_names.iter().map(|n| name(c, n)));
        }
        for c in &self.comps {
            cols.extend(c.discrete.names().map(|n| name(c, n)));
        }
        for k in self.spec.signals.keys() {
            cols.push(k.clone());
        }
        cols
    }

    /// Fills `r` with the recorded row at `t`: time, every component's outputs, the signals.
    fn row_into(&self, t: f64, r: &mut Vec<f64>) {
        r.clear();
        r.push(t);
        for c in &self.comps {
            r.extend_from_slice(&c.out_values);
        }
        for c in &self.comps {
            r.extend(c.discrete.ints.iter().map(|&n| f64::from(n)));
            r.extend(c.discrete.bools.values.iter().map(|&b| f64::from(b)));
        }
        for s in self.spec.signals.values() {
            r.push(s.at(t));
        }
    }

    /// Runs to the stop time and returns the recording.
    pub fn run(&mut self) -> Result<Recording, MasterError> {
        self.run_also(|_| Ok(()))
    }

    /// Runs to the stop time and returns the recording, handing each row to `also` as well
    /// (to write it while the run goes on).
    pub fn run_also(
        &mut self,
        mut also: impl FnMut(&[f64]) -> Result<(), MasterError>,
    ) -> Result<Recording, MasterError> {
        let mut rec = Recording::new(self.columns());
        self.run_with(|row| {
            rec.push(row.to_vec());
            also(row)
        })?;
        Ok(rec)
    }

    /// Runs to the stop time, handing each recorded row `[time, columns...]` (see
    /// [`System::columns`]) to `sink` as it is made, so a long run can stream to disk instead of
    /// holding its results. The loop allocates nothing per step.
    pub fn run_with(
        &mut self,
        mut sink: impl FnMut(&[f64]) -> Result<(), MasterError>,
    ) -> Result<(), MasterError> {
        let h = self.spec.base_step;
        let steps = (self.spec.stop_time / h).round() as usize;
        let mut row = Vec::with_capacity(self.columns().len() + 1);
        self.row_into(0.0, &mut row);
        sink(&row)?;
        let record_every = self.spec.record_every.max(1);
        let mut stepped = Vec::with_capacity(self.comps.len());
        let phases = self.phases;
        if self.spec.ordering == Ordering::Jacobi(JacobiStart::Zero) {
            // As FMPy's simulate_ssp, whose connectors start at 0: the first step sees zeros on
            // every connection, not the outputs after initialization.
            for c in &mut self.comps {
                c.out_values.fill(0.0);
                c.discrete.zero();
            }
        }
        // Counters instead of remainders (an integer division costs tens of cycles, a few per
        // component and base step): `since[i]` = n % every_i, `phase` = n % phases, and
        // `to_row` = the base steps from n to the next recorded row, record_every - n %
        // record_every.
        let mut since = vec![0usize; self.comps.len()];
        let mut phase = 0;
        let mut to_row = record_every;
        let jacobi = self.spec.ordering.is_jacobi();
        let substeps = self.spec.me_substeps.max(1);
        for n in 0..steps {
            // Integer step counting: t = n*h, never accumulated.
            let t = n as f64 * h;
            stepped.clear();
            for (i, &waited) in since.iter().enumerate() {
                if waited != 0 {
                    continue;
                }
                let every = self.comps[i].every;
                self.apply_inputs(i, t)?;
                let c = &mut self.comps[i];
                // A sampled component's last step ends at the stop time, not past it.
                let hi = (every as f64 * h).min((steps - n) as f64 * h);
                if c.inst.me().is_some() {
                    Self::me_step(c, t, hi, substeps)
                        .map_err(|e| e.context(|e| format!("{} at t = {t}: {e}", c.name)))?;
                } else {
                    c.inst
                        .do_step(t, hi)
                        .map_err(|e| e.context(|e| format!("{} at t = {t}: {e}", c.name)))?;
                }
                // Every output is read when a row is recorded before the component's next step
                // (the next row follows base step n + to_row - 1); otherwise those an input
                // takes before the next step suffice.
                let planned = (to_row > every).then_some(phase);
                if jacobi {
                    stepped.push((i, planned));
                } else {
                    // Gauss-Seidel: components later in the list see these outputs at once. A
                    // sampled controller's outputs after its step are its held output for
                    // [t, t + period).
                    Self::read_outputs(c, planned)?;
                }
            }
            for &(i, planned) in &stepped {
                Self::read_outputs(&mut self.comps[i], planned)?;
            }
            if to_row == 1 {
                self.row_into((n + 1) as f64 * h, &mut row);
                sink(&row)?;
                to_row = record_every;
            } else {
                to_row -= 1;
            }
            for (s, c) in since.iter_mut().zip(&self.comps) {
                *s += 1;
                if *s == c.every {
                    *s = 0;
                }
            }
            phase += 1;
            if phase == phases {
                phase = 0;
            }
        }
        for c in &mut self.comps {
            c.inst
                .terminate()
                .map_err(|e| e.context(|e| format!("{}: {e}", c.name)))?;
        }
        Ok(())
    }
}
