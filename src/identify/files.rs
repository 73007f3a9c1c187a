//! The files `ballbot identify` writes: refused before any work if they would overwrite an input,
//! land in a missing directory or cannot be written, then the experiment records of a synthetic run, the parameter
//! file (`-o`) with its uncertainty file beside it (standard errors and correlation, which
//! `ballbot sweep` draws from, docs/SWEEPS.md) and the Fig. 20/21-style validation curves and
//! plots (`--out-dir`).

use super::args::IdentifyArgs;
use ballbot_ident::experiment::SyntheticData;
use ballbot_ident::validation::to_recording;
use ballbot_ident::validation_plot::validation_svg;
use ballbot_ident::Report;
use ballbot_master::{check_writable, check_writable_dir, parent_exists, refuse_overwrite};
use ballbot_sweep::uncertainty::{beside, ParamUncertainty};
use std::path::Path;

/// Refuses, before any work, outputs that would overwrite an input or land in a missing directory.
pub fn check_outputs(args: &IdentifyArgs) -> Result<(), String> {
    let inputs: Vec<&Path> = [
        &args.yz,
        &args.xz,
        &args.xy,
        &args.validate_yz,
        &args.validate_xz,
        &args.validate_xy,
        &args.truth,
        &args.initial,
    ]
    .iter()
    .filter_map(|p| p.as_deref())
    .collect();
    if let Some(o) = &args.output {
        refuse_overwrite("-o", o, &inputs)?;
        parent_exists("-o", o)?;
        refuse_overwrite("the uncertainty file beside -o", &beside(o), &inputs)?;
        check_writable(o)?;
        check_writable(&beside(o))?;
    }
    if let Some(dir) = &args.out_dir {
        check_writable_dir(dir)?;
        // The files --out-dir writes: validation_* always, experiment_* for synthetic runs.
        let written = |name: &str| {
            name.starts_with("validation_") || (args.synthetic && name.starts_with("experiment_"))
        };
        let dir_c = std::fs::canonicalize(dir).ok();
        for i in &inputs {
            let same_dir = std::fs::canonicalize(i)
                .ok()
                .and_then(|c| c.parent().map(Path::to_path_buf));
            let name = i.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if dir_c.is_some() && same_dir == dir_c && written(name) {
                return Err(format!(
                    "--out-dir {} would overwrite the input {}; choose another directory",
                    dir.display(),
                    i.display()
                ));
            }
        }
    }
    Ok(())
}

fn create_dir(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

/// The synthetic records as `experiment_<plane>_<identification|validation>.csv` in `dir`.
pub fn write_experiments(dir: &Path, d: &SyntheticData) -> Result<(), String> {
    create_dir(dir)?;
    for (set, name) in [
        (&d.identification, "identification"),
        (&d.validation, "validation"),
    ] {
        for (plane, rec) in set {
            rec.write_csv(&dir.join(format!("experiment_{}_{name}.csv", plane.name())))?;
        }
    }
    Ok(())
}

/// The free parameters' standard errors and correlation, by their plant names.
pub fn uncertainty(report: &Report) -> Result<ParamUncertainty, String> {
    let names = &report.correlation_params;
    let std_errors = names
        .iter()
        .map(|p| {
            report
                .rows
                .iter()
                .find(|r| r.param == *p)
                .and_then(|r| r.std_error)
                .ok_or_else(|| format!("no standard error for the free parameter {}", p.name()))
        })
        .collect::<Result<Vec<f64>, String>>()?;
    let n = names.len();
    let c = &report.correlation;
    if c.nrows() != n || c.ncols() != n {
        return Err(format!(
            "the correlation matrix is {} x {} for {n} free parameters",
            c.nrows(),
            c.ncols()
        ));
    }
    Ok(ParamUncertainty {
        parameters: names.iter().map(|p| p.name().to_string()).collect(),
        std_errors,
        correlation: (0..n)
            .map(|i| (0..n).map(|j| c[(i, j)]).collect())
            .collect(),
    })
}

/// The parameter file of `-o` (TOML, JSON for .json, loadable by `Params::load` and the plant FMU)
/// and `validation_<plane>_<kind>.csv` and `.svg` in `--out-dir`.
pub fn write_outputs(args: &IdentifyArgs, report: &Report) -> Result<(), String> {
    if let Some(path) = &args.output {
        report.params.save(path).map_err(|e| e.to_string())?;
        uncertainty(report)?.save(&beside(path))?;
    }
    if let Some(dir) = args
        .out_dir
        .as_ref()
        .filter(|_| !report.validation.is_empty())
    {
        create_dir(dir)?;
        for v in &report.validation {
            let stem = format!(
                "validation_{}_{}",
                v.plane.name(),
                v.kind.label().replace(' ', "_")
            );
            to_recording(v).write_csv(&dir.join(format!("{stem}.csv")))?;
            let svg = dir.join(format!("{stem}.svg"));
            let text = validation_svg(v)?;
            std::fs::write(&svg, text)
                .map_err(|e| format!("cannot write {}: {e}", svg.display()))?;
        }
    }
    Ok(())
}
