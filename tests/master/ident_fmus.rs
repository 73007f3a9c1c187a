//! The identification experiments through the FMU zips (co-simulation master): the record against
//! the Rust closed-loop simulation of the same experiment, the speed-loop input model against the
//! plant input the FMUs produced, and the targets of docs/IDENTIFICATION.md ("Targets") met on FMU
//! data.
//!
//! The identification tests run full fits (about 20 s in a release build), so they are ignored in
//! debug builds: `cargo test --release --test master ident_fmus::`.

use crate::common;

use ballbot_fmu::ident::experiment::{
    ExperimentConfig, ExperimentSource, RustClosedLoop, SensorNoise,
};
use ballbot_fmu::ident::fmu_experiment::FmuClosedLoop;
use ballbot_fmu::ident::input::InputChoice;
use ballbot_fmu::ident::input::InputModel;
use ballbot_fmu::ident::param::Param;
use ballbot_fmu::ident::plane::{PlaneData, PlaneModel};
use ballbot_fmu::ident::IdentError;
use ballbot_fmu::identify::{run, IdentifyArgs};
use ballbot_fmu::master::scenarios::FmuSet;
use ballbot_fmu::master::MasterError;
use ballbot_fmu::model::Params;
use common::ident::{assert_table4_recovered, rel};

use common::packaged as fmu;

fn fmus() -> FmuSet {
    common::packaged_set()
}

/// An experiment whose plant file is not an FMU fails in the master: the identification's error
/// says so and carries the master's refusal of the file as its source.
#[test]
fn a_refused_fmu_is_the_masters_error_inside() {
    let dir = common::scratch_dir("ident-not-an-fmu");
    let bogus = dir.join("plant.fmu");
    std::fs::write(&bogus, b"not a zip").unwrap();
    let set = FmuSet {
        plant: bogus,
        ..fmus()
    };
    let cfg = ExperimentConfig::paper(PlaneModel::Yz, 1, 1, SensorNoise::none());
    let e = FmuClosedLoop { fmus: set }
        .run(&Params::default(), &cfg)
        .unwrap_err();
    match &e {
        IdentError::Master { source, .. } => {
            assert!(matches!(source, MasterError::Fmu(_)), "{source:?}")
        }
        other => panic!("expected the master's error, got {other:?}"),
    }
    let inner = std::error::Error::source(&e).expect("a source");
    assert!(inner.downcast_ref::<MasterError>().is_some(), "{inner}");
    assert!(e.to_string().contains("plant.fmu"), "{e}");
}

#[test]
fn fmu_experiment_matches_the_rust_experiment_up_to_the_speed_loops() {
    let p = Params::default();
    let cfg = ExperimentConfig::paper(PlaneModel::Yz, 3, 4, SensorNoise::none());
    let a = FmuClosedLoop { fmus: fmus() }.run(&p, &cfg).unwrap();
    let b = RustClosedLoop.run(&p, &cfg).unwrap();
    // The FMU record adds the controller's wheel speed references.
    assert_eq!(a.columns[..b.columns.len()], b.columns[..]);
    assert_eq!(
        a.columns[b.columns.len()..],
        ["psi_dot_ref_1", "psi_dot_ref_2", "psi_dot_ref_3"]
    );
    assert_eq!(a.rows.len(), b.rows.len());
    let (ta, tb) = (a.column("theta_x").unwrap(), b.column("theta_x").unwrap());
    let peak = tb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = ta
        .iter()
        .zip(&tb)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    // The Rust experiment applies the command directly, the FMUs through the 5 ms speed profile:
    // the tilts agree to a fraction of their swing, and the excitation is the same sequence.
    assert!(
        peak > 0.5f64.to_radians(),
        "the multisine excites the tilt: {peak}"
    );
    assert!(
        diff < 0.1 * peak,
        "theta_x differs by {diff} rad (peak {peak})"
    );
    assert_eq!(
        a.column("excitation_x").unwrap(),
        b.column("excitation_x").unwrap()
    );
}

