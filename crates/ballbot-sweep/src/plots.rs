//! The sweep's SVG figures: a 2-D grid's heat map with the stability boundary; histograms of the
//! metrics and a scatter of the two most influential parameters coloured by outcome.

use std::path::Path;

use plotters::prelude::*;

use crate::row::{Status, SweepRow};

fn err(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> String + '_ {
    move |e| format!("plotting {}: {e}", path.display())
}

/// The colour of an outcome.
fn outcome_color(s: Status) -> RGBColor {
    match s {
        Status::Ok => RGBColor(40, 150, 60),
        Status::Failed => RGBColor(240, 150, 20),
        Status::Fell => RGBColor(210, 30, 30),
        Status::Error => RGBColor(120, 120, 120),
    }
}

/// Blue (0) to yellow (1), a readable sequential scale.
fn scale_color(x: f64) -> RGBColor {
    let x = x.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * x).round() as u8;
    RGBColor(lerp(40.0, 250.0), lerp(40.0, 230.0), lerp(140.0, 40.0))
}

/// Cell edges around sorted axis values: midpoints, and half a spacing beyond the ends.
fn edges(v: &[f64]) -> Vec<f64> {
    if v.len() == 1 {
        return vec![v[0] - 0.5, v[0] + 0.5];
    }
    let mut e = vec![v[0] - (v[1] - v[0]) / 2.0];
    e.extend(v.windows(2).map(|w| (w[0] + w[1]) / 2.0));
    e.push(v[v.len() - 1] + (v[v.len() - 1] - v[v.len() - 2]) / 2.0);
    e
}

