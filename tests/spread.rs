//! Spread (`cell_size`, `max_per_cell`): at most K corners per grid cell,
//! the strongest of each cell, composed with `max_corners`; the same on
//! both backends, tiled or not.

mod common;

use std::collections::HashMap;

use optcorner::{Corner, DetectorConfig};

/// Many corners: random blocks on an awkward size.
fn image() -> image::GrayImage {
    common::random_blocks(233, 171, 7)
}

fn cell_of(c: &Corner, size: u32) -> (i64, i64) {
    let cell = |v: f32| ((f64::from(v) + 0.5) / f64::from(size)).floor() as i64;
    (cell(c.x), cell(c.y))
}

/// What the spread must keep, worked out from the unspread list: each
/// corner whose cell holds fewer than `k` corners ahead of it.
fn expected(all: &[Corner], size: u32, k: u32) -> Vec<Corner> {
    let mut seen: HashMap<(i64, i64), u32> = HashMap::new();
    let mut out = Vec::new();
    for c in all {
        let n = seen.entry(cell_of(c, size)).or_default();
        if *n < k {
            out.push(*c);
        }
        *n += 1;
    }
    out
}

#[test]
fn each_cell_keeps_its_strongest_corners() {
    let plain = DetectorConfig::default();
    for detector in common::both_backends(plain) {
        let backend = detector.backend();
        let all = detector.detect(&image()).unwrap();
        for (size, k) in [(16, 1), (40, 2), (7, 1), (500, 3)] {
            let config = DetectorConfig {
                cell_size: Some(size),
                max_per_cell: k,
                ..plain
            };
            let spread = optcorner::Detector::new(config, backend)
                .unwrap()
                .detect(&image())
                .unwrap();
            let want = expected(&all, size, k);
            assert!(
                want.len() < all.len(),
                "cell {size}: the grid drops nothing"
            );
            assert_eq!(spread, want, "{backend:?} cell {size}, {k} per cell");
            // With max_corners the spread comes first, then the strongest N.
            let capped = optcorner::Detector::new(
                DetectorConfig {
                    max_corners: Some(5),
                    ..config
                },
                backend,
            )
            .unwrap()
            .detect(&image())
            .unwrap();
            assert_eq!(capped, want[..want.len().min(5)], "{backend:?} cell {size}");
        }
    }
}

#[test]
fn spread_is_the_same_on_both_backends_and_in_tiles() {
    let config = DetectorConfig {
        cell_size: Some(32),
        max_per_cell: 2,
        ..DetectorConfig::default()
    };
    // The reference ignores `tile_size`; the GPU runs in 64-pixel tiles.
    let tiled = DetectorConfig {
        tile_size: Some(64),
        ..config
    };
    let mut detectors = common::both_backends(config);
    detectors.extend(common::both_backends(tiled));
    let results: Vec<Vec<(u32, u32)>> = detectors
        .iter()
        .map(|d| {
            d.detect(&image())
                .unwrap()
                .iter()
                .map(|c| (c.x.round() as u32, c.y.round() as u32))
                .collect()
        })
        .collect();
    assert!(results[0].len() > 10);
    for (r, d) in results.iter().zip(&detectors) {
        assert_eq!(r, &results[0], "{:?} differs", d.backend());
    }
    if detectors.len() == 4 {
        let gpu = detectors[1].detect(&image()).unwrap();
        let gpu_tiled = detectors[3].detect(&image()).unwrap();
        assert_eq!(gpu, gpu_tiled, "tiled spread differs");
    }
}
