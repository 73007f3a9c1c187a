//! A four-panel SVG plot of a recording: tilt, position, heading and wheel speeds.

use std::path::Path;

use plotters::prelude::*;

use super::replace;
use crate::MasterError;
use ballbot_record::plot_style::{place_legend, same_as_earlier, tick_label, ChartResult};
use ballbot_record::Recording;

/// One panel: a title, a y label and (column, scale, legend) curves.
struct Panel<'a> {
    title: &'a str,
    y_label: &'a str,
    curves: Vec<(&'a str, f64, &'a str)>,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Points per curve a panel can show: two (a column's lowest and highest) per pixel column of
/// a panel about this wide. Longer recordings are thinned to this, so a plot's size does not grow
/// with the run's length.
const PANEL_COLUMNS: usize = 500;

/// `(t, y)` thinned to at most `2 * columns` points: the time axis cut into `columns` equal
/// buckets, each kept as its lowest and its highest point, in time order. The drawn envelope is
/// the full curve's (every peak stays); a curve short enough is returned whole.
fn decimate(t: &[f64], y: &[f64], columns: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 2 * columns || columns == 0 {
        return t.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let (t0, t1) = (t[0], t[n - 1]);
    let width = (t1 - t0) / columns as f64;
    let mut out = Vec::with_capacity(2 * columns);
    let mut k = 0;
    while k < n {
        let bucket = (((t[k] - t0) / width) as usize).min(columns - 1);
        let (mut lo, mut hi) = (k, k);
        let mut j = k + 1;
        while j < n && (((t[j] - t0) / width) as usize).min(columns - 1) == bucket {
            if y[j] < y[lo] {
                lo = j;
            }
            if y[j] > y[hi] {
                hi = j;
            }
            j += 1;
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], y[a]));
        if b != a {
            out.push((t[b], y[b]));
        }
        k = j;
    }
    out
}

/// Size of the whole plot, and of the title strip above the 2 x 2 panels.
const SIZE: (u32, u32) = (1000, 760);
const TITLE_HEIGHT: u32 = 30;

/// Writes `path` (SVG) with the standard panels; curves whose column is missing are skipped.
/// The panels are drawn as separate SVG documents on two threads (drawing is most of a short
/// run's plot) and nested into one document.
pub fn plot_scenario(rec: &Recording, title: &str, path: &Path) -> Result<(), MasterError> {
    let panels = [
        Panel {
            title: "tilt",
            y_label: "deg",
            curves: vec![("theta_x", DEG, "theta_x"), ("theta_y", DEG, "theta_y")],
        },
        Panel {
            title: "ball position",
            y_label: "m",
            curves: vec![
                ("x_k", 1.0, "x_k"),
                ("y_k", 1.0, "y_k"),
                ("x_ref", 1.0, "x_ref"),
                ("y_ref", 1.0, "y_ref"),
            ],
        },
        Panel {
            title: "heading",
            y_label: "deg",
            curves: vec![
                ("theta_z", DEG, "theta_z"),
                ("theta_z_ref", DEG, "theta_z_ref"),
            ],
        },
        Panel {
            title: "wheel speeds",
            y_label: "rad/s",
            curves: vec![
                ("psi_dot_1", 1.0, "psi_dot_1"),
                ("psi_dot_2", 1.0, "psi_dot_2"),
                ("psi_dot_3", 1.0, "psi_dot_3"),
            ],
        },
    ];
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| MasterError::Output(format!("cannot create {}: {e}", dir.display())))?;
    }
    let err = |e: String| MasterError::Output(format!("plotting {}: {e}", path.display()));
    let time = rec.time();
    let t_end = time.last().copied().unwrap_or(1.0).max(1e-9);
    let panel_size = (SIZE.0 / 2, (SIZE.1 - TITLE_HEIGHT) / 2);
    let draw = |k: usize| panel_svg(rec, &panels[k], &time, t_end, panel_size);
    let (first, second) = std::thread::scope(|scope| {
        let other = scope.spawn(|| [draw(1), draw(3)]);
        let here = [draw(0), draw(2)];
        (here, other.join())
    });
    let [p0, p2] = first;
    let [p1, p3] = second.map_err(|_| err("a panel's drawing failed".into()))?;
    let mut doc = format!(
        "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\">\n",
        w = SIZE.0,
        h = SIZE.1
    );
    doc.push_str(&nested(
        &title_svg(title, (SIZE.0, TITLE_HEIGHT)).map_err(err)?,
        0,
        0,
    ));
    for (k, svg) in [p0, p1, p2, p3].into_iter().enumerate() {
        let (col, row) = (k as u32 % 2, k as u32 / 2);
        let svg = svg.map_err(err)?;
        doc.push_str(&nested(
            &svg,
            col * panel_size.0,
            TITLE_HEIGHT + row * panel_size.1,
        ));
    }
    doc.push_str("</svg>\n");
    Ok(replace::write_in_place(path, doc.as_bytes())?)
}

