//! Shared helpers for the GPU tests: the adapter, random images, comparisons.
#![allow(dead_code)]

use optcorner::gpu::{Geometry, GpuContext, GpuDetector};
use optcorner::{DetectorConfig, Error};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The awkward sizes every stage is checked on (width, height).
pub const AWKWARD_SIZES: [(u32, u32); 5] = [(1, 1), (1, 17), (31, 7), (257, 129), (640, 480)];

/// The default before issue 9: the cornerness alone, gated by the edge and
/// angle gates, at the relative threshold and refinement radius it had.
pub fn gated_cornerness() -> DetectorConfig {
    DetectorConfig {
        evidence_weight: 0.0,
        evidence_noise_multiple: 0.0,
        edge_gate: true,
        angle_gate: true,
        threshold_relative: Some(0.5),
        refine_radius: 5,
        ..DetectorConfig::default()
    }
}

/// Whether a value of the `CI` variable means "this is CI": anything but
/// unset, empty, `0` or `false` (any case, spaces trimmed).
pub fn is_ci_value(value: Option<&str>) -> bool {
    value.is_some_and(|v| {
        let v = v.trim();
        !(v.is_empty() || v == "0" || v.eq_ignore_ascii_case("false"))
    })
}

/// Whether the tests run under CI, where a missing GPU adapter fails the GPU
/// tests instead of skipping them. The one place that reads `CI`.
pub fn under_ci() -> bool {
    is_ci_value(std::env::var("CI").ok().as_deref())
}

/// Says on stderr that a test is skipped. Written to the stream itself, not
/// through `eprintln!`, so the test harness's output capture cannot hide it.
pub fn skip_note(message: impl std::fmt::Display) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "skipping {message}");
}

/// A GPU detector, or `None` (with a note) where no adapter exists outside CI.
/// Under CI (see [`under_ci`]) a missing adapter fails the test.
pub fn gpu_detector(config: DetectorConfig) -> Option<GpuDetector> {
    gpu_detector_or_skip(GpuDetector::new(config))
}

/// [`gpu_detector`] with its strip walks built in `geometry`, whatever the
/// adapter's type picks.
pub fn gpu_detector_in(config: DetectorConfig, geometry: Geometry) -> Option<GpuDetector> {
    let made = GpuContext::new()
        .and_then(|c| GpuDetector::with_context(c.with_geometry(geometry), config));
    gpu_detector_or_skip(made)
}

fn gpu_detector_or_skip(made: Result<GpuDetector, Error>) -> Option<GpuDetector> {
    match made {
        Ok(d) => Some(d),
        Err(e @ Error::NoAdapter(_)) => {
            if under_ci() {
                panic!("no GPU adapter under CI: {e}");
            }
            skip_note(format_args!("GPU test: {e}"));
            None
        }
        Err(e) => panic!("GPU detector could not be created: {e}"),
    }
}

/// The reference detector, and the GPU one where an adapter exists (see
/// [`gpu_detector`]), both with `config`.
pub fn both_backends(config: DetectorConfig) -> Vec<optcorner::Detector> {
    use optcorner::{Backend, Detector};
    let mut out = vec![Detector::new(config, Backend::Reference).unwrap()];
    if gpu_detector(config).is_some() {
        out.push(Detector::new(config, Backend::Gpu).unwrap());
    }
    out
}

/// The bundled sample, `examples/data/blocks.png`, in grey.
pub fn bundled_sample() -> image::GrayImage {
    image::open(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/data/blocks.png"
    ))
    .unwrap()
    .to_luma8()
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform random grey levels.
pub fn random_u8(width: u32, height: u32, seed: u64) -> image::GrayImage {
    let mut r = rng(seed);
    image::GrayImage::from_fn(width, height, |_, _| image::Luma([r.random::<u8>()]))
}

/// Random blocks of flat grey with noise: structure (edges, corners) rather
/// than pure noise, so the gating stages see real edges.
pub fn random_blocks(width: u32, height: u32, seed: u64) -> image::GrayImage {
    let mut r = rng(seed);
    let mut img =
        image::GrayImage::from_fn(width, height, |_, _| image::Luma([r.random_range(60..80)]));
    for _ in 0..(width * height / 400).max(3) {
        let (x0, y0) = (r.random_range(0..width), r.random_range(0..height));
        let (w, h) = (r.random_range(3..40), r.random_range(3..40));
        let v: u8 = r.random_range(0..=255);
        for y in y0..(y0 + h).min(height) {
            for x in x0..(x0 + w).min(width) {
                img.put_pixel(x, y, image::Luma([v]));
            }
        }
    }
    for p in img.pixels_mut() {
        let noise: i16 = r.random_range(-3..=3);
        p.0[0] = (p.0[0] as i16 + noise).clamp(0, 255) as u8;
    }
    img
}

/// A region of interest of random blobs (discs of random nonzero values,
/// not only 255, on 0) covering roughly half of the image: its border
/// crosses corners, edges and tiles at random.
pub fn random_blob_mask(width: u32, height: u32, seed: u64) -> image::GrayImage {
    let mut r = rng(seed ^ 0x6d61736b);
    let mut mask = image::GrayImage::new(width, height);
    let side = width.max(height) as f64;
    for _ in 0..(width * height / 4000).clamp(2, 12) {
        let (cx, cy) = (
            r.random_range(0.0..width as f64),
            r.random_range(0.0..height as f64),
        );
        let radius = r.random_range(0.04..0.15) * side + 1.0;
        let value: u8 = r.random_range(1..=255);
        for (x, y, p) in mask.enumerate_pixels_mut() {
            let (dx, dy) = (x as f64 - cx, y as f64 - cy);
            if dx * dx + dy * dy <= radius * radius {
                p.0[0] = value;
            }
        }
    }
    mask
}

/// The largest |a − b| relative to `scale`, with NaN (an unwritten poisoned
/// element) counted as infinitely wrong.
pub fn max_error(a: impl Iterator<Item = f64>, b: impl Iterator<Item = f64>) -> f64 {
    a.zip(b)
        .map(|(x, y)| {
            if x.is_nan() || y.is_nan() {
                f64::INFINITY
            } else {
                (x - y).abs()
            }
        })
        .fold(0.0, f64::max)
}

pub fn max_abs(a: impl Iterator<Item = f64>) -> f64 {
    a.map(f64::abs).fold(0.0, f64::max)
}

pub mod cli;
pub mod scenes;
pub mod temp_dir;
