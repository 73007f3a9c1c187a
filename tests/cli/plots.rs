//! The figures the `ballbot` binary writes, read back as SVG (tests/common/svg.rs): no "-0.0"
//! labels, no label clipped at a panel's edge, no legend on a curve, identical curves told apart,
//! a title that says when `--controller` replaced the controller; the sweep's heat map with a
//! readable colour bar, its "no value" colours explained and "stability boundary" only where a
//! run fell, and whole-number histogram counts.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use common::cli::*;
use common::svg::Svg;

const RUN: Duration = Duration::from_secs(120);

/// Runs scenario `name` (with `extra` options) into `out` and reads its plot.
fn scenario_plot(work: &Work, fmus: &Path, name: &str, extra: &[&str]) -> Svg {
    let out = work.path("out");
    let mut args = vec![
        "scenario",
        name,
        "--fmu-dir",
        fmus.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    succeeded(work, &args, RUN);
    Svg::read(&out.join(format!("{name}.svg")))
}

#[test]
fn scenario_plots_have_clean_labels_and_legends_off_the_curves() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    for name in ["balance", "two_loop_lowpass", "heading_tracking", "push"] {
        let svg = scenario_plot(&work, &fmus, name, &[]);
        assert_eq!(svg.legends().len(), 4, "{name}: one legend per panel");
        svg.assert_no_negative_zero(name);
        svg.assert_labels_inside(name);
        svg.assert_legends_off_the_curves(name);
        // The time axis ends with its last tick, whole.
        assert!(
            svg.strings().contains(&"10.0"),
            "{name}: {:?}",
            svg.strings()
        );
    }
}

#[test]
fn identical_curves_are_drawn_dashed_and_named() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    // A y transfer moves wheels 2 and 3 alike; a pure heading step moves all three alike.
    let svg = scenario_plot(&work, &fmus, "balance", &[]);
    let s = svg.strings();
    assert!(
        s.iter().any(|t| t.starts_with("psi_dot_3 (= psi_dot_2")),
        "{s:?}"
    );
    assert!(
        s.contains(&"psi_dot_2"),
        "psi_dot_2 keeps its own entry: {s:?}"
    );
    let svg = scenario_plot(&work, &fmus, "heading_tracking", &[]);
    let s = svg.strings();
    for (copy, of) in [
        ("psi_dot_2", "psi_dot_1"),
        ("psi_dot_3", "psi_dot_1"),
        ("theta_y", "theta_x"),
    ] {
        assert!(
            s.iter().any(|t| t.starts_with(&format!("{copy} (= {of}"))),
            "{copy}: {s:?}"
        );
    }
    // Dashed: many short pieces instead of one polyline.
    assert!(svg.polylines.len() > 100, "{}", svg.polylines.len());
}

#[test]
fn the_title_says_when_another_controller_ran() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    let mine = work.path("mine.fmu");
    std::fs::copy(fmus.join("BalanceController.fmu"), &mine).unwrap();
    let svg = scenario_plot(
        &work,
        &fmus,
        "balance",
        &["--controller", mine.to_str().unwrap(), "--stop", "1"],
    );
    let title = svg.texts[0].text.clone();
    assert!(
        title.contains("controller mine.fmu in place of BalanceController"),
        "{title}"
    );
    assert!(!title.contains("LQR"), "{title}");
    let svg = scenario_plot(&work, &fmus, "balance", &["--stop", "1"]);
    assert!(
        svg.texts[0].text.contains("LQR balancing"),
        "{}",
        svg.texts[0].text
    );
}

