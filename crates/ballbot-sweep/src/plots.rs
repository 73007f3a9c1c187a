//! The sweep's SVG figures: a 2-D grid's heat map with the boundary of the ok runs; histograms of
//! the metrics and a scatter of the two most influential parameters coloured by outcome.

use std::path::Path;

use ballbot_master::plot_style::{place_legend, tick_label, ChartResult};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

/// A metric's name in a figure: what it is and its unit.
pub fn metric_label(metric: &str) -> &str {
    match metric {
        "peak_tilt_deg" => "peak tilt [deg]",
        "settling_time_s" => "settling time [s]",
        "final_position_error_m" => "final position error [m]",
        "final_heading_error_deg" => "final heading error [deg]",
        "peak_wheel_speed_rad_s" => "peak wheel speed [rad/s]",
        "fall_time_s" => "fall time [s]",
        other => other,
    }
}

/// What a cell's colour or mark means, for the heat map's legend beside the plot.
enum Key {
    Line(RGBColor, u32),
    Cross,
    Circle,
    Fill(RGBAColor),
}

/// The colour of a cell without the metric, by the run's outcome.
fn no_value_color(s: Status) -> RGBAColor {
    outcome_color(s).mix(0.5)
}

/// A heat map of `metric` over a 2-D grid (run = i + nx * j), on a scale from the smallest to
/// the largest value; cells without the metric (not settled, fell, error) in the outcome's paler
/// colour; the edges between ok and not-ok cells as a black line (the stability boundary where a
/// run fell); fallen cells crossed, cells that missed a criterion circled. The colour bar and the
/// key are beside the plot, not on the cells.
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
    let cells_of = |j: usize| (0..nx).map(move |i| (i, j));
    let all_cells: Vec<(usize, usize)> = (0..ny).flat_map(cells_of).collect();
    let ok = |i: usize, j: usize| row_of(i, j).is_some_and(|r| r.status == Status::Ok);
    let mut boundary = Vec::new();
    for &(i, j) in &all_cells {
        if i + 1 < nx && ok(i, j) != ok(i + 1, j) {
            boundary.push(vec![(ex[i + 1], ey[j]), (ex[i + 1], ey[j + 1])]);
        }
        if j + 1 < ny && ok(i, j) != ok(i, j + 1) {
            boundary.push(vec![(ex[i], ey[j + 1]), (ex[i + 1], ey[j + 1])]);
        }
    }
    let marked = |s: Status| {
        all_cells
            .iter()
            .copied()
            .filter(|&(i, j)| row_of(i, j).is_some_and(|r| r.status == s))
            .collect::<Vec<_>>()
    };
    let (fell, failed) = (marked(Status::Fell), marked(Status::Failed));
    // "Stability" only where something fell; otherwise the line is where runs stop meeting the
    // criteria.
    let stability = !fell.is_empty() && !boundary.is_empty();
    let title = if stability {
        format!("{title}, and the stability boundary")
    } else {
        title.to_string()
    };
    let root = SVGBackend::new(path, (1100, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (main, side) = root.split_horizontally(750);
    let mut chart = ChartBuilder::on(&main)
        .caption(&title, ("sans-serif", 18))
        .margin(12)
        .margin_right(24)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(ex[0]..ex[nx], ey[0]..ey[ny])
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(names.0)
        .y_desc(names.1)
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|x| e(&x))?;
    let mut cells = Vec::new();
    let mut keys: Vec<(Key, String)> = Vec::new();
    let mut without: Vec<Status> = Vec::new();
    let mut not_run = false;
    for &(i, j) in &all_cells {
        let color = match row_of(i, j) {
            None => {
                not_run = true;
                WHITE.to_rgba()
            }
            Some(r) => match value(r) {
                Some(v) => scale_color((v - lo) / (hi - lo)).to_rgba(),
                None => {
                    if !without.contains(&r.status) {
                        without.push(r.status);
                    }
                    no_value_color(r.status)
                }
            },
        };
        cells.push(Rectangle::new(
            [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
            color.filled(),
        ));
    }
    chart.draw_series(cells).map_err(|x| e(&x))?;
    if !boundary.is_empty() {
        let what = if stability {
            "stability boundary (ok | not ok)"
        } else {
            "edge of the ok runs (nothing fell)"
        };
        keys.push((Key::Line(BLACK, 4), what.into()));
    }
    chart
        .draw_series(
            boundary
                .into_iter()
                .map(|p| PathElement::new(p, BLACK.stroke_width(4))),
        )
        .map_err(|x| e(&x))?;
    if !fell.is_empty() {
        keys.push((Key::Cross, "fell over".into()));
    }
    chart
        .draw_series(
            fell.iter()
                .map(|&(i, j)| Cross::new((xs[i], ys[j]), 5, BLACK.stroke_width(1))),
        )
        .map_err(|x| e(&x))?;
    if !failed.is_empty() {
        keys.push((Key::Circle, "missed a criterion".into()));
    }
    chart
        .draw_series(
            failed
                .iter()
                .map(|&(i, j)| Circle::new((xs[i], ys[j]), 4, BLACK.stroke_width(1))),
        )
        .map_err(|x| e(&x))?;
    // The metric's name without its unit: "no settling time: missed a criterion".
    let what = metric_label(metric).split(" [").next().unwrap_or(metric);
    for s in Status::ALL.into_iter().filter(|s| without.contains(s)) {
        keys.push((
            Key::Fill(no_value_color(s)),
            format!("no {what}: {}", status_words(s)),
        ));
    }
    if not_run {
        keys.push((Key::Fill(WHITE.to_rgba()), "not in the table".into()));
    }
    let label = metric_label(metric);
    let (bar, key_area) = side.split_vertically(430);
    // The colour bar of the metric.
    let mut cb = ChartBuilder::on(&bar)
        .caption(label, ("sans-serif", 17))
        .margin_top(52)
        .margin_bottom(8)
        .margin_left(12)
        .margin_right(230)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|x| e(&x))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&tick_label)
        .y_label_style(("sans-serif", 16))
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
    draw_keys(&key_area, &keys).map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))
}

