//! Eq. 16: the periodic multisine excitation D[n] = sum_k A_k cos(2 pi f_k n / f_s + phi_k).
//!
//! Every component sits on the harmonic grid of one period of N samples (f_k = h_k f_s / N with an
//! integer h_k), so a record of whole periods has no leakage and each frequency is excited by an
//! integer number of cycles. The paper's signal (section IV-B) is four sines in 0.5-2 Hz at
//! f_s = 125 Hz, i.e. harmonics 1..4 of 0.5 Hz with N = 250.
//!
//! Phases are either Schroeder's (phi_k = -pi k (k - 1) / F, a low crest factor for a flat amplitude
//! spectrum) or drawn uniformly from [0, 2 pi) with a seeded ChaCha8 generator, which gives
//! independent realisations for the identification and validation data sets.

use crate::IdentError;
use rand::Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};

/// How the phases are chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phases {
    /// Schroeder phases: phi_k = -pi k (k - 1) / F (k = 1..F).
    Schroeder,
    /// Uniform in [0, 2 pi) from this seed.
    Random(u64),
    /// All zero (the worst crest factor; for tests).
    Zero,
}

/// A periodic multisine on a harmonic grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Multisine {
    /// Sampling frequency f_s [Hz].
    pub fs: f64,
    /// Samples per period N.
    pub period: usize,
    /// Harmonic numbers h_k: component k has frequency h_k f_s / N.
    pub harmonics: Vec<usize>,
    /// Amplitudes A_k (signal units).
    pub amplitudes: Vec<f64>,
    /// Phases phi_k [rad].
    pub phases: Vec<f64>,
}

/// The largest period this module searches for a common harmonic grid (10 minutes at 125 Hz).
const MAX_PERIOD: usize = 75_000;

