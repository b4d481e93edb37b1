//! A region of interest (`Detector::detect_masked`) on both backends: no
//! corner on a masked pixel, an all-allowed region changes nothing, corners
//! far inside the region are those of the unmasked run when the region
//! holds the global maximum, the relative threshold follows the region's
//! maximum, tiles give the untiled result, and a region of the wrong size is
//! an error.

mod common;

use optcorner::gpu::GpuDetector;
use optcorner::reference::{decode::decode, ReferenceDetector};
use optcorner::{AsGrayInput, Corner, DetectorConfig, Error, Roi};

fn on_masked_pixel(corners: &[Corner], mask: &image::GrayImage) -> Vec<Corner> {
    let roi = Roi::from(mask);
    corners
        .iter()
        .filter(|c| !roi.allows_position(c.x, c.y))
        .copied()
        .collect()
}

#[test]
fn no_corner_lies_on_a_masked_pixel() {
    for detector in common::both_backends(DetectorConfig::default()) {
        let (mut kept, mut removed) = (0, 0);
        for (w, h, seed) in [(241, 163, 1), (163, 241, 2), (400, 97, 3)] {
            let image = common::random_blocks(w, h, seed);
            let mask = common::random_blob_mask(w, h, seed);
            let masked = detector.detect_masked(&image, &mask).unwrap();
            let bad = on_masked_pixel(&masked, &mask);
            assert!(
                bad.is_empty(),
                "{:?}: on masked pixels: {bad:?}",
                detector.backend()
            );
            kept += masked.len();
            removed += on_masked_pixel(&detector.detect(&image).unwrap(), &mask).len();
        }
        // The check means something only if the unmasked run had corners
        // where the mask forbids them, and the masked one kept some.
        assert!(kept > 10 && removed > 10, "kept {kept}, removed {removed}");
    }
}

#[test]
fn an_all_allowed_region_gives_exactly_the_unmasked_result() {
    for detector in common::both_backends(DetectorConfig::default()) {
        let image = common::random_blocks(211, 149, 5);
        let unmasked = detector.detect(&image).unwrap();
        assert!(unmasked.len() > 5);
        for value in [1u8, 7, 255] {
            let all = image::GrayImage::from_pixel(211, 149, image::Luma([value]));
            let (masked, used) = detector
                .detect_masked_with_thresholds(&image, &all)
                .unwrap();
            assert_eq!(masked, unmasked, "{:?}, value {value}", detector.backend());
            assert_eq!(used, detector.detect_with_thresholds(&image).unwrap().1);
        }
    }
}

/// The pixel of the largest cornerness, as the reference computes it.
fn argmax_cornerness(image: &image::GrayImage, config: DetectorConfig) -> (u32, u32) {
    let reference = ReferenceDetector::new(config).unwrap();
    let (cornerness, _) = reference.cornerness(&decode(&image.as_gray_input()));
    let (mut best, mut at) = (f64::NEG_INFINITY, 0);
    for (i, &v) in cornerness.data.iter().enumerate() {
        if v > best {
            (best, at) = (v, i);
        }
    }
    (at as u32 % image.width(), at as u32 / image.width())
}

#[test]
fn corners_far_inside_a_region_holding_the_maximum_are_unchanged() {
    let config = DetectorConfig::default();
    // Beyond the reach of suppression and of refinement's moves.
    let margin = (config.nms_radius + 2 * config.refine_radius + 2) as f32;
    for detector in common::both_backends(config) {
        let (w, h) = (300, 220);
        let image = common::random_blocks(w, h, 11);
        let (mx, my) = argmax_cornerness(&image, config);
        // A rectangle of about half the image around the maximum.
        let (x0, y0) = (mx.saturating_sub(70), my.saturating_sub(50));
        let (x1, y1) = ((mx + 80).min(w), (my + 60).min(h));
        let mask = image::GrayImage::from_fn(w, h, |x, y| {
            image::Luma([u8::from((x0..x1).contains(&x) && (y0..y1).contains(&y))])
        });
        let inner = |c: &&Corner| {
            c.x >= x0 as f32 + margin
                && c.x <= x1 as f32 - 1.0 - margin
                && c.y >= y0 as f32 + margin
                && c.y <= y1 as f32 - 1.0 - margin
        };
        let unmasked: Vec<Corner> = detector
            .detect(&image)
            .unwrap()
            .iter()
            .filter(inner)
            .copied()
            .collect();
        let masked = detector.detect_masked(&image, &mask).unwrap();
        let masked_inner: Vec<Corner> = masked.iter().filter(inner).copied().collect();
        assert!(unmasked.len() >= 3, "{} inner corners", unmasked.len());
        assert_eq!(masked_inner, unmasked, "{:?}", detector.backend());
        assert!(on_masked_pixel(&masked, &mask).is_empty());
    }
}