/// An outcome in a sentence.
fn status_words(s: Status) -> &'static str {
    match s {
        Status::Ok => "ok",
        Status::Failed => "missed a criterion",
        Status::Fell => "fell",
        Status::Error => "could not run",
    }
}

/// The heat map's key, one entry per line, drawn in `area` beside the plot.
fn draw_keys<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    keys: &[(Key, String)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font =
        TextStyle::from(("sans-serif", 15).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (key, text)) in keys.iter().enumerate() {
        let y = 16 + 24 * k as i32;
        let (x0, x1) = (14, 34);
        match key {
            Key::Line(c, w) => area.draw(&PathElement::new(
                vec![(x0, y), (x1, y)],
                c.stroke_width(*w),
            ))?,
            Key::Cross => area.draw(&Cross::new((24, y), 5, BLACK.stroke_width(1)))?,
            Key::Circle => area.draw(&Circle::new((24, y), 4, BLACK.stroke_width(1)))?,
            Key::Fill(c) => {
                area.draw(&Rectangle::new([(x0, y - 7), (x1, y + 7)], c.filled()))?;
                area.draw(&Rectangle::new(
                    [(x0, y - 7), (x1, y + 7)],
                    BLACK.stroke_width(1),
                ))?
            }
        }
        area.draw(&Text::new(text.as_str(), (44, y), font.clone()))?;
    }
    Ok(())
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
        ("peak_tilt_deg", ""),
        ("settling_time_s", " (settled runs)"),
        ("final_position_error_m", ""),
        ("final_heading_error_deg", ""),
        ("peak_wheel_speed_rad_s", ""),
        ("fall_time_s", " (fallen runs)"),
    ];
    let root = SVGBackend::new(path, (1100, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 18)).map_err(|x| e(&x))?;
    const BINS: usize = 30;
    for (area, (metric, which)) in root.split_evenly((2, 3)).iter().zip(panels) {
        let label = format!("{}{which}", metric_label(metric));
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
            .max(1) as u32;
        // Counts on an integer axis: whole-number ticks, labelled as such.
        let mut chart = ChartBuilder::on(area)
            .caption(&label, ("sans-serif", 14))
            .margin(8)
            .margin_right(20)
            .x_label_area_size(28)
            .y_label_area_size(40)
            .build_cartesian_2d(lo..hi, 0u32..top + (top / 12).max(1))
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .y_desc("runs")
            .x_label_formatter(&tick_label)
            .draw()
            .map_err(|x| e(&x))?;
        let mut bars = Vec::new();
        for (b, c) in counts.iter().enumerate() {
            let x0 = lo + b as f64 * w;
            let mut base = 0u32;
            for (k, s) in Status::ALL.iter().enumerate() {
                if c[k] > 0 {
                    let n = c[k] as u32;
                    bars.push(Rectangle::new(
                        [(x0, base), (x0 + w, base + n)],
                        outcome_color(*s).filled(),
                    ));
                    base += n;
                }
            }
        }
        chart.draw_series(bars).map_err(|x| e(&x))?;
        if values.is_empty() {
            chart
                .plotting_area()
                .draw(&Text::new(
                    "no run has this value",
                    ((lo + hi) / 2.0, top / 2 + 1),
                    TextStyle::from(("sans-serif", 14).into_font())
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(|x| e(&x))?;
        }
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
    let present: Vec<Status> = Status::ALL
        .into_iter()
        .filter(|s| pts.iter().any(|p| p.2 == *s))
        .collect();
    let labels: Vec<String> = present
        .iter()
        .map(|&s| format!("{} ({})", s.name(), pts.iter().filter(|p| p.2 == s).count()))
        .collect();
    const SIZE: (u32, u32) = (860, 700);
    fn layout<'a, DB: DrawingBackend>(
        area: &'a DrawingArea<DB, plotters::coord::Shift>,
        title: &str,
        x: (f64, f64),
        y: (f64, f64),
    ) -> ChartResult<'a, DB> {
        ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .margin_right(24)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
    }
    // The plotting area's size from the same layout on a scratch document, for the legend.
    let area_px = {
        let mut scratch = String::new();
        let area = SVGBackend::with_string(&mut scratch, SIZE).into_drawing_area();
        let c = layout(&area, title, (x0, x1), (y0, y1)).map_err(|x| e(&x))?;
        c.plotting_area().dim_in_pixel()
    };
    let marks: Vec<Vec<(f64, f64)>> = pts.iter().map(|p| vec![(p.0, p.1)]).collect();
    let place = place_legend(&labels, area_px, (x0, x1), (y0, y1), &marks, 4.0);
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let mut chart = layout(&root, title, (x0, x1), (y0, place.y_top)).map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(names.0)
        .y_desc(names.1)
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .draw()
        .map_err(|x| e(&x))?;
    for (s, label) in present.into_iter().zip(labels) {
        let c = outcome_color(s);
        chart
            .draw_series(
                pts.iter()
                    .filter(|p| p.2 == s)
                    .map(|p| Circle::new((p.0, p.1), 3, c.filled())),
            )
            .map_err(|x| e(&x))?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 8, y), 4, c.filled()));
    }
    chart
        .configure_series_labels()
        .position(place.corner.position())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))
}
