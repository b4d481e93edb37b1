//! `max_corners = N` gives the N strongest corners that pass the detector's
//! tests, where the image holds N: with `threshold_relative` unset the
//! relative threshold is then a floor (0.01) and N the cut, as in OpenCV's
//! `goodFeaturesToTrack`; and the counts say what ended the list. On both
//! backends.

mod common;

use common::scenes::to_u8;
use optcorner::{DetectorConfig, ListCounts};

/// 64 squares on grey 128, 20 px a side at a pitch of 48, alternately
/// brighter and darker by contrasts from 3 to 120 grey levels in geometric
/// steps, noise σ 1: 256 corners whose scores span far more than the
/// default 0.3 of the best.
fn graded_squares() -> image::GrayImage {
    let (size, pitch, side) = (384usize, 48usize, 20usize);
    let mut values = vec![128.0; size * size];
    for k in 0..64 {
        let (i, j) = (k % 8, k / 8);
        let contrast = 3.0 * 40f64.powf(k as f64 / 63.0);
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        for y in j * pitch + 14..j * pitch + 14 + side {
            for x in i * pitch + 14..i * pitch + 14 + side {
                values[y * size + x] = 128.0 + sign * contrast;
            }
        }
    }
    to_u8(&values, size as u32, size as u32, 1.0, 3)
}

fn run(config: DetectorConfig) -> Vec<(Vec<optcorner::Corner>, ListCounts)> {
    let image = graded_squares();
    common::both_backends(config)
        .into_iter()
        .map(|d| {
            let (corners, _, counts) = d.detect_with_counts(&image).unwrap();
            (corners, counts)
        })
        .collect()
}

#[test]
fn max_corners_gives_the_n_strongest_where_the_image_holds_n() {
    let asked = 150;
    let all = run(DetectorConfig {
        threshold_relative: Some(0.01),
        ..DetectorConfig::default()
    });
    let capped = run(DetectorConfig {
        max_corners: Some(asked),
        ..DetectorConfig::default()
    });
    for ((all, _), (capped, counts)) in all.iter().zip(&capped) {
        assert!(
            all.len() > asked,
            "the scene holds only {} corners",
            all.len()
        );
        assert_eq!(capped.len(), asked, "asked for {asked}: {counts:?}");
        assert_eq!(capped[..], all[..asked], "not the {asked} strongest");
        assert_eq!(counts.listed, asked);
        assert_eq!(counts.limit, "max_corners");
        // All of them on the reference; on the GPU, those at or above the
        // strongest cut (`optcorner::shared::strongest`).
        assert!(
            (asked..=all.len()).contains(&counts.spread),
            "{counts:?} of {}",
            all.len()
        );
    }
    assert_eq!(
        capped[0].1.spread,
        all[0].0.len(),
        "the reference counts all"
    );
}

#[test]
fn asking_for_more_than_the_image_holds_lists_all_that_pass_and_says_so() {
    for (corners, counts) in run(DetectorConfig {
        max_corners: Some(1000),
        ..DetectorConfig::default()
    }) {
        assert!(corners.len() < 1000);
        assert_eq!(counts.listed, corners.len());
        assert_eq!(counts.spread, corners.len());
        assert_eq!(counts.limit, "passed");
    }
}

/// A relative threshold given keeps its meaning with `max_corners`: here
/// the default 0.3 lists fewer than asked, and says the threshold's side
/// ended the list.
#[test]
fn a_relative_threshold_given_still_cuts_first() {
    let asked = 150;
    for (corners, counts) in run(DetectorConfig {
        threshold_relative: Some(0.3),
        max_corners: Some(asked),
        ..DetectorConfig::default()
    }) {
        assert!(corners.len() < asked, "{} corners", corners.len());
        assert_eq!(counts.limit, "passed");
    }
}

/// Texture: random grey, its left half at full contrast and its right
/// half at a tenth of it, smoothed a little so that corners are pixels
/// wide (σ 1, then to bytes).
fn two_textures(width: u32, height: u32) -> image::GrayImage {
    let noise = common::random_u8(width, height, 11);
    let texture = image::GrayImage::from_fn(width, height, |x, y| {
        let v = f64::from(noise.get_pixel(x, y).0[0]) - 127.5;
        let contrast = if x < width / 2 { 1.0 } else { 0.1 };
        image::Luma([(127.5 + contrast * v).round() as u8])
    });
    image::imageops::blur(&texture, 1.0)
}

/// On texture the candidates far outnumber what `N` needs, so the GPU
/// gates, selects and refines only the strongest of them
/// (`optcorner::shared::strongest`); the list is still the `N` strongest
/// of all, as the reference (which walks them all) lists them, and the
/// counts say that `max_corners` ended it. With a grid of one corner a
/// cell over both halves, the strongest candidates all lie in the strong
/// half and leave the weak half's cells empty: the GPU then runs again
/// over all of them, and the list is again the `N` strongest. With the
/// edge and angle gates, which take their share of the strongest, the
/// same.
#[test]
fn on_texture_asking_for_n_lists_the_n_strongest_of_all() {
    let image = two_textures(384, 256);
    let texture = DetectorConfig {
        threshold_relative: Some(0.01),
        evidence_noise_multiple: 0.0,
        ..DetectorConfig::default()
    };
    let gridded = DetectorConfig {
        cell_size: Some(32),
        ..texture
    };
    let gated = DetectorConfig {
        threshold_relative: Some(0.01),
        ..common::gated_cornerness()
    };
    // 12 × 8 cells of the grid, all of which hold a corner: 90 of them.
    for (config, asked) in [(texture, 40), (gridded, 90), (gated, 40)] {
        let detect = |config: DetectorConfig| {
            common::both_backends(config)
                .into_iter()
                .map(|d| d.detect_with_counts(&image).unwrap())
                .collect::<Vec<_>>()
        };
        let all = detect(config);
        let capped = detect(DetectorConfig {
            max_corners: Some(asked),
            ..config
        });
        for ((all, ..), (capped, _, counts)) in all.iter().zip(&capped) {
            assert!(all.len() >= asked, "{} corners, {config:?}", all.len());
            assert_eq!(capped.len(), asked, "{counts:?}");
            assert_eq!(capped[..], all[..asked], "not the {asked} strongest");
            assert_eq!(counts.limit, "max_corners");
        }
        // The reference counts every corner that passed; the GPU, where
        // the cut stood, those at or above it, and after running again
        // without it, all.
        if let [reference, gpu] = &capped[..] {
            let (counted, all) = (gpu.2.passed, reference.2.passed);
            if config == gridded {
                assert_eq!(counted, all, "the GPU did not run again without the cut");
            } else if config == texture {
                assert!(counted < all, "no cut: the GPU counted {counted} of {all}");
            }
        }
    }
}
