//! Scenario summaries: peak tilt, settling time, final position and heading errors.

use ballbot_record::Recording;

use crate::MasterError;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Bands that define "settled" (documented in the README's scenario table).
pub const TILT_BAND_DEG: f64 = 0.5;
pub const POSITION_BAND_M: f64 = 0.02;
pub const HEADING_BAND_DEG: f64 = 0.5;
/// A tilt beyond this [deg] is a fall: the robot is on the floor, whatever the run does after
/// (the sweeps' default `criteria.fall_tilt_deg`, docs/SWEEPS.md).
pub const FALL_TILT_DEG: f64 = 20.0;

/// The numbers printed for each scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub scenario: String,
    /// max |theta_x|, |theta_y| over the run [deg].
    pub peak_tilt_deg: f64,
    /// Last time any error was outside its band (tilt 0.5 deg, position 2 cm, heading 0.5 deg),
    /// or `None` if it still is at the end.
    pub settling_time_s: Option<f64>,
    /// Distance of the ball from its final target at the end [m].
    pub final_position_error_m: f64,
    /// |theta_z - theta_z_ref| at the end [deg].
    pub final_heading_error_deg: f64,
    /// max |psi_dot_i| [rad/s].
    pub peak_wheel_speed: f64,
    /// The first recorded time the tilt was beyond [`FALL_TILT_DEG`], if it ever was.
    pub fell_at_s: Option<f64>,
}

impl Summary {
    /// The settling time as the scenario line and the table give it: `1.46 s`, `not settled`,
    /// or `fell at t = 0.52 s`.
    pub fn settling_text(&self, unit: bool) -> String {
        let s = if unit { " s" } else { "" };
        match (self.fell_at_s, self.settling_time_s) {
            (Some(t), _) => format!("fell at t = {t:.2} s"),
            (None, Some(v)) => format!("{v:.2}{s}"),
            (None, None) => "not settled".into(),
        }
    }
}

fn col_or_zero(rec: &Recording, name: &str) -> Vec<f64> {
    rec.column(name)
        .unwrap_or_else(|_| vec![0.0; rec.rows.len()])
}

/// Computes the summary. The position target is the final value of x_ref/y_ref (0 if absent), the
/// heading target that of theta_z_ref.
pub fn summarize(scenario: &str, rec: &Recording) -> Result<Summary, MasterError> {
    let t = rec.time();
    let th_x = rec.column("theta_x")?;
    let th_y = rec.column("theta_y")?;
    let th_z = rec.column("theta_z")?;
    let x = rec.column("x_k")?;
    let y = rec.column("y_k")?;
    let x_ref = col_or_zero(rec, "x_ref");
    let y_ref = col_or_zero(rec, "y_ref");
    let z_ref = col_or_zero(rec, "theta_z_ref");
    let n = t.len();
    if n == 0 {
        return Err(MasterError::Input("empty recording".into()));
    }
    let (xt, yt, zt) = (x_ref[n - 1], y_ref[n - 1], z_ref[n - 1]);
    let peak_tilt_deg = th_x
        .iter()
        .chain(&th_y)
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        * DEG;
    let outside = |k: usize| {
        th_x[k].abs().max(th_y[k].abs()) * DEG > TILT_BAND_DEG
            || ((x[k] - xt).hypot(y[k] - yt)) > POSITION_BAND_M
            || (th_z[k] - zt).abs() * DEG > HEADING_BAND_DEG
    };
    let fell_at_s = (0..n)
        .find(|&k| th_x[k].abs().max(th_y[k].abs()) * DEG > FALL_TILT_DEG)
        .map(|k| t[k]);
    let settling_time_s = match (0..n).rev().find(|&k| outside(k)) {
        None => Some(0.0),
        Some(k) if k == n - 1 => None,
        Some(k) => Some(t[k + 1]),
    };
    let peak_wheel_speed = ["psi_dot_1", "psi_dot_2", "psi_dot_3"]
        .iter()
        .flat_map(|c| col_or_zero(rec, c))
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    Ok(Summary {
        scenario: scenario.to_string(),
        peak_tilt_deg,
        settling_time_s,
        final_position_error_m: (x[n - 1] - xt).hypot(y[n - 1] - yt),
        final_heading_error_deg: (th_z[n - 1] - zt).abs() * DEG,
        peak_wheel_speed,
        fell_at_s,
    })
}

/// A Markdown table of summaries.
pub fn markdown_table(rows: &[Summary]) -> String {
    let mut s = String::from(
        "| scenario | peak tilt [deg] | settling time [s] | final position error [m] | final heading error [deg] | peak wheel speed [rad/s] |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let settle = r.settling_text(false);
        s.push_str(&format!(
            "| {} | {:.3} | {} | {:.4} | {:.3} | {:.2} |\n",
            r.scenario,
            r.peak_tilt_deg,
            settle,
            r.final_position_error_m,
            r.final_heading_error_deg,
            r.peak_wheel_speed
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recording(tilt_deg: &[f64]) -> Recording {
        let cols = ["theta_x", "theta_y", "theta_z", "x_k", "y_k"];
        let mut rec = Recording::new(cols.iter().map(|c| c.to_string()).collect());
        for (k, th) in tilt_deg.iter().enumerate() {
            rec.push(vec![k as f64 * 0.5, th / DEG, 0.0, 0.0, 0.0, 0.0]);
        }
        rec
    }

    #[test]
    fn a_fall_is_the_first_time_beyond_the_fall_tilt() {
        let s = summarize("x", &recording(&[2.0, 5.0, 19.9, 25.0, 91.6, 10.0])).unwrap();
        assert_eq!(s.fell_at_s, Some(1.5));
        assert_eq!(s.settling_text(true), "fell at t = 1.50 s");
        assert!(markdown_table(&[s]).contains("| fell at t = 1.50 s |"));
        let s = summarize("x", &recording(&[2.0, 1.0, 0.1, 0.0])).unwrap();
        assert_eq!(s.fell_at_s, None);
        assert_eq!(s.settling_text(true), "1.00 s");
        assert_eq!(s.settling_text(false), "1.00");
    }
}
