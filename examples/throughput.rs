//! Time of each GPU stage and of the whole detector at 512×512 and 1920×1080.
//!
//! ```text
//! cargo run --release --example throughput [-- RUNS] [--set KNOB=VALUE ...] [--size WxH ...]
//! ```
//!
//! `--geometries`: time each dispatch geometry (`optcorner::gpu::Geometry`)
//! on this adapter in turn, instead of only the one its type picks;
//! `--set`: any knob of `optcorner knobs`, over the default configuration;
//! `--size`: the sizes to time instead of 512×512 and 1920×1080;
//! `--image`: an image of your own (in grey) instead of the drawn blocks.
//!
//! Stage times come from GPU timestamp queries where the adapter has them
//! (and from the wall clock around each stage's own submit otherwise); the
//! whole is the wall time of `detect`, all stages in one submit. The f64
//! reference backend runs on the same image as a peer in the same process.

use std::time::Instant;

use optcorner::gpu::{Geometry, GpuContext, GpuDetector};
use optcorner::{AsGrayInput, Backend, Detector, DetectorConfig};

/// Flat blocks of random grey with mild noise: real edges and corners.
fn scene(width: u32, height: u32, seed: u64) -> image::GrayImage {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move |n: u32| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 33) % n as u64) as u32
    };
    let mut img = image::GrayImage::from_pixel(width, height, image::Luma([90]));
    for _ in 0..(width * height / 2000).max(4) {
        let (x0, y0, w, h, v) = (
            next(width),
            next(height),
            8 + next(80),
            8 + next(80),
            next(256) as u8,
        );
        for y in y0..(y0 + h).min(height) {
            for x in x0..(x0 + w).min(width) {
                img.put_pixel(x, y, image::Luma([v]));
            }
        }
    }
    for p in img.pixels_mut() {
        p.0[0] = p.0[0].saturating_add(next(5) as u8);
    }
    img
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut runs = 10;
    let mut config = DetectorConfig::default();
    let mut sizes = Vec::new();
    let mut own_image = None;
    let mut every_geometry = false;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--image" {
            let path = args.next().ok_or("--image needs a path")?;
            own_image = Some(image::open(&path)?.to_luma8());
        } else if arg == "--size" {
            let size = args.next().ok_or("--size needs WxH")?;
            let (w, h) = size.split_once('x').ok_or("--size needs WxH")?;
            sizes.push((w.parse::<u32>()?, h.parse::<u32>()?));
        } else if arg == "--geometries" {
            every_geometry = true;
        } else if arg == "--set" {
            let setting = args.next().ok_or("--set needs KNOB=VALUE")?;
            let (knob, value) = setting.split_once('=').ok_or("--set needs KNOB=VALUE")?;
            config.set_knob(knob, value)?;
        } else {
            runs = arg.parse()?;
        }
    }
    if let Some(image) = &own_image {
        sizes = vec![image.dimensions()];
    }
    if sizes.is_empty() {
        sizes = vec![(512, 512), (1920, 1080)];
    }
    let own = GpuContext::new()?.summary.geometry;
    let geometries = if every_geometry {
        Geometry::ALL.to_vec()
    } else {
        vec![own]
    };
    for geometry in geometries {
        let context = GpuContext::new()?.with_geometry(geometry);
        let gpu = GpuDetector::with_context(context, config)?;
        let adapter = &gpu.context().summary;
        println!(
            "adapter: {} ({}, {}), timestamps: {}, dispatch geometry: {}",
            adapter.name,
            adapter.backend,
            adapter.device_type,
            adapter.timestamp_queries,
            geometry.name()
        );
        time_sizes(&gpu, &sizes, runs, own_image.as_ref(), config)?;
    }
    Ok(())
}

/// Each stage's time and the whole detector's at each size, on `gpu`.
fn time_sizes(
    gpu: &GpuDetector,
    sizes: &[(u32, u32)],
    runs: usize,
    own_image: Option<&image::GrayImage>,
    config: DetectorConfig,
) -> Result<(), Box<dyn std::error::Error>> {
    for &(width, height) in sizes {
        let image = own_image
            .cloned()
            .unwrap_or_else(|| scene(width, height, 7));
        let input = image.as_gray_input();
        let megapixels = (width * height) as f64 / 1e6;
        let corners = gpu.detect(&input)?; // warm-up: buffers for this size
        let mut stage_totals: Vec<(&'static str, f64, f64)> = Vec::new();
        for _ in 0..runs {
            let (_, timings) = gpu.detect_profiled(&input)?;
            if stage_totals.is_empty() {
                stage_totals = timings.iter().map(|t| (t.stage, 0.0, 0.0)).collect();
            }
            for (total, t) in stage_totals.iter_mut().zip(&timings) {
                total.1 += t.wall_ms;
                total.2 += t.gpu_ms.unwrap_or(f64::NAN);
            }
        }
        let started = Instant::now();
        for _ in 0..runs {
            gpu.detect(&input)?;
        }
        let whole_ms = started.elapsed().as_secs_f64() * 1e3 / runs as f64;
        println!(
            "\n{width}×{height}: {} corners, mean of {runs} runs",
            corners.len()
        );
        println!("{:<20} {:>10} {:>10}", "stage", "gpu ms", "wall ms");
        for (stage, wall, gpu_ms) in &stage_totals {
            println!(
                "{stage:<20} {:>10.2} {:>10.2}",
                gpu_ms / runs as f64,
                wall / runs as f64
            );
        }
        println!(
            "{:<20} {:>21.2}  ({:.1} megapixels/s)",
            "whole detect",
            whole_ms,
            megapixels / (whole_ms / 1e3)
        );
        if width == 512 {
            let reference = Detector::new(config, Backend::Reference)?;
            let started = Instant::now();
            let same = reference.detect(&image)?;
            let reference_ms = started.elapsed().as_secs_f64() * 1e3;
            println!(
                "{:<20} {:>21.2}  (GPU backend {:.1}× faster; {} corners)",
                "reference (f64 CPU)",
                reference_ms,
                reference_ms / whole_ms,
                same.len()
            );
        }
    }
    Ok(())
}
