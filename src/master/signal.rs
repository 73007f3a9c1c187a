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