/// The speed-loop input model re-runs the loops on the recorded 125 Hz references; its 1 kHz
/// accelerations, averaged over each sample, equal the record's psi_ddot, which is the mean of what
/// the SpeedLoops FMU actually gave the plant. Exact to rounding: the timing and the law match.
#[test]
fn speed_loop_model_recovers_the_plant_input() {
    let p = Params::default();
    for plane in [PlaneModel::Xz, PlaneModel::Heading] {
        let cfg = ExperimentConfig::paper(plane, 2, 5, SensorNoise::realistic(3));
        let rec = FmuClosedLoop { fmus: fmus() }.run(&p, &cfg).unwrap();
        let model = InputModel::detect(&rec);
        assert!(matches!(model, InputModel::SpeedLoops(_)), "{model:?}");
        let fine = model.wheel_accelerations(&rec, cfg.ts()).unwrap();
        let mut peak = 0.0f64;
        for (w, fw) in fine.iter().enumerate() {
            let held = rec.column(&format!("psi_ddot_{}", w + 1)).unwrap();
            assert_eq!(fw.len(), 8 * held.len());
            for (k, h) in held.iter().enumerate() {
                let mean = fw[8 * k..8 * k + 8].iter().sum::<f64>() / 8.0;
                assert!(
                    (mean - h).abs() < 1e-9 * (1.0 + h.abs()),
                    "{} plane, wheel {}, sample {k}: {mean} vs {h}",
                    plane.name(),
                    w + 1
                );
                peak = peak.max(h.abs());
            }
        }
        assert!(peak > 0.2, "the experiment drives the wheels: {peak}");
        // Inside a sample the profile is not flat: held and speed-loop inputs differ.
        let held = PlaneData::from_recording(&rec, plane, &p, &InputModel::Held).unwrap();
        let sl = PlaneData::from_recording(&rec, plane, &p, &model).unwrap();
        assert_eq!((held.steps, sl.steps), (1, 8));
        let spread = (0..sl.len())
            .map(|k| {
                let s = sl.input(k);
                s.iter().fold(f64::MIN, |m, v| m.max(*v))
                    - s.iter().fold(f64::MAX, |m, v| m.min(*v))
            })
            .fold(0.0f64, f64::max);
        assert!(
            spread > peak,
            "{} plane: spread {spread}, peak {peak}",
            plane.name()
        );
    }
}

fn through_fmus(input: InputChoice) -> IdentifyArgs {
    let dir = fmu("BallbotPlant").parent().unwrap().to_path_buf();
    IdentifyArgs {
        synthetic: true,
        through_fmus: Some(dir),
        input,
        quiet: true,
        ..IdentifyArgs::default()
    }
}

/// The targets (docs/IDENTIFICATION.md, "Targets") on data from the FMU chain, the estimator
/// modelling the speed loops.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test master ident_fmus::"
)]
fn table4_through_the_fmus() {
    let r = run(&through_fmus(InputChoice::Auto)).unwrap();
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("through the speed loops")),
        "{:?}",
        r.notes
    );
    assert_table4_recovered(&r);
}

/// The same FMU data with the input taken as held over each 8 ms sample: the fit looks as good
/// (residuals at the noise level, A and B close), but J_w and G slide far along the near-null
/// scaling direction. This is why the estimator needs the speed-loop model.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test master ident_fmus::"
)]
fn held_input_on_fmu_data_biases_the_scaling_direction() {
    let r = run(&through_fmus(InputChoice::Held)).unwrap();
    let truth = Params::default();
    assert!(r.sigma2 < 2.0, "sigma^2 {}", r.sigma2);
    for q in [Param::Jw, Param::Gx] {
        let e = rel(q.get(&r.params), q.get(&truth));
        assert!(e > 0.1, "{} only {:.2} % off", q.name(), 100.0 * e);
    }
}
