//! Records cut into segments for the fit, with the channel scales.
//!
//! A vertical plane is open-loop unstable, so a record is fitted in segments (2 s by default), each
//! from its own initial state (see [`super::variable_projection`]). Longer segments carry more
//! information about the slow ball dynamics (with 2 s instead of 1 s the standard errors of J_w and
//! G drop from about 1.2 % to 0.6 %), but with 3 s or 4 s segments the fit from a start 30 % off
//! ended in biased local minima (parameters up to 200 % off). Segments are independent
//! output-error problems of eq. 17.
//!
//! The channel scales divide each channel's residuals (see [`Weighting`]); the noise level of a
//! channel is estimated from the record itself by [`noise_level`].

use super::options::{FitOptions, Weighting};
use crate::filter::zero_phase_moving_average;
use crate::plane::{PlaneData, CHANNELS};
use crate::IdentError;

/// One signal per output channel.
pub type Channels = [Vec<f64>; CHANNELS];

/// One segment of a record: its sample range and its filtered measurements.
#[derive(Clone, Debug)]
pub(crate) struct Segment {
    pub(crate) start: usize,
    pub(crate) len: usize,
    /// Filtered measured outputs over the segment.
    pub(crate) y: Channels,
    /// The first two filtered samples of each channel, the start of the initial-state fit. Kept
    /// filtered in [`SegmentedRecord::unfiltered`]: a rate differenced from raw encoder counts (one
    /// count per sample is 0.4 rad/s) grows, through the unstable mode, beyond what three
    /// Gauss-Newton steps recover (seen on one segment of FMU data: residuals 500 times the noise).
    pub(crate) start_values: [[f64; 2]; CHANNELS],
}

/// A data set cut into segments, with its channel scales.
#[derive(Clone, Debug)]
pub(crate) struct SegmentedRecord {
    pub(crate) data: PlaneData,
    pub(crate) segments: Vec<Segment>,
    /// Divisor of each channel's residuals (see [`Weighting`]).
    pub(crate) scale: [f64; CHANNELS],
}

impl SegmentedRecord {
    /// Cuts `d` into segments of `opts.segment_seconds` (a remainder shorter than half a segment
    /// joins the last one), filters the measurements and weighs the channels.
    pub(crate) fn new(d: &PlaneData, opts: &FitOptions) -> Result<Self, IdentError> {
        d.check()?;
        let seg_len = ((opts.segment_seconds / d.dt).round() as usize).max(10);
        let n = d.len();
        if n < seg_len {
            return Err(IdentError::Record(format!(
                "{}-plane data: {n} samples ({:.2} s) are shorter than one segment of {} s",
                d.plane.name(),
                n as f64 * d.dt,
                opts.segment_seconds
            )));
        }
        let mut bounds = Vec::new();
        let mut s = 0;
        while s < n {
            let mut len = seg_len.min(n - s);
            if n - (s + len) < seg_len / 2 {
                len = n - s;
            }
            bounds.push((s, len));
            s += len;
        }
        let mut scale = [0.0; CHANNELS];
        for (c, y) in d.y.iter().enumerate() {
            let mean = y.iter().sum::<f64>() / n as f64;
            let sd = (y.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64).sqrt();
            if sd.is_nan() || sd <= 0.0 {
                return Err(IdentError::Record(format!(
                    "{}-plane data: channel {} is constant; the experiment did not excite it",
                    d.plane.name(),
                    d.plane.channel_names()[c]
                )));
            }
            scale[c] = match opts.weighting {
                Weighting::Signal => sd,
                Weighting::Noise => noise_level(y).max(1e-3 * sd),
            };
        }
        let segments = bounds
            .into_iter()
            .map(|(start, len)| {
                let y: Channels = std::array::from_fn(|c| {
                    zero_phase_moving_average(&d.y[c][start..start + len], opts.filter_window)
                });
                Segment {
                    start,
                    len,
                    start_values: std::array::from_fn(|c| [y[c][0], y[c][1]]),
                    y,
                }
            })
            .collect();
        Ok(SegmentedRecord {
            data: d.clone(),
            segments,
            scale,
        })
    }

    /// The same segments with the raw measurements (the start values stay filtered).
    pub(crate) fn unfiltered(&self) -> SegmentedRecord {
        SegmentedRecord {
            segments: self
                .segments
                .iter()
                .map(|g| Segment {
                    y: std::array::from_fn(|c| self.data.y[c][g.start..g.start + g.len].to_vec()),
                    ..g.clone()
                })
                .collect(),
            ..self.clone()
        }
    }

    /// Number of residuals of this record.
    pub(crate) fn residual_count(&self) -> usize {
        self.data.len() * CHANNELS
    }
}

/// White-noise level of a signal from its third differences: sqrt(mean((third difference)^2) /
/// 20). White noise of variance s^2 has third differences of variance 20 s^2, while a 0.5-2 Hz
/// signal at 125 Hz has almost none.
pub fn noise_level(y: &[f64]) -> f64 {
    if y.len() < 4 {
        return 0.0;
    }
    let sum: f64 = y
        .windows(4)
        .map(|w| {
            let d = w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0];
            d * d
        })
        .sum();
    (sum / (y.len() - 3) as f64 / 20.0).sqrt()
}