impl Multisine {
    /// `count` components equally spaced over [f_lo, f_hi] (count = 1 uses f_lo), each of amplitude
    /// `amplitude`, on the shortest period N whose harmonic grid contains all of them.
    pub fn band(
        f_lo: f64,
        f_hi: f64,
        count: usize,
        fs: f64,
        amplitude: f64,
        phases: Phases,
    ) -> Result<Self, IdentError> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(IdentError::Options(format!(
                "multisine: sampling frequency {fs} Hz must be positive"
            )));
        }
        if count == 0 {
            return Err(IdentError::Options(
                "multisine: need at least one component".into(),
            ));
        }
        if !(f_lo.is_finite() && f_hi.is_finite() && f_lo > 0.0 && f_hi >= f_lo) {
            return Err(IdentError::Options(format!(
                "multisine: band [{f_lo}, {f_hi}] Hz must satisfy 0 < f_lo <= f_hi"
            )));
        }
        if f_hi >= fs / 2.0 {
            return Err(IdentError::Options(format!(
                "multisine: f_hi = {f_hi} Hz is not below the Nyquist frequency {} Hz",
                fs / 2.0
            )));
        }
        if count > 1 && f_hi == f_lo {
            return Err(IdentError::Options(
                "multisine: several components need f_hi > f_lo".into(),
            ));
        }
        let freqs: Vec<f64> = (0..count)
            .map(|k| {
                if count == 1 {
                    f_lo
                } else {
                    f_lo + (f_hi - f_lo) * k as f64 / (count - 1) as f64
                }
            })
            .collect();
        // Shortest N with every f_k N / f_s an integer (to 1e-9 of a cycle per period).
        let period = (1..=MAX_PERIOD)
            .find(|&n| {
                freqs.iter().all(|f| {
                    let h = f * n as f64 / fs;
                    (h - h.round()).abs() < 1e-9 && h.round() >= 1.0
                })
            })
            .ok_or_else(|| {
                IdentError::options(format!(
                    "multisine: no period up to {MAX_PERIOD} samples puts {freqs:?} Hz on one \
                     harmonic grid at f_s = {fs} Hz"
                ))
            })?;
        let harmonics = freqs
            .iter()
            .map(|f| (f * period as f64 / fs).round() as usize)
            .collect();
        Self::new(fs, period, harmonics, vec![amplitude; count], phases)
    }

    /// The paper's signal: four sines over 0.5-2 Hz at 125 Hz, `amplitude` each.
    pub fn paper(amplitude: f64, phases: Phases) -> Self {
        // The parameters are fixed and valid, so this cannot fail.
        Self::band(0.5, 2.0, 4, 125.0, amplitude, phases).expect("paper multisine is valid")
    }

    /// From explicit harmonics and amplitudes.
    pub fn new(
        fs: f64,
        period: usize,
        harmonics: Vec<usize>,
        amplitudes: Vec<f64>,
        phases: Phases,
    ) -> Result<Self, IdentError> {
        if harmonics.len() != amplitudes.len() || harmonics.is_empty() {
            return Err(IdentError::Options(format!(
                "multisine: {} harmonics but {} amplitudes",
                harmonics.len(),
                amplitudes.len()
            )));
        }
        if let Some(h) = harmonics.iter().find(|&&h| h == 0 || 2 * h >= period) {
            return Err(IdentError::Options(format!(
                "multisine: harmonic {h} is not in 1..{} for a period of {period} samples",
                period.div_ceil(2)
            )));
        }
        if let Some(a) = amplitudes.iter().find(|a| !a.is_finite()) {
            return Err(IdentError::Options(format!(
                "multisine: amplitude {a} is not finite"
            )));
        }
        let f = harmonics.len();
        let phases = match phases {
            Phases::Schroeder => (1..=f)
                .map(|k| -PI * (k * (k - 1)) as f64 / f as f64)
                .collect(),
            Phases::Random(seed) => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                (0..f).map(|_| rng.random::<f64>() * TAU).collect()
            }
            Phases::Zero => vec![0.0; f],
        };
        Ok(Multisine {
            fs,
            period,
            harmonics,
            amplitudes,
            phases,
        })
    }

    /// Frequencies f_k [Hz].
    pub fn frequencies(&self) -> Vec<f64> {
        self.harmonics
            .iter()
            .map(|&h| h as f64 * self.fs / self.period as f64)
            .collect()
    }

    /// Period length [s].
    pub fn period_seconds(&self) -> f64 {
        self.period as f64 / self.fs
    }

    /// D[n] for any sample index (periodic in n with period N).
    pub fn value(&self, n: usize) -> f64 {
        let m = (n % self.period) as f64;
        let w = TAU * m / self.period as f64;
        self.harmonics
            .iter()
            .zip(&self.amplitudes)
            .zip(&self.phases)
            .map(|((&h, &a), &ph)| a * (w * h as f64 + ph).cos())
            .sum()
    }

    /// D at continuous time t [s] (the same sum, evaluated between samples too).
    pub fn at_time(&self, t: f64) -> f64 {
        self.harmonics
            .iter()
            .zip(&self.amplitudes)
            .zip(&self.phases)
            .map(|((&h, &a), &ph)| {
                a * (TAU * h as f64 * self.fs / self.period as f64 * t + ph).cos()
            })
            .sum()
    }

    /// `periods` whole periods, N * periods samples.
    pub fn samples(&self, periods: usize) -> Vec<f64> {
        (0..self.period * periods).map(|n| self.value(n)).collect()
    }
}

