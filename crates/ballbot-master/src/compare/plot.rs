//! The figure of one scenario on both plants (`ballbot compare`): tilt, ball position, heading
//! and the ball's path seen from above, the planar plant wide and light, the 3-D plant thin.

use crate::MasterError;
use std::path::Path;

use plotters::prelude::*;

use super::Comparison;
use crate::output::{write_in_place, Recording};

const DEG: f64 = 180.0 / std::f64::consts::PI;
const SIZE: (u32, u32) = (1000, 760);

/// One curve: the column on the x axis (None: time), the column on the y axis, its scale and
/// legend, its colour.
struct Curve<'a> {
    x: Option<&'a str>,
    y: &'a str,
    scale: f64,
    legend: &'a str,
    color: RGBColor,
}

/// A curve of one of the two runs (0 planar, 1 3-D) with its points.
type Drawn<'a> = (usize, &'a Curve<'a>, Vec<(f64, f64)>);

struct Panel<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    curves: Vec<Curve<'a>>,
}

/// A reference signal (x_ref, ...) rather than a plant output.
fn is_reference(c: &Curve) -> bool {
    c.y.ends_with("_ref")
}

fn curve<'a>(y: &'a str, scale: f64, color: RGBColor) -> Curve<'a> {
    Curve {
        x: None,
        y,
        scale,
        legend: y,
        color,
    }
}

/// `(x, y)` of one curve of one recording, at most about 1000 points (every k-th row).
fn points(rec: &Recording, c: &Curve) -> Vec<(f64, f64)> {
    let y = rec.column(c.y).unwrap_or_default();
    let x = match c.x {
        Some(name) => rec.column(name).unwrap_or_default(),
        None => rec.time(),
    };
    let every = (y.len() / 1000).max(1);
    x.iter()
        .zip(&y)
        .step_by(every)
        .map(|(a, b)| (*a, b * c.scale))
        .collect()
}

/// Writes `path` (SVG): the scenario on the planar plant and on the 3-D plant.
pub fn plot_comparison(c: &Comparison, path: &Path) -> Result<(), MasterError> {
    let (blue, red, green, grey) = (
        RGBColor(30, 80, 200),
        RGBColor(210, 40, 40),
        RGBColor(30, 150, 60),
        RGBColor(120, 120, 120),
    );
    let panels = [
        Panel {
            title: "tilt",
            x_label: "time [s]",
            y_label: "deg",
            curves: vec![curve("theta_x", DEG, blue), curve("theta_y", DEG, red)],
        },
        Panel {
            title: "ball position",
            x_label: "time [s]",
            y_label: "m",
            curves: vec![
                curve("x_k", 1.0, blue),
                curve("y_k", 1.0, red),
                curve("x_ref", 1.0, grey),
                curve("y_ref", 1.0, grey),
            ],
        },
        Panel {
            title: "heading",
            x_label: "time [s]",
            y_label: "deg",
            curves: vec![
                curve("theta_z", DEG, green),
                curve("theta_z_ref", DEG, grey),
            ],
        },
        Panel {
            title: "ball path seen from above",
            x_label: "x_k [m]",
            y_label: "y_k [m]",
            curves: vec![Curve {
                x: Some("x_k"),
                y: "y_k",
                scale: 1.0,
                legend: "ball",
                color: blue,
            }],
        },
    ];
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| MasterError::Output(format!("cannot create {}: {e}", dir.display())))?;
    }
    let err = |e: &dyn std::fmt::Display| {
        MasterError::Output(format!("plotting {}: {e}", path.display()))
    };
    let mut doc = String::new();
    {
        let root = SVGBackend::with_string(&mut doc, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let s = &c.scenario;
        let title = format!(
            "{}: {} (planar plant wide and light, 3-D plant thin)",
            s.name, s.description
        );
        let root = root
            .titled(&title, ("sans-serif", 13))
            .map_err(|e| err(&e))?;
        let areas = root.split_evenly((2, 2));
        for (panel, area) in panels.iter().zip(areas.iter()) {
            draw_panel(c, panel, area).map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(write_in_place(path, doc.as_bytes())?)
}

fn draw_panel(
    c: &Comparison,
    panel: &Panel,
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    // Curves whose column the loop does not record (a reference without a signal) are left out.
    let present = |rec: &Recording, cv: &Curve| {
        rec.column(cv.y).is_ok() && cv.x.is_none_or(|x| rec.column(x).is_ok())
    };
    // (which run, the curve, its points)
    let mut all: Vec<Drawn> = Vec::new();
    for (k, o) in c.outcomes.iter().enumerate() {
        // A reference is the same signal in both runs: drawn once.
        for cv in panel
            .curves
            .iter()
            .filter(|cv| present(&o.recording, cv) && !(k > 0 && is_reference(cv)))
        {
            all.push((k, cv, points(&o.recording, cv)));
        }
    }
    let bounds = |pick: fn(&(f64, f64)) -> f64| {
        all.iter()
            .flat_map(|(_, _, p)| p.iter().map(pick))
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    let padded = |(lo, hi): (f64, f64)| {
        if !lo.is_finite() {
            return (-1.0, 1.0);
        }
        let pad = if hi - lo < 1e-6 {
            0.5
        } else {
            (hi - lo) * 0.08
        };
        (lo - pad, hi + pad)
    };
    let (x0, x1) = padded(bounds(|p| p.0));
    let (y0, y1) = padded(bounds(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label)
        .y_desc(panel.y_label)
        .draw()
        .map_err(|e| err(&e))?;
    // The planar plant wide and light underneath, the 3-D plant thin on top: where they agree
    // the thin line runs inside the wide one.
    for (k, cv, pts) in all {
        let (style, legend) = if is_reference(cv) {
            (cv.color.stroke_width(1), cv.legend.to_string())
        } else if k == 0 {
            (
                cv.color.mix(0.35).stroke_width(6),
                format!("{} (planar)", cv.legend),
            )
        } else {
            (cv.color.stroke_width(2), format!("{} (3-D)", cv.legend))
        };
        chart
            .draw_series(LineSeries::new(pts, style))
            .map_err(|e| err(&e))?
            .label(legend)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 11))
        .draw()
        .map_err(|e| err(&e))?;
    Ok(())
}
