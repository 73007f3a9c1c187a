//! What a run leaves: the recording and its CSV, plots, summaries, and the checks and file
//! replacement that keep a failed run from destroying an earlier result or an input.

mod csv_thread;
mod output_guard;
mod plot;
pub mod plot_style;
mod record;
pub(crate) mod replace;
mod summary;

pub use csv_thread::CsvWriterThread;
pub use output_guard::{check_writable, check_writable_dir, parent_exists, refuse_overwrite};
pub use plot::plot_scenario;
pub use record::{short_number, CsvStream, Recording};
pub use replace::write_in_place;
pub use summary::{markdown_table, summarize, Summary, FALL_TILT_DEG};
