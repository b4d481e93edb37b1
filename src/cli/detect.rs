//! `optcorner detect`: corners of a batch of images, one JSON file each.
//!
//! A bad input is reported on stderr and skipped; the batch goes on and the
//! exit status is 1. Outputs are written to a temporary file in the output
//! directory and renamed into place, so no reader sees a half-written file,
//! and no output may replace one of the batch's input files.

use std::collections::HashSet;
use std::ffi::OsString;
use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use image::{DynamicImage, ImageError, ImageReader};
use optcorner::{Backend, Corner, Detector, DetectorConfig};
use serde::Serialize;

use super::report_error;

#[derive(Args, Debug)]
#[command(after_help = "Writes DIR/<image stem>.json for each IMAGE:\n  \
    {\"image\": PATH, \"width\": W, \"height\": H, \"corners\": \
    [{\"x\", \"y\", \"response\", \"type\", \"type_name\"}, ...]}\n\
    Corners are strongest first; x is the column, y the row, from the top-left pixel centre.\n\n\
    Example:\n  optcorner detect examples/data/blocks.png --out out --format json")]
pub struct DetectArgs {
    /// Input images (PNG, JPEG, TIFF, ...); colour is converted to grey.
    #[arg(value_name = "IMAGE", required = true)]
    pub images: Vec<PathBuf>,

    /// Output directory, created if missing.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Json)]
    pub format: Format,

    /// Where the detector runs: `gpu` (any wgpu adapter, software Vulkan
    /// such as lavapipe included) or `reference` (f64 CPU code, no GPU).
    #[arg(long, value_enum, default_value_t = BackendArg::Gpu)]
    pub backend: BackendArg,

    /// Relative threshold: candidates need C ≥ F·max C, F in [0, 1]
    /// [default: the preset's, 0.5].
    #[arg(long = "threshold-rel", value_name = "F", value_parser = parse_fraction)]
    pub threshold_rel: Option<f64>,

    /// Keep at most N corners per image, strongest first [default: all].
    #[arg(long = "max-corners", value_name = "N",
          value_parser = clap::value_parser!(u64).range(1..))]
    pub max_corners: Option<u64>,

    /// Parameter set: `default` (zero-mean masks, NMS, border margin) or
    /// `paper` (the paper's literal method).
    #[arg(long, value_enum, default_value_t = Preset::Default)]
    pub preset: Preset,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// One JSON object per image.
    Json,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BackendArg {
    /// WGSL compute shaders through wgpu.
    Gpu,
    /// The f64 CPU reference.
    Reference,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// The project's tuned configuration.
    Default,
    /// The paper's literal method (raw masks, no NMS, no border margin).
    Paper,
}

#[derive(Serialize)]
struct ImageOut<'a> {
    image: &'a str,
    width: u32,
    height: u32,
    corners: Vec<CornerOut>,
}

#[derive(Serialize)]
struct CornerOut {
    x: f32,
    y: f32,
    response: f32,
    #[serde(rename = "type")]
    corner_type: u32,
    type_name: &'static str,
}

impl From<&Corner> for CornerOut {
    fn from(c: &Corner) -> Self {
        CornerOut {
            x: c.x,
            y: c.y,
            response: c.response,
            corner_type: c.corner_type.number(),
            type_name: c.corner_type.name(),
        }
    }
}

pub fn config(args: &DetectArgs) -> DetectorConfig {
    let mut config = match args.preset {
        Preset::Default => DetectorConfig::default(),
        Preset::Paper => DetectorConfig::paper(),
    };
    if let Some(t) = args.threshold_rel {
        config.threshold_relative = t;
    }
    if let Some(n) = args.max_corners {
        config.max_corners = Some(usize::try_from(n).unwrap_or(usize::MAX));
    }
    config
}

