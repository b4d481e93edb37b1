//! Images processed in tiles give exactly what one piece gives, and images
//! larger than one GPU buffer work.

mod common;

use optcorner::gpu::{GpuDetector, RunStats};
use optcorner::{AsGrayInput, Corner, DetectorConfig};

/// Every bit of every corner, the angle's included.
type CornerBits = (u32, u32, u32, u32, Option<(u32, u32)>);

fn bits(corners: &[Corner]) -> Vec<CornerBits> {
    corners
        .iter()
        .map(|c| {
            (
                c.x.to_bits(),
                c.y.to_bits(),
                c.response.to_bits(),
                c.corner_type.number(),
                c.angle
                    .map(|a| (a.opening_degrees.to_bits(), a.bisector_degrees.to_bits())),
            )
        })
        .collect()
}

/// The tiles of a `width × height` image in cores of side `core`.
fn tile_count(width: u32, height: u32, core: u32) -> usize {
    (width.div_ceil(core) * height.div_ceil(core)) as usize
}

/// Detects in tiles, checking that it did run in the tiles `tile_size` asks for.
fn detect_in_tiles(gpu: &GpuDetector, image: &image::GrayImage) -> Vec<Corner> {
    let core = gpu.config().tile_size.expect("a tile size");
    let (corners, stats) = gpu.detect_with_stats(&image.as_gray_input()).unwrap();
    assert_eq!(
        stats,
        RunStats {
            tiles: tile_count(image.width(), image.height(), core),
            tile_core: Some(core),
        },
        "{}×{} in tiles of {core}",
        image.width(),
        image.height()
    );
    assert!(stats.tiles > 1, "more than one tile");
    corners
}

#[test]
fn small_tiles_give_the_untiled_result_bit_for_bit() {
    for (name, base) in [
        ("default", DetectorConfig::default()),
        ("paper", DetectorConfig::paper()),
        ("gated cornerness", common::gated_cornerness()),
        (
            // Absolute Canny thresholds: the histogram runs for the floor.
            "paper with an evidence floor",
            DetectorConfig {
                evidence_weight: 0.8,
                evidence_noise_multiple: 2.0,
                evidence_min_ratio: 0.1,
                ..DetectorConfig::paper()
            },
        ),
    ] {
        let Some(whole) = common::gpu_detector(base) else {
            return;
        };
        for (w, h, seed) in [(257, 129, 31), (131, 211, 32)] {
            let image = common::random_blocks(w, h, seed);
            let (expected, stats) = whole.detect_with_stats(&image.as_gray_input()).unwrap();
            assert_eq!(stats.tiles, 1, "{name} {w}×{h} in one piece");
            assert!(
                expected.len() > 10,
                "{name} {w}×{h}: {} corners",
                expected.len()
            );
            assert!(
                base.refine_radius == 0 || expected.iter().any(|c| c.angle.is_some()),
                "{name}: angles to compare"
            );
            for tile in [16, 37, 64] {
                let config = DetectorConfig {
                    tile_size: Some(tile),
                    ..base
                };
                let tiled = detect_in_tiles(&GpuDetector::new(config).unwrap(), &image);
                assert_eq!(
                    bits(&tiled),
                    bits(&expected),
                    "{name} {w}×{h} in tiles of {tile}"
                );
            }
        }
    }
}

