//! A recorded simulation as plain data, with no FMU in sight: what the master writes and what the
//! identification and the sweeps read, so that they can use it without the FMU importer.
//!
//! - `recording.rs`: [`Recording`] (named columns over time), its FMPy-compatible CSV, read and
//!   written whole or streamed row by row ([`CsvStream`]), and [`short_number`] for messages.
//! - [`replace`]: a finished output file put where an earlier one may be, without a reader ever
//!   seeing half a file.
//! - [`plot_style`]: what the SVG figures share (tick labels, legend placement).
//! - `error.rs`: [`RecordError`], a file that cannot be read versus one that cannot be written
//!   versus a column the recording does not have.

mod error;
pub mod plot_style;
mod recording;
pub mod replace;

pub use error::RecordError;
pub use recording::{short_number, CsvStream, Recording};
pub use replace::write_in_place;
