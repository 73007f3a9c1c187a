//! The arguments of `ballbot identify` and their defaults (the same for the command line and for
//! [`IdentifyArgs::default`], which the tests start from).

use ballbot_ident::input::InputChoice;
use ballbot_ident::report_markdown::Section;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use std::path::PathBuf;

/// Identify J_k, J_b, J_w, G_x, G_y, G_z, B_vk (and l) from multisine experiments (section IV).
#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct IdentifyArgs {
    /// Simulate the experiments (PD-balanced closed loop with multisine excitation) instead of
    /// reading CSV records.
    #[arg(long)]
    pub synthetic: bool,
    /// With --synthetic: run the experiments through the FMUs in this directory (BallbotPlant,
    /// SpeedLoops, BalanceController as fmu-build writes them) in the co-simulation master,
    /// instead of the Rust closed-loop simulation.
    #[arg(long, value_name = "DIR")]
    pub through_fmus: Option<PathBuf>,
    /// Identification record of the yz-plane experiment (CSV with psi_ddot_1..3, theta_x, omega_x,
    /// psi_1..3).
    #[arg(long, value_name = "CSV")]
    pub yz: Option<PathBuf>,
    /// Identification record of the xz-plane experiment.
    #[arg(long, value_name = "CSV")]
    pub xz: Option<PathBuf>,
    /// Identification record of the heading (xy-plane) experiment.
    #[arg(long, value_name = "CSV")]
    pub xy: Option<PathBuf>,
    /// Validation record of the yz-plane.
    #[arg(long, value_name = "CSV")]
    pub validate_yz: Option<PathBuf>,
    /// Validation record of the xz-plane.
    #[arg(long, value_name = "CSV")]
    pub validate_xz: Option<PathBuf>,
    /// Validation record of the heading.
    #[arg(long, value_name = "CSV")]
    pub validate_xy: Option<PathBuf>,
    /// Seed of the synthetic excitation phases and sensor noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Synthetic IMU angle noise, standard deviation [deg] (0 = none).
    #[arg(long, default_value_t = 0.05)]
    pub imu_noise_deg: f64,
    /// Synthetic gyro noise, standard deviation [deg/s].
    #[arg(long, default_value_t = 0.1)]
    pub gyro_noise_deg: f64,
    /// Synthetic encoder resolution [counts/rev] (0 = exact angles).
    #[arg(long, default_value_t = 2048)]
    pub encoder_counts: u32,
    /// Synthetic record length in excitation periods (2 s each).
    #[arg(long, default_value_t = 30)]
    pub periods: usize,
    /// Parameters of the synthetic plant (TOML or JSON); default Tables 3 and 4.
    #[arg(long, value_name = "FILE")]
    pub truth: Option<PathBuf>,
    /// Initial guess (TOML or JSON). Default: Tables 3 and 4 for CSV input; for --synthetic the
    /// truth with every free parameter moved by --offset (alternating signs).
    #[arg(long, value_name = "FILE")]
    pub initial: Option<PathBuf>,
    /// Relative error of the synthetic initial guess.
    #[arg(long, default_value_t = 0.3)]
    pub offset: f64,
    /// Parameters held at their initial values (the anchors that remove the null directions).
    #[arg(long, value_delimiter = ',', default_value = "l,Q_z")]
    pub fix: Vec<String>,
    /// Segment length of the output-error fit [s] (at least 10 samples of the records).
    #[arg(long, default_value_t = 2.0)]
    pub segment: f64,
    /// Zero-phase moving-average window in samples (at least 1; 1 = no filter).
    #[arg(long, default_value_t = 5)]
    pub filter: usize,
    /// Weight the outputs by their standard deviation instead of their noise level.
    #[arg(long)]
    pub signal_weights: bool,
    /// How the recorded input reached the plant: `held` (psi_ddot_1..3 over each sample),
    /// `speed-loops` (psi_dot_ref_1..3 through the speed loops below, as in the FMU chain), or
    /// `auto`: speed loops for records with psi_dot_ref_1..3 columns, held otherwise.
    #[arg(long, default_value = "auto", value_parser = input_choice())]
    pub input: InputChoice,
    /// Speed-loop model: sample period [s] (the SpeedLoops FMU's sample_period).
    #[arg(long, default_value_t = 0.001)]
    pub speed_loop_period: f64,
    /// Speed-loop model: time constant of the speed profile [s] (the FMU's tau).
    #[arg(long, default_value_t = 0.005)]
    pub speed_loop_tau: f64,
    /// Speed-loop model: wheel acceleration limit [rad/s2] (the FMU's accel_limit).
    #[arg(long, default_value_t = 2000.0)]
    pub speed_loop_accel_limit: f64,
    /// Speed-loop model: wheel speed limit [rad/s] (the FMU's speed_limit).
    #[arg(long, default_value_t = 100.0)]
    pub speed_loop_speed_limit: f64,
    /// PD gains Kp,Kd,N of the experiments (for the free-run validation).
    #[arg(long, value_delimiter = ',', default_value = "23,4,300")]
    pub pd: Vec<f64>,
    /// Write the identified parameters here (TOML; JSON if the name ends in .json).
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Write validation CSVs and SVG plots (and synthetic experiment records) here.
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// No progress spinner.
    #[arg(long)]
    pub quiet: bool,
    /// Print one part of the report as Markdown instead of the tables (summary, parameters, fit,
    /// validation), as the documents quote it (docs/IDENTIFICATION.md).
    #[arg(long, value_name = "SECTION", value_parser = markdown_section())]
    pub markdown: Option<Section>,
}

