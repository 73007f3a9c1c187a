//! Parameter identification as in section IV of Abdelrahim et al. (2025): multisine experiments on
//! the PD-balanced robot, output-error nonlinear least squares, identifiability analysis, BFR and
//! RMSE validation. See docs/IDENTIFICATION.md for the method and results.
//!
//! - [`multisine`]: the excitation of eq. 16, Schroeder or random phases, crest factor.
//! - [`filter`]: the zero-phase moving average applied to the measurements.
//! - [`metrics`]: BFR (eq. 18) and RMSE (eq. 19).
//! - [`experiment`]: the closed-loop experiments (Fig. 16, 18) as Rust simulations, behind
//!   [`experiment::ExperimentSource`].
//! - `fmu_experiment` (feature `fmus`, on by default): the same experiment through the three
//!   FMUs and the co-simulation master; without the feature the crate needs no FMU importer.
//! - [`input`]: how the recorded controller output reached the plant (held, or through the speed
//!   loops).
//! - [`param`]: the parameters identification can estimate.
//! - [`plane`]: the planar sub-models and their data; [`plane_simulation`]: their re-simulation;
//!   [`plane_sensitivity`]: the same with the derivatives of the outputs (the fit's Jacobian).
//! - [`fit`]: the output-error fit (eq. 17) with Levenberg-Marquardt, one file per part of it;
//!   it reports its progress through a callback ([`fit::FitProgress`]) and draws nothing.
//! - [`identifiability`]: sensitivity SVD, the scaling invariance, identifiable combinations.
//! - [`procedure`]: analysis, fixing, fitting in order; [`procedure::perturbed`], the synthetic
//!   runs' initial guess.
//! - [`validation`], [`validation_plot`]: BFR/RMSE on separate data, Fig. 20/21-style curves and
//!   SVG.
//! - [`report`]: the tables and the identified parameter set.
//! - [`IdentError`]: what failed: a record, a setting, an experiment (through the FMUs: the
//!   master's error as its source), the fit or a figure.

mod error;
pub mod experiment;
pub mod filter;
pub mod fit;
#[cfg(feature = "fmus")]
pub mod fmu_experiment;
pub mod identifiability;
pub mod input;
pub mod metrics;
pub mod multisine;
pub mod param;
pub mod plane;
pub mod plane_sensitivity;
pub mod plane_simulation;
pub mod procedure;
pub mod report;
pub mod report_markdown;
pub mod validation;
pub mod validation_plot;

pub use error::IdentError;
pub use report::Report;
