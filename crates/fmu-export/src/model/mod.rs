//! The model author's API: a model's declaration (declaration.rs, `declare_variables!`), the
//! [`FmuModel`] trait it implements, typed handles of its values (typed.rs), and the two patterns
//! that need less than the trait: a sampled model (sampled.rs on sample_clock.rs) and
//! Co-Simulation of a continuous model on its Model Exchange equations (continuous.rs). The
//! example [`Oscillator`](example::Oscillator) uses all of it. The crate root re-exports these.

mod continuous;
mod declaration;
mod declare_variables;
pub mod example;
mod fmu_model;
mod sample_clock;
mod sampled;
mod typed;

pub use continuous::rk4_do_step;
pub use declaration::*;
pub use fmu_model::*;
pub use sampled::{Sampled, SampledEvolving, SampledModel};
pub use typed::{Bool, Group, Int};
