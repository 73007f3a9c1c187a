//! The progress bar of a sweep on stderr: runs done of the total, rate and ETA (hidden when
//! stderr is not a terminal, as indicatif does).

use ballbot_sweep::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// Draws the sweep's progress events (nothing if not `visible`).
pub struct SweepBar {
    visible: bool,
    bar: Option<ProgressBar>,
}

impl SweepBar {
    pub fn new(visible: bool) -> Self {
        SweepBar { visible, bar: None }
    }

    pub fn show(&mut self, p: Progress) {
        if !self.visible {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let b = ProgressBar::new(p.total as u64);
            b.set_style(
                ProgressStyle::with_template(
                    "[{elapsed_precise}] {bar:40} {pos}/{len} runs ({per_sec}, ETA {eta}) {msg}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            if p.kept > 0 {
                b.set_message(format!("{} kept from the earlier run", p.kept));
            }
            // The rate and ETA count only the runs of this process.
            b.set_position(p.done as u64);
            b.reset_eta();
            b
        });
        bar.set_position(p.done as u64);
        if p.done >= p.total {
            bar.finish_and_clear();
        }
    }
}
