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
        assert_eq!(counts.spread, all.len());
    }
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
