//! Fig. 20/21-style plots: measured against simulated outputs of one plane, as SVG text (plotters'
//! SVG backend needs no font files). The `ballbot` command writes it next to a CSV of the same
//! curves ([`crate::validation::to_recording`]).

use crate::plane::CHANNELS;
use crate::validation::PlaneValidation;
use crate::IdentError;
use ballbot_record::plot_style::{place_legend, tick_label, ChartResult};
use plotters::prelude::*;

/// The SVG of three panels (tilt or heading, rate, wheel angle), measured in blue, simulated in red.
pub fn validation_svg(v: &PlaneValidation) -> Result<String, IdentError> {
    let mut svg = String::new();
    draw_validation(&mut svg, v)?;
    Ok(svg)
}

/// Draws `v` into `svg`; the backend holds the string until it is dropped at the end.
fn draw_validation(svg: &mut String, v: &PlaneValidation) -> Result<(), IdentError> {
    let err = |e: &dyn std::fmt::Display| {
        IdentError::Output(format!(
            "plotting the {}-plane validation ({}): {e}",
            v.plane.name(),
            v.kind.label()
        ))
    };
    let names = v.plane.channel_names();
    let deg = 180.0 / std::f64::consts::PI;
    // Angles and rates in degrees as in the paper's figures; the wheel angle in rad.
    let scales = [deg, deg, 1.0];
    let units = ["deg", "deg/s", "rad"];
    let root = SVGBackend::with_string(svg, (1000, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let title = format!(
        "{}-plane validation ({}): measured vs simulated",
        v.plane.name(),
        v.kind.label()
    );
    let root = root
        .titled(&title, ("sans-serif", 20))
        .map_err(|e| err(&e))?;
    let t0 = v.time.first().copied().unwrap_or(0.0);
    let t1 = v.time.last().copied().unwrap_or(1.0).max(t0 + 1e-9);
    for (c, area) in root.split_evenly((CHANNELS, 1)).iter().enumerate() {
        let m: Vec<f64> = v.measured[c].iter().map(|x| x * scales[c]).collect();
        let s: Vec<f64> = v.simulated[c].iter().map(|x| x * scales[c]).collect();
        let (lo, hi) = m
            .iter()
            .chain(&s)
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let (lo, hi) = if lo.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (-1.0, 1.0)
        };
        let pad = 0.08 * (hi - lo);
        let fit = &v.fits[c];
        // The RMSE in the unit of the axis below it (the fit's own unit scaled as the curves).
        let caption = format!(
            "{}: BFR {} %, RMSE {:.3e} {}",
            names[c],
            fit.bfr.map_or("-".to_string(), |b| format!("{b:.1}")),
            fit.rmse * scales[c],
            units[c]
        );
        let (xs, ys) = ((t0, t1), (lo - pad, hi + pad));
        // The legend goes where it covers no curve (above them if need be), placed on the
        // plotting area's size from the same layout on a scratch document.
        let area_px = {
            let mut scratch = String::new();
            let probe =
                SVGBackend::with_string(&mut scratch, area.dim_in_pixel()).into_drawing_area();
            let chart = layout(&probe, &caption, xs, ys).map_err(|e| err(&e))?;
            chart.plotting_area().dim_in_pixel()
        };
        let curves: Vec<Vec<(f64, f64)>> = [&m, &s]
            .iter()
            .map(|vals| v.time.iter().copied().zip(vals.iter().copied()).collect())
            .collect();
        let labels = ["measured".to_string(), "simulated".to_string()];
        let place = place_legend(&labels, area_px, xs, ys, &curves, 2.0);
        let mut chart = layout(area, &caption, xs, (ys.0, place.y_top)).map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(units[c])
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .draw()
            .map_err(|e| err(&e))?;
        for (vals, color, label) in [(&m, BLUE, "measured"), (&s, RED, "simulated")] {
            chart
                .draw_series(LineSeries::new(
                    v.time.iter().copied().zip(vals.iter().copied()),
                    color.stroke_width(1),
                ))
                .map_err(|e| err(&e))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(place.corner.position())
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

/// A panel's chart: caption, margins (room on the right for the last time tick's label), label
/// areas and ranges.
fn layout<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    x: (f64, f64),
    y: (f64, f64),
) -> ChartResult<'a, DB> {
    ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(8)
        .margin_right(22)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::fits;
    use crate::plane::PlaneModel;
    use crate::validation::ValidationKind;

    #[test]
    fn svg_has_the_title_the_legend_and_the_fit_measures() {
        let time: Vec<f64> = (0..50).map(|k| 0.008 * k as f64).collect();
        let measured: [Vec<f64>; CHANNELS] =
            std::array::from_fn(|c| time.iter().map(|t| (t * (c + 1) as f64).sin()).collect());
        let simulated = measured.clone();
        let names = PlaneModel::Xz.channel_names();
        let v = PlaneValidation {
            plane: PlaneModel::Xz,
            kind: ValidationKind::FreeRun,
            fits: fits(&names, &measured, &simulated).unwrap(),
            time,
            measured,
            simulated,
        };
        let svg = validation_svg(&v).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for part in [
            "xz-plane validation (free run)",
            "measured",
            "simulated",
            "theta_y: BFR 100.0 %",
        ] {
            assert!(svg.contains(part), "{part} missing");
        }
        // Each caption gives the RMSE in the unit of its axis (deg for angles, as plotted).
        for (name, unit) in [("theta_y", "deg"), ("omega_y", "deg/s"), ("psi_y", "rad")] {
            let k = svg
                .find(&format!("{name}: BFR"))
                .unwrap_or_else(|| panic!("{name}"));
            let caption = svg[k..k + svg[k..].find('<').unwrap()].trim();
            assert!(caption.ends_with(&format!(" {unit}")), "{caption}");
        }
        assert!(!svg.contains("\n-0.0\n"), "a -0.0 tick label");
    }
}