#[test]
fn hysteresis_crosses_tiles() {
    // A faint step (weak edges only) that turns a corner far from the one
    // spot where it is strong: the corner has an edge next to it only if
    // hysteresis carries that strength along the step through many tiles.
    let (w, h) = (200u32, 60u32);
    let image = image::GrayImage::from_fn(w, h, |x, y| {
        // The step's contrast fades from 60 (strong) to 15 (weak) over x < 20.
        let contrast = 15.0 + 45.0 * (1.0 - x as f64 / 20.0).max(0.0);
        let bright = y >= 30 && x < 150;
        image::Luma([(100.0 + if bright { contrast } else { 0.0 }) as u8])
    });
    // The edge gate reads hysteresis's edges (without a gate, none are
    // computed). The step's gradient peaks near 0.4 of its contrast, so
    // these thresholds make it strong only where its contrast is over 30.
    let base = DetectorConfig {
        threshold_relative: Some(0.05),
        edge_gate: true,
        canny: optcorner::CannyConfig {
            thresholds: optcorner::EdgeThresholds::Absolute {
                low: 3.0,
                high: 12.0,
            },
            ..DetectorConfig::default().canny
        },
        ..DetectorConfig::default()
    };
    let Some(whole) = common::gpu_detector(base) else {
        return;
    };
    let tiled = common::gpu_detector(DetectorConfig {
        tile_size: Some(16),
        ..base
    })
    .unwrap();
    let expected = whole.detect(&image.as_gray_input()).unwrap();
    let far = |c: &&Corner| (c.x - 149.0).abs() <= 2.0 && (c.y - 30.0).abs() <= 2.0;
    assert!(
        expected.iter().any(|c| far(&c)),
        "no corner at the faint turn: {expected:?}"
    );
    assert_eq!(bits(&detect_in_tiles(&tiled, &image)), bits(&expected));
}

#[test]
fn an_image_whose_f32_plane_exceeds_128_mib_runs_in_tiles() {
    // 6000×6000: one f32 plane is 144 MB, beyond lavapipe's 128 MiB binding.
    let (w, h) = (6000u32, 6000u32);
    let Some(auto) = common::gpu_detector(DetectorConfig::default()) else {
        return;
    };
    // An adapter that binds the whole image would run it in one piece:
    // there, tiles are forced.
    let gpu = if auto.runs_in_tiles(w, h) {
        auto
    } else {
        GpuDetector::new(DetectorConfig {
            tile_size: Some(2048),
            ..DetectorConfig::default()
        })
        .unwrap()
    };
    let squares: Vec<(u32, u32)> = (0..5)
        .flat_map(|i| (0..5).map(move |j| (700 + i * 1100, 700 + j * 1100)))
        .collect();
    let image = image::GrayImage::from_fn(w, h, |x, y| {
        let inside = squares
            .iter()
            .any(|&(sx, sy)| x >= sx && x < sx + 300 && y >= sy && y < sy + 300);
        image::Luma([if inside { 200 } else { 60 }])
    });
    let (corners, stats) = gpu.detect_with_stats(&image.as_gray_input()).unwrap();
    let core = stats.tile_core.expect("it ran in tiles");
    assert!(core < w, "tiles smaller than the image: {stats:?}");
    assert_eq!(stats.tiles, tile_count(w, h, core), "{stats:?}");
    assert_eq!(
        corners.len(),
        4 * squares.len(),
        "{:?}",
        &corners[..corners.len().min(10)]
    );
    for &(sx, sy) in &squares {
        for (cx, cy) in [
            (sx, sy),
            (sx + 299, sy),
            (sx, sy + 299),
            (sx + 299, sy + 299),
        ] {
            assert!(
                corners
                    .iter()
                    .any(|c| (c.x - cx as f32).abs() <= 1.5 && (c.y - cy as f32).abs() <= 1.5),
                "no corner near ({cx}, {cy})"
            );
        }
    }
}

/// Canny's adaptive thresholds and the noise level come from one histogram
/// of the whole image, over its pixels at even coordinates: tiles whose
/// cores start at odd columns and rows (37) count the same pixels.
#[test]
fn tiles_give_the_untiled_edge_thresholds() {
    let Some(whole) = common::gpu_detector(DetectorConfig::default()) else {
        return;
    };
    for (w, h, seed) in [(257, 129, 41), (131, 211, 42)] {
        // Noise, so that nearly every pixel's gradient falls in its own bin.
        let image = common::random_u8(w, h, seed);
        let (_, expected) = whole
            .detect_with_thresholds(&image.as_gray_input())
            .unwrap();
        // Uniform noise of σ 255 / √12: Immerkær's mask reads it in every tile.
        assert!(
            expected.noise_level.is_some_and(|n| n > 0.0),
            "{expected:?}"
        );
        for tile in [16, 37, 64] {
            let tiled = GpuDetector::new(DetectorConfig {
                tile_size: Some(tile),
                ..DetectorConfig::default()
            })
            .unwrap();
            let (_, used) = tiled
                .detect_with_thresholds(&image.as_gray_input())
                .unwrap();
            assert_eq!(used, expected, "{w}×{h} in tiles of {tile}");
        }
    }
}

