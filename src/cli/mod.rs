//! The subcommands of the `optcorner` binary.

pub mod batch;
pub mod decode;
pub mod detect;
pub mod info;
pub mod inputs;
pub mod masks;
pub mod output;
pub mod overlay;
pub mod params;

use std::io::{self, Write};
use std::process::ExitCode;

/// Prints `error: {message}` on stderr (never panics, unlike `eprintln!`).
pub fn report_error(message: impl std::fmt::Display) {
    let _ = writeln!(io::stderr().lock(), "error: {message}");
}

/// Writes `text` to stdout. A closed pipe (`| head`) ends quietly with
/// status 1; any other write error is reported.
pub fn emit(text: &str) -> ExitCode {
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::FAILURE,
        Err(e) => {
            report_error(format_args!("cannot write to standard output: {e}"));
            ExitCode::FAILURE
        }
    }
}
