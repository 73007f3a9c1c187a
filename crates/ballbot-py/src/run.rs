//! `ballbot_fmu.run()`: one scenario through the FMUs in this process, as `ballbot scenario`
//! runs it (the same loop, options and checks), returned instead of written.

use std::collections::BTreeMap;
use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyBytes;

use ballbot_fmu::fmu_dir;
use ballbot_fmu::master::names::closest;
use ballbot_fmu::master::read_description;
use ballbot_fmu::master::run_size;
use ballbot_fmu::master::scenarios::{self, FmuSet, Plant, RunOptions};
use ballbot_fmu::master::SystemSpec;
use ballbot_fmu::model::Params;

use crate::error;

/// What the Python call asks for (its keywords).
struct Request {
    scenario: String,
    fmu_dir: Option<PathBuf>,
    controller: Option<PathBuf>,
    plant: String,
    plant_me: bool,
    controllers_me: bool,
    params_file: Option<PathBuf>,
    params: BTreeMap<String, f64>,
    stop_time: Option<f64>,
    start_values: BTreeMap<String, f64>,
    step: f64,
    output_interval: Option<f64>,
    no_speed_loops: bool,
    allow_unconnected: Vec<String>,
}

/// A finished run: the CSV's columns (time first), its rows as one row-major block of f64, and
/// the unit of each column that has one.
struct Recorded {
    columns: Vec<String>,
    values: Vec<u8>,
    rows: usize,
    units: BTreeMap<String, String>,
}

/// What the Python side receives: the columns, the rows as native-endian f64 bytes, the row
/// count and the units by column.
type RunResult<'py> = (
    Vec<String>,
    Bound<'py, PyBytes>,
    usize,
    BTreeMap<String, String>,
);

/// Runs a scenario; see `ballbot_fmu.run` (python/ballbot_fmu/api.py) for the arguments.
#[pyfunction]
#[pyo3(signature = (scenario, *, fmu_dir=None, controller=None, plant="planar".to_string(), plant_me=false,
    controllers_me=false, params_file=None, params=None, stop_time=None, start_values=None,
    step=1e-3, output_interval=None, no_speed_loops=false, allow_unconnected=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn run_scenario<'py>(
    py: Python<'py>,
    scenario: String,
    fmu_dir: Option<PathBuf>,
    controller: Option<PathBuf>,
    plant: String,
    plant_me: bool,
    controllers_me: bool,
    params_file: Option<PathBuf>,
    params: Option<BTreeMap<String, f64>>,
    stop_time: Option<f64>,
    start_values: Option<BTreeMap<String, f64>>,
    step: f64,
    output_interval: Option<f64>,
    no_speed_loops: bool,
    allow_unconnected: Vec<String>,
) -> PyResult<RunResult<'py>> {
    let req = Request {
        scenario,
        fmu_dir,
        controller,
        plant,
        plant_me,
        controllers_me,
        params_file,
        params: params.unwrap_or_default(),
        stop_time,
        start_values: start_values.unwrap_or_default(),
        step,
        output_interval,
        no_speed_loops,
        allow_unconnected,
    };
    // The lock is released for the run: a PythonFMU controller takes it for its calls.
    let r = py.detach(|| run(&req)).map_err(error)?;
    Ok((r.columns, PyBytes::new(py, &r.values), r.rows, r.units))
}

