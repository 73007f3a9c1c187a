//! An SVG file as the plot tests read it: the text labels, rectangles and polylines plotters
//! writes, each with the nested `<svg>` (a panel) it sits in and its coordinates in that panel,
//! and the checks every figure must pass (no "-0.0" label, no label beyond its panel, no legend
//! on a curve).
#![allow(dead_code)]

use quick_xml::events::{BytesStart, Event};

/// A nested `<svg>` (the outermost document is panel 0).
#[derive(Clone, Debug)]
pub struct Panel {
    pub width: f64,
    pub height: f64,
}

#[derive(Clone, Debug)]
pub struct Text {
    pub panel: usize,
    pub x: f64,
    pub y: f64,
    pub anchor: String,
    pub size: f64,
    pub rotated: bool,
    pub text: String,
}

#[derive(Clone, Debug)]
pub struct Rect {
    pub panel: usize,
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
    pub fill: String,
    pub stroke: String,
}

#[derive(Clone, Debug)]
pub struct Polyline {
    pub panel: usize,
    pub points: Vec<(f64, f64)>,
}

#[derive(Clone, Debug, Default)]
pub struct Svg {
    pub panels: Vec<Panel>,
    pub texts: Vec<Text>,
    pub rects: Vec<Rect>,
    pub polylines: Vec<Polyline>,
}

fn attr(e: &BytesStart, key: &str) -> Option<String> {
    e.attributes()
        .filter_map(|a| a.ok())
        .find(|a| a.key.as_ref() == key.as_bytes())
        .map(|a| a.unescape_value().unwrap().into_owned())
}

fn num(e: &BytesStart, key: &str) -> f64 {
    attr(e, key).and_then(|v| v.parse().ok()).unwrap_or(0.0)
}

impl Svg {
    pub fn parse(text: &str) -> Svg {
        let mut svg = Svg::default();
        let mut r = quick_xml::Reader::from_str(text);
        // Panels open at this point, innermost last.
        let mut open: Vec<usize> = Vec::new();
        let mut in_text: Option<Text> = None;
        loop {
            let ev = r.read_event().expect("well-formed SVG");
            match ev {
                Event::Eof => break,
                Event::Start(ref e) | Event::Empty(ref e) => {
                    let empty = matches!(ev, Event::Empty(_));
                    let here = *open.last().unwrap_or(&0);
                    match e.name().as_ref() {
                        b"svg" => {
                            svg.panels.push(Panel {
                                width: num(e, "width"),
                                height: num(e, "height"),
                            });
                            if !empty {
                                open.push(svg.panels.len() - 1);
                            }
                        }
                        b"text" => {
                            in_text = Some(Text {
                                panel: here,
                                x: num(e, "x"),
                                y: num(e, "y"),
                                anchor: attr(e, "text-anchor").unwrap_or_else(|| "start".into()),
                                size: num(e, "font-size"),
                                rotated: attr(e, "transform").is_some(),
                                text: String::new(),
                            })
                        }
                        b"rect" => svg.rects.push(Rect {
                            panel: here,
                            x: num(e, "x"),
                            y: num(e, "y"),
                            w: num(e, "width"),
                            h: num(e, "height"),
                            fill: attr(e, "fill").unwrap_or_default(),
                            stroke: attr(e, "stroke").unwrap_or_default(),
                        }),
                        b"polyline" => {
                            let points = attr(e, "points")
                                .unwrap_or_default()
                                .split_whitespace()
                                .filter_map(|p| {
                                    let (x, y) = p.split_once(',')?;
                                    Some((x.parse().ok()?, y.parse().ok()?))
                                })
                                .collect();
                            svg.polylines.push(Polyline {
                                panel: here,
                                points,
                            })
                        }
                        _ => {}
                    }
                }
                Event::Text(t) => {
                    if let Some(txt) = in_text.as_mut() {
                        txt.text.push_str(t.unescape().unwrap().trim());
                    }
                }
                Event::End(e) => match e.name().as_ref() {
                    b"svg" => {
                        open.pop();
                    }
                    b"text" => svg.texts.extend(in_text.take()),
                    _ => {}
                },
                _ => {}
            }
        }
        svg
    }

    pub fn read(path: &std::path::Path) -> Svg {
        Svg::parse(&std::fs::read_to_string(path).unwrap())
    }

    /// Every text, as one string each.
    pub fn strings(&self) -> Vec<&str> {
        self.texts.iter().map(|t| t.text.as_str()).collect()
    }

    /// The legend boxes: plotters' black border rectangles drawn without fill.
    pub fn legends(&self) -> Vec<&Rect> {
        self.rects
            .iter()
            .filter(|r| r.fill == "none" && r.stroke == "#000000")
            .collect()
    }

    /// No tick or other label reads "-0", "-0.0", ...
    pub fn assert_no_negative_zero(&self, what: &str) {
        for t in &self.texts {
            let s = t.text.as_str();
            let zero = s
                .strip_prefix('-')
                .is_some_and(|r| !r.is_empty() && r.chars().all(|c| c == '0' || c == '.'));
            assert!(!zero, "{what}: the label {s:?}");
        }
    }

    /// Every horizontal label lies inside its panel: its width estimated at 0.6 em per character
    /// (about the average advance of DejaVu Sans, which SVG renderers use for sans-serif), placed
    /// by its anchor.
    pub fn assert_labels_inside(&self, what: &str) {
        for t in self
            .texts
            .iter()
            .filter(|t| !t.rotated && !t.text.is_empty())
        {
            let w = 0.6 * t.size * t.text.chars().count() as f64;
            let (x0, x1) = match t.anchor.as_str() {
                "middle" => (t.x - w / 2.0, t.x + w / 2.0),
                "end" => (t.x - w, t.x),
                _ => (t.x, t.x + w),
            };
            let width = self.panels[t.panel].width;
            assert!(
                x0 >= -0.5 && x1 <= width + 0.5,
                "{what}: {:?} spans x {x0:.1}..{x1:.1}, beyond its panel of width {width}",
                t.text
            );
        }
    }

    /// No legend box covers a curve of its panel (the glyphs drawn inside the box, in its left
    /// 40 pixels, are not curves).
    pub fn assert_legends_off_the_curves(&self, what: &str) {
        for box_ in self.legends() {
            let inside = |&(x, y): &(f64, f64)| {
                x > box_.x && x < box_.x + box_.w && y > box_.y && y < box_.y + box_.h
            };
            for p in self.polylines.iter().filter(|p| p.panel == box_.panel) {
                let glyph = p.points.iter().all(|q| inside(q) && q.0 < box_.x + 40.0);
                if glyph {
                    continue;
                }
                let hit = p.points.iter().any(inside)
                    || p.points.windows(2).any(|s| crosses(s[0], s[1], box_));
                assert!(
                    !hit,
                    "{what}: the legend at ({}, {}) {}x{} of panel {} covers a curve",
                    box_.x, box_.y, box_.w, box_.h, box_.panel
                );
            }
        }
    }
}

/// Whether the segment a-b passes through the inside of `r` (Liang-Barsky clipping).
fn crosses(a: (f64, f64), b: (f64, f64), r: &Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x),
        (dx, r.x + r.w - a.0),
        (-dy, a.1 - r.y),
        (dy, r.y + r.h - a.1),
    ] {
        if p == 0.0 {
            if q <= 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 >= t1 {
                return false;
            }
        }
    }
    true
}
