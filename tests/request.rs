//! One detect per backend, over a `Request`: the shorthand methods give
//! what the request gives, a timed request on the GPU times every stage
//! that runs and finds the same corners, and a bad request is refused the
//! same way on both backends.

mod common;

use optcorner::gpu::Stage;
use optcorner::{Backend, DetectorConfig, Error, Request, Roi};

#[test]
fn the_shorthand_methods_give_what_the_request_gives() {
    let image = common::random_blocks(150, 97, 5);
    let left = image::GrayImage::from_fn(150, 97, |x, _| image::Luma([(x < 70) as u8]));
    for detector in common::both_backends(DetectorConfig::default()) {
        let whole = detector.detect_request(&Request::of(&image)).unwrap();
        assert!(whole.corners.len() > 5, "{} corners", whole.corners.len());
        assert_eq!(detector.detect(&image).unwrap(), whole.corners);
        let (corners, used, counts) = detector.detect_with_counts(&image).unwrap();
        assert_eq!(
            (corners, used, counts),
            (whole.corners.clone(), whole.thresholds, whole.counts)
        );
        let roi = Roi::from(&left);
        let within = detector
            .detect_request(&Request::of(&image).within(&roi))
            .unwrap();
        assert!(within.corners.len() < whole.corners.len());
        assert!(within.corners.iter().all(|c| c.x < 70.5));
        assert_eq!(
            detector.detect_masked(&image, &left).unwrap(),
            within.corners
        );
    }
}

#[test]
fn a_timed_request_on_the_gpu_times_every_stage_that_runs_and_finds_the_same_corners() {
    let config = DetectorConfig {
        max_corners: Some(20),
        ..DetectorConfig::default()
    };
    let image = common::random_blocks(200, 120, 9);
    for detector in common::both_backends(config) {
        let plain = detector.detect_request(&Request::of(&image)).unwrap();
        let timed = detector
            .detect_request(&Request::of(&image).timed())
            .unwrap();
        assert_eq!(timed.corners, plain.corners);
        assert_eq!(timed.counts, plain.counts);
        match detector.backend() {
            Backend::Reference => assert!(timed.timings.is_empty()),
            Backend::Gpu => {
                assert!(plain.timings.is_empty(), "an untimed request is not timed");
                for stage in Stage::ORDER.iter().filter(|s| s.runs_with(&config)) {
                    assert!(
                        timed.timings.iter().any(|t| t.stage == stage.name()),
                        "no timing for {}: {:?}",
                        stage.name(),
                        timed.timings
                    );
                }
            }
        }
    }
}

#[test]
fn a_bad_request_is_refused_alike_on_both_backends() {
    let empty = image::GrayImage::new(0, 12);
    let image = common::random_blocks(40, 30, 1);
    let small = image::GrayImage::new(39, 30);
    let roi = Roi::from(&small);
    for detector in common::both_backends(DetectorConfig::default()) {
        let refused = detector.detect_request(&Request::of(&empty)).unwrap_err();
        assert!(
            matches!(
                refused,
                Error::EmptyImage {
                    width: 0,
                    height: 12
                }
            ),
            "{refused:?}"
        );
        let refused = detector
            .detect_request(&Request::of(&image).within(&roi))
            .unwrap_err();
        assert!(
            matches!(
                refused,
                Error::RoiSize {
                    roi_width: 39,
                    image_width: 40,
                    ..
                }
            ),
            "{refused:?}"
        );
    }
}
