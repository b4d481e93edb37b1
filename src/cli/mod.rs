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

/// A flag's parser for whole numbers in `min..=max`, whose message reads as
/// the knobs' do (`must be a whole number in 1..=1024, got 0`). Flags that
/// take it also take negative numbers as values (`allow_negative_numbers`),
/// so `--jobs -1` meets this range message rather than clap's "unexpected
/// argument".
pub fn whole_in(min: u64, max: u64) -> impl Fn(&str) -> Result<u64, String> + Clone {
    move |text: &str| {
        let range = if max == u64::MAX {
            format!("a whole number ≥ {min}")
        } else {
            format!("a whole number in {min}..={max}")
        };
        match text.trim().parse::<i128>() {
            Ok(n) if (i128::from(min)..=i128::from(max)).contains(&n) => Ok(n as u64),
            Ok(n) => Err(format!("must be {range}, got {n}")),
            Err(_) => Err(format!("must be {range}, got `{text}`")),
        }
    }
}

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
