//! The seeded Gaussian noise of the sensor model: xoshiro256++ seeded through SplitMix64 (the
//! published generators of Blackman and Vigna), normal values by the Box-Muller transform.
//! Written here rather than taken from a random-number crate so that the FMU binaries carry no
//! generator framework; the stream is fixed by the seed alone and serializes with the FMU state.

use serde::{Deserialize, Serialize};

/// A reproducible stream of standard normal numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaussianNoise {
    s: [u64; 4],
    /// The second value of the last Box-Muller pair, returned by the next call.
    spare: Option<f64>,
}

impl GaussianNoise {
    /// The stream of `seed` (any u64, 0 included).
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut splitmix = || {
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        GaussianNoise {
            s: [splitmix(), splitmix(), splitmix(), splitmix()],
            spare: None,
        }
    }

    fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1]: never 0, so its logarithm is finite.
    fn unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// The next uniform number in (0, 1], from the same stream (for samplers built on it, such as
    /// the sweeps' Monte Carlo designs).
    pub fn uniform(&mut self) -> f64 {
        self.unit()
    }

    /// The next standard normal number (mean 0, variance 1).
    pub fn standard_normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.unit().ln()).sqrt();
        let phi = 2.0 * std::f64::consts::PI * self.unit();
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_other_seed_other_stream() {
        let draw = |seed| {
            let mut g = GaussianNoise::new(seed);
            (0..64).map(|_| g.standard_normal()).collect::<Vec<_>>()
        };
        assert_eq!(draw(7), draw(7));
        assert_ne!(draw(7), draw(8));
        assert!(draw(0).iter().all(|z| z.is_finite()));
    }

    #[test]
    fn moments_are_standard_normal() {
        let mut g = GaussianNoise::new(42);
        let n = 200_000;
        let z: Vec<f64> = (0..n).map(|_| g.standard_normal()).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let kurt = z.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n as f64 / (var * var);
        // Standard errors for n = 2e5: mean 0.0022, variance 0.0032, kurtosis 0.011.
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.015, "variance {var}");
        assert!((kurt - 3.0).abs() < 0.06, "kurtosis {kurt}");
        let within_1 = z.iter().filter(|x| x.abs() < 1.0).count() as f64 / n as f64;
        assert!((within_1 - 0.6827).abs() < 0.005, "P(|z|<1) = {within_1}");
    }

    #[test]
    fn serialized_stream_continues_where_it_stopped() {
        let mut g = GaussianNoise::new(3);
        g.standard_normal();
        let saved = serde_json::to_string(&g).unwrap();
        let mut restored: GaussianNoise = serde_json::from_str(&saved).unwrap();
        for _ in 0..5 {
            assert_eq!(g.standard_normal(), restored.standard_normal());
        }
    }
}
