//! The zero-phase moving average the paper applies to the IMU and encoder data (section IV-B:
//! MATLAB `filtfilt` with a window of five).
//!
//! A causal moving average of `w` samples runs forward, then backward over the result, so the phase
//! cancels and the net filter is a symmetric triangle of 2w - 1 taps with gain
//! (sin(pi f w / f_s) / (w sin(pi f / f_s)))^2 (0.980 at 2 Hz for w = 5 at 125 Hz).
//!
//! Edges, explicitly: like `filtfilt`, the signal is first extended at each end by an odd reflection
//! about the end sample (x_pad[-i] = 2 x[0] - x[i]) of 3 (w - 1) samples, which keeps the level and
//! slope at the ends, so neither pass has a start-up transient; the padding is dropped afterwards.
//! Signals too short for that padding (fewer than 3 (w - 1) + 1 samples) use the longest padding they
//! allow. Because the fit filters measured and simulated outputs with this same function over the same
//! sample ranges, whatever edge error remains is identical on both sides and does not bias the fit.

/// Zero-phase moving average of window `w` (w <= 1 returns the input unchanged).
pub fn zero_phase_moving_average(x: &[f64], w: usize) -> Vec<f64> {
    let n = x.len();
    if w <= 1 || n < 2 {
        return x.to_vec();
    }
    let pad = (3 * (w - 1)).min(n - 1);
    let mut ext = Vec::with_capacity(n + 2 * pad);
    ext.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
    ext.extend_from_slice(x);
    ext.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
    causal_moving_average_in_place(&mut ext, w);
    backward_moving_average(&ext, w, pad, n)
}

/// x[k] = mean(x[k-w+1..=k]) in place, with the first samples averaging what exists (k + 1 < w).
/// Only the padded part sees those short windows.
fn causal_moving_average_in_place(x: &mut [f64], w: usize) {
    let mut sum = 0.0;
    // The window's oldest input, which the output has overwritten: kept in a ring of w values.
    let mut ring = vec![0.0; w];
    let mut slot = 0;
    for (k, xk) in x.iter_mut().enumerate() {
        let v = *xk;
        sum += v;
        if k >= w {
            sum -= ring[slot];
        }
        ring[slot] = v;
        slot = if slot + 1 == w { 0 } else { slot + 1 };
        *xk = sum / (k + 1).min(w) as f64;
    }
}

/// The causal moving average of `x` run backward (from the last sample), samples
/// `start..start + len` of the result: the second pass of the zero-phase filter without reversing
/// the signal twice (same additions in the same order, so the same rounding).
fn backward_moving_average(x: &[f64], w: usize, start: usize, len: usize) -> Vec<f64> {
    let n = x.len();
    let mut out = vec![0.0; len];
    let mut sum = 0.0;
    for k in 0..n - start {
        let i = n - 1 - k;
        sum += x[i];
        if k >= w {
            sum -= x[i + w];
        }
        if i < start + len {
            out[i - start] = sum / (k + 1).min(w) as f64;
        }
    }
    out
}

/// Amplitude gain of [`zero_phase_moving_average`] away from the edges at frequency `f` [Hz].
pub fn gain(f: f64, fs: f64, w: usize) -> f64 {
    if w <= 1 || f == 0.0 {
        return 1.0;
    }
    let a = std::f64::consts::PI * f / fs;
    let g = (w as f64 * a).sin() / (w as f64 * a.sin());
    g * g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interior_is_the_triangle_of_nine_taps() {
        let x: Vec<f64> = (0..60).map(|i| ((i * 37) % 11) as f64).collect();
        let y = zero_phase_moving_average(&x, 5);
        let taps = [1.0, 2.0, 3.0, 4.0, 5.0, 4.0, 3.0, 2.0, 1.0];
        for k in 20..40 {
            let expect: f64 = (0..9).map(|j| taps[j] * x[k + j - 4]).sum::<f64>() / 25.0;
            assert!((y[k] - expect).abs() < 1e-12, "sample {k}");
        }
    }

    #[test]
    fn lines_pass_unchanged_including_edges() {
        // The odd reflection continues a straight line exactly, so there is no edge error.
        let x: Vec<f64> = (0..40).map(|i| 0.3 * i as f64 - 2.0).collect();
        let y = zero_phase_moving_average(&x, 5);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn no_phase_shift_and_predicted_gain() {
        let fs = 125.0;
        let f = 2.0;
        let x: Vec<f64> = (0..1000)
            .map(|i| (std::f64::consts::TAU * f * i as f64 / fs).sin())
            .collect();
        let y = zero_phase_moving_average(&x, 5);
        let g = gain(f, fs, 5);
        assert!((g - 0.980).abs() < 1e-3, "{g}");
        for k in 100..900 {
            assert!((y[k] - g * x[k]).abs() < 1e-9, "sample {k}");
        }
    }

    #[test]
    fn noise_is_reduced() {
        // Alternating +-1 is the Nyquist tone, which a 5-average nearly removes.
        let x: Vec<f64> = (0..100)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let y = zero_phase_moving_average(&x, 5);
        assert!(y[10..90].iter().all(|v| v.abs() < 0.05));
    }

    /// The filter as defined in the module doc, by reversing the signal: the in-place passes must
    /// give the same values bit for bit.
    fn reference(x: &[f64], w: usize) -> Vec<f64> {
        let causal = |x: &[f64]| -> Vec<f64> {
            let mut sum = 0.0;
            (0..x.len())
                .map(|k| {
                    sum += x[k];
                    if k >= w {
                        sum -= x[k - w];
                    }
                    sum / (k + 1).min(w) as f64
                })
                .collect()
        };
        let n = x.len();
        let pad = (3 * (w - 1)).min(n - 1);
        let mut ext: Vec<f64> = (1..=pad).rev().map(|i| 2.0 * x[0] - x[i]).collect();
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
        let mut back: Vec<f64> = causal(&ext).into_iter().rev().collect();
        back = causal(&back);
        back.reverse();
        back[pad..pad + n].to_vec()
    }

    #[test]
    fn same_as_the_two_reversals() {
        for (n, w) in [(250, 5), (3, 5), (7, 5), (100, 2), (40, 9)] {
            let x: Vec<f64> = (0..n)
                .map(|i| (0.37 * i as f64).sin() * 1e-3 + 0.1)
                .collect();
            assert_eq!(
                zero_phase_moving_average(&x, w),
                reference(&x, w),
                "n {n} w {w}"
            );
        }
    }

    #[test]
    fn short_and_trivial_inputs() {
        assert!(zero_phase_moving_average(&[], 5).is_empty());
        assert_eq!(zero_phase_moving_average(&[2.0], 5), vec![2.0]);
        assert_eq!(
            zero_phase_moving_average(&[1.0, 2.0, 3.0], 1),
            vec![1.0, 2.0, 3.0]
        );
        // Too short for the full padding: the result keeps its length and stays near the data.
        let y = zero_phase_moving_average(&[1.0, 2.0, 3.0], 5);
        assert_eq!(y.len(), 3);
        assert!(y.iter().all(|v| (0.0..=4.0).contains(v)), "{y:?}");
    }
}
