//! One very large image through the GPU backend (in tiles where it exceeds
//! the adapter's buffers): time, corners and peak resident memory.
//!
//! ```text
//! cargo run --release --example large [-- WIDTH HEIGHT]
//! ```

use std::time::Instant;

use optcorner::{Backend, Detector, DetectorConfig};

/// Peak resident memory of this process, from /proc/self/status (VmHWM).
fn peak_resident_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib: f64 = status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.0);
    kib / 1024.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let width: u32 = args
        .next()
        .map(|a| a.parse())
        .transpose()?
        .unwrap_or(10_000);
    let height: u32 = args
        .next()
        .map(|a| a.parse())
        .transpose()?
        .unwrap_or(10_000);
    // A grid of bright squares: four known corners each.
    let image = image::GrayImage::from_fn(width, height, |x, y| {
        let inside = x % 500 >= 100 && x % 500 < 400 && y % 500 >= 100 && y % 500 < 400;
        image::Luma([if inside { 200 } else { 60 }])
    });
    let decoded_mib = (width as f64 * height as f64) / (1024.0 * 1024.0);
    let detector = Detector::new(DetectorConfig::default(), Backend::Gpu)?;
    let before = peak_resident_mib();
    let started = Instant::now();
    let corners = detector.detect(&image)?;
    let seconds = started.elapsed().as_secs_f64();
    let squares = (width / 500) as usize * (height / 500) as usize;
    println!(
        "{width}×{height}: {} corners ({} expected) in {seconds:.1} s",
        corners.len(),
        4 * squares
    );
    println!(
        "decoded image {decoded_mib:.0} MiB; peak resident {:.0} MiB ({before:.0} MiB before detect)",
        peak_resident_mib()
    );
    Ok(())
}
