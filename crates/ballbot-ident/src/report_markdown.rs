//! Parts of a [`Report`] as Markdown, for the documents that quote an identification's numbers:
//! `ballbot identify --markdown SECTION` prints one, and `tests/docs/doc_numbers.rs` checks every
//! block of README.md and docs/ that a `<!-- ballbot ... -->` line says it came from against what
//! that command prints now (docs/IDENTIFICATION.md, "Numbers in the documents").

use crate::procedure::ParamStatus;
use crate::report::{ParamRow, Report};
use crate::validation::ValidationKind;

/// The parts of a report that [`Report::markdown`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// One sentence: how close the identified parameters, A and B came, and the validation BFR.
    Summary,
    /// The parameter table.
    Parameters,
    /// sigma^2, the linear models' errors and the heading gain's.
    Fit,
    /// BFR / RMSE of every plane, channel and simulation on the validation data.
    Validation,
}

impl Section {
    /// Every section with the name `--markdown` takes.
    pub const NAMED: [(&'static str, Section); 4] = [
        ("summary", Section::Summary),
        ("parameters", Section::Parameters),
        ("fit", Section::Fit),
        ("validation", Section::Validation),
    ];
}

impl std::str::FromStr for Section {
    type Err = String;
    fn from_str(s: &str) -> Result<Section, String> {
        Section::NAMED
            .iter()
            .find(|(n, _)| *n == s)
            .map(|&(_, k)| k)
            .ok_or_else(|| {
                let names: Vec<&str> = Section::NAMED.iter().map(|(n, _)| *n).collect();
                format!("unknown section {s:?} (one of {})", names.join(", "))
            })
    }
}

/// `v` with `digits` significant digits, in plain notation between 1e-3 and 1e5.
fn sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&magnitude) {
        return format!("{v:.*e}", digits.saturating_sub(1));
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A percentage with two decimals, three below 0.1 % (so that a small one does not read 0.00).
fn percent(p: f64) -> String {
    let decimals = if p.abs() < 0.1 { 3 } else { 2 };
    format!("{p:.decimals$} %")
}

/// The relative error of `e` against `t`, signed, as [`percent`] writes it.
fn rel_error(e: f64, t: f64) -> String {
    let p = 100.0 * (e / t - 1.0);
    let s = percent(p);
    if p >= 0.0 {
        format!("+{s}")
    } else {
        s
    }
}

/// `v` with at most `digits` significant digits and no trailing zeros (a true value as given).
fn short(v: f64, digits: usize) -> String {
    let s = sig(v, digits);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn is_estimated(r: &ParamRow) -> bool {
    matches!(r.status, ParamStatus::Identified | ParamStatus::Weak)
}

impl Report {
    /// `section` as Markdown (no trailing newline).
    pub fn markdown(&self, section: Section) -> String {
        match section {
            Section::Summary => self.md_summary(),
            Section::Parameters => self.md_parameters(),
            Section::Fit => self.md_fit(),
            Section::Validation => self.md_validation(),
        }
    }

    fn md_parameters(&self) -> String {
        let truth = self.rows.iter().any(|r| r.truth.is_some());
        let mut out = String::from("| parameter | initial | estimate | std. error | status |");
        out.push_str(if truth { " true | error |\n" } else { "\n" });
        out.push_str(if truth {
            "|---|---|---|---|---|---|---|"
        } else {
            "|---|---|---|---|---|"
        });
        for r in &self.rows {
            let se = r.std_error.map_or("-".to_string(), |s| {
                format!("{} ({})", sig(s, 2), percent(100.0 * s / r.estimate.abs()))
            });
            out.push_str(&format!(
                "\n| {} [{}] | {} | {} | {se} | {} |",
                r.param.name(),
                r.param.unit(),
                sig(r.initial, 4),
                sig(r.estimate, 4),
                r.status.label()
            ));
            if let Some(t) = r.truth {
                let err = if is_estimated(r) {
                    rel_error(r.estimate, t)
                } else {
                    String::new()
                };
                out.push_str(&format!(" {} | {err} |", short(t, 6)));
            }
        }
        out
    }

    /// The relative errors of A21, A24, A41, A44, B2, B4 of a plane, as written.
    fn linear_errors(&self) -> Vec<(String, Vec<String>)> {
        self.linear
            .iter()
            .filter_map(|l| {
                let (at, bt) = l.truth?;
                let entries = [
                    ("A21", l.a[(1, 0)], at[(1, 0)]),
                    ("A24", l.a[(1, 3)], at[(1, 3)]),
                    ("A41", l.a[(3, 0)], at[(3, 0)]),
                    ("A44", l.a[(3, 3)], at[(3, 3)]),
                    ("B2", l.b[1], bt[1]),
                    ("B4", l.b[3], bt[3]),
                ];
                Some((
                    l.plane.name().to_string(),
                    entries
                        .iter()
                        .map(|(n, e, t)| format!("{n} {}", rel_error(*e, *t)))
                        .collect(),
                ))
            })
            .collect()
    }

    /// The largest relative error of A and B over the vertical planes [%].
    fn linear_worst(&self) -> Option<f64> {
        self.linear
            .iter()
            .filter_map(|l| l.max_rel_error())
            .reduce(f64::max)
            .map(|w| 100.0 * w)
    }

    fn md_fit(&self) -> String {
        let mut out = format!("sigma^2 = {:.2}", self.sigma2);
        if let Some(worst) = self.linear_worst() {
            let planes = self.linear_errors();
            let listed = if planes.len() == 2 && planes[0].1 == planes[1].1 {
                format!(
                    "{} and {} alike: {}",
                    planes[0].0,
                    planes[1].0,
                    planes[0].1.join(", ")
                )
            } else {
                planes
                    .iter()
                    .map(|(p, e)| format!("{p}: {}", e.join(", ")))
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            out.push_str(&format!(
                "; A and B of the vertical planes within {} of the truth ({listed})",
                percent(worst)
            ));
        }
        if let Some((g, Some(t))) = self.heading_gain {
            out.push_str(&format!("; Q_z G_z {}", rel_error(g, t)));
        }
        out.push('.');
        out
    }

    fn md_validation(&self) -> String {
        let mut out = String::from(
            "| plane | simulation | tilt / heading | rate | wheel angle psi |\n|---|---|---|---|---|",
        );
        for v in &self.validation {
            out.push_str(&format!("\n| {} | {} |", v.plane.name(), v.kind.label()));
            for (fit, unit) in v.fits.iter().zip(v.plane.channel_units()) {
                let bfr = fit.bfr.map_or("-".to_string(), |b| format!("{b:.2}"));
                out.push_str(&format!(" {bfr} / {} {unit} |", sig(fit.rmse, 2)));
            }
        }
        out
    }

    fn md_summary(&self) -> String {
        let mut parts = Vec::new();
        for (status, what) in [
            (ParamStatus::Identified, ""),
            (ParamStatus::Weak, "the weakly determined "),
        ] {
            let rows: Vec<&ParamRow> = self
                .rows
                .iter()
                .filter(|r| r.status == status && r.truth.is_some())
                .collect();
            if rows.is_empty() {
                continue;
            }
            let worst = rows
                .iter()
                .map(|r| (100.0 * (r.estimate / r.truth.unwrap_or(r.estimate) - 1.0)).abs())
                .fold(0.0, f64::max);
            let names: Vec<&str> = rows.iter().map(|r| r.param.name()).collect();
            parts.push(format!(
                "{what}{} within {}",
                names.join(", "),
                percent(worst)
            ));
        }
        if let Some(worst) = self.linear_worst() {
            parts.push(format!("A and B within {}", percent(worst)));
        }
        let segments: Vec<f64> = self
            .validation
            .iter()
            .filter(|v| v.kind == ValidationKind::Segments)
            .flat_map(|v| v.fits.iter().filter_map(|f| f.bfr))
            .collect();
        if let (Some(lo), Some(hi)) = (
            segments.iter().copied().reduce(f64::min),
            segments.iter().copied().reduce(f64::max),
        ) {
            parts.push(format!("validation BFR {lo:.1}-{hi:.1} % on the segments"));
        }
        parts.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_as_the_tables_write_them() {
        assert_eq!(sig(0.009842, 4), "0.009842");
        assert_eq!(sig(8.34331, 4), "8.343");
        assert_eq!(sig(2.119934, 4), "2.120");
        assert_eq!(sig(0.000138, 2), "1.4e-4");
        assert_eq!(sig(0.00273, 2), "0.0027");
        assert_eq!(sig(-2.6729, 4), "-2.673");
        assert_eq!(sig(123456.0, 3), "1.23e5");
        assert_eq!(short(1.0009433962264151, 6), "1.00094");
        assert_eq!(short(0.01, 6), "0.01");
        assert_eq!(rel_error(2.119934, 2.12), "-0.003 %");
        assert_eq!(rel_error(8.5, 8.44), "+0.71 %");
    }

    #[test]
    fn sections_by_name() {
        assert_eq!("fit".parse::<Section>(), Ok(Section::Fit));
        assert!("nope".parse::<Section>().unwrap_err().contains("summary"));
    }
}
