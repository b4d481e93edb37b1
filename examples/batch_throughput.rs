//! Batch throughput of `optcorner detect`: writes synthetic 640×480 PNGs
//! (random rectangles and polygons with noise, deterministic) into a temp
//! directory, then times the release binary over them with `--jobs 1` and
//! with the default (all cores), printing images/s and the GPU's share of
//! the wall time from the binary's summary line.
//!
//! ```sh
//! cargo build --release
//! cargo run --release --example batch_throughput -- [COUNT] [--backend gpu|reference] [--rounds R]
//! ```
//!
//! `OPTCORNER_BIN` overrides the binary (default `target/release/optcorner`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use image::{GrayImage, Luma};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const WIDTH: u32 = 640;
const HEIGHT: u32 = 480;

fn main() {
    let mut count = 500usize;
    let mut backend = "gpu".to_string();
    let mut rounds = 1usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--backend" => backend = args.next().expect("--backend needs a value"),
            // Alternate the two settings this many times (a shared machine's
            // load drifts; interleaving keeps the ratio fair).
            "--rounds" => {
                rounds = args
                    .next()
                    .and_then(|r| r.parse().ok())
                    .expect("--rounds needs a whole number")
            }
            n => count = n.parse().expect("COUNT must be a whole number"),
        }
    }
    let bin = std::env::var_os("OPTCORNER_BIN").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("target/release/optcorner"),
        PathBuf::from,
    );
    assert!(
        bin.exists(),
        "{} missing: run `cargo build --release`",
        bin.display()
    );

    let root =
        std::env::temp_dir().join(format!("optcorner-batch-throughput-{}", std::process::id()));
    let input = root.join("in");
    std::fs::create_dir_all(&input).expect("create temp dir");
    let t = Instant::now();
    for i in 0..count {
        scene(i as u64)
            .save(input.join(format!("scene-{i:04}.png")))
            .expect("write PNG");
    }
    println!(
        "wrote {count} synthetic {WIDTH}×{HEIGHT} PNGs in {:.1} s to {}",
        t.elapsed().as_secs_f64(),
        input.display()
    );
    let info = Command::new(&bin)
        .arg("info")
        .output()
        .expect("run optcorner info");
    for line in String::from_utf8_lossy(&info.stdout).lines().take(4) {
        println!("  {line}");
    }

    for jobs in (0..rounds).flat_map(|_| [Some("1"), None]) {
        let out = root.join(format!("out-{}", jobs.unwrap_or("default")));
        let mut cmd = Command::new(&bin);
        cmd.arg("detect").arg(&input).arg("--out").arg(&out).args([
            "--format",
            "json",
            "--backend",
            &backend,
        ]);
        if let Some(j) = jobs {
            cmd.args(["--jobs", j]);
        }
        let t = Instant::now();
        let o = cmd.output().expect("run optcorner detect");
        let wall = t.elapsed().as_secs_f64();
        let summary = String::from_utf8_lossy(&o.stderr);
        println!(
            "--jobs {:<7} exit {:?}: {:.1} images/s ({count} in {wall:.2} s)\n  summary: {}",
            jobs.unwrap_or("default"),
            o.status.code(),
            count as f64 / wall,
            summary.trim()
        );
    }
    let _ = std::fs::remove_dir_all(&root);
}

/// A grey ground with 6–14 rectangles and convex polygons of random grey
/// levels, plus uniform noise of ±6 grey levels.
fn scene(seed: u64) -> GrayImage {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut image = GrayImage::from_pixel(WIDTH, HEIGHT, Luma([rng.random_range(40..200)]));
    for _ in 0..rng.random_range(6..15) {
        let level = rng.random_range(0..=255u8);
        let (cx, cy) = (
            rng.random_range(40.0..WIDTH as f64 - 40.0),
            rng.random_range(40.0..HEIGHT as f64 - 40.0),
        );
        let r = rng.random_range(15.0..90.0);
        let polygon: Vec<(f64, f64)> = if rng.random_bool(0.5) {
            let (w, h) = (r, rng.random_range(15.0..90.0));
            vec![
                (cx - w, cy - h),
                (cx + w, cy - h),
                (cx + w, cy + h),
                (cx - w, cy + h),
            ]
        } else {
            // Convex: vertices at increasing angles around the centre.
            let n = rng.random_range(3..7);
            let mut angles: Vec<f64> = (0..n)
                .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
                .collect();
            angles.sort_by(f64::total_cmp);
            angles
                .iter()
                .map(|a| (cx + r * a.cos(), cy + r * a.sin()))
                .collect()
        };
        fill(&mut image, &polygon, level);
    }
    for p in image.pixels_mut() {
        p[0] = (p[0] as i32 + rng.random_range(-6..=6)).clamp(0, 255) as u8;
    }
    image
}

/// Fills a convex polygon (vertices in order) by testing pixel centres.
fn fill(image: &mut GrayImage, polygon: &[(f64, f64)], level: u8) {
    let (x0, x1) = bounds(polygon.iter().map(|p| p.0), WIDTH);
    let (y0, y1) = bounds(polygon.iter().map(|p| p.1), HEIGHT);
    for y in y0..y1 {
        for x in x0..x1 {
            let (px, py) = (x as f64, y as f64);
            let mut sign = 0.0f64;
            let inside = polygon
                .iter()
                .zip(polygon.iter().cycle().skip(1))
                .all(|(a, b)| {
                    let cross = (b.0 - a.0) * (py - a.1) - (b.1 - a.1) * (px - a.0);
                    if cross == 0.0 {
                        return true;
                    }
                    if sign == 0.0 {
                        sign = cross.signum();
                    }
                    cross.signum() == sign
                });
            if inside {
                image.put_pixel(x, y, Luma([level]));
            }
        }
    }
}

fn bounds(values: impl Iterator<Item = f64>, limit: u32) -> (u32, u32) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    (
        lo.floor().max(0.0) as u32,
        (hi.ceil().max(0.0) as u32 + 1).min(limit),
    )
}
