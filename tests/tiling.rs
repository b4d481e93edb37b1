//! Images processed in tiles give exactly what one piece gives, and images
//! larger than one GPU buffer work.

mod common;

use optcorner::{Backend, Corner, Detector, DetectorConfig};

fn bits(corners: &[Corner]) -> Vec<(u32, u32, u32, u32)> {
    corners
        .iter()
        .map(|c| {
            (
                c.x.to_bits(),
                c.y.to_bits(),
                c.response.to_bits(),
                c.corner_type.number(),
            )
        })
        .collect()
}

#[test]
fn small_tiles_give_the_untiled_result_bit_for_bit() {
    for (name, base) in [
        ("default", DetectorConfig::default()),
        ("paper", DetectorConfig::paper()),
    ] {
        let Some(_) = common::gpu_detector(base) else {
            return;
        };
        let whole = Detector::new(base, Backend::Gpu).unwrap();
        for (w, h, seed) in [(257, 129, 31), (131, 211, 32)] {
            let image = common::random_blocks(w, h, seed);
            let expected = whole.detect(&image).unwrap();
            assert!(
                expected.len() > 10,
                "{name} {w}×{h}: {} corners",
                expected.len()
            );
            for tile in [16, 37, 64] {
                let config = DetectorConfig {
                    tile_size: Some(tile),
                    ..base
                };
                let tiled = Detector::new(config, Backend::Gpu)
                    .unwrap()
                    .detect(&image)
                    .unwrap();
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
    let base = DetectorConfig {
        threshold_relative: 0.05,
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
    let input = optcorner::AsGrayInput::as_gray_input(&image);
    let expected = whole.detect(&input).unwrap();
    let far = |c: &&Corner| (c.x - 149.0).abs() <= 2.0 && (c.y - 30.0).abs() <= 2.0;
    assert!(
        expected.iter().any(|c| far(&c)),
        "no corner at the faint turn: {expected:?}"
    );
    assert_eq!(bits(&tiled.detect(&input).unwrap()), bits(&expected));
}

#[test]
fn an_image_whose_f32_plane_exceeds_128_mib_runs_in_tiles() {
    // 6000×6000: one f32 plane is 144 MB, beyond lavapipe's 128 MiB binding.
    let (w, h) = (6000u32, 6000u32);
    let squares: Vec<(u32, u32)> = (0..5)
        .flat_map(|i| (0..5).map(move |j| (700 + i * 1100, 700 + j * 1100)))
        .collect();
    let image = image::GrayImage::from_fn(w, h, |x, y| {
        let inside = squares
            .iter()
            .any(|&(sx, sy)| x >= sx && x < sx + 300 && y >= sy && y < sy + 300);
        image::Luma([if inside { 200 } else { 60 }])
    });
    let Some(gpu) = common::gpu_detector(DetectorConfig::default()) else {
        return;
    };
    let corners = gpu
        .detect(&optcorner::AsGrayInput::as_gray_input(&image))
        .unwrap();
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
