//! A lost GPU device is an `Error`, never a panic or a hang: wgpu's own
//! loss path, provoked with `wgpu::Device::destroy` on the detector's device.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

use optcorner::gpu::GpuDetector;
use optcorner::{AsGrayInput, Corner, DetectorConfig, Error, Roi};

mod common;

/// `f` under `catch_unwind`: a panic fails the test with its message.
fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(p) => {
            let message = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{what} panicked: {message}");
        }
    }
}

fn assert_lost(what: &str, result: Result<Vec<Corner>, Error>) {
    match result {
        Err(Error::DeviceLost(why)) => assert!(!why.is_empty(), "{what}: a reason"),
        other => panic!("{what}: want Err(DeviceLost), got {other:?}"),
    }
}

fn destroyed(config: DetectorConfig) -> Option<(GpuDetector, image::GrayImage)> {
    let detector = common::gpu_detector(config)?;
    let image = common::bundled_sample();
    // A run first, so that the loss meets kept buffers and pipelines, as a
    // batch's would.
    let before = detector.detect(&image.as_gray_input()).unwrap();
    assert!(!before.is_empty());
    assert!(!detector.is_device_lost());
    detector.context().device.destroy();
    Some((detector, image))
}

#[test]
fn detect_on_a_destroyed_device_is_an_error_then_and_after() {
    let Some((detector, image)) = destroyed(DetectorConfig::default()) else {
        return;
    };
    let input = image.as_gray_input();
    assert_lost(
        "first detect",
        no_panic("first detect", || detector.detect(&input)),
    );
    assert!(detector.is_device_lost());
    // Later calls fail at once, before touching the device.
    let started = Instant::now();
    assert_lost(
        "second detect",
        no_panic("second detect", || detector.detect(&input)),
    );
    let mask = image::GrayImage::from_pixel(image.width(), image.height(), image::Luma([255]));
    let roi = Roi::from(&mask);
    assert_lost(
        "masked detect",
        no_panic("masked detect", || detector.detect_masked(&input, &roi)),
    );
    let profiled = no_panic("profiled detect", || detector.detect_profiled(&input));
    assert!(
        matches!(profiled, Err(Error::DeviceLost(_))),
        "{profiled:?}"
    );
    let stages = no_panic("run_stages", || detector.run_stages(&input));
    assert!(
        matches!(stages, Err(Error::DeviceLost(_))),
        "{:?}",
        stages.err()
    );
    assert!(started.elapsed() < Duration::from_secs(5), "no waiting");
}

#[test]
fn a_tiled_detect_on_a_destroyed_device_is_an_error() {
    let config = DetectorConfig {
        tile_size: Some(64),
        ..DetectorConfig::default()
    };
    let Some((detector, image)) = destroyed(config) else {
        return;
    };
    let input = image.as_gray_input();
    assert_lost(
        "tiled detect",
        no_panic("tiled detect", || detector.detect(&input)),
    );
    assert_lost(
        "tiled again",
        no_panic("tiled again", || detector.detect(&input)),
    );
}

#[test]
fn a_new_detector_runs_after_another_lost_its_device() {
    let Some((lost, image)) = destroyed(DetectorConfig::default()) else {
        return;
    };
    let input = image.as_gray_input();
    let _ = lost.detect(&input);
    let fresh = GpuDetector::new(DetectorConfig::default()).unwrap();
    assert!(!fresh.is_device_lost());
    assert!(!fresh.detect(&input).unwrap().is_empty());
}

/// A validation error (an uncaptured one, which wgpu's default handler
/// would turn into a panic) is `Error::Gpu` too, and it does not lose the
/// device.
#[test]
fn a_validation_error_is_an_error_and_the_device_stays() {
    let Some(detector) = common::gpu_detector(DetectorConfig::default()) else {
        return;
    };
    let context = detector.context();
    let buffer = context.storage_init("words", &[1u32, 2, 3, 4]);
    // Buffer copies must be a multiple of 4 bytes.
    let bad = no_panic("unaligned read", || {
        pollster::block_on(context.read::<u8>(&buffer, 0, 3))
    });
    match &bad {
        Err(Error::Gpu(message)) => assert!(message.contains("COPY_BUFFER_ALIGNMENT"), "{message}"),
        other => panic!("want Err(Gpu), got {other:?}"),
    }
    assert!(!detector.is_device_lost());
    let good: Vec<u32> = pollster::block_on(context.read(&buffer, 4, 8)).unwrap();
    assert_eq!(good, [2, 3]);
    let image = common::bundled_sample();
    assert!(!detector.detect(&image.as_gray_input()).unwrap().is_empty());
}
