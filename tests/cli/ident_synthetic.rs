//! The targets of docs/IDENTIFICATION.md ("Targets"): identification on synthetic data from the
//! Table 4 parameters with realistic sensor noise (0.05 deg IMU angles, 0.1 deg/s gyro, 2048-count
//! encoders) from a start 30 % off.
//!
//! Each test runs full fits of the three planes (about 6 s each in a release build, minutes in a
//! debug build), so they are ignored in debug builds: `cargo test --release --test cli ident_synthetic::`.

use crate::common;

use ballbot_fmu::ident::identifiability::invariants;
use ballbot_fmu::ident::param::Param;
use ballbot_fmu::ident::plane::PlaneModel;
use ballbot_fmu::ident::procedure::perturbed;
use ballbot_fmu::identify::{run, IdentifyArgs};
use ballbot_fmu::model::Params;
use common::ident::{
    assert_invariants, assert_linear_models, assert_table4_recovered, assert_validation, rel,
};

fn synthetic(seed: u64) -> IdentifyArgs {
    IdentifyArgs {
        synthetic: true,
        quiet: true,
        seed,
        ..IdentifyArgs::default()
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test cli ident_synthetic::"
)]
fn table4_from_30_percent_off_with_noise() {
    assert_table4_recovered(&run(&synthetic(1)).unwrap());
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test cli ident_synthetic::"
)]
fn deterministic_for_a_seed() {
    let short = |seed| IdentifyArgs {
        periods: 10,
        ..synthetic(seed)
    };
    let a = run(&short(7)).unwrap();
    let b = run(&short(7)).unwrap();
    assert_eq!(a.params, b.params);
    assert_eq!(a.evaluations, b.evaluations);
    let c = run(&short(8)).unwrap();
    assert_ne!(a.params, c.params);
}

/// The anchor l itself 30 % off, as the CAD guess of every parameter: the data cannot tell, the fit
/// slides along the scaling invariance by the anchor's factor, and everything the data determine
/// (the combinations, A and B, the responses) is still right.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test cli ident_synthetic::"
)]
fn anchor_off_moves_along_the_invariance_only() {
    let truth = Params::default();
    let mut initial = perturbed(&truth, &[Param::L, Param::Qz], 0.3);
    initial.l = 1.3 * truth.l;
    let dir = std::env::temp_dir().join(format!("ballbot-ident-anchor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let init_path = dir.join("cad.toml");
    initial.save(&init_path).unwrap();
    let r = run(&IdentifyArgs {
        initial: Some(init_path),
        ..synthetic(2)
    })
    .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(r.params.l, initial.l);
    let lambda = 1.3;
    for q in [Param::Jw, Param::Gx, Param::Gy, Param::Bvk] {
        let e = rel(q.get(&r.params), lambda * q.get(&truth));
        assert!(
            e < 0.03,
            "{} not scaled by {lambda}: {:.3} %",
            q.name(),
            100.0 * e
        );
    }
    assert_linear_models(&r, 0.02);
    assert_invariants(&r, 0.03);
    assert_validation(&r);
    for plane in [PlaneModel::Yz, PlaneModel::Xz] {
        let est = invariants(&r.params, plane);
        let tru = invariants(&truth, plane);
        assert!(rel(est[1].value, tru[1].value) < 0.03, "M_b l / G");
    }
}
