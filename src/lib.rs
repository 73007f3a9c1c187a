//! ballbot-fmu: the `ballbot` command line ([`cli`], which the binary and the Python wheel's
//! `python -m ballbot_fmu` run) and the project's integration tests and benches. The work is done
//! by the crates under `crates/` (docs/ARCHITECTURE.md shows how they depend on each other); this
//! library re-exports them so that tests and benches name one dependency.

pub use ballbot_fmus as fmus;
pub use ballbot_ident as ident;
pub use ballbot_master as master;
pub use ballbot_model::{control, model, model3d, sim};
pub use ballbot_view as view;
pub use fmu_export;

pub mod cli;
pub mod fmu_dir;
pub mod identify;
pub mod sweep;
