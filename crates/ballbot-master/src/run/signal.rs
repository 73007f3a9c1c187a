//! Time signals for the inputs no FMU drives: references and disturbances.

/// A scalar signal of time.
#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    Constant(f64),
    /// `before` until `at`, `after` from `at` on.
    Step {
        at: f64,
        before: f64,
        after: f64,
    },
    /// `amplitude` on `[at, at + width)`, 0 elsewhere.
    Pulse {
        at: f64,
        width: f64,
        amplitude: f64,
    },
    /// From `from` at time `at`, moving at `rate` (units/s) until it reaches `to`.
    Ramp {
        at: f64,
        from: f64,
        to: f64,
        rate: f64,
    },
    /// Sum of signals.
    Sum(Vec<Signal>),
    /// `values[k]` on `[k*period, (k+1)*period)` (zero-order hold; 0 after the last sample), e.g.
    /// a multisine sampled at the controller's rate.
    Samples {
        period: f64,
        values: Vec<f64>,
    },
}

impl Signal {
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(c) => *c,
            Signal::Step { at, before, after } => {
                if t >= *at {
                    *after
                } else {
                    *before
                }
            }
            Signal::Pulse {
                at,
                width,
                amplitude,
            } => {
                if t >= *at && t < at + width {
                    *amplitude
                } else {
                    0.0
                }
            }
            Signal::Ramp { at, from, to, rate } => {
                if t <= *at {
                    return *from;
                }
                let span = to - from;
                let travelled = rate.abs() * (t - at);
                if travelled >= span.abs() {
                    *to
                } else {
                    from + travelled * span.signum()
                }
            }
            Signal::Sum(parts) => parts.iter().map(|s| s.at(t)).sum(),
            Signal::Samples { period, values } => {
                // A small tolerance so that t = k*period computed as n*h lands in sample k.
                let k = (t / period + 1e-9).floor();
                if k < 0.0 {
                    0.0
                } else {
                    values.get(k as usize).copied().unwrap_or(0.0)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Signal;

    #[test]
    fn ramp_reaches_target_and_stays() {
        let r = Signal::Ramp {
            at: 1.0,
            from: 0.0,
            to: -0.13,
            rate: 0.01,
        };
        assert_eq!(r.at(0.5), 0.0);
        assert!((r.at(2.0) + 0.01).abs() < 1e-12);
        assert_eq!(r.at(100.0), -0.13);
    }

    #[test]
    fn samples_are_held_over_their_period() {
        let s = Signal::Samples {
            period: 0.008,
            values: vec![1.0, 2.0, 3.0],
        };
        assert_eq!(s.at(0.0), 1.0);
        assert_eq!(s.at(7.0 * 0.001), 1.0);
        assert_eq!(s.at(8.0 * 0.001), 2.0);
        assert_eq!(s.at(0.0239), 3.0);
        assert_eq!(s.at(0.03), 0.0);
    }

    #[test]
    fn pulse_is_half_open() {
        let p = Signal::Pulse {
            at: 2.0,
            width: 0.1,
            amplitude: 5.0,
        };
        assert_eq!(p.at(1.999), 0.0);
        assert_eq!(p.at(2.0), 5.0);
        assert_eq!(p.at(2.1), 0.0);
    }
}
