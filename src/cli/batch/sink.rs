//! Where the records that are not files of their own go: JSON lines, or
//! anything on stdout (where CSV rows follow one header).

use std::io::{self, Write};

use crate::cli::output::AtomicFile;

pub enum Sink {
    /// Every task writes its own file.
    Files,
    Stdout,
    File(AtomicFile),
}

impl Sink {
    /// Writes one record, as the main thread receives them: in input order.
    pub fn emit(&mut self, line: &[u8]) -> io::Result<()> {
        match self {
            Sink::Files => Ok(()),
            Sink::Stdout => io::stdout().lock().write_all(line),
            Sink::File(f) => f
                .write_all(line)
                .map_err(|e| io::Error::new(e.kind(), format!("cannot write corners.jsonl: {e}"))),
        }
    }

    /// Flushes stdout (a closed pipe is no error here) or commits the file.
    pub fn finish(self) -> Result<(), String> {
        match self {
            Sink::Files => Ok(()),
            Sink::Stdout => match io::stdout().lock().flush() {
                Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
                    Err(format!("cannot write to standard output: {e}"))
                }
                _ => Ok(()),
            },
            Sink::File(f) => f
                .commit()
                .map_err(|e| format!("cannot write corners.jsonl: {e}")),
        }
    }
}