/// A heat map of `metric` over a 2-D grid (run = i + nx * j), on a scale from the smallest to
/// the largest value; cells without the metric (not settled, fell, error) in the outcome's colour;
/// the stability boundary as a black line between ok and not-ok cells; fallen cells crossed.
pub fn heat_map(
    path: &Path,
    names: (&str, &str),
    axes: (&[f64], &[f64]),
    rows: &[SweepRow],
    metric: &str,
    title: &str,
) -> Result<(), String> {
    let e = err(path);
    let (xs, ys) = axes;
    let (nx, ny) = (xs.len(), ys.len());
    let (ex, ey) = (edges(xs), edges(ys));
    let by_run: std::collections::BTreeMap<usize, &SweepRow> =
        rows.iter().map(|r| (r.run, r)).collect();
    let row_of = |i: usize, j: usize| by_run.get(&(i + nx * j)).copied();
    let value = |r: &SweepRow| {
        r.metrics
            .as_ref()
            .and_then(|m| m.quantity(metric))
            .filter(|v| v.is_finite())
    };
    let (lo, hi) = rows
        .iter()
        .filter_map(value)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let (lo, hi) = if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo < 1e-12 {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    };
    let root = SVGBackend::new(path, (900, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (main, bar) = root.split_horizontally(790);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(ex[0]..ex[nx], ey[0]..ey[ny])
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(names.0)
        .y_desc(names.1)
        .draw()
        .map_err(|x| e(&x))?;
    let ok = |i: usize, j: usize| row_of(i, j).is_some_and(|r| r.status == Status::Ok);
    let mut cells = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let color = match row_of(i, j) {
                None => WHITE.to_rgba(),
                Some(r) => match value(r) {
                    Some(v) => scale_color((v - lo) / (hi - lo)).to_rgba(),
                    None => outcome_color(r.status).mix(0.5),
                },
            };
            cells.push(Rectangle::new(
                [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                color.filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(|x| e(&x))?;
    let mut boundary = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx && ok(i, j) != ok(i + 1, j) {
                boundary.push(vec![(ex[i + 1], ey[j]), (ex[i + 1], ey[j + 1])]);
            }
            if j + 1 < ny && ok(i, j) != ok(i, j + 1) {
                boundary.push(vec![(ex[i], ey[j + 1]), (ex[i + 1], ey[j + 1])]);
            }
        }
    }
    chart
        .draw_series(
            boundary
                .into_iter()
                .map(|p| PathElement::new(p, BLACK.stroke_width(4))),
        )
        .map_err(|x| e(&x))?
        .label("stability boundary (ok | not ok)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK.stroke_width(4)));
    let marked = |s: Status| {
        (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .filter(move |&(i, j)| row_of(i, j).is_some_and(|r| r.status == s))
            .collect::<Vec<_>>()
    };
    chart
        .draw_series(
            marked(Status::Fell)
                .into_iter()
                .map(|(i, j)| Cross::new((xs[i], ys[j]), 5, BLACK.stroke_width(1))),
        )
        .map_err(|x| e(&x))?
        .label("fell over")
        .legend(|(x, y)| Cross::new((x + 8, y), 5, BLACK.stroke_width(1)));
    chart
        .draw_series(
            marked(Status::Failed)
                .into_iter()
                .map(|(i, j)| Circle::new((xs[i], ys[j]), 4, BLACK.stroke_width(1))),
        )
        .map_err(|x| e(&x))?
        .label("missed a criterion")
        .legend(|(x, y)| Circle::new((x + 8, y), 4, BLACK.stroke_width(1)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(&x))?;
    // The colour bar of the metric.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(50)
        .margin_bottom(52)
        .margin_right(8)
        .y_label_area_size(50)
        .caption(metric, ("sans-serif", 11))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|x| e(&x))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .draw()
        .map_err(|x| e(&x))?;
    cb.draw_series((0..100).map(|k| {
        let (a, b) = (k as f64 / 100.0, (k + 1) as f64 / 100.0);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            scale_color(a).filled(),
        )
    }))
    .map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))
}

/// Where two plants agree about success, over a 2-D grid (run = i + nx * j): each cell in the
/// colour of the pair of outcomes (both ok, both not, only the first ok, only the second ok),
/// the second plant's falls crossed and its missed criteria circled.
pub fn disagreement_map(
    path: &Path,
    names: (&str, &str),
    axes: (&[f64], &[f64]),
    plants: (&str, &str),
    rows: (&[SweepRow], &[SweepRow]),
    title: &str,
) -> Result<(), String> {
    let e = err(path);
    let (xs, ys) = axes;
    let (nx, ny) = (xs.len(), ys.len());
    let (ex, ey) = (edges(xs), edges(ys));
    let index = |rows: &[SweepRow]| -> std::collections::BTreeMap<usize, Status> {
        rows.iter().map(|r| (r.run, r.status)).collect()
    };
    let (first, second) = (index(rows.0), index(rows.1));
    let classes = [
        ("both ok".to_string(), RGBColor(120, 200, 130)),
        ("neither ok".to_string(), RGBColor(170, 170, 170)),
        (format!("only {} ok", plants.0), RGBColor(220, 50, 40)),
        (format!("only {} ok", plants.1), RGBColor(60, 110, 220)),
    ];
    let class = |run: usize| -> Option<usize> {
        let (a, b) = (first.get(&run)?, second.get(&run)?);
        Some(match (*a == Status::Ok, *b == Status::Ok) {
            (true, true) => 0,
            (false, false) => 1,
            (true, false) => 2,
            (false, true) => 3,
        })
    };
    let root = SVGBackend::new(path, (1000, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    // The legend in a strip of its own, so that it hides no cell.
    let (main, side) = root.split_horizontally(790);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(ex[0]..ex[nx], ey[0]..ey[ny])
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(names.0)
        .y_desc(names.1)
        .draw()
        .map_err(|x| e(&x))?;
    for (k, (_, color)) in classes.iter().enumerate() {
        let cells: Vec<Rectangle<(f64, f64)>> = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .filter(|&(i, j)| class(i + nx * j) == Some(k))
            .map(|(i, j)| Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], color.filled()))
            .collect();
        chart.draw_series(cells).map_err(|x| e(&x))?;
    }
    let marked = |s: Status| {
        (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .filter(|&(i, j)| second.get(&(i + nx * j)) == Some(&s))
            .collect::<Vec<_>>()
    };
    chart
        .draw_series(
            marked(Status::Fell)
                .into_iter()
                .map(|(i, j)| Cross::new((xs[i], ys[j]), 5, BLACK.stroke_width(1))),
        )
        .map_err(|x| e(&x))?;
    chart
        .draw_series(
            marked(Status::Failed)
                .into_iter()
                .map(|(i, j)| Circle::new((xs[i], ys[j]), 4, BLACK.stroke_width(1))),
        )
        .map_err(|x| e(&x))?;
    let font = ("sans-serif", 13).into_font();
    let mut y = 80;
    for (label, color) in &classes {
        side.draw(&Rectangle::new([(8, y - 6), (22, y + 6)], color.filled()))
            .map_err(|x| e(&x))?;
        side.draw(&Text::new(label.clone(), (30, y - 7), font.clone()))
            .map_err(|x| e(&x))?;
        y += 26;
    }
    side.draw(&Cross::new((15, y), 5, BLACK.stroke_width(1)))
        .map_err(|x| e(&x))?;
    side.draw(&Text::new(
        format!("{} fell over", plants.1),
        (30, y - 7),
        font.clone(),
    ))
    .map_err(|x| e(&x))?;
    y += 26;
    side.draw(&Circle::new((15, y), 4, BLACK.stroke_width(1)))
        .map_err(|x| e(&x))?;
    side.draw(&Text::new(
        format!("{} missed a criterion", plants.1),
        (30, y - 7),
        font,
    ))
    .map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))
}

/// Histograms of the metrics, one panel each, bars stacked by outcome.
pub fn histograms(path: &Path, rows: &[SweepRow], title: &str) -> Result<(), String> {
    let e = err(path);
    let panels = [
        ("peak_tilt_deg", "peak tilt [deg]"),
        ("settling_time_s", "settling time [s] (settled runs)"),
        ("final_position_error_m", "final position error [m]"),
        ("final_heading_error_deg", "final heading error [deg]"),
        ("peak_wheel_speed_rad_s", "peak wheel speed [rad/s]"),
        ("fall_time_s", "fall time [s] (fallen runs)"),
    ];
    let root = SVGBackend::new(path, (1100, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 18)).map_err(|x| e(&x))?;
    const BINS: usize = 30;
    for (area, (metric, label)) in root.split_evenly((2, 3)).iter().zip(panels) {
        let values: Vec<(f64, Status)> = rows
            .iter()
            .filter_map(|r| Some((r.metrics.as_ref()?.quantity(metric)?, r.status)))
            .filter(|(v, _)| v.is_finite())
            .collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (v, _)| {
                (a.min(*v), b.max(*v))
            });
        let (lo, hi) = if !lo.is_finite() {
            (0.0, 1.0)
        } else if hi - lo < 1e-12 {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        };
        let w = (hi - lo) / BINS as f64;
        let mut counts = vec![[0usize; 4]; BINS];
        for (v, s) in &values {
            let b = (((v - lo) / w) as usize).min(BINS - 1);
            counts[b][Status::ALL.iter().position(|x| x == s).unwrap_or(3)] += 1;
        }
        let top = counts
            .iter()
            .map(|c| c.iter().sum::<usize>())
            .max()
            .unwrap_or(0)
            .max(1);
        let mut chart = ChartBuilder::on(area)
            .caption(label, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(40)
            .build_cartesian_2d(lo..hi, 0.0..top as f64 * 1.08)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .y_desc("runs")
            .draw()
            .map_err(|x| e(&x))?;
        let mut bars = Vec::new();
        for (b, c) in counts.iter().enumerate() {
            let x0 = lo + b as f64 * w;
            let mut base = 0usize;
            for (k, s) in Status::ALL.iter().enumerate() {
                if c[k] > 0 {
                    bars.push(Rectangle::new(
                        [(x0, base as f64), (x0 + w, (base + c[k]) as f64)],
                        outcome_color(*s).filled(),
                    ));
                    base += c[k];
                }
            }
        }
        chart.draw_series(bars).map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))
}