fn run(req: &Request) -> Result<Recorded, String> {
    let dir = req.fmu_dir.clone().unwrap_or_else(fmu_dir::default_dir);
    let plant: Plant = req
        .plant
        .parse()
        .map_err(|e: String| format!("plant={e}"))?;
    let mut fmus = FmuSet::in_dir_for(&dir, plant);
    if let Some(c) = &req.controller {
        if !c.is_file() {
            return Err(format!("controller={}: no such file", c.display()));
        }
        fmus.controller = c.clone();
    }
    fmu_dir::require(&fmus, "fmu_dir=", None)?;
    let mut s = scenarios::by_name(&req.scenario)?;
    if let Some(p) = &req.params_file {
        s = s.with_plant_params_for(&Params::load(p).map_err(|e| e.to_string())?, plant);
    }
    if !req.params.is_empty() {
        s = s.with_plant_params_for(&params_of(&req.params)?, plant);
    }
    if req.controller.is_some() {
        // The scenario's controller settings are BalanceController's.
        s.controller.clear();
    }
    if let Some(t) = req.stop_time {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!(
                "stop_time={t}: must be a positive number of seconds"
            ));
        }
        s.stop_time = t;
    }
    let record_every = match req.output_interval {
        Some(i) => {
            run_size::record_every(i, req.step).map_err(|e| format!("output_interval={i}: {e}"))?
        }
        None => run_size::record_every(run_size::DEFAULT_OUTPUT_INTERVAL, req.step).unwrap_or(1),
    };
    if !req.allow_unconnected.is_empty() && req.controller.is_none() {
        return Err("allow_unconnected applies to the inputs of a controller= FMU".into());
    }
    let direct = match &req.controller {
        Some(c) => scenarios::drives_plant_directly(c)?,
        None => false,
    };
    let opts = RunOptions {
        plant_me: req.plant_me,
        controllers_me: req.controllers_me,
        base_step: req.step,
        record_every,
        speed_loops: !(req.no_speed_loops || direct),
        check_controller_inputs: req.controller.is_some(),
        allow_unconnected: req.allow_unconnected.clone(),
    };
    let mut spec = scenarios::system_spec(&s, &fmus, &opts);
    set_start_values(&mut spec, &req.start_values)?;
    run_size::base_steps(&spec).map_err(|e| format!("scenario {}: {e}", s.name))?;
    let mut sys = scenarios::prepare_spec(&s, &fmus, &opts, spec.clone())?;
    let names = sys.columns();
    run_size::check_columns(&spec, names.len()).map_err(|e| format!("scenario {}: {e}", s.name))?;
    let width = names.len() + 1;
    let mut values = Vec::new();
    let mut rows = 0;
    sys.run_with(|row| {
        for x in row {
            values.extend_from_slice(&x.to_ne_bytes());
        }
        rows += 1;
        Ok(())
    })
    .map_err(|e| format!("scenario {}: {e}", s.name))?;
    debug_assert_eq!(values.len(), rows * width * 8);
    drop(sys);
    let mut by_name = BTreeMap::new();
    for c in &spec.components {
        by_name.insert(c.name.clone(), crate::units::of_fmu(&c.fmu)?);
    }
    let mut units = BTreeMap::from([("time".to_string(), "s".to_string())]);
    for col in &names {
        // A column is `name`, or `component.name` where two components output that name; a
        // signal's column takes the unit of the input it drives.
        let (comp, var) = match col.split_once('.') {
            Some((c, v)) if by_name.contains_key(c) => (Some(c), v),
            _ => (None, col.as_str()),
        };
        let unit = by_name
            .iter()
            .filter(|(c, _)| comp.is_none_or(|k| k == c.as_str()))
            .find_map(|(_, u)| u.get(var));
        if let Some(u) = unit {
            units.insert(col.clone(), u.clone());
        }
    }
    let columns = std::iter::once("time".to_string()).chain(names).collect();
    Ok(Recorded {
        columns,
        values,
        rows,
        units,
    })
}

/// Plant parameters given by name (a dict): the keys and checks of a parameter file.
fn params_of(map: &BTreeMap<String, f64>) -> Result<Params, String> {
    let text: String = map
        .iter()
        .map(|(k, v)| {
            if v.is_finite() {
                Ok(format!("{k} = {v:?}\n"))
            } else {
                Err(format!("params[{k:?}] = {v}: must be finite"))
            }
        })
        .collect::<Result<_, String>>()?;
    Params::from_toml_str(&text).map_err(|e| format!("params: {e}"))
}

/// Puts `start_values` (FMPy's word: start values by variable name) into the components' start
/// values: `plant.X`, `controller.X`, `speed_loops.X`, or a bare name, which goes to the plant
/// when the plant has such a variable, else to the controller. An initial-state parameter
/// (`theta_x_0`) replaces the scenario's start value of that state, as in a sweep.
fn set_start_values(spec: &mut SystemSpec, values: &BTreeMap<String, f64>) -> Result<(), String> {
    if values.is_empty() {
        return Ok(());
    }
    let mut vars = BTreeMap::new();
    for c in &spec.components {
        let (_, _, md) = read_description(&c.fmu)?;
        vars.insert(c.name.clone(), md.variables());
    }
    for (key, &v) in values {
        let (comp, name) = match key.split_once('.') {
            Some((c, n)) if vars.contains_key(c) => (c.to_string(), n),
            _ => {
                let has = |c: &str| vars.get(c).is_some_and(|m| m.contains_key(key.as_str()));
                let comp = ["plant", "controller", "speed_loops"]
                    .into_iter()
                    .find(|c| has(c))
                    .ok_or_else(|| unknown(key, &vars))?;
                (comp.to_string(), key.as_str())
            }
        };
        if !vars[&comp].contains_key(name) {
            return Err(unknown(key, &vars));
        }
        let c = spec
            .components
            .iter_mut()
            .find(|c| c.name == comp)
            .expect("a component of the spec");
        if let Some(state) = name.strip_suffix("_0") {
            c.start.remove(state);
        }
        c.start.insert(name.to_string(), v);
    }
    Ok(())
}

fn unknown(
    key: &str,
    vars: &BTreeMap<String, BTreeMap<String, ballbot_fmu::master::VarInfo>>,
) -> String {
    let names: Vec<String> = vars
        .iter()
        .flat_map(|(c, m)| m.keys().map(move |n| format!("{c}.{n}")))
        .collect();
    let bare = key.rsplit('.').next().unwrap_or(key);
    let near = closest(key, names.iter().map(String::as_str))
        .or_else(|| {
            names
                .iter()
                .map(String::as_str)
                .find(|n| closest(bare, [n.rsplit('.').next().unwrap_or(n)]).is_some())
        })
        .map_or(String::new(), |n| format!("; the closest is {n}"));
    format!("start_values[{key:?}]: no component of the loop has a variable of that name{near}")
}
