//! Repeatability on warped photographs: optcorner's side. See
//! `bench/repeatability.py` (which writes the images, runs the peers and
//! scores every detector) and the "Repeatability" section of
//! `bench/README.md`.
//!
//! ```text
//! python3 bench/repeatability.py generate DIR
//! cargo run --release --example repeatability -- detect DIR [--backend gpu|reference] [--preset default|paper]
//! python3 bench/repeatability.py detect DIR && python3 bench/repeatability.py score DIR
//! ```
//!
//! `detect` runs optcorner on every image of `DIR/pairs.json` with
//! `threshold_relative = 0` and `evidence_noise_multiple = 0` (the
//! thresholds, which the peers' long lists do without too; every other knob
//! as in the preset, so the eigenvalue ratio, the gates where on, and NMS
//! still apply), drops corners within `--border`
//! pixels of the image border and keeps the strongest `--keep`, written to
//! `DIR/detections/optcorner-<preset>.json` in the format the peers use.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Parser, Subcommand};
use optcorner::{Backend, Detector, DetectorConfig};
use serde::{Deserialize, Serialize};

type AnyResult<T> = Result<T, Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(about = "optcorner detections for the repeatability benchmark")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Detect corners on every image listed in DIR/pairs.json.
    Detect {
        dir: PathBuf,
        #[arg(long, default_value = "gpu")]
        backend: String,
        #[arg(long, default_value = "default")]
        preset: String,
        /// Corners kept per image, strongest first.
        #[arg(long, default_value_t = 500)]
        keep: usize,
        /// Corners closer than this to the image border are dropped first, pixels.
        #[arg(long, default_value_t = 8.0)]
        border: f64,
        /// Override knobs for diagnostics, e.g. `--set refine_radius=0
        /// --set angle_tolerance=0` (any knob of the library's table,
        /// `optcorner::knobs::KNOBS`).
        #[arg(long)]
        set: Vec<String>,
        /// Detection file name (default optcorner-<preset>).
        #[arg(long)]
        name: Option<String>,
    },
}

/// The part of `pairs.json` this example reads.
#[derive(Deserialize)]
struct Pairs {
    images: Vec<String>,
}

#[derive(Serialize)]
struct ImageDetections {
    file: String,
    width: u32,
    height: u32,
    /// `[x, y, score]`, strongest first; x the column, y the row (pixel centres).
    ranked: Vec<[f64; 3]>,
    /// Each ranked corner's type number (1..=12, `optcorner::CornerType`).
    corner_types: Vec<u32>,
    /// Each ranked corner's `[opening, bisector]`, degrees (bisector
    /// counter-clockwise from +x, y up), or null where it has none.
    angles: Vec<Option<[f64; 2]>>,
}

#[derive(Serialize)]
struct DetectionFile {
    name: String,
    label: String,
    params: String,
    adapter: String,
    seconds: f64,
    images: Vec<ImageDetections>,
}

fn main() -> AnyResult<()> {
    match Cli::parse().command {
        Command::Detect {
            dir,
            backend,
            preset,
            keep,
            border,
            set,
            name,
        } => detect(&dir, &backend, &preset, keep, border, &set, name),
    }
}

fn adapter_name(backend: Backend) -> String {
    match backend {
        Backend::Reference => "f64 CPU reference".into(),
        Backend::Gpu => match optcorner::gpu::GpuDetector::new(DetectorConfig::default()) {
            Ok(g) => {
                let s = &g.context().summary;
                format!(
                    "{} ({}, {}, {})",
                    s.name, s.backend, s.device_type, s.driver
                )
            }
            Err(e) => format!("unknown ({e})"),
        },
    }
}

fn set_knob(config: &mut DetectorConfig, assignment: &str) -> AnyResult<()> {
    let (knob, value) = assignment
        .split_once('=')
        .ok_or_else(|| format!("--set wants KNOB=VALUE, got {assignment}"))?;
    Ok(config.set_knob(knob, value)?)
}

fn detect(
    dir: &Path,
    backend: &str,
    preset: &str,
    keep: usize,
    border: f64,
    set: &[String],
    name: Option<String>,
) -> AnyResult<()> {
    let backend = match backend {
        "gpu" => Backend::Gpu,
        "reference" => Backend::Reference,
        _ => return Err(format!("--backend must be gpu or reference, got {backend}").into()),
    };
    let preset_config = match preset {
        "default" => DetectorConfig::default(),
        "paper" => DetectorConfig::paper(),
        _ => return Err(format!("--preset must be default or paper, got {preset}").into()),
    };
    let mut config = DetectorConfig {
        threshold_relative: Some(0.0),
        threshold_absolute: 0.0,
        evidence_noise_multiple: 0.0,
        max_corners: None,
        ..preset_config
    };
    for assignment in set {
        set_knob(&mut config, assignment)?;
    }
    config.validate()?;
    let pairs_path = dir.join("pairs.json");
    let text = std::fs::read_to_string(&pairs_path).map_err(|e| {
        format!(
            "{}: {e} (run `bench/repeatability.py generate` first)",
            pairs_path.display()
        )
    })?;
    let pairs: Pairs = serde_json::from_str(&text)?;
    let adapter = adapter_name(backend);
    let detector = Detector::new(config, backend)?;
    let started = Instant::now();
    let mut images = Vec::new();
    let mut total = 0usize;
    for file in &pairs.images {
        let img = image::open(dir.join(file))
            .map_err(|e| format!("{file}: {e}"))?
            .to_luma8();
        let (w, h) = img.dimensions();
        let (max_x, max_y) = ((w - 1) as f64 - border, (h - 1) as f64 - border);
        let kept: Vec<optcorner::Corner> = detector
            .detect(&img)?
            .into_iter()
            .filter(|c| {
                let (x, y) = (c.x as f64, c.y as f64);
                x >= border && y >= border && x <= max_x && y <= max_y
            })
            .take(keep)
            .collect();
        total += kept.len();
        images.push(ImageDetections {
            file: file.clone(),
            width: w,
            height: h,
            ranked: kept
                .iter()
                .map(|c| [c.x as f64, c.y as f64, c.response as f64])
                .collect(),
            corner_types: kept.iter().map(|c| c.corner_type.number()).collect(),
            angles: kept
                .iter()
                .map(|c| {
                    c.angle
                        .map(|a| [a.opening_degrees as f64, a.bisector_degrees as f64])
                })
                .collect(),
        });
    }
    let seconds = started.elapsed().as_secs_f64();
    let tweaks = if set.is_empty() {
        String::new()
    } else {
        format!(" ({})", set.join(", "))
    };
    let name = name.unwrap_or_else(|| format!("optcorner-{preset}"));
    eprintln!(
        "{name}: {} images in {seconds:.1} s on {adapter}, {:.0} corners per image kept",
        images.len(),
        total as f64 / images.len().max(1) as f64
    );
    let out = DetectionFile {
        label: format!("optcorner {preset}{tweaks}"),
        params: format!(
            "preset {preset} with threshold_relative=0, threshold_absolute=0, \
             evidence_noise_multiple=0; \
             border {border} px dropped, strongest {keep} kept; {config:?}"
        ),
        adapter,
        seconds,
        images,
        name,
    };
    let out_dir = dir.join("detections");
    std::fs::create_dir_all(&out_dir)?;
    let path = out_dir.join(format!("{}.json", out.name));
    std::fs::write(&path, serde_json::to_string(&out)?)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}
