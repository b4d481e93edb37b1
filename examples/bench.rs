//! Quality benchmark: optcorner and its peers on synthetic scenes with exact
//! ground truth. See `bench/README.md`.
//!
//! ```text
//! cargo run --release --example bench -- generate DIR [--per-level 40] [--size 256]
//! cargo run --release --example bench -- evaluate DIR [--preset default|paper] [--backend gpu|reference]
//! cargo run --release --example bench -- score DIR DETECTIONS.json... [--results FILE]
//! cargo run --release --example bench -- sweep DIR --knob NAME --values A,B,C
//! ```
//!
//! `evaluate` writes `DIR/detections/optcorner-<preset>.json` (the same
//! format `bench/peers.py` writes for the peers) and scores it; `score` puts
//! any number of detection files side by side. All scoring is in
//! `bench/metrics.rs`.

#[path = "bench/families.rs"]
mod families;
#[path = "bench/metrics.rs"]
mod metrics;
#[path = "bench/scenes.rs"]
mod scenes;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Parser, Subcommand};
use metrics::{Accumulator, Detection, Scores, BUCKETS};
use optcorner::{Backend, Detector, DetectorConfig};
use scenes::Polarity;
use serde::{Deserialize, Serialize};

type AnyResult<T> = Result<T, Box<dyn std::error::Error>>;

/// Noise levels, grey levels (contrast 100).
const SIGMAS: [f64; 4] = [0.0, 4.0, 8.0, 16.0];

#[derive(Parser)]
#[command(about = "Quality benchmark of optcorner against ground truth")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write the synthetic scenes (PNG) and DIR/ground_truth.json.
    Generate {
        dir: PathBuf,
        /// Images per noise level (half of each polarity).
        #[arg(long, default_value_t = 40)]
        per_level: usize,
        /// Image side, pixels (one shape per 128×128 cell).
        #[arg(long, default_value_t = 256)]
        size: u32,
        /// `standard`: contrast 100, noise σ 0/4/8/16. `dim`: contrast 20,
        /// blurred by a Gaussian of σ 1.5 px, noise σ 0/2/4. `blur`: contrast
        /// 100, blurred by σ 1, 1.25, 1.5, 1.75, 2 px (scene i: i mod 5),
        /// noise 0/4/8. `low-contrast`: contrast 20, sharp, noise 0/2/4.
        /// `junctions`: T, Y and X junctions in polygons of 3–4 grey
        /// levels. `adjacent`: corners with a bar 3–6 px beyond them. Both
        /// of the last at noise 0/4/8/16 (see `bench/families.rs`).
        #[arg(long, default_value = "standard")]
        family: String,
        /// `tuning` (scene seeds 1000 + i: the benchmark's usual scenes) or
        /// `held-out` (seeds 2 000 000 + i), to choose parameters on one and
        /// report the other.
        #[arg(long, default_value = "tuning")]
        split: String,
    },
    /// Run optcorner on every image, score it, print tables.
    Evaluate {
        dir: PathBuf,
        #[arg(long, default_value = "default")]
        preset: String,
        #[arg(long, default_value = "gpu")]
        backend: String,
        /// Also score these detection files (peers) side by side.
        #[arg(long)]
        with: Vec<PathBuf>,
        /// Results JSON (default DIR/results.json).
        #[arg(long)]
        results: Option<PathBuf>,
        /// Match tolerance, pixels.
        #[arg(long, default_value_t = metrics::TOLERANCE)]
        tolerance: f64,
        /// Override knobs of the preset, e.g. `--set evidence_weight=0.9
        /// --set angle_gate=false` (any knob of `optcorner knobs`).
        #[arg(long)]
        set: Vec<String>,
        /// Detection file name (default optcorner-<preset>).
        #[arg(long)]
        name: Option<String>,
    },
    /// Score detection files side by side.
    Score {
        dir: PathBuf,
        files: Vec<PathBuf>,
        /// Results JSON (default DIR/results.json).
        #[arg(long)]
        results: Option<PathBuf>,
        /// Match tolerance, pixels.
        #[arg(long, default_value_t = metrics::TOLERANCE)]
        tolerance: f64,
    },
    /// Vary one DetectorConfig knob, print AP / best F1 / F1 at default.
    Sweep {
        dir: PathBuf,
        /// Any knob of the library's table (`optcorner::knobs::KNOBS`, the
        /// CLI's flags with underscores)
        #[arg(long)]
        knob: String,
        /// Comma-separated values.
        #[arg(long)]
        values: String,
        #[arg(long, default_value = "default")]
        preset: String,
        #[arg(long, default_value = "gpu")]
        backend: String,
        /// Use at most this many images per noise level.
        #[arg(long)]
        limit: Option<usize>,
        /// Match tolerance, pixels.
        #[arg(long, default_value_t = metrics::TOLERANCE)]
        tolerance: f64,
    },
}