/// A sweep file in `work`, run into `work/<name>`; returns the output directory.
fn sweep(work: &Work, fmus: &Path, name: &str, text: &str) -> PathBuf {
    let file = work.path(&format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = work.path(name);
    succeeded(
        work,
        &[
            "sweep",
            file.to_str().unwrap(),
            "--fmu-dir",
            fmus.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        RUN,
    );
    out
}

/// The two-loop transfer over added mass x floor friction, 6 s: nothing falls, the smoothest
/// floor misses the settling criterion.
const NOTHING_FALLS: &str = "scenario = \"two_loop\"\nmode = \"two_loop\"\nheat_map_metric = \"settling_time_s\"\nstop_time = 6.0\n[criteria]\nfall_tilt_deg = 20.0\nrequire_settled = true\n[[grid]]\nname = \"added_mass\"\nfrom = 0.0\nto = 2.0\nsteps = 4\n[[grid]]\nname = \"B_vk\"\nfrom = 0.5\nto = 15.0\nsteps = 4\n";

/// The LQR's tilt gain from twice its value (-40; nominal -18.07) through 0 to +20: the last
/// falls, 0 misses a criterion.
const SOME_FALL: &str = "scenario = \"balance\"\nstop_time = 3.0\nheat_map_metric = \"settling_time_s\"\n[criteria]\nfall_tilt_deg = 20.0\n[[grid]]\nname = \"lqr_K_theta\"\nfrom = -40.0\nto = 20.0\nsteps = 4\n[[grid]]\nname = \"B_vk\"\nfrom = 1.0\nto = 15.0\nsteps = 2\n";

#[test]
fn sweep_figures_explain_their_colours_and_say_stability_only_where_a_run_fell() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    let out = sweep(&work, &fmus, "calm", NOTHING_FALLS);
    let heat = Svg::read(&out.join("heat_map.svg"));
    let s = heat.strings();
    heat.assert_no_negative_zero("heat map");
    heat.assert_labels_inside("heat map");
    assert!(
        !s.iter().any(|t| t.contains("stability")),
        "nothing fell: {s:?}"
    );
    assert!(!s.contains(&"fell over"), "{s:?}");
    // The colour bar is labelled with the metric's name and unit, its ticks readable.
    assert!(s.contains(&"settling time [s]"), "{s:?}");
    assert!(!s.contains(&"settling_time_s"), "{s:?}");
    let ticks: Vec<_> = heat
        .texts
        .iter()
        .filter(|t| t.x > 750.0 && t.text.parse::<f64>().is_ok())
        .collect();
    assert!(ticks.len() >= 3, "colour bar ticks: {s:?}");
    for t in ticks {
        assert!(
            t.size >= 12.0,
            "colour bar tick {:?} at {} px",
            t.text,
            t.size
        );
    }
    // The cells without a value are explained, beside the plot (not on its cells).
    let key = heat
        .texts
        .iter()
        .find(|t| t.text == "no settling time: missed a criterion")
        .unwrap_or_else(|| panic!("{s:?}"));
    assert!(key.x > 750.0, "{key:?}");
    assert!(
        heat.legends().iter().all(|r| r.x > 750.0),
        "no legend box on the cells"
    );

    // Histogram counts are whole numbers.
    let hist = Svg::read(&out.join("histograms.svg"));
    hist.assert_no_negative_zero("histograms");
    hist.assert_labels_inside("histograms");
    let counts: Vec<&str> = hist
        .texts
        .iter()
        .filter(|t| t.anchor == "end" && t.text.parse::<f64>().is_ok())
        .map(|t| t.text.as_str())
        .collect();
    assert!(counts.len() > 6, "{:?}", hist.strings());
    for c in counts {
        assert!(c.parse::<u64>().is_ok(), "a count labelled {c:?}");
    }

    // Where runs fell, the boundary is a stability boundary and the crosses are explained.
    let out = sweep(&work, &fmus, "falls", SOME_FALL);
    let heat = Svg::read(&out.join("heat_map.svg"));
    let s = heat.strings();
    assert!(s.contains(&"stability boundary (ok | not ok)"), "{s:?}");
    assert!(s[0].ends_with("and the stability boundary"), "{s:?}");
    assert!(s.contains(&"fell over"), "{s:?}");
    assert!(s.contains(&"no settling time: fell"), "{s:?}");
}