impl Default for IdentifyArgs {
    fn default() -> Self {
        IdentifyArgs {
            synthetic: false,
            through_fmus: None,
            yz: None,
            xz: None,
            xy: None,
            validate_yz: None,
            validate_xz: None,
            validate_xy: None,
            seed: 1,
            imu_noise_deg: 0.05,
            gyro_noise_deg: 0.1,
            encoder_counts: 2048,
            periods: 30,
            truth: None,
            initial: None,
            offset: 0.3,
            fix: vec!["l".into(), "Q_z".into()],
            segment: 2.0,
            filter: 5,
            signal_weights: false,
            input: InputChoice::Auto,
            speed_loop_period: 0.001,
            speed_loop_tau: 0.005,
            speed_loop_accel_limit: 2000.0,
            speed_loop_speed_limit: 100.0,
            pd: vec![23.0, 4.0, 300.0],
            output: None,
            out_dir: None,
            quiet: false,
            markdown: None,
        }
    }
}

/// `--markdown`: one of the names of [`Section`], listed in the help.
fn markdown_section() -> impl TypedValueParser<Value = Section> {
    PossibleValuesParser::new(Section::NAMED.map(|(n, _)| n)).try_map(|s| s.parse::<Section>())
}

/// `--input`: one of the names of [`InputChoice`], listed in the help.
fn input_choice() -> impl TypedValueParser<Value = InputChoice> {
    PossibleValuesParser::new(InputChoice::ALL.map(InputChoice::name))
        .try_map(|s| InputChoice::parse(&s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct IdentifyCommand {
        #[command(flatten)]
        args: IdentifyArgs,
    }

    #[test]
    fn command_line_defaults_are_the_default() {
        let parsed = IdentifyCommand::try_parse_from(["identify"]).unwrap();
        assert_eq!(parsed.args, IdentifyArgs::default());
    }

    #[test]
    fn input_takes_the_names_and_lists_them() {
        let parsed =
            IdentifyCommand::try_parse_from(["identify", "--input", "speed-loops"]).unwrap();
        assert_eq!(parsed.args.input, InputChoice::SpeedLoops);
        let e = IdentifyCommand::try_parse_from(["identify", "--input", "hold"])
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("hold") && e.contains("auto, held, speed-loops"),
            "{e}"
        );
    }
}