#[derive(Serialize, Deserialize, Clone)]
struct GtCorner {
    x: f64,
    y: f64,
    angle: f64,
    /// `corner` (two grey levels) or `junction` (three or more: family
    /// `junctions`; its `angle` is its smallest sector).
    #[serde(default = "corner_kind")]
    kind: String,
}

fn corner_kind() -> String {
    "corner".into()
}

#[derive(Serialize, Deserialize, Clone)]
struct GtImage {
    file: String,
    width: u32,
    height: u32,
    noise_sigma: f64,
    polarity: String,
    scene: usize,
    corners: Vec<GtCorner>,
}

#[derive(Serialize, Deserialize)]
struct GroundTruth {
    #[serde(default)]
    family: String,
    #[serde(default)]
    split: String,
    images: Vec<GtImage>,
}

/// One detector's detections on every image: `ranked` is the long list for
/// the precision–recall curve, `default` what its usual parameters return.
/// Points are `[x, y, score]`, x the column, y the row (pixel centres).
#[derive(Serialize, Deserialize)]
struct DetectionFile {
    name: String,
    label: String,
    #[serde(default)]
    params: String,
    #[serde(default)]
    adapter: String,
    #[serde(default)]
    seconds: f64,
    images: Vec<ImageDetections>,
}

#[derive(Serialize, Deserialize)]
struct ImageDetections {
    file: String,
    ranked: Vec<[f64; 3]>,
    default: Vec<[f64; 3]>,
}

#[derive(Serialize)]
struct GroupResult {
    sigma: f64,
    polarity: String,
    scores: Scores,
}

#[derive(Serialize)]
struct DetectorResult {
    name: String,
    label: String,
    params: String,
    adapter: String,
    seconds: f64,
    groups: Vec<GroupResult>,
}

