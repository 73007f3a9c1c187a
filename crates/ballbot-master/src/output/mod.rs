//! What a run leaves: the recording and its CSV (crates/ballbot-record), plots, summaries, and the checks and file
//! replacement that keep a failed run from destroying an earlier result or an input.

mod csv_thread;
mod output_guard;
mod plot;
mod summary;

pub use ballbot_record::{replace, short_number, write_in_place, CsvStream, Recording};
pub use csv_thread::CsvWriterThread;
pub use output_guard::{check_writable, check_writable_dir, parent_exists, refuse_overwrite};
pub use plot::plot_scenario;
pub use summary::{markdown_table, summarize, Summary, FALL_TILT_DEG};
