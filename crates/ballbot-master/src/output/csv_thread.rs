//! A [`CsvStream`] on a thread of its own, so that formatting the numbers of a run overlaps the
//! run instead of following it (on a 2-core machine formatting a 60 s run at 8 ms took about a
//! tenth of the whole command, BENCHMARKS.md).
//!
//! The rows go to a temporary file next to the target, put in its place when the run has
//! succeeded (replace.rs): a failed run leaves the previous file as it was, a reader never sees
//! half a file, and releasing a previous file's blocks (several milliseconds for a long run's
//! CSV) happens on the writer thread, not before the run.

use ballbot_record::replace::{partial_path, put_in_place};
use ballbot_record::CsvStream;
use std::path::Path;

use crate::MasterError;
use ballbot_record::RecordError;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

/// Rows handed to the writer at once: few enough hand-overs to cost nothing per row.
const ROWS_PER_CHUNK: usize = 256;
/// Chunks that may wait for the writer before the run waits for it (bounds the memory held).
const CHUNKS_IN_FLIGHT: usize = 64;

/// Rows go in with [`CsvWriterThread::row`]; [`CsvWriterThread::finish`] waits for the file.
pub struct CsvWriterThread {
    cells: usize,
    chunk: Vec<f64>,
    to_writer: Option<SyncSender<Message>>,
    writer: Option<JoinHandle<Result<(), MasterError>>>,
}

enum Message {
    Rows(Vec<f64>),
    /// The run succeeded: put the file in place.
    Commit,
}

impl CsvWriterThread {
    /// Creates the temporary file and writes its header here (so a path that cannot be written
    /// is reported before the run starts), then starts the writer.
    pub fn create(path: &Path, columns: &[String]) -> Result<CsvWriterThread, MasterError> {
        let partial = partial_path(path);
        let mut out = CsvStream::create(&partial, columns).map_err(|e| {
            // The message names the file the user asked for.
            MasterError::from(e)
                .context(|m| m.replace(&partial.display().to_string(), &path.display().to_string()))
        })?;
        let cells = columns.len() + 1;
        let (to_writer, messages) = sync_channel::<Message>(CHUNKS_IN_FLIGHT);
        let target = path.to_path_buf();
        let writer = std::thread::Builder::new()
            .name("csv writer".into())
            .spawn(move || {
                let written = (|| -> Result<(), RecordError> {
                    for m in messages {
                        match m {
                            Message::Rows(chunk) => {
                                for r in chunk.chunks_exact(cells) {
                                    out.row(r)?;
                                }
                            }
                            Message::Commit => {
                                out.finish()?;
                                return put_in_place(&partial, &target);
                            }
                        }
                    }
                    // No commit: the run failed, the previous file stays.
                    Err(RecordError::Write(String::new()))
                })()
                .map_err(MasterError::from);
                if written.is_err() {
                    let _ = std::fs::remove_file(&partial);
                }
                written
            })
            .map_err(|e| {
                MasterError::Host(format!(
                    "cannot start the CSV writer for {}: {e}",
                    path.display()
                ))
            })?;
        Ok(CsvWriterThread {
            cells,
            chunk: Vec::with_capacity(cells * ROWS_PER_CHUNK),
            to_writer: Some(to_writer),
            writer: Some(writer),
        })
    }

    /// Queues one row `[time, columns...]`. A writer that has stopped (a write failed) keeps
    /// its error for [`CsvWriterThread::finish`]; rows after that are dropped.
    pub fn row(&mut self, r: &[f64]) -> Result<(), MasterError> {
        if r.len() != self.cells {
            return Err(MasterError::Output(format!(
                "a CSV row of {} values, expected {}",
                r.len(),
                self.cells
            )));
        }
        self.chunk.extend_from_slice(r);
        if self.chunk.len() >= self.cells * ROWS_PER_CHUNK {
            self.hand_over();
        }
        Ok(())
    }

    fn hand_over(&mut self) {
        if self.chunk.is_empty() {
            return;
        }
        let full = std::mem::replace(
            &mut self.chunk,
            Vec::with_capacity(self.cells * ROWS_PER_CHUNK),
        );
        self.send(Message::Rows(full));
    }

    fn send(&mut self, m: Message) {
        if let Some(tx) = &self.to_writer {
            if tx.send(m).is_err() {
                // The writer returned early with an error: finish() reports it.
                self.to_writer = None;
            }
        }
    }

    /// Hands over the last rows, puts the file in place, and returns the writer's result.
    pub fn finish(mut self) -> Result<(), MasterError> {
        self.hand_over();
        self.send(Message::Commit);
        self.close()
    }

    fn close(&mut self) -> Result<(), MasterError> {
        self.to_writer = None;
        match self.writer.take() {
            Some(w) => w.join().unwrap_or_else(|_| {
                Err(MasterError::Output(
                    "the CSV writer stopped unexpectedly".into(),
                ))
            }),
            None => Ok(()),
        }
    }
}

impl Drop for CsvWriterThread {
    /// A run that failed (dropped without [`CsvWriterThread::finish`]) leaves the previous file
    /// as it was, removes the temporary one and leaves no thread behind.
    fn drop(&mut self) {
        let _ = self.close();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ballbot_record::Recording;

    #[test]
    fn writes_what_write_csv_writes() {
        let dir = tempfile::tempdir().unwrap();
        let cols = vec!["a".to_string(), "b".to_string()];
        let mut rec = Recording::new(cols.clone());
        // More rows than one chunk, and a last chunk that is not full.
        for k in 0..(ROWS_PER_CHUNK * 3 + 17) {
            let t = k as f64 * 1e-3;
            rec.push(vec![t, t.sin(), -0.5 * t]);
        }
        let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
        rec.write_csv(&a).unwrap();
        let mut w = CsvWriterThread::create(&b, &cols).unwrap();
        for r in &rec.rows {
            w.row(r).unwrap();
        }
        w.finish().unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    }

    #[test]
    fn a_failed_run_keeps_the_previous_file_and_leaves_no_partial_one() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.csv");
        std::fs::write(&path, "previous").unwrap();
        let mut w = CsvWriterThread::create(&path, &["a".into()]).unwrap();
        for k in 0..(ROWS_PER_CHUNK * 2) {
            w.row(&[k as f64, 1.0]).unwrap();
        }
        drop(w);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "previous");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "only the previous file: {left:?}");
        // A run that succeeds replaces it.
        let mut w = CsvWriterThread::create(&path, &["a".into()]).unwrap();
        w.row(&[0.0, 1.0]).unwrap();
        w.finish().unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "\"time\",\"a\"\n0,1\n"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_row_of_the_wrong_length_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let mut w = CsvWriterThread::create(&dir.path().join("c.csv"), &["a".into()]).unwrap();
        let e = w.row(&[0.0, 1.0, 2.0]).unwrap_err();
        assert!(
            matches!(&e, MasterError::Output(m) if m.contains("3 values, expected 2")),
            "{e}"
        );
    }

    #[test]
    fn an_unwritable_path_is_reported_before_the_run() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("file");
        std::fs::write(&file, "").unwrap();
        // A directory below a file cannot be created.
        let e = CsvWriterThread::create(&file.join("x.csv"), &["a".into()])
            .err()
            .unwrap();
        assert!(
            matches!(&e, MasterError::Output(m) if m.contains("cannot write")),
            "{e}"
        );
    }
}
