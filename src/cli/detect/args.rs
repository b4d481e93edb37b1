//! `optcorner detect`'s flags and its `--help`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::cli::output::Format;
use crate::cli::params::ParamArgs;

pub use optcorner::image_file::DEFAULT_MAX_PIXELS;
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
          value_parser = crate::cli::whole_in(1, MAX_JOBS))]
    pub jobs: Option<u64>,

    /// Refuse images with more pixels than this, read from the file's header
    /// before decoding.
    #[arg(long = "max-pixels", value_name = "N", default_value_t = DEFAULT_MAX_PIXELS,
          allow_negative_numbers = true, value_parser = crate::cli::whole_in(1, u64::MAX))]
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
   \"counts\": {how many corners passed each cut, and what stopped the rest},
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

Exit status: 0 every input done; 1 some input failed, no GPU adapter, \
interrupted (Ctrl-C) or standard output closed; 2 usage error (nothing is \
detected or written).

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
        crate::cli::overlay::legend()
    );
    cmd.after_help(legend).mut_arg("jobs", |a| {
        a.help(format!(
            "Threads that decode and write images while the detector runs \
             [default: all cores, here {cores}]"
        ))
    })
}
