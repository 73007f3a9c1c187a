//! `fmu-build --cross-check DIR`: the FMUs in the layout of the FMI Cross-Check, the convention
//! by which exporting tools show their FMUs to the FMI community (docs/FMI.md, "FMI
//! Cross-Check"):
//!
//! `DIR/fmus/<2.0|3.0>/<cs|me>/<platform>/ballbot-fmu/<version>/<Model>/` holding `<Model>.fmu`,
//! `<Model>_ref.csv` (the Rust reference of the FMU's test experiment, registry.rs),
//! `<Model>_in.csv` (its inputs, where it has any), `<Model>_ref.opt` (start, stop, step,
//! relative tolerance) and `ReadMe.txt`. The experiment starts from the FMU's own start values,
//! since an importer of the cross-check sets none; every CSV stays under the rules' 1 MB.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::registry::{Fmu, Table, TestSpec};
use crate::FmiVersion;

/// The exporting tool's name in the layout.
pub const TOOL: &str = "ballbot-fmu";
/// The rules' largest CSV file [bytes].
pub const MAX_CSV_BYTES: usize = 1_000_000;

/// Writes the cross-check directories of `fmus` under `dir`, from the packaged archives in
/// `fmu_dir` (`<id>.fmu` and `fmi3/<id>.fmu`), and returns the model directories written.
pub fn write(
    fmus: &[Fmu],
    fmu_dir: &Path,
    platform_folder: &str,
    dir: &Path,
) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    for f in fmus {
        // The experiment as an importer of the cross-check runs it: the FMU's start values.
        let spec = TestSpec {
            start_values: &[],
            ..f.test
        };
        let table = (f.reference)(&spec)
            .map_err(|e| format!("{}: reference simulation failed: {e}", f.info.name))?;
        for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let (number, archive) = match version {
                FmiVersion::Fmi2 => ("2.0", fmu_dir.join(format!("{}.fmu", f.info.name))),
                FmiVersion::Fmi3 => (
                    "3.0",
                    fmu_dir.join("fmi3").join(format!("{}.fmu", f.info.name)),
                ),
            };
            for (kind, supported) in [("cs", f.info.co_simulation), ("me", f.info.model_exchange)] {
                if !supported {
                    continue;
                }
                let model = dir
                    .join("fmus")
                    .join(number)
                    .join(kind)
                    .join(platform_folder)
                    .join(TOOL)
                    .join(env!("CARGO_PKG_VERSION"))
                    .join(f.info.name);
                write_model(f, &spec, &table, &archive, kind, number, &model)?;
                written.push(model);
            }
        }
    }
    Ok(written)
}

fn write_model(
    f: &Fmu,
    spec: &TestSpec,
    table: &Table,
    archive: &Path,
    kind: &str,
    version: &str,
    model: &Path,
) -> Result<(), String> {
    let id = f.info.name;
    std::fs::create_dir_all(model)
        .map_err(|e| format!("cannot create {}: {e}", model.display()))?;
    let file = |name: &str| model.join(format!("{id}{name}"));
    std::fs::copy(archive, file(".fmu")).map_err(|e| {
        format!(
            "cannot copy {} to {}: {e}",
            archive.display(),
            file(".fmu").display()
        )
    })?;
    // Outputs whose instants depend on the integrator are left out of the ME reference.
    let skip: &[&str] = if kind == "me" { spec.me_skip } else { &[] };
    put(&file("_ref.csv"), &reference_csv(table, skip)?)?;
    if !spec.inputs.is_empty() {
        put(&file("_in.csv"), &inputs_csv(f, spec)?)?;
    }
    let t0 = f.info.default_experiment.start;
    put(
        &file("_ref.opt"),
        &format!(
            "StartTime, {t0:?}\nStopTime, {:?}\nStepSize, {:?}\nRelTol, {:?}\n",
            spec.stop_time, spec.step, f.info.default_experiment.tolerance
        ),
    )?;
    put(&model.join("ReadMe.txt"), &readme(f, spec, kind, version))
}