#[derive(Serialize)]
struct Results {
    tolerance_px: f64,
    border_exclusion_px: f64,
    angle_buckets: [&'static str; 5],
    detectors: Vec<DetectorResult>,
}

fn main() -> AnyResult<()> {
    match Cli::parse().command {
        Command::Generate {
            dir,
            per_level,
            size,
            family,
            split,
        } => generate(&dir, per_level, size, &family, &split),
        Command::Evaluate {
            dir,
            preset,
            backend,
            with,
            results,
            tolerance,
            set,
            name,
        } => {
            let gt = load_truth(&dir)?;
            let mut config = preset_config(&preset)?;
            for assignment in &set {
                let (knob, value) = assignment
                    .split_once('=')
                    .ok_or_else(|| format!("--set wants KNOB=VALUE, got {assignment}"))?;
                config.set_knob(knob, value)?;
            }
            let name = name.unwrap_or_else(|| format!("optcorner-{preset}"));
            let det = run_optcorner(&dir, &gt, config, parse_backend(&backend)?, &name)?;
            let out_dir = dir.join("detections");
            std::fs::create_dir_all(&out_dir)?;
            let path = out_dir.join(format!("{}.json", det.name));
            std::fs::write(&path, serde_json::to_string(&det)?)?;
            eprintln!("wrote {}", path.display());
            let mut files = vec![det];
            for f in with {
                files.push(load_detections(&f)?);
            }
            report(&dir, &gt, &files, results, tolerance)
        }
        Command::Score {
            dir,
            files,
            results,
            tolerance,
        } => {
            let gt = load_truth(&dir)?;
            let files = files
                .iter()
                .map(|f| load_detections(f))
                .collect::<AnyResult<Vec<_>>>()?;
            report(&dir, &gt, &files, results, tolerance)
        }
        Command::Sweep {
            dir,
            knob,
            values,
            preset,
            backend,
            limit,
            tolerance,
        } => sweep(
            &dir,
            &knob,
            &values,
            &preset,
            parse_backend(&backend)?,
            limit,
            tolerance,
        ),
    }
}

fn parse_backend(s: &str) -> AnyResult<Backend> {
    match s {
        "gpu" => Ok(Backend::Gpu),
        "reference" => Ok(Backend::Reference),
        _ => Err(format!("--backend must be gpu or reference, got {s}").into()),
    }
}

fn preset_config(s: &str) -> AnyResult<DetectorConfig> {
    match s {
        "default" => Ok(DetectorConfig::default()),
        "paper" => Ok(DetectorConfig::paper()),
        _ => Err(format!("--preset must be default or paper, got {s}").into()),
    }
}

/// Scene seeds of the tuning split are `1000 + i` (the benchmark as it
/// always was), of the held-out split `2_000_000 + i`; noise seeds likewise.
fn split_seeds(split: &str) -> AnyResult<(u64, u64)> {
    match split {
        "tuning" => Ok((1000, 7_000_000)),
        "held-out" => Ok((2_000_000, 9_000_000)),
        _ => Err(format!("--split must be tuning or held-out, got {split}").into()),
    }
}

/// Grey levels plus seeded Gaussian noise, rounded to 8 bits.
fn render_levels(levels: &[f64], size: u32, sigma: f64, noise_seed: u64) -> image::GrayImage {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(noise_seed);
    let mut img = image::GrayImage::new(size, size);
    for (p, &v) in img.pixels_mut().zip(levels) {
        let v = if sigma > 0.0 {
            v + sigma * scenes::gaussian(&mut rng)
        } else {
            v
        };
        p.0[0] = v.round().clamp(0.0, 255.0) as u8;
    }
    img
}

/// A scene's grey levels before noise.
enum Grey {
    /// The standard polygons' coverage, drawn between two levels.
    Polygons(scenes::Scene, Vec<f64>),
    Levels(Vec<f64>),
}

fn generate(dir: &Path, per_level: usize, size: u32, family: &str, split: &str) -> AnyResult<()> {
    let (scene_base, noise_base) = split_seeds(split)?;
    // (grey levels, blur σ for scene i, noise levels)
    type Blur = fn(usize) -> f64;
    let (levels, blur, sigmas): ((f64, f64), Blur, &[f64]) = match family {
        "standard" | "junctions" | "adjacent" => ((scenes::DARK, scenes::BRIGHT), |_| 0.0, &SIGMAS),
        "dim" => ((118.0, 138.0), |_| 1.5, &[0.0, 2.0, 4.0]),
        "blur" => (
            (scenes::DARK, scenes::BRIGHT),
            |i| 1.0 + 0.25 * (i % 5) as f64,
            &[0.0, 4.0, 8.0],
        ),
        "low-contrast" => ((118.0, 138.0), |_| 0.0, &[0.0, 2.0, 4.0]),
        _ => {
            return Err(format!(
                "--family must be standard, dim, blur, low-contrast, junctions or adjacent, got {family}"
            )
            .into())
        }
    };
    std::fs::create_dir_all(dir)?;
    let mut images = Vec::new();
    for scene_index in 0..per_level {
        let polarity = if scene_index % 2 == 0 {
            Polarity::BrightOnDark
        } else {
            Polarity::DarkOnBright
        };
        let seed = scene_base + scene_index as u64;
        let (grey, corners): (Grey, Vec<GtCorner>) = match family {
            "junctions" | "adjacent" => {
                let s =
                    families::family_scene(family, seed, size, polarity == Polarity::BrightOnDark);
                let corners = s
                    .truth
                    .iter()
                    .map(|t| GtCorner {
                        x: t.corner.x,
                        y: t.corner.y,
                        angle: t.corner.angle,
                        kind: if t.junction { "junction" } else { "corner" }.into(),
                    })
                    .collect();
                (Grey::Levels(s.levels), corners)
            }
            _ => {
                let scene = scenes::random_scene(seed, size, polarity);
                let mut coverage = scene.coverage();
                let b = blur(scene_index);
                if b > 0.0 {
                    coverage = scenes::blur(&coverage, size as usize, b);
                }
                let corners = scene
                    .ground_truth()
                    .iter()
                    .map(|c| GtCorner {
                        x: c.x,
                        y: c.y,
                        angle: c.angle,
                        kind: "corner".into(),
                    })
                    .collect();
                (Grey::Polygons(scene, coverage), corners)
            }
        };
        for &sigma in sigmas {
            let file = format!("s{:02}_{:03}.png", sigma as u32, scene_index);
            let noise_seed = noise_base + scene_index as u64 * 100 + sigma as u64;
            match &grey {
                Grey::Polygons(scene, coverage) => {
                    scene.render_between(coverage, levels, sigma, noise_seed)
                }
                Grey::Levels(grey) => render_levels(grey, size, sigma, noise_seed),
            }
            .save(dir.join(&file))?;
            images.push(GtImage {
                file,
                width: size,
                height: size,
                noise_sigma: sigma,
                polarity: polarity.name().into(),
                scene: scene_index,
                corners: corners.clone(),
            });
        }
    }
    images.sort_by(|a, b| {
        a.noise_sigma
            .total_cmp(&b.noise_sigma)
            .then(a.scene.cmp(&b.scene))
    });
    let mut buckets = [0usize; 5];
    for im in images.iter().filter(|i| i.noise_sigma == 0.0) {
        for c in &im.corners {
            buckets[metrics::bucket(c.angle)] += 1;
        }
    }
    std::fs::write(
        dir.join("ground_truth.json"),
        serde_json::to_string_pretty(&GroundTruth {
            family: family.into(),
            split: split.into(),
            images,
        })?,
    )?;
    eprintln!(
        "wrote {} images per noise level ({size}×{size}, family {family}, split {split}) and ground_truth.json to {}; true corners per level by angle {:?}: {:?}",
        per_level,
        dir.display(),
        BUCKETS,
        buckets
    );
    Ok(())
}

fn load_truth(dir: &Path) -> AnyResult<GroundTruth> {
    let path = dir.join("ground_truth.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("{}: {e} (run `generate` first)", path.display()))?;
    Ok(serde_json::from_str(&text)?)
}

fn load_detections(path: &Path) -> AnyResult<DetectionFile> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?)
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

fn to_points(corners: &[optcorner::Corner]) -> Vec<[f64; 3]> {
    corners
        .iter()
        .map(|c| [c.x as f64, c.y as f64, c.response as f64])
        .collect()
}

/// Runs optcorner with `config` for the default list and without its
/// thresholds (`threshold_relative`, `threshold_absolute` and the evidence
/// noise floor at 0; everything else equal) for the ranked list.
fn run_optcorner(
    dir: &Path,
    gt: &GroundTruth,
    config: DetectorConfig,
    backend: Backend,
    name: &str,
) -> AnyResult<DetectionFile> {
    let adapter = adapter_name(backend);
    let default = Detector::new(config, backend)?;
    let ranking = Detector::new(
        DetectorConfig {
            threshold_relative: Some(0.0),
            threshold_absolute: 0.0,
            evidence_noise_multiple: 0.0,
            max_corners: None,
            ..config
        },
        backend,
    )?;
    let started = Instant::now();
    let mut images = Vec::new();
    // Opening-angle errors of the default list's matches, per noise level.
    let mut angle_errors: std::collections::BTreeMap<u32, Vec<f64>> = Default::default();
    for im in &gt.images {
        let img = image::open(dir.join(&im.file))?.to_luma8();
        let found = default.detect(&img)?;
        let errors = angle_errors.entry(im.noise_sigma as u32).or_default();
        for truth in im.corners.iter().filter(|c| c.kind == "corner") {
            // The opening is measured through the bright side.
            let want = if im.polarity == "bright-on-dark" {
                truth.angle
            } else {
                360.0 - truth.angle
            };
            let near = found
                .iter()
                .find(|c| (c.x as f64 - truth.x).hypot(c.y as f64 - truth.y) <= metrics::TOLERANCE);
            if let Some(a) = near.and_then(|c| c.angle) {
                errors.push((a.opening_degrees as f64 - want).abs());
            }
        }
        images.push(ImageDetections {
            file: im.file.clone(),
            ranked: to_points(&ranking.detect(&img)?),
            default: to_points(&found),
        });
    }
    {
        eprintln!(
            "| σ | matched corners with an angle | median opening error ° | 90th percentile ° | across the wrong side (error > 90°) |"
        );
        eprintln!("|---|---:|---:|---:|---:|");
        for (sigma, errors) in &mut angle_errors {
            errors.sort_by(f64::total_cmp);
            let at = |q: f64| {
                errors
                    .get(((errors.len() as f64 - 1.0) * q).round() as usize)
                    .copied()
                    .unwrap_or(f64::NAN)
            };
            eprintln!(
                "| {sigma} | {} | {:.1} | {:.1} | {} |",
                errors.len(),
                at(0.5),
                at(0.9),
                errors.iter().filter(|&&e| e > 90.0).count()
            );
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    eprintln!(
        "{name}: {} images in {seconds:.1} s on {adapter}",
        images.len()
    );
    Ok(DetectionFile {
        name: name.into(),
        label: name.into(),
        params: format!("{config:?}"),
        adapter,
        seconds,
        images,
    })
}

fn points(p: &[[f64; 3]]) -> Vec<Detection> {
    p.iter()
        .map(|&[x, y, score]| Detection { x, y, score })
        .collect()
}

/// Scores one detector per (σ, polarity) and per σ over both polarities.
fn score_file(
    gt: &GroundTruth,
    det: &DetectionFile,
    tolerance: f64,
) -> AnyResult<Vec<GroupResult>> {
    let by_file: BTreeMap<&str, &ImageDetections> =
        det.images.iter().map(|i| (i.file.as_str(), i)).collect();
    let mut acc: BTreeMap<(u64, String), Accumulator> = BTreeMap::new();
    for im in &gt.images {
        let d = by_file
            .get(im.file.as_str())
            .ok_or_else(|| format!("{}: no detections for {}", det.name, im.file))?;
        let truth: Vec<(f64, f64, f64)> = im.corners.iter().map(|c| (c.x, c.y, c.angle)).collect();
        let (ranked, default) = (points(&d.ranked), points(&d.default));
        for pol in [im.polarity.clone(), "both".to_string()] {
            acc.entry((im.noise_sigma.to_bits(), pol))
                .or_insert_with(|| Accumulator::with_tolerance(tolerance))
                .add(&truth, &ranked, &default, im.width, im.height);
        }
    }
    let mut groups: Vec<GroupResult> = acc
        .into_iter()
        .map(|((s, polarity), a)| GroupResult {
            sigma: f64::from_bits(s),
            polarity,
            scores: a.finish(),
        })
        .collect();
    groups.sort_by(|a, b| {
        a.sigma
            .total_cmp(&b.sigma)
            .then(polarity_rank(&a.polarity).cmp(&polarity_rank(&b.polarity)))
    });
    Ok(groups)
}

fn polarity_rank(p: &str) -> usize {
    match Polarity::parse(p) {
        None => 0,
        Some(Polarity::BrightOnDark) => 1,
        Some(Polarity::DarkOnBright) => 2,
    }
}

fn f(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:.3}")
    }
}

fn f2(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:.2}")
    }
}

