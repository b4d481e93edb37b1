//! Many images through one detector in one process: resident memory must not
//! grow, and the rate stays steady.
//!
//! ```text
//! cargo run --release --example load [-- IMAGES [WIDTH HEIGHT]]
//! ```
//!
//! Prints resident memory (from /proc/self/statm) after a tenth of the images
//! and after all of them, and images per second. Sizes vary a little from
//! image to image, as in a real batch, so buffer reuse and regrowth are both
//! exercised.

use std::time::Instant;

use optcorner::{Backend, Detector, DetectorConfig};

fn resident_mib() -> f64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: f64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.0);
    pages * 4096.0 / (1024.0 * 1024.0)
}

fn scene(width: u32, height: u32, seed: u32) -> image::GrayImage {
    image::GrayImage::from_fn(width, height, |x, y| {
        let cell = ((x / 37 + seed) ^ (y / 29)) % 3;
        image::Luma([60 + 70 * cell as u8 + ((x * 7 + y * 13 + seed) % 5) as u8])
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let count: u32 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(2000);
    let width: u32 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(320);
    let height: u32 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(240);
    let detector = Detector::new(DetectorConfig::default(), Backend::Gpu)?;
    println!("start: {:.1} MiB resident", resident_mib());
    let started = Instant::now();
    let mut corners = 0usize;
    let mut at_tenth = 0.0;
    for i in 0..count {
        // Three sizes in turn: the buffers grow once to cover all three.
        let (w, h) = (width + (i % 3) * 8, height + (i % 3) * 4);
        corners += detector.detect(&scene(w, h, i))?.len();
        if i + 1 == count / 10 {
            at_tenth = resident_mib();
            println!("after {} images: {at_tenth:.1} MiB resident", i + 1);
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    let end = resident_mib();
    println!(
        "after {count} images: {end:.1} MiB resident ({:+.1} MiB since {})",
        end - at_tenth,
        count / 10
    );
    println!("{:.1} images/s, {corners} corners", count as f64 / seconds);
    Ok(())
}
