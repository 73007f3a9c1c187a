//! Building and packaging the project's FMUs: compiles the cdylib crates, writes
//! `<target>/fmu/<modelIdentifier>.fmu` for every FMU of the registry, checks the checked-in
//! `modelDescription/<modelIdentifier>.xml` (and the FMI 3.0 one in `modelDescription/fmi3/`),
//! writes the Rust reference results the validation tests compare against, and runs FMPy's
//! validation.

pub mod artifacts;
pub mod cross_check;
mod docpage;
pub mod fmus;
pub mod platform;
pub mod registry;

use fmu_export::tooling::fmi2::xml;
use registry::Fmu;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

pub use artifacts::Libraries;
pub use docpage::documentation_page;
pub use platform::{BuildTarget, Platform};

/// The workspace root (where Cargo.toml of ballbot-fmu is).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// Cargo's target directory: `$CARGO_TARGET_DIR`, else `<root>/target`.
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let d = PathBuf::from(d);
            if d.is_absolute() {
                d
            } else {
                workspace_root().join(d)
            }
        }
        _ => workspace_root().join("target"),
    }
}

/// Where the .fmu files go: `$FMU_DIR`, else `<target>/fmu`.
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os("FMU_DIR") {
        Some(d) if !d.is_empty() => PathBuf::from(d),
        _ => target_dir().join("fmu"),
    }
}

/// What [`build_all`] does.
#[derive(Clone, Debug)]
pub struct Options {
    /// Fail if a checked-in modelDescription/<id>.xml differs, instead of rewriting it.
    pub check: bool,
    /// Compile the cdylibs (off: package the libraries the last build of this target and
    /// profile recorded).
    pub compile: bool,
    /// Optimized (Cargo profile `fmu-release`, see the workspace Cargo.toml) or `dev`.
    pub release: bool,
    /// `cargo build --target` triple; None: the host.
    pub target: Option<String>,
    pub out_dir: PathBuf,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            check: false,
            compile: true,
            release: true,
            target: None,
            out_dir: fmu_dir(),
        }
    }
}

impl Options {
    /// Cargo's name of the profile.
    pub fn profile(&self) -> &'static str {
        if self.release {
            "fmu-release"
        } else {
            "dev"
        }
    }

    /// What cargo builds for; an error names an unsupported triple.
    pub fn build_target(&self) -> Result<BuildTarget, String> {
        BuildTarget::new(self.target.as_deref())
    }
}

/// Compile the cdylib packages of `fmus` with one cargo invocation (same target dir) and record
/// which library file cargo wrote for each (read from its JSON messages).
pub fn compile(fmus: &[Fmu], opts: &Options) -> Result<Libraries, String> {
    let target = opts.build_target()?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--message-format", "json-render-diagnostics"])
        .current_dir(workspace_root())
        .env("CARGO_TARGET_DIR", target_dir())
        // The messages come on stdout; the rendered diagnostics and progress stay on the terminal.
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit());
    cmd.args(["--profile", opts.profile()]);
    if let Some(t) = target.cargo_triple() {
        cmd.args(["--target", t]);
    }
    let packages: Vec<&str> = fmus.iter().map(|f| f.package).collect();
    for p in &packages {
        cmd.args(["-p", p]);
    }
    let out = cmd.output().map_err(|e| format!("cannot run cargo: {e}"))?;
    let record = record_path(opts)?;
    if !out.status.success() {
        artifacts::forget(&record, &target, opts.profile(), &packages)?;
        return Err(format!(
            "cargo build of the FMU libraries for {} failed ({})",
            target.name(),
            out.status
        ));
    }
    let messages = String::from_utf8_lossy(&out.stdout);
    let files = artifacts::cdylibs_in(&messages, &packages, target.platform())?;
    let libs = Libraries::new(target, opts.profile(), files);
    artifacts::write_record(&record, &libs)?;
    Ok(libs)
}

/// The libraries of `fmus` that the last [`compile`] for this target and profile wrote, if they
/// are still the files it wrote.
pub fn recorded(fmus: &[Fmu], opts: &Options) -> Result<Libraries, String> {
    let target = opts.build_target()?;
    let packages: Vec<&str> = fmus.iter().map(|f| f.package).collect();
    artifacts::read_record(&record_path(opts)?, &target, opts.profile(), &packages)
}