fn report(
    dir: &Path,
    gt: &GroundTruth,
    files: &[DetectionFile],
    results_path: Option<PathBuf>,
    tolerance: f64,
) -> AnyResult<()> {
    let mut detectors = Vec::new();
    for det in files {
        detectors.push(DetectorResult {
            name: det.name.clone(),
            label: det.label.clone(),
            params: det.params.clone(),
            adapter: det.adapter.clone(),
            seconds: det.seconds,
            groups: score_file(gt, det, tolerance)?,
        });
    }
    print_tables(&detectors, tolerance);
    let results = Results {
        tolerance_px: tolerance,
        border_exclusion_px: metrics::BORDER_EXCLUSION,
        angle_buckets: BUCKETS,
        detectors,
    };
    let path = results_path.unwrap_or_else(|| dir.join("results.json"));
    std::fs::write(&path, serde_json::to_string(&results)?)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn sigmas_of(detectors: &[DetectorResult]) -> Vec<f64> {
    let mut s: Vec<f64> = detectors
        .iter()
        .flat_map(|d| d.groups.iter().map(|g| g.sigma))
        .collect();
    s.sort_by(f64::total_cmp);
    s.dedup();
    s
}

fn group<'a>(d: &'a DetectorResult, sigma: f64, polarity: &str) -> Option<&'a Scores> {
    d.groups
        .iter()
        .find(|g| g.sigma == sigma && g.polarity == polarity)
        .map(|g| &g.scores)
}