/// The maximum for the relative threshold is over each tile's core, not its
/// apron: where a tile's plane ends the image is clamped, which bends an
/// edge that crosses it at a slant into a corner the whole image does not
/// have. A disc of contrast 160 (no corners) and a square of contrast 40:
/// the fake corners in the aprons would outscore the square's, raise the
/// threshold and drop them.
#[test]
fn the_maximum_is_over_the_tiles_cores() {
    let (w, h) = (160u32, 160u32);
    let image = image::GrayImage::from_fn(w, h, |x, y| {
        let (dx, dy) = (x as f64 - 100.0, y as f64 - 100.0);
        let disc = dx * dx + dy * dy < 45.0 * 45.0;
        let square = (20..50).contains(&x) && (20..50).contains(&y);
        image::Luma([if disc {
            200
        } else if square {
            80
        } else {
            40
        }])
    });
    let Some(whole) = common::gpu_detector(DetectorConfig::default()) else {
        return;
    };
    let expected = whole.detect(&image.as_gray_input()).unwrap();
    let square_corners = expected.iter().filter(|c| c.x < 60.0 && c.y < 60.0).count();
    assert_eq!(square_corners, 4, "the square's corners: {expected:?}");
    for tile in [16, 37] {
        let tiled = GpuDetector::new(DetectorConfig {
            tile_size: Some(tile),
            ..DetectorConfig::default()
        })
        .unwrap();
        assert_eq!(
            bits(&detect_in_tiles(&tiled, &image)),
            bits(&expected),
            "tiles of {tile}"
        );
    }
}

/// Dark squares `side` px wide on a grid of `pitch`, from `first`.
fn squares(size: u32, first: u32, pitch: u32, side: u32, levels: (u8, u8)) -> image::GrayImage {
    image::GrayImage::from_fn(size, size, |x, y| {
        let inside = |v: u32| v >= first && (v - first) % pitch < side;
        image::Luma([if inside(x) && inside(y) {
            levels.1
        } else {
            levels.0
        }])
    })
}

#[test]
fn tiles_after_a_run_in_one_piece_list_every_candidate() {
    // With max_corners, a run in one piece leaves its strongest cut in the
    // buffers the detector keeps, and tiles list every candidate: a tiled
    // run on those buffers gives what a fresh detector's gives. The first
    // image's corners are stronger (contrast 255) than any of the second's
    // (140), so a cut left over from it would list none of them.
    let (w, h) = (6000u32, 6000u32);
    let config = DetectorConfig {
        max_corners: Some(8),
        ..DetectorConfig::default()
    };
    let Some(used) = common::gpu_detector(config) else {
        return;
    };
    if !used.runs_in_tiles(w, h) {
        // Only an image too large to bind runs in tiles on a detector that
        // also runs images in one piece.
        eprintln!("the adapter binds every plane of a 6000×6000 image: nothing to check");
        return;
    }
    let fresh = GpuDetector::new(config).unwrap();
    // Larger than a tile with its apron, so that the tiles reuse its buffers.
    let strong = squares(1200, 40, 90, 40, (0, 255));
    let whole = used.detect(&strong.as_gray_input()).unwrap();
    assert_eq!(whole.len(), 8);
    let weak = squares(w, 700, 1100, 300, (60, 200));
    let after = used.detect(&weak.as_gray_input()).unwrap();
    assert_eq!(after.len(), 8);
    assert_eq!(
        bits(&after),
        bits(&fresh.detect(&weak.as_gray_input()).unwrap())
    );
}
