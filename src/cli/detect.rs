//! `optcorner detect`: corners of a batch of images.
//!
//! Inputs are files, directories or `-` (paths on stdin), see [`super::inputs`].
//! Without `--out` (or with `--out -`) the results go to standard output:
//! JSON lines by default, one CSV table with `--format csv`, or one JSON
//! document with `--format json` for a single image. With `--out DIR` each
//! result is written under DIR at the input's path relative to the directory
//! it was found in, as JSON (the default there) or CSV, or all of them as
//! JSON lines in `DIR/corners.jsonl`. A bad input is reported on stderr and
//! skipped; the batch goes on and the exit status is 1.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use optcorner::{Backend, Detector};

use super::batch::{self, Settings, Sink, Task, Verbosity};
use super::decode::decode_mask;
use super::inputs::{self, with_suffix};
use super::output::{AtomicFile, Format};
use super::params::{ParamArgs, Parameters};
use super::report_error;

pub const DEFAULT_MAX_PIXELS: u64 = 500_000_000;
/// The most `--jobs` threads.
const MAX_JOBS: u64 = 1024;

#[derive(Args, Debug)]
#[command(after_help = AFTER_HELP)]
pub struct DetectArgs {
    /// Input images, directories of images, or `-` to read paths from stdin,
    /// one per line. Formats (known by content, else by extension): PNG,
    /// JPEG, TIFF, BMP, PNM, WebP; 8- or 16-bit or float; grey, grey+alpha,
    /// RGB or RGBA. Other formats (GIF, TGA, ICO, ...) are refused as
    /// unsupported. Colour becomes grey with the Rec. 709 luma weights
    /// 0.2126 R + 0.7152 G + 0.0722 B on the stored values; alpha is ignored;
    /// 16-bit and float keep their precision; NaN and infinite float pixels
    /// count as 0. An EXIF orientation is applied first, as photo viewers
    /// do: corners, width and height are those of the displayed image.
    #[arg(value_name = "INPUT", required = true)]
    pub images: Vec<PathBuf>,

    /// Write one file per image under DIR (created if missing) instead of
    /// to standard output; `-` is standard output, as without --out.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Output format: `jsonl` (one line per image, in input order, on stdout
    /// or in DIR/corners.jsonl), `json` (DIR/<name>.json each; on stdout, one
    /// document, for a single image only), `csv` (DIR/<name>.csv each; on
    /// stdout, one table with an `image` column first) [default: jsonl on
    /// stdout, json with --out DIR].
    #[arg(long, value_enum)]
    pub format: Option<Format>,

    /// Where the detector runs: `gpu` (any wgpu adapter, software Vulkan
    /// such as lavapipe included) or `reference` (f64 CPU code, no GPU).
    #[arg(long, value_enum, default_value_t = BackendArg::Gpu)]
    pub backend: BackendArg,

    /// Descend into subdirectories of directory inputs (without it they are
    /// skipped, and stderr says how many).
    #[arg(short, long)]
    pub recursive: bool,

    /// Also write DIR/<name>.overlay.png (needs --out DIR): the image with a
    /// marker at each corner, coloured by type (see below).
    #[arg(long)]
    pub overlay: bool,

    /// Threads that decode and write images while the detector runs
    /// [default: all cores].
    #[arg(short, long, value_name = "N", allow_negative_numbers = true,
          value_parser = super::whole_in(1, MAX_JOBS))]
    pub jobs: Option<u64>,

    /// Refuse images with more pixels than this, read from the file's header
    /// before decoding.
    #[arg(long = "max-pixels", value_name = "N", default_value_t = DEFAULT_MAX_PIXELS,
          allow_negative_numbers = true, value_parser = super::whole_in(1, u64::MAX))]
    pub max_pixels: u64,

    /// Region of interest for every input image: a grey image of the
    /// image's size (as displayed, after EXIF orientation), nonzero where
    /// corners may be reported. The maximum for --threshold-rel is taken
    /// over allowed pixels, and masked pixels suppress none; edges still
    /// come from the whole image.
    #[arg(long, value_name = "FILE", conflicts_with = "mask_dir")]
    pub mask: Option<PathBuf>,

    /// A region of interest per input image (as --mask): DIR/<the input's
    /// path relative to the directory it was found in, extension .png>,
    /// e.g. in/a/x.jpg -> DIR/a/x.png when `in` was given, DIR/x.png for a
    /// file given by name. An image without its mask fails (reported; the
    /// batch goes on).
    #[arg(long = "mask-dir", value_name = "DIR")]
    pub mask_dir: Option<PathBuf>,

    /// Print only errors (no progress bar, no summary).
    #[arg(short, long, conflicts_with = "verbose")]
    pub quiet: bool,

    /// Print a line per image on stderr (corners, output, timings).
    #[arg(short, long)]
    pub verbose: bool,

    #[command(flatten)]
    pub params: ParamArgs,
}

