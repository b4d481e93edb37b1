//! `optcorner detect`: corners of a batch of images.
//!
//! Inputs are files, directories or `-` (paths on stdin), see [`crate::cli::inputs`].
//! Without `--out` (or with `--out -`) the results go to standard output:
//! JSON lines by default, one CSV table with `--format csv`, or one JSON
//! document with `--format json` for a single image. With `--out DIR` each
//! result is written under DIR at the input's path relative to the directory
//! it was found in, as JSON (the default there) or CSV, or all of them as
//! JSON lines in `DIR/corners.jsonl`. A bad input is reported on stderr and
//! skipped; the batch goes on and the exit status is 1.
//!
//! A run is planned ([`plan`]: the checks that can stop it, the tasks),
//! then run ([`crate::cli::batch`]); the detector starts between the two
//! steps of the plan.

mod args;
mod plan;

use std::process::ExitCode;

use optcorner::{Backend, Detector, DetectorConfig};

use crate::cli::batch::{self, Engine};
use crate::cli::report_error;
use plan::usage_error;

use args::BackendArg;
pub use args::{annotate_help, DetectArgs};

pub fn run(args: &DetectArgs) -> ExitCode {
    match plan_and_run(args) {
        Ok(code) | Err(code) => code,
    }
}

/// The run; `Err` where it stops before the first image.
fn plan_and_run(args: &DetectArgs) -> Result<ExitCode, ExitCode> {
    let request = plan::request(args)?;
    let engine = start(args.backend, request.config)?;
    let plan = plan::plan(args, request)?;
    batch::install_interrupt_handler();
    let summary = batch::run(&plan.tasks, &engine, &plan.settings, plan.sink);
    Ok(
        if summary.failed > 0 || summary.interrupted || summary.broken_pipe {
            ExitCode::FAILURE
        } else {
            ExitCode::SUCCESS
        },
    )
}

/// The detector on `backend`, in the engine that the batch shares.
fn start(backend: BackendArg, config: DetectorConfig) -> Result<Engine, ExitCode> {
    let backend = match backend {
        BackendArg::Gpu => Backend::Gpu,
        BackendArg::Reference => Backend::Reference,
    };
    let detector = Detector::new(config, backend).map_err(|e| {
        report_error(e);
        ExitCode::FAILURE
    })?;
    Engine::new(detector, config).map_err(usage_error)
}
