//! Runs the GPU and the f64 reference backends on the same images and says
//! how far their corner lists agree.
//!
//! ```text
//! cargo run --release --example compare_backends -- IMAGE...
//! ```

use std::time::Instant;

use optcorner::{Backend, Corner, Detector, DetectorConfig};

/// Corners of `a` with a corner of the same type in `b` within 1/1000 px
/// (sub-pixel positions: f32 on the GPU against f64).
fn matched(a: &[Corner], b: &[Corner]) -> usize {
    a.iter()
        .filter(|c| {
            b.iter().any(|d| {
                d.corner_type == c.corner_type
                    && (d.x - c.x).abs() <= 1e-3
                    && (d.y - c.y).abs() <= 1e-3
            })
        })
        .count()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gpu = Detector::new(DetectorConfig::default(), Backend::Gpu)?;
    let reference = Detector::new(DetectorConfig::default(), Backend::Reference)?;
    let mut all_agree = true;
    println!("| image | size | GPU | reference | same | GPU only | reference only | GPU ms | reference ms |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for path in std::env::args().skip(1) {
        let image = image::open(&path)?.to_luma8();
        let started = Instant::now();
        let g = gpu.detect(&image)?;
        let gpu_ms = started.elapsed().as_secs_f64() * 1e3;
        let started = Instant::now();
        let r = reference.detect(&image)?;
        let reference_ms = started.elapsed().as_secs_f64() * 1e3;
        let same = matched(&g, &r);
        all_agree &= same == g.len() && same == r.len();
        println!(
            "| {path} | {}×{} | {} | {} | {same} | {} | {} | {gpu_ms:.0} | {reference_ms:.0} |",
            image.width(),
            image.height(),
            g.len(),
            r.len(),
            g.len() - same,
            r.len() - matched(&r, &g),
        );
    }
    if !all_agree {
        std::process::exit(1);
    }
    Ok(())
}