fn print_tables(detectors: &[DetectorResult], tolerance: f64) {
    let sigmas = sigmas_of(detectors);
    let Some(first) = detectors.first() else {
        return;
    };
    let n = |s: f64| group(first, s, "both").map(|g| (g.n_images, g.n_truth, g.n_truth_bucket));
    println!(
        "Match tolerance {} px, one detection per true corner (greedy, strongest first); detections within {} px of the border dropped for every detector.\n",
        tolerance,
        metrics::BORDER_EXCLUSION
    );
    // Summary.
    let mut head = String::from("| detector |");
    let mut rule = String::from("|---|");
    for s in &sigmas {
        head += &format!(" AP σ={s} |");
        rule += "---:|";
    }
    for s in &sigmas {
        head += &format!(" best F1 σ={s} |");
        rule += "---:|";
    }
    for s in &sigmas {
        head += &format!(" F1@default σ={s} |");
        rule += "---:|";
    }
    println!("### Summary (both polarities)\n\n{head}\n{rule}");
    for d in detectors {
        let mut row = format!("| {} |", d.label);
        for key in 0..3 {
            for &s in &sigmas {
                let v = group(d, s, "both").map_or(f64::NAN, |g| match key {
                    0 => g.ap,
                    1 => g.best_f1,
                    _ => g.default_f1,
                });
                row += &format!(" {} |", f(v));
            }
        }
        println!("{row}");
    }
    println!();
    for &s in &sigmas {
        if let Some((images, truth, buckets)) = n(s) {
            println!(
                "### σ = {s} ({images} images, {truth} true corners; by angle {}: {})\n",
                BUCKETS.join(" / "),
                buckets.map(|b| b.to_string()).join(" / ")
            );
        }
        println!(
            "Ranked list (threshold swept): recall by angle and mean error at the best-F1 cut.\n"
        );
        println!(
            "| detector | polarity | AP | best F1 | P | R | err px | {} |",
            BUCKETS.map(|b| format!("R {b}")).join(" | ")
        );
        println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for d in detectors {
            for pol in ["both", "bright-on-dark", "dark-on-bright"] {
                if let Some(g) = group(d, s, pol) {
                    println!(
                        "| {} | {pol} | {} | {} | {} | {} | {} | {} |",
                        d.label,
                        f(g.ap),
                        f(g.best_f1),
                        f(g.best_precision),
                        f(g.best_recall),
                        f2(g.best_error),
                        g.best_bucket_recall.map(f2).join(" | ")
                    );
                }
            }
        }
        println!("\nDefault parameters (every corner returned).\n");
        println!(
            "| detector | polarity | corners | P | R | F1 | err px | {} |",
            BUCKETS.map(|b| format!("R {b}")).join(" | ")
        );
        println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for d in detectors {
            for pol in ["both", "bright-on-dark", "dark-on-bright"] {
                if let Some(g) = group(d, s, pol) {
                    println!(
                        "| {} | {pol} | {} | {} | {} | {} | {} | {} |",
                        d.label,
                        g.default_count,
                        f(g.default_precision),
                        f(g.default_recall),
                        f(g.default_f1),
                        f2(g.default_error),
                        g.default_bucket_recall.map(f2).join(" | ")
                    );
                }
            }
        }
        println!();
    }
}

