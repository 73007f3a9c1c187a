//! Output-error nonlinear least squares (eq. 17): re-simulate the planar models with the measured
//! inputs, compare the simulated and measured outputs, and minimize the sum of squared errors with
//! Levenberg-Marquardt (the `levenberg-marquardt` crate, MINPACK's algorithm on nalgebra).
//! docs/IDENTIFICATION.md describes the method; each file here holds one of its parts, with the
//! reasons for its choices:
//!
//! - [`options`]: the settings of a fit and the channel weighting.
//! - [`segments`]: records cut into segments, each with its filtered measurements and the channel
//!   scales (noise levels).
//! - [`variable_projection`]: the residual function; every segment's initial state is fitted
//!   inside it, so the outer problem sees only the physical parameters.
//! - [`bounds`]: the smooth reparametrization that keeps a parameter inside its bounds.
//! - [`least_squares`]: the Levenberg-Marquardt problem on top of these, and [`fit`].
//! - `parallel`: the segments spread over the cores, results in a fixed order.
//! - [`mod@covariance`]: standard errors and correlations at the estimate.
//! - [`progress`]: what a running fit reports to its caller (the library draws nothing).
//!
//! **Same filter on both sides.** The paper smooths the measurements with a zero-phase moving
//! average of five; the simulated outputs go through the same filter over the same samples, so the
//! filter's 2 % gain loss at 2 Hz and its edges cannot bias the fit.

pub mod bounds;
pub mod covariance;
pub mod least_squares;
pub mod options;
mod parallel;
pub mod progress;
pub mod segments;
pub mod variable_projection;

pub use bounds::Bound;
pub use covariance::{correlation, covariance};
pub(crate) use least_squares::estimate;
pub use least_squares::{fit, FitResult};
pub use options::{FitOptions, Weighting};
pub use progress::FitProgress;
pub use segments::{noise_level, Channels};
pub use variable_projection::Evaluator;