/// `<target>/fmu-build/<triple or host>.<profile>.json`: which library each package's last build
/// wrote.
pub fn record_path(opts: &Options) -> Result<PathBuf, String> {
    Ok(artifacts::record_path(
        &target_dir(),
        &opts.build_target()?,
        opts.profile(),
    ))
}

/// Check (or write) the checked-in modelDescription/<id>.xml and its FMI 3.0 counterpart
/// modelDescription/fmi3/<id>.xml.
pub fn sync_checked_in_xml(fmu: &Fmu, check: bool) -> Result<(), String> {
    let dir = workspace_root().join("modelDescription");
    let name = format!("{}.xml", fmu.info.name);
    sync_file(
        fmu,
        &xml::model_description(fmu.info)?,
        &dir.join(&name),
        check,
    )?;
    let fmi3 = fmu_export::tooling::fmi3::xml::model_description(fmu.info)?;
    sync_file(fmu, &fmi3, &dir.join("fmi3").join(&name), check)
}

fn sync_file(fmu: &Fmu, xml: &str, path: &Path, check: bool) -> Result<(), String> {
    let old = std::fs::read_to_string(path).ok();
    if old.as_deref() == Some(xml) {
        return Ok(());
    }
    if check {
        return Err(format!(
            "{} differs from the generated modelDescription of {} (the interface changed: run \
             `cargo run --release -p fmu-build` and review the diff)",
            path.display(),
            fmu.info.name
        ));
    }
    std::fs::create_dir_all(path.parent().unwrap_or(Path::new("."))).map_err(|e| e.to_string())?;
    std::fs::write(path, xml).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Which standard an archive follows. One library serves both: it exports the fmi2* and the
/// fmi3* functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

/// Write `<out>/<id>.fmu` (FMI 2.0) or `<out>/fmi3/<id>.fmu` (FMI 3.0) from an already built
/// library for `platform`.
pub fn package(
    fmu: &Fmu,
    library: &Path,
    platform: Platform,
    version: FmiVersion,
    out_dir: &Path,
) -> Result<PathBuf, String> {
    let id = fmu.info.name;
    let so =
        std::fs::read(library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    let (xml, folder, out_dir) = match version {
        FmiVersion::Fmi2 => (
            xml::model_description(fmu.info)?,
            platform.folder,
            out_dir.to_path_buf(),
        ),
        FmiVersion::Fmi3 => (
            fmu_export::tooling::fmi3::xml::model_description(fmu.info)?,
            platform.fmi3_folder,
            out_dir.join("fmi3"),
        ),
    };
    let out_dir = out_dir.as_path();
    let html = documentation_page(fmu.info)?;
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let path = out_dir.join(format!("{id}.fmu"));
    let tmp = out_dir.join(format!(".{id}.fmu.tmp"));
    let file =
        std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    // A fixed timestamp keeps the archive reproducible.
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let binary = format!("binaries/{folder}/{id}.{}", platform.extension);
    let entries: [(&str, &[u8]); 3] = [
        ("modelDescription.xml", xml.as_bytes()),
        (&binary, &so),
        ("documentation/index.html", html.as_bytes()),
    ];
    for (name, data) in entries {
        // The library is stored, not deflated: an importer unpacks it every time it loads the
        // FMU, and inflating a megabyte costs more than the rest of a short run (BENCHMARKS.md).
        let o = if name == binary {
            opts.unix_permissions(0o755)
                .compression_method(zip::CompressionMethod::Stored)
        } else {
            opts
        };
        zip.start_file(name, o)
            .map_err(|e| format!("{}: {e}", tmp.display()))?;
        zip.write_all(data)
            .map_err(|e| format!("{}: {e}", tmp.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &path)
        .map_err(|e| format!("cannot move {} to {}: {e}", tmp.display(), path.display()))?;
    Ok(path)
}

/// Write `<out>/reference/<id>/{input.csv,cs.csv,spec.json}`: the test experiment of the FMU, its
/// input signals and the Rust reference result, for the Python tests.
pub fn write_reference(fmu: &Fmu, out_dir: &Path) -> Result<PathBuf, String> {
    let spec = &fmu.test;
    let dir = out_dir.join("reference").join(fmu.info.name);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let table = (fmu.reference)(spec)
        .map_err(|e| format!("{}: reference simulation failed: {e}", fmu.info.name))?;
    std::fs::write(dir.join("cs.csv"), table.to_csv()).map_err(|e| e.to_string())?;
    let t0 = fmu.info.default_experiment.start;
    let n = ((spec.stop_time - t0) / spec.step).round() as u64;
    let mut input = String::from("time");
    for (name, _) in spec.inputs {
        fmu.info.vr_of(name)?;
        input.push_str(&format!(",{name}"));
    }
    input.push('\n');
    // The inputs as the Rust reference applies them: sampled at the communication points and
    // held. Each point after the first gets two rows (the held value, then the new one), which
    // FMPy reads as a discontinuity, so Model Exchange sees exactly the same piecewise-constant
    // input as Co-Simulation.
    let row = |t: f64, at: f64| {
        let mut r = format!("{t:?}");
        for (_, s) in spec.inputs {
            r.push_str(&format!(",{:?}", s.at(at)));
        }
        r.push('\n');
        r
    };
    input.push_str(&row(t0, t0));
    for k in 1..=n {
        let t = t0 + k as f64 * spec.step;
        input.push_str(&row(t, t0 + (k - 1) as f64 * spec.step));
        input.push_str(&row(t, t));
    }
    std::fs::write(dir.join("input.csv"), input).map_err(|e| e.to_string())?;
    let starts: Vec<String> = spec
        .start_values
        .iter()
        .map(|(n, v)| Ok(format!("\"{}\": {v:?}", fmu.info.vr_of(n).map(|_| *n)?)))
        .collect::<Result<_, String>>()?;
    let strings = |xs: &[&str]| {
        xs.iter()
            .map(|s| format!("\"{s}\""))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let inputs: Vec<&str> = spec.inputs.iter().map(|(n, _)| *n).collect();
    let json = format!(
        "{{\n  \"model\": \"{}\",\n  \"start_time\": {t0:?},\n  \"stop_time\": {:?},\n  \"step\": {:?},\n  \
         \"start_values\": {{{}}},\n  \"inputs\": [{}],\n  \"me_tolerance\": {:?},\n  \"euler_tolerance\": {:?},\n  \
         \"me_skip\": [{}],\n  \"co_simulation\": {},\n  \"model_exchange\": {}\n}}\n",
        fmu.info.name,
        spec.stop_time,
        spec.step,
        starts.join(", "),
        strings(&inputs),
        spec.me_tolerance,
        spec.euler_tolerance,
        strings(spec.me_skip),
        fmu.info.co_simulation,
        fmu.info.model_exchange,
    );
    std::fs::write(dir.join("spec.json"), json).map_err(|e| e.to_string())?;
    Ok(dir)
}

/// Build and package every FMU of `fmus`; returns the .fmu paths.
pub fn build_all(fmus: &[Fmu], opts: &Options) -> Result<Vec<PathBuf>, String> {
    // An unsupported --target fails before anything is written.
    opts.build_target()?;
    let mut errors = Vec::new();
    for f in fmus {
        if let Err(e) = sync_checked_in_xml(f, opts.check) {
            errors.push(e);
        }
    }
    if !errors.is_empty() {
        return Err(errors.join("\n"));
    }
    let libs = if opts.compile {
        compile(fmus, opts)?
    } else {
        recorded(fmus, opts)?
    };
    let mut out = Vec::new();
    for f in fmus {
        for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            out.push(package(
                f,
                libs.of(f)?,
                libs.target.platform(),
                version,
                &opts.out_dir,
            )?);
        }
        write_reference(f, &opts.out_dir)?;
    }
    Ok(out)
}

/// The Python interpreter of the project's venv (`<root>/.venv/bin/python`), else `python3`.
pub fn python() -> PathBuf {
    let venv = workspace_root().join(".venv/bin/python");
    if venv.exists() {
        venv
    } else {
        PathBuf::from("python3")
    }
}

/// FMPy's validate_fmu on each file; the problems it reports, per file.
pub fn validate(paths: &[PathBuf]) -> Result<(), String> {
    let script = "import sys\nfrom fmpy.validation import validate_fmu\nbad = 0\nfor f in sys.argv[1:]:\n    \
                  p = validate_fmu(f)\n    print(f, 'OK' if not p else p)\n    bad += len(p)\nsys.exit(1 if bad else 0)\n";
    let status = Command::new(python())
        .arg("-c")
        .arg(script)
        .args(paths)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", python().display()))?;
    if !status.success() {
        return Err("FMPy validation reported problems (see above)".into());
    }
    Ok(())
}