fn set_knob(config: &mut DetectorConfig, knob: &str, value: &str) -> AnyResult<()> {
    Ok(config.set_knob(knob, value)?)
}

fn sweep(
    dir: &Path,
    knob: &str,
    values: &str,
    preset: &str,
    backend: Backend,
    limit: Option<usize>,
    tolerance: f64,
) -> AnyResult<()> {
    let mut gt = load_truth(dir)?;
    if let Some(limit) = limit {
        gt.images.retain(|i| i.scene < limit);
    }
    let mut rows = Vec::new();
    for value in values.split(',') {
        let mut config = preset_config(preset)?;
        set_knob(&mut config, knob, value.trim())?;
        config.validate()?;
        let det = run_optcorner(dir, &gt, config, backend, &format!("{knob}={value}"))?;
        rows.push(DetectorResult {
            name: det.name.clone(),
            label: det.label.clone(),
            params: det.params.clone(),
            adapter: det.adapter.clone(),
            seconds: det.seconds,
            groups: score_file(&gt, &det, tolerance)?,
        });
    }
    let sigmas = sigmas_of(&rows);
    println!(
        "Sweep of `{knob}` from preset `{preset}` ({} images per noise level, both polarities, tolerance {tolerance} px): AP / best F1 / F1 at the configured threshold.\n",
        gt.images.iter().filter(|i| i.noise_sigma == sigmas[0]).count()
    );
    let head: Vec<String> = sigmas.iter().map(|s| format!("σ={s}")).collect();
    println!("| {knob} | {} |", head.join(" | "));
    println!("|---|{}", "---:|".repeat(sigmas.len()));
    for r in &rows {
        let cells: Vec<String> = sigmas
            .iter()
            .map(|&s| {
                group(r, s, "both").map_or("–".into(), |g| {
                    format!("{} / {} / {}", f(g.ap), f(g.best_f1), f(g.default_f1))
                })
            })
            .collect();
        println!(
            "| {} | {} |",
            r.label.split('=').nth(1).unwrap_or(""),
            cells.join(" | ")
        );
    }
    Ok(())
}
