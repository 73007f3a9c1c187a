//! `ballbot_fmu.sweep()`: a sweep of a SWEEP.toml file or of a dict of the same keys, run here
//! as `ballbot sweep` runs it (the same checks, table, summary and figures).

use std::path::PathBuf;

use pyo3::prelude::*;

use ballbot_fmu::sweep::{run_spec, SweepArgs};
use ballbot_sweep::SweepSpec;

use crate::error;

/// Runs a sweep and returns what `ballbot sweep` prints. `file` is the SWEEP.toml, or, with
/// `text`, the name the dict's sweep goes by (relative paths in it are taken from `base_dir`).
#[pyfunction]
#[pyo3(signature = (file, *, text=None, base_dir=None, out=None, jobs=None, chunk=None,
    resume=false, merge=Vec::new(), controller=None, fmu_dir=None, check=false, quiet=true))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    file: PathBuf,
    text: Option<String>,
    base_dir: Option<PathBuf>,
    out: Option<PathBuf>,
    jobs: Option<u64>,
    chunk: Option<String>,
    resume: bool,
    merge: Vec<PathBuf>,
    controller: Option<PathBuf>,
    fmu_dir: Option<PathBuf>,
    check: bool,
    quiet: bool,
) -> PyResult<String> {
    let chunk = chunk
        .map(|c| c.parse().map_err(|e| format!("chunk={c:?}: {e}")))
        .transpose()
        .map_err(error)?;
    if jobs == Some(0) {
        return Err(error("jobs=0: give at least 1 worker thread".into()));
    }
    let args = SweepArgs {
        file,
        jobs,
        chunk,
        out,
        resume,
        merge,
        fmu_dir,
        controller,
        check,
        quiet,
    };
    py.detach(|| {
        let spec = match &text {
            Some(t) => {
                let dir = base_dir.unwrap_or_default();
                SweepSpec::parse(t, &dir).map_err(|e| format!("{}: {e}", args.file.display()))?
            }
            None => SweepSpec::load(&args.file)?,
        };
        run_spec(&args, spec)
    })
    .map_err(error)
}

/// The TOML text of a sweep given as JSON (the dict, through `json.dumps`), so that a dict is
/// read and checked exactly as a file.
#[pyfunction]
pub fn toml_of_json(json: String) -> PyResult<String> {
    let value: serde_json::Value =
        serde_json::from_str(&json).map_err(|e| error(format!("sweep dict: {e}")))?;
    let table = toml::Value::try_from(value).map_err(|e| error(format!("sweep dict: {e}")))?;
    toml::to_string(&table).map_err(|e| error(format!("sweep dict: {e}")))
}