/// Crest factor max|x| / rms(x) (sqrt 2 for one sine); `None` for an empty or all-zero signal.
pub fn crest_factor(x: &[f64]) -> Option<f64> {
    if x.is_empty() {
        return None;
    }
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    (rms > 0.0).then(|| peak / rms)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_signal_is_four_harmonics_of_half_a_hertz() {
        let m = Multisine::paper(0.2, Phases::Schroeder);
        assert_eq!(m.period, 250);
        assert_eq!(m.harmonics, vec![1, 2, 3, 4]);
        let f = m.frequencies();
        for (a, b) in f.iter().zip([0.5, 1.0, 1.5, 2.0]) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn whole_periods_repeat_and_have_zero_mean() {
        let m = Multisine::paper(1.0, Phases::Random(3));
        let x = m.samples(3);
        assert_eq!(x.len(), 750);
        for n in 0..250 {
            assert!((x[n] - x[n + 250]).abs() < 1e-12);
        }
        assert!(x.iter().sum::<f64>().abs() < 1e-9);
    }

    #[test]
    fn spectrum_has_power_only_at_the_chosen_lines() {
        let m = Multisine::paper(0.7, Phases::Random(11));
        let x = m.samples(1);
        let n = x.len() as f64;
        for h in 0..20usize {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let w = TAU * h as f64 * i as f64 / n;
                re += v * w.cos();
                im -= v * w.sin();
            }
            let amp = 2.0 * (re * re + im * im).sqrt() / n;
            let expect = if (1..=4).contains(&h) { 0.7 } else { 0.0 };
            assert!((amp - expect).abs() < 1e-9, "harmonic {h}: {amp}");
        }
    }

    #[test]
    fn schroeder_beats_zero_phases() {
        let cf_s = crest_factor(&Multisine::paper(1.0, Phases::Schroeder).samples(1)).unwrap();
        let cf_0 = crest_factor(&Multisine::paper(1.0, Phases::Zero).samples(1)).unwrap();
        // Zero phases add up at n = 0: peak 4, rms sqrt(4 / 2), crest factor 2 sqrt 2.
        assert!((cf_0 - 8f64.sqrt()).abs() < 1e-9, "{cf_0}");
        assert!(cf_s < 0.75 * cf_0, "Schroeder {cf_s} vs zero {cf_0}");
        let one = Multisine::band(1.0, 1.0, 1, 125.0, 1.0, Phases::Zero).unwrap();
        assert!((crest_factor(&one.samples(1)).unwrap() - 2f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn seeds_are_deterministic_and_distinct() {
        let a = Multisine::paper(1.0, Phases::Random(1));
        assert_eq!(a, Multisine::paper(1.0, Phases::Random(1)));
        assert_ne!(a.phases, Multisine::paper(1.0, Phases::Random(2)).phases);
        assert!(a.phases.iter().all(|p| (0.0..TAU).contains(p)));
    }

    #[test]
    fn continuous_time_matches_samples() {
        let m = Multisine::paper(1.0, Phases::Random(5));
        for n in [0, 17, 249, 400] {
            assert!((m.value(n) - m.at_time(n as f64 / 125.0)).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_designs_are_refused_with_the_culprit() {
        let e = Multisine::band(0.5, 80.0, 4, 125.0, 1.0, Phases::Zero).unwrap_err();
        assert!(e.to_string().contains("Nyquist"), "{e}");
        let e = Multisine::band(0.0, 2.0, 4, 125.0, 1.0, Phases::Zero).unwrap_err();
        assert!(e.to_string().contains("band"), "{e}");
        let e = Multisine::band(0.5, 2.0, 0, 125.0, 1.0, Phases::Zero).unwrap_err();
        assert!(e.to_string().contains("component"), "{e}");
        let e = Multisine::band(0.5, 2.0, 4, -1.0, 1.0, Phases::Zero).unwrap_err();
        assert!(e.to_string().contains("sampling"), "{e}");
        let e = Multisine::new(125.0, 250, vec![1, 200], vec![1.0, 1.0], Phases::Zero).unwrap_err();
        assert!(e.to_string().contains("200"), "{e}");
        // Irrational ratio: 1 and sqrt 2 Hz share no grid.
        let e = Multisine::band(1.0, 2f64.sqrt(), 2, 125.0, 1.0, Phases::Zero).unwrap_err();
        assert!(e.to_string().contains("harmonic grid"), "{e}");
        assert_eq!(crest_factor(&[]), None);
        assert_eq!(crest_factor(&[0.0, 0.0]), None);
    }
}
