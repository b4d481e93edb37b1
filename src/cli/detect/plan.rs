//! Planning a `detect` run from its command line: every check that can
//! stop it, and the list of tasks with their settings, decided before the
//! first image is read. It comes in two steps, so that the GPU starts
//! between them: what the command line alone decides ([`request`]), and
//! the outputs and inputs ([`plan`]), which need the output directory
//! created.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use optcorner::image_file::{IMAGE_EXTENSIONS, OVERLAY_SUFFIX};
use optcorner::DetectorConfig;

use super::args::DetectArgs;
use crate::cli::batch::{Settings, Sink, Task, Verbosity};
use crate::cli::decode::{decode_mask, MaskImage};
use crate::cli::inputs::{self, with_suffix, Input};
use crate::cli::output::{AtomicFile, Format};
use crate::cli::params::Parameters;
use crate::cli::report_error;

/// What the command line alone decides.
pub struct Request<'a> {
    pub config: DetectorConfig,
    /// `--out DIR`; `None` for standard output.
    out_arg: Option<&'a Path>,
    format: Format,
    /// The inputs, listed before the GPU starts where the results go to
    /// standard output.
    early: Option<inputs::Expanded>,
    /// `--mask FILE`, as shown, and read.
    mask: Option<(String, MaskImage)>,
}

/// A run ready to go.
pub struct Plan {
    pub tasks: Vec<Task>,
    pub settings: Settings,
    pub sink: Sink,
}

/// The configuration, the format and the `--mask` image, with the checks
/// on them; on standard output, the inputs too.
pub fn request(args: &DetectArgs) -> Result<Request<'_>, ExitCode> {
    let config = args.params.config().map_err(usage_error)?;
    // `--out -` is standard output, as no `--out` at all.
    let out_arg = args.out.as_deref().filter(|p| p.as_os_str() != "-");
    let to_stdout = out_arg.is_none();
    let format = args.format.unwrap_or(if to_stdout {
        Format::Jsonl
    } else {
        Format::Json
    });
    if to_stdout && args.overlay {
        return Err(usage_error(
            "'--overlay' writes an image file per input and needs '--out DIR'; \
             standard output carries only the corners",
        ));
    }
    // On stdout there is no output directory to keep out of the inputs, so
    // they are listed first: a conflict is refused before the GPU starts.
    let early = if to_stdout {
        Some(expand_inputs(args, None)?)
    } else {
        None
    };
    if let Some(e) = &early {
        if format == Format::Json && e.inputs.len() > 1 {
            return Err(usage_error(format_args!(
                "'--format json' writes one JSON document per image, and standard output \
                 holds one document; {} images were given: use '--format jsonl' (one line \
                 per image, the default on standard output) or '--out DIR' (DIR/<name>.json each)",
                e.inputs.len()
            )));
        }
    }
    // Read once, before the GPU starts: every image uses it.
    let mask = match &args.mask {
        None => None,
        Some(path) => match decode_mask(path, args.max_pixels) {
            Ok(m) => Some((path.display().to_string(), m)),
            Err(e) => return Err(setup_error(format_args!("mask {}: {e}", path.display()))),
        },
    };
    Ok(Request {
        config,
        out_arg,
        format,
        early,
        mask,
    })
}

/// The output directory (created), the inputs, the sink and the tasks.
pub fn plan(args: &DetectArgs, request: Request) -> Result<Plan, ExitCode> {
    let Request {
        config,
        out_arg,
        format,
        early,
        mask,
    } = request;
    let out_dir = match out_arg {
        None => None,
        Some(dir) => Some(prepare_out_dir(dir).map_err(setup_error)?),
    };
    let expanded = match early {
        Some(e) => e,
        None => expand_inputs(args, out_dir.as_deref())?,
    };
    if !args.quiet {
        note_skipped_subdirectories(&expanded);
    }
    let inputs = expanded.inputs;
    if inputs.is_empty() {
        report_error(nothing_found(
            args,
            !expanded.skipped_subdirectories.is_empty(),
        ));
        return Err(ExitCode::FAILURE);
    }
    let mut protected = inputs::protected_names(&inputs);
    // Masks are inputs too: no output may replace one.
    let masks = args.mask.iter().cloned().chain(
        args.mask_dir
            .iter()
            .flat_map(|d| inputs.iter().map(move |i| inputs::mask_path(d, i))),
    );
    protected.extend(masks.filter_map(|m| std::fs::canonicalize(m).ok()));
    let sink = open_sink(out_dir.as_deref(), format, &protected)?;
    let tasks = inputs
        .into_iter()
        .map(|input| task(args, input, out_dir.as_deref(), out_arg, format))
        .collect();
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |n| n as usize,
    );
    let verbosity = if args.quiet {
        Verbosity::Quiet
    } else if args.verbose {
        Verbosity::Verbose
    } else {
        Verbosity::Normal
    };
    let settings = Settings {
        format,
        max_pixels: args.max_pixels,
        jobs,
        verbosity,
        progress: !args.quiet && std::io::stderr().is_terminal(),
        parameters: Parameters::from(&config),
        protected,
        mask,
    };
    Ok(Plan {
        tasks,
        settings,
        sink,
    })
}