/// The runs over two parameters, each point coloured by its outcome.
pub fn scatter(
    path: &Path,
    names: (&str, &str),
    columns: (usize, usize),
    rows: &[SweepRow],
    title: &str,
) -> Result<(), String> {
    let e = err(path);
    let pts: Vec<(f64, f64, Status)> = rows
        .iter()
        .map(|r| (r.values[columns.0], r.values[columns.1], r.status))
        .filter(|(a, b, _)| a.is_finite() && b.is_finite())
        .collect();
    let range = |f: &dyn Fn(&(f64, f64, Status)) -> f64| {
        let (lo, hi) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(f(p)), b.max(f(p)))
            });
        if !lo.is_finite() {
            (0.0, 1.0)
        } else {
            let pad = ((hi - lo) * 0.05).max(1e-9 * lo.abs().max(1.0));
            (lo - pad, hi + pad)
        }
    };
    let (x0, x1) = range(&|p| p.0);
    let (y0, y1) = range(&|p| p.1);
    let root = SVGBackend::new(path, (860, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(names.0)
        .y_desc(names.1)
        .draw()
        .map_err(|x| e(&x))?;
    for s in Status::ALL {
        let c = outcome_color(s);
        let n = pts.iter().filter(|p| p.2 == s).count();
        chart
            .draw_series(
                pts.iter()
                    .filter(|p| p.2 == s)
                    .map(|p| Circle::new((p.0, p.1), 3, c.filled())),
            )
            .map_err(|x| e(&x))?
            .label(format!("{} ({n})", s.name()))
            .legend(move |(x, y)| Circle::new((x + 8, y), 4, c.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))
}