fn put(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The reference as the rules want it: `time` and the outputs by name on the first line, one row
/// per communication point; every k-th row when all of them would pass 1 MB.
fn reference_csv(table: &Table, skip: &[&str]) -> Result<String, String> {
    let keep: Vec<usize> = (0..table.names.len())
        .filter(|&j| !skip.contains(&table.names[j].as_str()))
        .collect();
    let mut header = String::from("time");
    for &j in &keep {
        header.push(',');
        header.push_str(&table.names[j]);
    }
    header.push('\n');
    let row = |k: usize| {
        let mut r = format!("{:?}", table.time[k]);
        for &j in &keep {
            let _ = write!(r, ",{:?}", table.rows[k][j]);
        }
        r.push('\n');
        r
    };
    let n = table.time.len();
    let full: usize = header.len() + (0..n).map(|k| row(k).len()).sum::<usize>();
    let every = full.div_ceil(MAX_CSV_BYTES - MAX_CSV_BYTES / 20).max(1);
    let mut csv = header;
    for k in (0..n).filter(|k| k % every == 0 || *k == n - 1) {
        csv.push_str(&row(k));
    }
    if csv.len() > MAX_CSV_BYTES {
        return Err(format!(
            "the reference of {} columns does not fit in {MAX_CSV_BYTES} bytes",
            keep.len()
        ));
    }
    Ok(csv)
}

/// The inputs as the reference applies them, sampled at the communication points and held: each
/// point after the first has two rows (the held value, then the new one), which an importer reads
/// as a discontinuity (FMPy's `Input`), so it sees the same piecewise-constant input.
fn inputs_csv(f: &Fmu, spec: &TestSpec) -> Result<String, String> {
    let t0 = f.info.default_experiment.start;
    let n = ((spec.stop_time - t0) / spec.step).round() as u64;
    let mut csv = String::from("time");
    for (name, _) in spec.inputs {
        f.info.vr_of(name)?;
        csv.push(',');
        csv.push_str(name);
    }
    csv.push('\n');
    let row = |csv: &mut String, t: f64, at: f64| {
        let _ = write!(csv, "{t:?}");
        for (_, s) in spec.inputs {
            let _ = write!(csv, ",{:?}", s.at(at));
        }
        csv.push('\n');
    };
    row(&mut csv, t0, t0);
    for k in 1..=n {
        let t = t0 + k as f64 * spec.step;
        row(&mut csv, t, t0 + (k - 1) as f64 * spec.step);
        row(&mut csv, t, t);
    }
    if csv.len() > MAX_CSV_BYTES {
        return Err(format!(
            "{}: the inputs of its test experiment take {} bytes, more than {MAX_CSV_BYTES}",
            f.info.name,
            csv.len()
        ));
    }
    Ok(csv)
}

fn readme(f: &Fmu, spec: &TestSpec, kind: &str, version: &str) -> String {
    let interface = if kind == "cs" {
        "Co-Simulation"
    } else {
        "Model Exchange"
    };
    let inputs = if spec.inputs.is_empty() {
        "The model has no input signals in this experiment.".to_string()
    } else {
        let names: Vec<&str> = spec.inputs.iter().map(|(n, _)| *n).collect();
        format!(
            "{}_in.csv gives the inputs {} sampled at every communication point and held until \
             the next (a repeated time row marks each change); other inputs keep their start \
             values.",
            f.info.name,
            names.join(", ")
        )
    };
    format!(
        "{name} ({interface}, FMI {version}), exported by {TOOL} {tool_version}\n\
         \n\
         {description}\n\
         \n\
         Experiment: from {t0} s to {stop} s, communication step {step} s, from the FMU's own \
         start values. {inputs}\n\
         \n\
         {name}_ref.csv is the result of the model's Rust implementation stepped exactly as a \
         Co-Simulation master steps the FMU (inputs sampled at each communication point and held), \
         not of the FMU itself; FMPy's simulation of the FMU with {name}_ref.opt matches it \
         within the cross-check's tolerance.\n\
         \n\
         Source and documentation: the ballbot-fmu repository (docs/FMI.md, docs/INTERFACE.md). \
         License: MIT OR Apache-2.0.\n",
        name = f.info.name,
        tool_version = env!("CARGO_PKG_VERSION"),
        description = f.info.description,
        t0 = f.info.default_experiment.start,
        stop = spec.stop_time,
        step = spec.step,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_reference_is_thinned_under_the_limit() {
        let n = 200_000;
        let table = Table {
            names: vec!["a".into(), "b".into()],
            time: (0..n).map(|k| k as f64 * 1e-3).collect(),
            rows: (0..n)
                .map(|k| vec![k as f64 / 7.0, -(k as f64) / 3.0])
                .collect(),
        };
        let csv = reference_csv(&table, &[]).unwrap();
        assert!(csv.len() <= MAX_CSV_BYTES, "{}", csv.len());
        assert!(csv.starts_with("time,a,b\n0.0,0.0,-0.0\n"));
        let last = csv.lines().last().unwrap();
        assert!(
            last.starts_with(&format!("{:?},", (n - 1) as f64 * 1e-3)),
            "{last}"
        );
        let short = reference_csv(&table, &["b"]).unwrap();
        assert!(short.starts_with("time,a\n"));
    }
}