pub fn run(args: &DetectArgs) -> ExitCode {
    let backend = match args.backend {
        BackendArg::Gpu => Backend::Gpu,
        BackendArg::Reference => Backend::Reference,
    };
    let detector = match Detector::new(config(args), backend) {
        Ok(d) => d,
        Err(e) => {
            report_error(e);
            return ExitCode::FAILURE;
        }
    };
    if args.out.exists() && !args.out.is_dir() {
        report_error(format_args!(
            "{}: output path exists and is not a directory",
            args.out.display()
        ));
        return ExitCode::FAILURE;
    }
    if let Err(e) = fs::create_dir_all(&args.out) {
        report_error(format_args!(
            "{}: cannot create output directory: {e}",
            args.out.display()
        ));
        return ExitCode::FAILURE;
    }
    let out_dir = match fs::canonicalize(&args.out) {
        Ok(d) => d,
        Err(e) => {
            report_error(format_args!(
                "{}: cannot open output directory: {e}",
                args.out.display()
            ));
            return ExitCode::FAILURE;
        }
    };
    // Every name an input goes by, so that no output replaces one.
    let protected: HashSet<PathBuf> = args.images.iter().flat_map(|p| resolved(p)).collect();
    let mut written = HashSet::new();
    let mut failures = 0usize;
    for path in &args.images {
        match process(path, &out_dir, &detector, &protected, &mut written) {
            Ok((count, name)) => {
                let _ = writeln!(
                    io::stdout().lock(),
                    "{}: {count} corners -> {}",
                    path.display(),
                    args.out.join(name).display()
                );
            }
            Err(reason) => {
                failures += 1;
                report_error(format_args!("{}: {reason}", path.display()));
            }
        }
    }
    if failures > 0 {
        report_error(format_args!(
            "{failures} of {} inputs failed",
            args.images.len()
        ));
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// The canonical path of `p` and its directory-canonical path (its symlink
/// itself, not resolved), where they exist.
fn resolved(p: &Path) -> Vec<PathBuf> {
    let mut names = Vec::new();
    if let Ok(c) = fs::canonicalize(p) {
        names.push(c);
    }
    if let Some(name) = p.file_name() {
        let parent = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if let Ok(d) = fs::canonicalize(parent) {
            names.push(d.join(name));
        }
    }
    names
}

/// One input: the corner count and the output's file name, or why it failed.
fn process(
    path: &Path,
    out_dir: &Path,
    detector: &Detector,
    protected: &HashSet<PathBuf>,
    written: &mut HashSet<PathBuf>,
) -> Result<(usize, OsString), String> {
    let stem = path
        .file_stem()
        .ok_or_else(|| "not a file name".to_string())?;
    let mut name = stem.to_os_string();
    name.push(".json");
    let output = out_dir.join(&name);
    if protected.contains(&output) {
        return Err(format!(
            "refusing to write {}: that is an input file",
            name.to_string_lossy()
        ));
    }
    if written.contains(&output) {
        return Err(format!(
            "{} was already written for an earlier input with the same file stem; \
             run it separately or rename it",
            name.to_string_lossy()
        ));
    }
    let image = decode(path)?;
    let (width, height) = (image.width(), image.height());
    let corners = match &image {
        Gray::U8(i) => detector.detect(i),
        Gray::U16(i) => detector.detect(i),
        Gray::F32(i) => detector.detect(i),
    }
    .map_err(|e| format!("detection failed: {e}"))?;
    let record = ImageOut {
        image: &path.to_string_lossy(),
        width,
        height,
        corners: corners.iter().map(CornerOut::from).collect(),
    };
    let mut json =
        serde_json::to_vec_pretty(&record).map_err(|e| format!("cannot encode JSON: {e}"))?;
    json.push(b'\n');
    write_atomically(out_dir, &output, &json)
        .map_err(|e| format!("cannot write {}: {e}", name.to_string_lossy()))?;
    written.insert(output);
    Ok((corners.len(), name))
}

enum Gray {
    U8(image::GrayImage),
    U16(image::ImageBuffer<image::Luma<u16>, Vec<u16>>),
    F32(image::ImageBuffer<image::Luma<f32>, Vec<f32>>),
}

impl Gray {
    fn width(&self) -> u32 {
        match self {
            Gray::U8(i) => i.width(),
            Gray::U16(i) => i.width(),
            Gray::F32(i) => i.width(),
        }
    }
    fn height(&self) -> u32 {
        match self {
            Gray::U8(i) => i.height(),
            Gray::U16(i) => i.height(),
            Gray::F32(i) => i.height(),
        }
    }
}

/// Reads and decodes an image (format from its content, else its extension)
/// and brings it to grey at its own depth: 16-bit sources to `u16`, float
/// sources to `f32`, everything else to `u8`.
fn decode(path: &Path) -> Result<Gray, String> {
    let meta = fs::metadata(path).map_err(|e| format!("cannot read: {e}"))?;
    if meta.is_dir() {
        return Err("cannot read: is a directory".into());
    }
    if meta.len() == 0 {
        return Err("cannot decode: the file is empty".into());
    }
    let image = ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|e| format!("cannot read: {e}"))?
        .decode()
        .map_err(|e| match e {
            ImageError::IoError(e) => format!("cannot read: {e}"),
            other => format!("cannot decode: {other}"),
        })?;
    Ok(match &image {
        DynamicImage::ImageLuma16(_)
        | DynamicImage::ImageLumaA16(_)
        | DynamicImage::ImageRgb16(_)
        | DynamicImage::ImageRgba16(_) => Gray::U16(image.to_luma16()),
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => {
            Gray::F32(image.to_luma32f())
        }
        _ => Gray::U8(image.to_luma8()),
    })
}

/// Writes `bytes` to a hidden temporary file in `dir`, then renames it to
/// `target`; the temporary file is removed if anything fails.
fn write_atomically(dir: &Path, target: &Path, bytes: &[u8]) -> io::Result<()> {
    let base = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let pid = std::process::id();
    let mut attempt = 0u32;
    let (tmp, mut file) = loop {
        let tmp = dir.join(format!(".{base}.{pid}.{attempt}.tmp"));
        match File::create_new(&tmp) {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 100 => attempt += 1,
            Err(e) => return Err(e),
        }
    };
    let result = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            fs::rename(&tmp, target)
        });
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

fn parse_fraction(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        Ok(v) => Err(format!("must be a fraction in [0, 1], got {v}")),
        Err(_) => Err(format!("`{s}` is not a number")),
    }
}
