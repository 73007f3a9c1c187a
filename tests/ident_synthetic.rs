//! Issue 5, "what it must show": identification on synthetic data from the Table 4 parameters with
//! realistic sensor noise (0.05 deg IMU angles, 0.1 deg/s gyro, 2048-count encoders) from a start
//! 30 % off.
//!
//! Each test runs full fits of the three planes (about 6 s each in a release build, minutes in a
//! debug build), so they are ignored in debug builds: `cargo test --release --test ident_synthetic`.

use ballbot_fmu::ident::cli::perturbed;
use ballbot_fmu::ident::identifiability::invariants;
use ballbot_fmu::ident::plane::{Param, Plane};
use ballbot_fmu::ident::procedure::Status;
use ballbot_fmu::ident::validation::Kind;
use ballbot_fmu::ident::{run, IdentifyArgs, Report};
use ballbot_fmu::model::Params;

fn synthetic(seed: u64) -> IdentifyArgs {
    IdentifyArgs {
        synthetic: true,
        quiet: true,
        seed,
        ..IdentifyArgs::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// A, B of both vertical planes and the heading gain within `tol` of the truth, entry by entry.
fn assert_linear_models(r: &Report, tol: f64) {
    assert_eq!(r.linear.len(), 2);
    for l in &r.linear {
        let e = l.max_rel_error().unwrap();
        assert!(
            e < tol,
            "{}-plane A/B off by {:.3} %",
            l.plane.name(),
            100.0 * e
        );
    }
    let (g, t) = r.heading_gain.unwrap();
    assert!(rel(g, t.unwrap()) < tol, "Q_z G_z {g}");
}

fn assert_invariants(r: &Report, tol: f64) {
    assert_eq!(r.invariants.len(), 11);
    for i in &r.invariants {
        let t = i.truth.unwrap();
        assert!(
            rel(i.estimate, t) < tol,
            "{}: {} vs {t}",
            i.name,
            i.estimate
        );
    }
}

fn assert_validation(r: &Report) {
    // Segments: every channel of every plane. Free run: tilt and rate; the free-run ball position
    // drifts with the noise-driven controller actions it cannot see (see noise_free_free_run).
    assert_eq!(r.validation.len(), 6);
    for v in &r.validation {
        for f in &v.fits {
            let bfr = f.bfr.unwrap();
            if v.kind == Kind::FreeRun && f.name.starts_with("psi") {
                continue;
            }
            assert!(
                bfr >= 90.0,
                "{} {} {}: BFR {bfr:.2} %",
                v.plane.name(),
                v.kind.label(),
                f.name
            );
        }
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test ident_synthetic"
)]
fn table4_from_30_percent_off_with_noise() {
    let r = run(&synthetic(1)).unwrap();
    let truth = Params::default();
    // The anchors are known, every other parameter started 30 % off.
    for row in &r.rows {
        let t = row.param.get(&truth);
        match row.status {
            Status::Fixed => assert_eq!(row.estimate, t),
            _ => assert!(rel(row.initial, t) > 0.29, "{} start", row.param.name()),
        }
    }
    for q in [
        Param::Jb,
        Param::Jw,
        Param::Gx,
        Param::Gy,
        Param::Gz,
        Param::Bvk,
    ] {
        assert_eq!(r.row(q).unwrap().status, Status::Identified, "{}", q.name());
    }
    for row in &r.rows {
        let se = row.std_error.unwrap_or(0.0);
        let err = rel(row.estimate, row.param.get(&truth));
        match row.status {
            // Identified means a relative standard error up to 1 %, so 3 % is a 3-sigma bound.
            Status::Identified => assert!(err < 0.03, "{}: {:.3} %", row.param.name(), 100.0 * err),
            Status::Weak => assert!(
                err * row.estimate < 3.0 * se,
                "{}: {:.3} %",
                row.param.name(),
                100.0 * err
            ),
            Status::Fixed => {}
            Status::Unidentifiable => panic!("{} fixed as unidentifiable", row.param.name()),
        }
    }
    assert_linear_models(&r, 0.02);
    assert_invariants(&r, 0.03);
    assert_validation(&r);
    // The residuals sit at the noise level the weighting estimated.
    assert!(r.sigma2 > 0.2 && r.sigma2 < 2.0, "sigma^2 {}", r.sigma2);
    // The SVD finds the two invariances and nothing else.
    assert_eq!(r.null_directions.len(), 2, "{:?}", r.null_directions);
    assert!(r.scaling_alignment.unwrap() > 0.999);
    assert!(r
        .null_directions
        .iter()
        .any(|d| d.contains("g_z") && d.contains("q_z")));
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test ident_synthetic"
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
    ignore = "slow in debug: cargo test --release --test ident_synthetic"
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
    for plane in [Plane::Yz, Plane::Xz] {
        let est = invariants(&r.params, plane);
        let tru = invariants(&truth, plane);
        assert!(rel(est[1].value, tru[1].value) < 0.03, "M_b l / G");
    }
}
