//! What the project's plots share (scenario panels here, the identification and sweep figures in
//! their crates): tick labels without "-0.0", a legend placed where it covers no data, and curves
//! that coincide with an earlier one told apart instead of hidden under it.

use plotters::chart::{ChartContext, SeriesLabelPosition};
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::drawing::DrawingAreaErrorKind;
use plotters::element::MultiLineText;
use plotters::prelude::DrawingBackend;
use plotters::style::{IntoFont, TextStyle};

/// A chart with two `f64` axes, as every plot of the project draws.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// What building a [`Chart`] gives.
pub type ChartResult<'a, DB> =
    Result<Chart<'a, DB>, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A tick label as plotters formats an `f64` axis, but never "-0.0": a tick at zero computed as
/// a tiny negative multiple of the step is labelled "0.0".
pub fn tick_label(v: &f64) -> String {
    let s = RangedCoordf64::format(v);
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// The font size of legend entries (plotters' default for series labels).
pub const LEGEND_FONT: f64 = 12.0;

/// Pixels plotters puts around the legend's text and before it (its glyph column): the defaults
/// of `configure_series_labels`.
const LEGEND_MARGIN: i32 = 10;
const LEGEND_GLYPHS: i32 = 30;
/// Where plotters puts a corner legend: this far from the plotting area's edges.
const LEGEND_INSET: i32 = 5;

/// The size in pixels of the legend box plotters draws for `labels` (its own estimate of the
/// text, which sets the box it draws).
pub fn legend_size(labels: &[String]) -> (i32, i32) {
    let style: TextStyle = ("sans-serif", LEGEND_FONT).into_font().into();
    let mut text = MultiLineText::<(i32, i32), &str>::new((0, 0), &style);
    for l in labels {
        text.push_line(l.as_str());
    }
    let (w, h) = text.estimate_dimension().unwrap_or((0, 0));
    (w + LEGEND_GLYPHS + 2 * LEGEND_MARGIN, h + 2 * LEGEND_MARGIN)
}

/// A corner of the plotting area, for a legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

impl Corner {
    /// As plotters' `configure_series_labels().position(...)` takes it.
    pub fn position(self) -> SeriesLabelPosition {
        match self {
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
        }
    }
}

/// The box (x0, y0, x1, y1) of a legend of `size` at `corner` of a plotting area of `area` pixels,
/// as plotters lays it out.
fn legend_box(corner: Corner, size: (i32, i32), area: (u32, u32)) -> [i32; 4] {
    let (w, h) = size;
    let (aw, ah) = (area.0 as i32, area.1 as i32);
    let x = match corner {
        Corner::UpperLeft | Corner::LowerLeft => LEGEND_INSET,
        _ => aw - w - LEGEND_INSET,
    };
    let y = match corner {
        Corner::UpperLeft | Corner::UpperRight => LEGEND_INSET,
        _ => ah - h - LEGEND_INSET,
    };
    [x, y, x + w, y + h]
}

/// Whether the segment a-b comes within `pad` pixels of the box `r`.
fn segment_hits(a: (f64, f64), b: (f64, f64), r: [i32; 4], pad: f64) -> bool {
    let (x0, y0, x1, y1) = (
        f64::from(r[0]) - pad,
        f64::from(r[1]) - pad,
        f64::from(r[2]) + pad,
        f64::from(r[3]) + pad,
    );
    // Liang-Barsky clipping of the segment against the box.
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Where a legend goes and the top of the y range that makes room for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegendPlace {
    pub corner: Corner,
    /// The y range's upper end: the one asked for, or higher so that the legend sits above the
    /// data.
    pub y_top: f64,
}

/// Places a legend of `labels` in the first corner of a plotting area of `area` pixels (x range
/// `xs`, y range `ys`) where it covers no point or segment of `curves` (data coordinates; a
/// curve of one point is a marker of `pad` pixels); where every corner would cover data, the
/// y range is raised until the upper right one is free.
pub fn place_legend(
    labels: &[String],
    area: (u32, u32),
    xs: (f64, f64),
    ys: (f64, f64),
    curves: &[Vec<(f64, f64)>],
    pad: f64,
) -> LegendPlace {
    let size = legend_size(labels);
    let (w, h) = (f64::from(area.0), f64::from(area.1));
    let px = |(x, y): (f64, f64), top: f64| {
        ((x - xs.0) / (xs.1 - xs.0) * w, (top - y) / (top - ys.0) * h)
    };
    let covers = |corner, top: f64| {
        let r = legend_box(corner, size, area);
        curves.iter().any(|c| {
            let pts: Vec<(f64, f64)> = c
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&p| px(p, top))
                .collect();
            match pts.as_slice() {
                [] => false,
                [p] => segment_hits(*p, *p, r, pad),
                _ => pts.windows(2).any(|s| segment_hits(s[0], s[1], r, pad)),
            }
        })
    };
    for corner in [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
    ] {
        if !covers(corner, ys.1) {
            return LegendPlace {
                corner,
                y_top: ys.1,
            };
        }
    }
    // Raise the top until the band the legend takes (and a margin) lies above every point.
    let band = (f64::from(size.1 + LEGEND_INSET) + 2.0 * pad + 4.0) / h;
    let data_top = curves
        .iter()
        .flatten()
        .map(|p| p.1)
        .filter(|y| y.is_finite())
        .fold(ys.0, f64::max);
    let y_top = ys.0 + (data_top - ys.0) / (1.0 - band.min(0.6));
    LegendPlace {
        corner: Corner::UpperRight,
        y_top: y_top.max(ys.1),
    }
}

/// For each curve, the first earlier curve it coincides with (every value within `1e-9` of the
/// larger of 1 and the curves' span), so that it can be drawn dashed over it and its legend entry
/// say so, instead of hiding exactly under it.
pub fn same_as_earlier(curves: &[&[f64]]) -> Vec<Option<usize>> {
    let span = curves
        .iter()
        .flat_map(|c| c.iter())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let tol = 1e-9 * (span.1 - span.0).abs().max(1.0);
    (0..curves.len())
        .map(|j| {
            (0..j).find(|&i| {
                curves[i].len() == curves[j].len()
                    && curves[i]
                        .iter()
                        .zip(curves[j])
                        .all(|(a, b)| (a - b).abs() <= tol)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_negative_zero() {
        assert_eq!(tick_label(&-1e-17), "0.0");
        assert_eq!(tick_label(&-0.0), "0.0");
        assert_eq!(tick_label(&-0.5), "-0.5");
        assert_eq!(tick_label(&10.0), "10.0");
        assert_eq!(tick_label(&-0.005), "-0.005");
    }

    #[test]
    fn a_legend_goes_where_no_curve_is_and_else_above_them() {
        let area = (400, 300);
        let labels = vec!["theta_x".to_string(), "theta_y".to_string()];
        // A curve in the upper right: the legend goes upper left.
        let upper_right = vec![vec![(8.0, 0.0), (9.0, 9.0), (10.0, 10.0)]];
        let p = place_legend(&labels, area, (0.0, 10.0), (0.0, 10.0), &upper_right, 2.0);
        assert_eq!(p.corner, Corner::UpperLeft);
        assert_eq!(p.y_top, 10.0);
        // A horizontal line through the top and one through the bottom: every corner is
        // covered, so the range is raised above the data and the legend sits in the new band.
        let both = vec![vec![(0.0, 9.8), (10.0, 9.8)], vec![(0.0, 0.2), (10.0, 0.2)]];
        let p = place_legend(&labels, area, (0.0, 10.0), (0.0, 10.0), &both, 2.0);
        assert_eq!(p.corner, Corner::UpperRight);
        assert!(p.y_top > 10.0, "{p:?}");
        let again = place_legend(&labels, area, (0.0, 10.0), (0.0, p.y_top), &both, 2.0);
        assert_eq!(again.corner, Corner::UpperRight);
        assert_eq!(again.y_top, p.y_top);
    }

    #[test]
    fn coinciding_curves_are_found() {
        let a = [0.0, 1.0, 2.0];
        let b = [0.0, 1.0, 2.0 + 1e-12];
        let c = [0.0, 1.0, 2.5];
        assert_eq!(
            same_as_earlier(&[&a, &c, &b, &c]),
            [None, None, Some(0), Some(1)]
        );
    }
}
