//! The arguments of `ballbot identify` checked, each refusal naming its option, and turned into
//! what the run needs: the anchors, the PD gains, the truth of a synthetic run and the initial
//! guess.

use super::args::IdentifyArgs;
use ballbot_ident::fit::{FitOptions, Weighting};
use ballbot_ident::input::InputModel;
use ballbot_ident::param::Param;
use ballbot_ident::procedure::{perturbed, IdentifyConfig};
use ballbot_master::{short_number, Recording};
use ballbot_model::control::pd::PdController;
use ballbot_model::control::speed_loop::SpeedLoop;
use ballbot_model::model::Params;
use std::path::Path;

/// The options that need no file, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedOptions {
    /// `--fix`.
    pub fixed: Vec<Param>,
    /// `--pd`: Kp, Kd, N.
    pub pd: [f64; 3],
}

/// Checks the options that need no file, before anything is read or simulated.
pub fn check_options(args: &IdentifyArgs) -> Result<CheckedOptions, String> {
    let fixed: Vec<Param> = args
        .fix
        .iter()
        .filter(|s| !s.trim().is_empty())
        .map(|s| Param::parse(s))
        .collect::<Result<_, _>>()
        .map_err(|e| format!("--fix: {e}"))?;
    let [kp, kd, n] = <[f64; 3]>::try_from(args.pd.as_slice())
        .map_err(|_| format!("--pd: need three values Kp,Kd,N, got {:?}", args.pd))?;
    // Checked now, not after the fit that needs it.
    PdController::new(kp, kd, n, 0.008).map_err(|e| format!("--pd {kp},{kd},{n}: {e}"))?;
    if !(args.offset.is_finite() && args.offset > -1.0 && args.offset < 1.0) {
        return Err(format!("--offset {} must be in (-1, 1)", args.offset));
    }
    if args.filter == 0 {
        return Err(
            "--filter 0: the moving-average window must be at least 1 sample (1 = no filter)"
                .into(),
        );
    }
    if !(args.segment.is_finite() && args.segment > 0.0) {
        return Err(format!(
            "--segment {}: must be a positive number of seconds",
            short_number(args.segment)
        ));
    }
    Ok(CheckedOptions {
        fixed,
        pd: [kp, kd, n],
    })
}

/// The parameters a run starts from.
#[derive(Clone, Debug, PartialEq)]
pub struct StartingPoint {
    /// The plant of a synthetic run (`--truth`, default Tables 3 and 4); none for CSV records.
    pub truth: Option<Params>,
    /// The initial guess of the fit.
    pub initial: Params,
}

/// Checks the data source (synthetic or records) and loads the truth and the initial guess.
pub fn starting_point(args: &IdentifyArgs, fixed: &[Param]) -> Result<StartingPoint, String> {
    let load_params = |p: &Path| Params::load(p).map_err(|e| e.to_string());
    let csv_given = [&args.yz, &args.xz, &args.xy].iter().any(|p| p.is_some());
    if args.synthetic == csv_given {
        return Err(
            "give either --synthetic or experiment records (--yz, --xz, --xy), not both or neither"
                .into(),
        );
    }
    if args.through_fmus.is_some() && !args.synthetic {
        return Err(
            "--through-fmus only applies to --synthetic runs (records from CSV files were \
                    made elsewhere)"
                .into(),
        );
    }
    let truth = match (&args.truth, args.synthetic) {
        (Some(p), true) => Some(load_params(p)?),
        (None, true) => Some(Params::default()),
        (Some(_), false) => return Err("--truth only applies to --synthetic runs".into()),
        (None, false) => None,
    };
    let initial = match (&args.initial, &truth) {
        (Some(p), _) => load_params(p)?,
        (None, Some(t)) => perturbed(t, fixed, args.offset),
        (None, None) => Params::default(),
    };
    Ok(StartingPoint { truth, initial })
}

/// The speed-loop model of the `--speed-loop-*` options.
fn speed_loop(args: &IdentifyArgs) -> Result<SpeedLoop, String> {
    SpeedLoop::new(
        args.speed_loop_period,
        args.speed_loop_tau,
        args.speed_loop_accel_limit,
        args.speed_loop_speed_limit,
        0.0,
    )
    .map_err(|e| {
        format!(
            "speed-loop input model (--speed-loop-period, -tau, -accel-limit, -speed-limit): {e}"
        )
    })
}

/// The input model of `rec` as `--input` and the `--speed-loop-*` options choose it.
pub fn input_model(args: &IdentifyArgs, rec: &Recording) -> Result<InputModel, String> {
    args.input.model_for(rec, || speed_loop(args))
}

/// The fit's settings from `--segment`, `--filter` and `--signal-weights`.
fn fit_options(args: &IdentifyArgs) -> FitOptions {
    FitOptions {
        segment_seconds: args.segment,
        filter_window: args.filter,
        weighting: if args.signal_weights {
            Weighting::Signal
        } else {
            Weighting::Noise
        },
        ..FitOptions::default()
    }
}

/// The procedure's settings: the fit's, from the initial guess with the anchors held.
pub fn procedure_config(args: &IdentifyArgs, fixed: Vec<Param>, initial: Params) -> IdentifyConfig {
    IdentifyConfig {
        initial,
        fixed,
        fit: fit_options(args),
        ..IdentifyConfig::default()
    }
}