const AFTER_HELP: &str = "\
Without --out the results go to standard output (progress, errors and the \
summary to stderr): one JSON line per image in input order, or with \
--format csv one table, or with --format json one document (a single image \
only: several would not make one JSON document). With --out DIR outputs \
mirror each input's path relative to the directory given on the command \
line (in/a/x.png -> DIR/a/x.json when `in` was given); a file given by name \
goes to DIR/<stem>.json. Names that would collide get -2, -3, ... in input \
order. JSON (and each JSON line):
  {\"image\": PATH, \"width\": W, \"height\": H, \"orientation\": O,
   \"corners\": [{\"x\", \"y\", \"response\", \"type\", \"type_name\",
                \"opening_angle\", \"bisector\"}, ...],
   \"parameters\": {every detector setting used}}
CSV has a row per corner with the same fields as columns (after an `image` \
column on stdout); an angle that could not be measured is null in JSON and \
an empty cell in CSV. Corners are strongest first; x is the column, y the row, from the top-left \
pixel centre of the image as displayed: W, H and the corners come after the \
EXIF orientation O (1-8, 1 when none: 6 means the stored pixels were turned \
90 degrees clockwise) has been applied. Directories are read in name order; \
their subdirectories only with -r (else stderr says how many were skipped); \
their files are picked by extension (png jpg jpeg tif tiff bmp pgm ppm pnm pbm webp, any case; \
*.overlay.png skipped). Outputs are written to a temporary name and renamed, \
never over an input. A file that cannot be read or decoded (empty, \
truncated, not an image, unsupported, over --max-pixels) is reported with \
its reason and skipped. A GPU error fails that image; the GPU device is then \
rebuilt for the rest, or, if it cannot be, the rest run on the reference \
backend (said once on stderr). Ctrl-C stops between images, keeping finished \
outputs. With --mask FILE (every image) or --mask-dir DIR (DIR/<relative \
path>.png for each) corners are reported only where the mask is nonzero; a \
mask of another size than its image, or missing from DIR, fails that image \
(an unreadable --mask FILE stops the run before any).

Exit status: 0 all done, 1 some inputs failed or interrupted, 2 usage error.

Examples:
  optcorner detect photo.png
  optcorner detect photos -r --format csv > corners.csv
  optcorner detect photos --recursive --out corners --overlay";

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BackendArg {
    /// WGSL compute shaders through wgpu.
    Gpu,
    /// The f64 CPU reference.
    Reference,
}

/// The overlay legend, appended to `--help` at start-up.
pub fn annotate_help(cmd: clap::Command) -> clap::Command {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let legend = format!(
        "{AFTER_HELP}\n\nOverlay colours by corner type: {}.",
        super::overlay::legend()
    );
    cmd.after_help(legend).mut_arg("jobs", |a| {
        a.help(format!(
            "Threads that decode and write images while the detector runs \
             [default: all cores, here {cores}]"
        ))
    })
}

fn usage_error(message: impl std::fmt::Display) -> ExitCode {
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

pub fn run(args: &DetectArgs) -> ExitCode {
    let config = match args.params.config() {
        Ok(c) => c,
        Err(e) => return usage_error(e),
    };
    // `--out -` is standard output, as no `--out` at all.
    let out_arg = args.out.as_deref().filter(|p| p.as_os_str() != "-");
    let to_stdout = out_arg.is_none();
    let format = args.format.unwrap_or(if to_stdout {
        Format::Jsonl
    } else {
        Format::Json
    });
    if to_stdout && args.overlay {
        return usage_error(
            "'--overlay' writes an image file per input and needs '--out DIR'; \
             standard output carries only the corners",
        );
    }
    // On stdout there is no output directory to keep out of the inputs, so
    // they are listed first: a conflict is refused before the GPU starts.
    let early = if to_stdout {
        match expand_inputs(args, None) {
            Ok(e) => Some(e),
            Err(code) => return code,
        }
    } else {
        None
    };
    if let Some(e) = &early {
        if format == Format::Json && e.inputs.len() > 1 {
            return usage_error(format_args!(
                "'--format json' writes one JSON document per image, and standard output \
                 holds one document; {} images were given: use '--format jsonl' (one line \
                 per image, the default on standard output) or '--out DIR' (DIR/<name>.json each)",
                e.inputs.len()
            ));
        }
    }
    // Read once, before the GPU starts: every image uses it.
    let mask = match &args.mask {
        None => None,
        Some(path) => match decode_mask(path, args.max_pixels) {
            Ok(m) => Some((path.display().to_string(), m)),
            Err(e) => return setup_error(format_args!("mask {}: {e}", path.display())),
        },
    };
    let backend = match args.backend {
        BackendArg::Gpu => Backend::Gpu,
        BackendArg::Reference => Backend::Reference,
    };
    let detector = match Detector::new(config, backend) {
        Ok(d) => d,
        Err(e) => {
            report_error(e);
            return ExitCode::FAILURE;
        }
    };
    let engine = match batch::Engine::new(detector, config) {
        Ok(e) => e,
        Err(message) => return usage_error(message),
    };
    let out_dir = match out_arg {
        None => None,
        Some(dir) => match prepare_out_dir(dir) {
            Ok(d) => Some(d),
            Err(message) => return setup_error(message),
        },
    };
    let expanded = match early {
        Some(e) => e,
        None => match expand_inputs(args, out_dir.as_deref()) {
            Ok(e) => e,
            Err(code) => return code,
        },
    };
    if !args.quiet {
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
    let inputs = expanded.inputs;
    if inputs.is_empty() {
        report_error(nothing_found(
            args,
            !expanded.skipped_subdirectories.is_empty(),
        ));
        return ExitCode::FAILURE;
    }
    let mut protected = inputs::protected_names(&inputs);
    // Masks are inputs too: no output may replace one.
    let masks = args.mask.iter().cloned().chain(
        args.mask_dir
            .iter()
            .flat_map(|d| inputs.iter().map(move |i| inputs::mask_path(d, i))),
    );
    protected.extend(masks.filter_map(|m| std::fs::canonicalize(m).ok()));
    let sink = match (&out_dir, format) {
        (None, _) => Sink::Stdout,
        (Some(dir), Format::Jsonl) => {
            let target = dir.join("corners.jsonl");
            if protected.contains(&target) {
                report_error(format_args!(
                    "refusing to write {}: that is an input file",
                    target.display()
                ));
                return ExitCode::FAILURE;
            }
            match AtomicFile::create(&target) {
                Ok(f) => Sink::File(f),
                Err(e) => {
                    report_error(format_args!("cannot write {}: {e}", target.display()));
                    return ExitCode::FAILURE;
                }
            }
        }
        (Some(_), _) => Sink::Files,
    };
    let shown_out = |rel: &std::path::Path| out_arg.unwrap_or(std::path::Path::new("")).join(rel);
    let tasks: Vec<Task> = inputs
        .into_iter()
        .map(|input| {
            let file = |suffix: &str| {
                out_dir.as_ref().map(|d| {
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
                file(inputs::OVERLAY_SUFFIX)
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
        })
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
    batch::install_interrupt_handler();
    let summary = batch::run(&tasks, &engine, &settings, sink);
    if summary.failed > 0 || summary.interrupted || summary.broken_pipe {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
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
    let names = inputs::IMAGE_EXTENSIONS.map(|e| format!("*.{e}")).join(" ");
    let deeper = if skipped_subdirectories {
        "; -r descends into subdirectories"
    } else {
        ""
    };
    format!(
        "no image files found in {place} (a folder's files are picked by name: {names}, \
         any case, not *{}){deeper}",
        inputs::OVERLAY_SUFFIX
    )
}

/// The inputs on the command line, expanded; on failure, the exit status.
fn expand_inputs(
    args: &DetectArgs,
    skip_dir: Option<&std::path::Path>,
) -> Result<inputs::Expanded, ExitCode> {
    inputs::expand(&args.images, args.recursive, skip_dir).map_err(|e| {
        report_error(format_args!("cannot read the list of inputs on stdin: {e}"));
        ExitCode::FAILURE
    })
}

/// Creates the output directory and returns its canonical path.
fn prepare_out_dir(out: &std::path::Path) -> Result<PathBuf, String> {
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