/// A strong square on the left, a faint one on the right: the faint one's
/// corners are below half the image's maximum, but not below half of the
/// right half's (at a relative threshold of one half).
#[test]
fn the_relative_threshold_follows_the_maximum_within_the_region() {
    let (w, h) = (160u32, 80u32);
    let image = image::GrayImage::from_fn(w, h, |x, y| {
        let in_square = |x0: u32| (x0..x0 + 40).contains(&x) && (20..60).contains(&y);
        image::Luma([if in_square(20) {
            250
        } else if in_square(100) {
            110
        } else {
            50
        }])
    });
    let right = image::GrayImage::from_fn(w, h, |x, _| image::Luma([u8::from(x >= 80)]));
    let config = DetectorConfig {
        threshold_relative: Some(0.5),
        ..DetectorConfig::default()
    };
    for detector in common::both_backends(config) {
        let unmasked = detector.detect(&image).unwrap();
        let on_right = unmasked.iter().filter(|c| c.x >= 80.0).count();
        assert_eq!(on_right, 0, "{:?}: {unmasked:?}", detector.backend());
        let masked = detector.detect_masked(&image, &right).unwrap();
        assert_eq!(masked.len(), 4, "{:?}: {masked:?}", detector.backend());
        assert!(masked.iter().all(|c| c.x >= 99.0 && c.x <= 140.0));
    }
}

#[test]
fn a_masked_tiled_run_gives_the_untiled_result_bit_for_bit() {
    let base = DetectorConfig::default();
    let Some(whole) = common::gpu_detector(base) else {
        return;
    };
    let tiled = GpuDetector::new(DetectorConfig {
        tile_size: Some(64),
        ..base
    })
    .unwrap();
    for (w, h, seed) in [(257, 129, 21), (131, 211, 22)] {
        let image = common::random_blocks(w, h, seed);
        let mask = common::random_blob_mask(w, h, seed);
        // Some tiles wholly masked, some wholly allowed.
        let mut mask_with_holes = mask.clone();
        for (x, y, p) in mask_with_holes.enumerate_pixels_mut() {
            if x < 64 && y < 64 {
                p.0[0] = 0;
            } else if x >= 128 && (64..128).contains(&y) {
                p.0[0] = 9;
            }
        }
        let input = image.as_gray_input();
        for mask in [&mask, &mask_with_holes] {
            let roi = Roi::from(mask);
            let (in_tiles, stats) = tiled.detect_masked_with_stats(&input, &roi).unwrap();
            assert!(stats.tiles > 1, "{stats:?}");
            let (one_piece, _) = whole.detect_masked_with_thresholds(&input, &roi).unwrap();
            assert!(one_piece.len() > 3, "{w}×{h}: {} corners", one_piece.len());
            assert_eq!(in_tiles, one_piece, "{w}×{h}");
            let bits = |c: &[Corner]| -> Vec<(u32, u32, u32)> {
                c.iter()
                    .map(|c| (c.x.to_bits(), c.y.to_bits(), c.response.to_bits()))
                    .collect()
            };
            assert_eq!(bits(&in_tiles), bits(&one_piece));
            assert!(on_masked_pixel(&in_tiles, mask).is_empty());
        }
    }
}

#[test]
fn a_region_of_the_wrong_size_is_an_error_naming_both_sizes() {
    let image = common::random_blocks(40, 30, 1);
    for detector in common::both_backends(DetectorConfig::default()) {
        for (mw, mh) in [(30, 40), (40, 31), (1, 1)] {
            let mask = image::GrayImage::from_pixel(mw, mh, image::Luma([1]));
            match detector.detect_masked(&image, &mask) {
                Err(e @ Error::RoiSize { .. }) => {
                    let text = e.to_string();
                    assert!(
                        text.contains(&format!("{mw}×{mh}")) && text.contains("40×30"),
                        "{text}"
                    );
                }
                other => panic!("{:?}: {mw}×{mh}: {other:?}", detector.backend()),
            }
        }
    }
    let bytes = [1u8; 11];
    assert!(matches!(
        Roi::new(4, 3, &bytes),
        Err(Error::RoiData {
            width: 4,
            height: 3,
            len: 11
        })
    ));
}

#[test]
fn max_corners_counts_allowed_corners_only() {
    let image = common::random_blocks(241, 163, 1);
    let mask = common::random_blob_mask(241, 163, 1);
    let limited = DetectorConfig {
        max_corners: Some(5),
        ..DetectorConfig::default()
    };
    let all = common::both_backends(DetectorConfig::default());
    for (unlimited, five) in all.iter().zip(common::both_backends(limited)) {
        let every = unlimited.detect_masked(&image, &mask).unwrap();
        assert!(every.len() > 5, "{} corners", every.len());
        let strongest = five.detect(&image).unwrap();
        assert!(
            !on_masked_pixel(&strongest, &mask).is_empty(),
            "the test needs a masked corner among the five strongest"
        );
        // Dropping after the cut would leave fewer than five here.
        assert_eq!(five.detect_masked(&image, &mask).unwrap(), every[..5]);
    }
}
