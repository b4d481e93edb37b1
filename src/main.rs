//! `optcorner`: the command-line front end of the Optimal Corner Detector.
//!
//! ```text
//! optcorner detect INPUT... --out DIR|- [--format json|csv|jsonl] [--backend gpu|reference]
//!                  [--recursive] [--overlay] [--jobs N] [--max-pixels N] [-q|-v]
//!                  [--preset default|paper] [--config FILE.json] [--half-size N] ...
//! optcorner masks [--size 9] (--type K | --symmetric DEG | --all) [--z 0.2] [--scale S]
//! optcorner info
//! optcorner knobs
//! ```
//!
//! Exit status: 0 every input done; 1 some input failed, no GPU adapter,
//! interrupted (Ctrl-C) or standard output closed; 2 usage error (nothing is
//! detected or written).

mod cli;

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// Optimal Corner Detector (Rangarajan, Shah & Van Brackle, 1989) on the GPU.
#[derive(Parser, Debug)]
#[command(
    name = "optcorner",
    version,
    about,
    long_about = "Optimal Corner Detector (Rangarajan, Shah & Van Brackle, 1989) \
                  on wgpu compute shaders, with an f64 CPU reference.\n\n\
                  Exit status: 0 every input done; 1 some input failed, no \
                  GPU adapter, interrupted (Ctrl-C) or standard output closed; \
                  2 usage error (nothing is detected or written)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Detect corners in images, directories or a list on stdin; write JSON,
    /// CSV or JSON lines (and overlays).
    Detect(Box<cli::detect::DetectArgs>),
    /// Print a corner mask (paper Figs. 2, 4, 5).
    Masks(cli::masks::MasksArgs),
    /// Describe the GPU adapter the detector would use (exit 1 if there is none).
    Info,
    /// Print the detector's knobs (name, flag, range, defaults, meaning) as
    /// a Markdown table: the library's knob table, which README.md quotes.
    Knobs,
}

fn main() -> ExitCode {
    // The detector's defaults and the overlay legend are read from the
    // library into `detect --help`.
    let command = Cli::command().mut_subcommand("detect", cli::detect::annotate_help);
    let matches = command.get_matches();
    let args = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    match args.command {
        Command::Detect(a) => cli::detect::run(&a),
        Command::Masks(a) => cli::masks::run(&a),
        Command::Info => cli::info::run(),
        Command::Knobs => {
            print!("{}", cli::params::markdown_table());
            ExitCode::SUCCESS
        }
    }
}