/// The note, per directory input, of the subdirectories it skipped.
fn note_skipped_subdirectories(expanded: &inputs::Expanded) {
    for (dir, n) in &expanded.skipped_subdirectories {
        let noun = if *n == 1 {
            "subdirectory"
        } else {
            "subdirectories"
        };
        let _ = writeln!(
            std::io::stderr().lock(),
            "note: {}: skipped {n} {noun}; -r descends",
            dir.display()
        );
    }
}

/// Where the records that are not files of their own go.
fn open_sink(
    out_dir: Option<&Path>,
    format: Format,
    protected: &std::collections::HashSet<PathBuf>,
) -> Result<Sink, ExitCode> {
    match (out_dir, format) {
        (None, _) => Ok(Sink::Stdout),
        (Some(dir), Format::Jsonl) => {
            let target = dir.join("corners.jsonl");
            if protected.contains(&target) {
                report_error(format_args!(
                    "refusing to write {}: that is an input file",
                    target.display()
                ));
                return Err(ExitCode::FAILURE);
            }
            match AtomicFile::create(&target) {
                Ok(f) => Ok(Sink::File(f)),
                Err(e) => {
                    report_error(format_args!("cannot write {}: {e}", target.display()));
                    Err(ExitCode::FAILURE)
                }
            }
        }
        (Some(_), _) => Ok(Sink::Files),
    }
}

/// One input's task: the files it writes under `out_dir` (each as a
/// canonical path and as shown, under `out_arg`) and its own mask.
fn task(
    args: &DetectArgs,
    input: Input,
    out_dir: Option<&Path>,
    out_arg: Option<&Path>,
    format: Format,
) -> Task {
    let shown_out = |rel: &Path| out_arg.unwrap_or(Path::new("")).join(rel);
    let file = |suffix: &str| {
        out_dir.map(|d| {
            let rel = with_suffix(&input.key, suffix);
            (d.join(&rel), shown_out(&rel))
        })
    };
    let record = match format {
        Format::Json => file(".json"),
        Format::Csv => file(".csv"),
        Format::Jsonl => None,
    };
    let overlay = if args.overlay {
        file(OVERLAY_SUFFIX)
    } else {
        None
    };
    Task {
        shown: input.path.to_string_lossy().into_owned(),
        mask: args.mask_dir.as_ref().map(|d| inputs::mask_path(d, &input)),
        input,
        record,
        overlay,
    }
}

/// A usage error: the message, a pointer to `--help`, status 2.
pub fn usage_error(message: impl std::fmt::Display) -> ExitCode {
    report_error(format_args!(
        "{message}\n\nFor more information, try '--help'."
    ));
    ExitCode::from(2)
}

/// A file or folder that a flag names cannot be used (`--mask FILE`, `--out
/// DIR`; `--config FILE` fails through [`usage_error`]): the run stops before
/// any image, with the usage errors' status, 2.
fn setup_error(message: impl std::fmt::Display) -> ExitCode {
    report_error(message);
    ExitCode::from(2)
}

/// Why no input was found: the folders looked in and the names looked for.
fn nothing_found(args: &DetectArgs, skipped_subdirectories: bool) -> String {
    let folders: Vec<String> = args
        .images
        .iter()
        .filter(|p| p.as_os_str() != "-")
        .map(|p| p.display().to_string())
        .collect();
    let place = if folders.is_empty() {
        "the paths on standard input".to_string()
    } else {
        folders.join(", ")
    };
    let names = IMAGE_EXTENSIONS.map(|e| format!("*.{e}")).join(" ");
    let deeper = if skipped_subdirectories {
        "; -r descends into subdirectories"
    } else {
        ""
    };
    format!(
        "no image files found in {place} (a folder's files are picked by name: {names}, \
         any case, not *{}){deeper}",
        OVERLAY_SUFFIX
    )
}

/// The inputs on the command line, expanded; on failure, the exit status.
fn expand_inputs(args: &DetectArgs, skip_dir: Option<&Path>) -> Result<inputs::Expanded, ExitCode> {
    inputs::expand(&args.images, args.recursive, skip_dir).map_err(|e| {
        report_error(format_args!("cannot read the list of inputs on stdin: {e}"));
        ExitCode::FAILURE
    })
}

/// Creates the output directory and returns its canonical path.
fn prepare_out_dir(out: &Path) -> Result<PathBuf, String> {
    if out.exists() && !out.is_dir() {
        return Err(format!(
            "{}: output path exists and is not a directory",
            out.display()
        ));
    }
    std::fs::create_dir_all(out)
        .map_err(|e| format!("{}: cannot create output directory: {e}", out.display()))?;
    std::fs::canonicalize(out)
        .map_err(|e| format!("{}: cannot open output directory: {e}", out.display()))
}
