//! The scalar the 3-D equations are written in: `f64` for the right-hand side, [`Dual`] for its
//! exact directional derivatives (forward-mode automatic differentiation). One generic code path
//! serves both, so the Jacobians cannot disagree with the equations (docs/MODEL3D.md,
//! "Jacobians").

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// What the equations need of a number: field operations (also with `f64` constants on the right)
/// and the few elementary functions they call.
pub trait Real:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// A constant.
    fn cst(x: f64) -> Self;
    /// The value (the real part of a dual number).
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn tanh(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    fn asin(self) -> Self;
    /// Clamped to [-1, 1] (asin's argument, which rounding can push a few ulp past +-1); the
    /// derivative is that of the branch taken.
    #[inline(always)]
    fn clamp_unit(self) -> Self {
        if self.re() > 1.0 {
            Self::cst(1.0)
        } else if self.re() < -1.0 {
            Self::cst(-1.0)
        } else {
            self
        }
    }
}

impl Real for f64 {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline(always)]
    fn asin(self) -> Self {
        f64::asin(self)
    }
}

/// A dual number `re + eps * e` with `e^2 = 0`: evaluating f at `x + dx e` gives `f(x) + f'(x) dx e`
/// exactly (up to rounding), one directional derivative per evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual {
    pub re: f64,
    pub eps: f64,
}

impl Dual {
    /// `re` with tangent `eps`.
    #[inline(always)]
    pub const fn new(re: f64, eps: f64) -> Self {
        Dual { re, eps }
    }
}

impl Add for Dual {
    type Output = Dual;
    #[inline(always)]
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.re + o.re, self.eps + o.eps)
    }
}

impl Sub for Dual {
    type Output = Dual;
    #[inline(always)]
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.re - o.re, self.eps - o.eps)
    }
}

impl Mul for Dual {
    type Output = Dual;
    #[inline(always)]
    fn mul(self, o: Dual) -> Dual {
        Dual::new(self.re * o.re, self.re * o.eps + self.eps * o.re)
    }
}

impl Div for Dual {
    type Output = Dual;
    #[inline(always)]
    fn div(self, o: Dual) -> Dual {
        let q = self.re / o.re;
        Dual::new(q, (self.eps - q * o.eps) / o.re)
    }
}

impl Neg for Dual {
    type Output = Dual;
    #[inline(always)]
    fn neg(self) -> Dual {
        Dual::new(-self.re, -self.eps)
    }
}

impl Add<f64> for Dual {
    type Output = Dual;
    #[inline(always)]
    fn add(self, o: f64) -> Dual {
        Dual::new(self.re + o, self.eps)
    }
}

impl Sub<f64> for Dual {
    type Output = Dual;
    #[inline(always)]
    fn sub(self, o: f64) -> Dual {
        Dual::new(self.re - o, self.eps)
    }
}

impl Mul<f64> for Dual {
    type Output = Dual;
    #[inline(always)]
    fn mul(self, o: f64) -> Dual {
        Dual::new(self.re * o, self.eps * o)
    }
}

impl Div<f64> for Dual {
    type Output = Dual;
    #[inline(always)]
    fn div(self, o: f64) -> Dual {
        Dual::new(self.re / o, self.eps / o)
    }
}

impl AddAssign for Dual {
    #[inline(always)]
    fn add_assign(&mut self, o: Dual) {
        *self = *self + o;
    }
}

impl SubAssign for Dual {
    #[inline(always)]
    fn sub_assign(&mut self, o: Dual) {
        *self = *self - o;
    }
}

impl MulAssign for Dual {
    #[inline(always)]
    fn mul_assign(&mut self, o: Dual) {
        *self = *self * o;
    }
}

impl Real for Dual {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        Dual::new(x, 0.0)
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        Dual::new(s, self.eps / (2.0 * s))
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        Dual::new(t, self.eps * (1.0 - t * t))
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
        let r2 = self.re * self.re + x.re * x.re;
        Dual::new(
            self.re.atan2(x.re),
            (x.re * self.eps - self.re * x.eps) / r2,
        )
    }
    #[inline(always)]
    fn asin(self) -> Self {
        Dual::new(self.re.asin(), self.eps / (1.0 - self.re * self.re).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every elementary rule against a central difference.
    #[test]
    fn dual_rules_match_central_differences() {
        type Case = (&'static str, fn(Dual) -> Dual, fn(f64) -> f64);
        let fns: [Case; 7] = [
            ("mul/div", |x| x * x / (x + 2.0), |x| x * x / (x + 2.0)),
            (
                "sqrt",
                |x| Real::sqrt(x * x + 1.0),
                |x| (x * x + 1.0).sqrt(),
            ),
            ("tanh", |x| Real::tanh(x * 3.0), |x| (x * 3.0).tanh()),
            (
                "atan2 y",
                |x| Real::atan2(x, Dual::cst(0.7)),
                |x| x.atan2(0.7),
            ),
            (
                "atan2 x",
                |x| Real::atan2(Dual::cst(-0.4), x),
                |x| (-0.4f64).atan2(x),
            ),
            ("asin", |x| Real::asin(x * 0.5), |x| (x * 0.5).asin()),
            (
                "neg/sub",
                |x| -(x - 3.0) * 2.0 - x,
                |x| -(x - 3.0) * 2.0 - x,
            ),
        ];
        for (name, f, g) in fns {
            for x in [-1.3, -0.2, 0.4, 1.1] {
                let d = f(Dual::new(x, 1.0));
                let h = 1e-6;
                let fd = (g(x + h) - g(x - h)) / (2.0 * h);
                assert!((d.re - g(x)).abs() < 1e-15, "{name} value at {x}");
                assert!(
                    (d.eps - fd).abs() < 1e-8,
                    "{name} at {x}: {} vs {fd}",
                    d.eps
                );
            }
        }
    }
}
