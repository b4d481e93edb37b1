//! Runs the GPU and the f64 reference backends on the same images and says
//! how far their corner lists agree.
//!
//! ```text
//! cargo run --release --example compare_backends -- IMAGE...
//! ```

use std::collections::BTreeSet;
use std::time::Instant;

use optcorner::{Backend, Corner, Detector, DetectorConfig};

fn key(corners: &[Corner]) -> BTreeSet<(u32, u32, u32)> {
    corners
        .iter()
        .map(|c| (c.x as u32, c.y as u32, c.corner_type.number()))
        .collect()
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
        let (kg, kr) = (key(&g), key(&r));
        let same = kg.intersection(&kr).count();
        all_agree &= kg == kr;
        println!(
            "| {path} | {}×{} | {} | {} | {same} | {} | {} | {gpu_ms:.0} | {reference_ms:.0} |",
            image.width(),
            image.height(),
            g.len(),
            r.len(),
            kg.difference(&kr).count(),
            kr.difference(&kg).count(),
        );
    }
    if !all_agree {
        std::process::exit(1);
    }
    Ok(())
}
