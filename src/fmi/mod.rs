//! The generic FMI 2.0 export layer. It knows nothing of ballbots.
pub mod model;
pub use model::*;