/// A whole SVG document (as plotters writes it: no XML declaration) placed at (x, y) inside
/// another: the same element with a position.
fn nested(svg: &str, x: u32, y: u32) -> String {
    match svg.strip_prefix("<svg ") {
        Some(rest) => format!("<svg x=\"{x}\" y=\"{y}\" {rest}"),
        None => svg.to_string(),
    }
}

/// The title strip.
fn title_svg(title: &str, size: (u32, u32)) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        root.titled(title, ("sans-serif", 20))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// One panel as an SVG document of `size`: its curves, a curve that coincides with an earlier one
/// dashed over it (its legend entry says which), and the legend where it covers no curve.
fn panel_svg(
    rec: &Recording,
    panel: &Panel,
    time: &[f64],
    t_end: f64,
    size: (u32, u32),
) -> Result<String, String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let colors = [BLUE, RED, GREEN, MAGENTA];
    let curves: Vec<(Vec<f64>, &str)> = panel
        .curves
        .iter()
        .filter_map(|(col, scale, legend)| {
            rec.column(col)
                .ok()
                .map(|v| (v.iter().map(|x| x * scale).collect(), *legend))
        })
        .collect();
    let same = same_as_earlier(&curves.iter().map(|(v, _)| v.as_slice()).collect::<Vec<_>>());
    let labels: Vec<String> = curves
        .iter()
        .zip(&same)
        .map(|((_, legend), s)| match s {
            Some(i) => format!("{legend} (= {}, dashed)", curves[*i].1),
            None => legend.to_string(),
        })
        .collect();
    let points: Vec<Vec<(f64, f64)>> = curves
        .iter()
        .map(|(v, _)| decimate(time, v, PANEL_COLUMNS))
        .collect();
    let (mut lo, mut hi) = curves
        .iter()
        .flat_map(|(v, _)| v.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    // A flat curve gets a unit-sized window instead of a window of rounding noise.
    let pad = if hi - lo < 1e-6 {
        1.0
    } else {
        (hi - lo) * 0.08
    };
    let (x_range, y_range) = ((0.0, t_end), (lo - pad, hi + pad));
    // The plotting area's size, from the same layout on a scratch document.
    let area_px = {
        let mut scratch = String::new();
        let area = SVGBackend::with_string(&mut scratch, size).into_drawing_area();
        let chart = layout(&area, panel.title, x_range, y_range).map_err(|e| err(&e))?;
        chart.plotting_area().dim_in_pixel()
    };
    let place = place_legend(&labels, area_px, x_range, y_range, &points, 3.0);
    let mut out = String::new();
    {
        let area = SVGBackend::with_string(&mut out, size).into_drawing_area();
        area.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart =
            layout(&area, panel.title, x_range, (y_range.0, place.y_top)).map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(panel.y_label)
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .draw()
            .map_err(|e| err(&e))?;
        let mut repeats = 0;
        for (k, (pts, label)) in points.into_iter().zip(labels).enumerate() {
            let color = colors[k % colors.len()];
            let drawn = if same[k].is_some() {
                // Each further copy with shorter dashes and longer gaps, so that the ones
                // beneath show through.
                let (dash, gap) = [(8, 6), (3, 11), (2, 16)][repeats % 3];
                repeats += 1;
                chart.draw_series(DashedLineSeries::new(pts, dash, gap, color.stroke_width(2)))
            } else {
                chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))
            };
            let dashed = same[k].is_some();
            drawn
                .map_err(|e| err(&e))?
                .label(label)
                .legend(move |(x, y)| {
                    if dashed {
                        PathElement::new(vec![(x, y), (x + 6, y)], color.stroke_width(2))
                    } else {
                        PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                    }
                });
        }
        chart
            .configure_series_labels()
            .position(place.corner.position())
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        area.present().map_err(|e| err(&e))?;
    }
    Ok(out)
}

/// Pixels right of the plotting area: room for half of the last time tick's label, which sits
/// on the area's right edge.
const RIGHT_MARGIN: u32 = 22;

/// A panel's chart: caption, margins, label areas and ranges.
fn layout<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
) -> ChartResult<'a, DB> {
    ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .margin_right(RIGHT_MARGIN)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
}

#[cfg(test)]
mod tests {
    use super::decimate;

    #[test]
    fn decimation_bounds_the_points_and_keeps_every_peak() {
        let n = 100_000;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        let mut y: Vec<f64> = t.iter().map(|t| (7.0 * t).sin()).collect();
        y[31_337] = 5.0;
        y[77_777] = -4.0;
        let d = decimate(&t, &y, 500);
        assert!(d.len() <= 1000, "{}", d.len());
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "time order");
        assert!(d.contains(&(t[31_337], 5.0)) && d.contains(&(t[77_777], -4.0)));
        let (lo, hi) = d
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.1), b.max(p.1))
            });
        assert_eq!((lo, hi), (-4.0, 5.0));
        // A short curve is drawn as it is.
        assert_eq!(decimate(&t[..800], &y[..800], 500).len(), 800);
    }
}
