//! Canny's thresholds follow the image (`EdgeThresholds::Adaptive`, the
//! default): `a·I + b` gives the corners of `I`, noise alone gives almost
//! none, and a dim, soft scene still gives its corners; on both backends.

#[path = "../examples/bench/scenes.rs"]
#[allow(dead_code)]
mod bench_scenes;
mod common;

use common::bundled_sample as sample;

fn detectors() -> Vec<Detector> {
    common::both_backends(DetectorConfig::default())
}

use common::scenes::{render, to_u8};
use optcorner::{Corner, Detector, DetectorConfig};

/// Polygons of 100 grey levels on 80, both polarities, noise σ 4: 200×150.
fn scene(contrast: f64, blur: f64, noise: f64, seed: u64) -> (image::GrayImage, Vec<(f64, f64)>) {
    let (width, height) = (200, 150);
    let triangle = [(25.0, 120.0), (70.0, 20.0), (95.0, 110.0)];
    let quad = [(120.0, 30.0), (180.0, 45.0), (165.0, 125.0), (115.0, 95.0)];
    let inside = common::scenes::inside_polygon;
    let ground = 100.0;
    let bright = render(width, height, 0.0, contrast, |x, y| inside(&triangle, x, y));
    let dark = render(width, height, 0.0, -contrast, |x, y| inside(&quad, x, y));
    let mut values: Vec<f64> = bright
        .iter()
        .zip(&dark)
        .map(|(a, b)| ground + a + b)
        .collect();
    if blur > 0.0 {
        values = bench_scenes::blur(&values, width as usize, blur);
    }
    let truth = triangle.iter().chain(&quad).copied().collect();
    (to_u8(&values, width, height, noise, seed), truth)
}

fn recall(corners: &[Corner], truth: &[(f64, f64)], tolerance: f64) -> f64 {
    let found = truth
        .iter()
        .filter(|(x, y)| {
            corners
                .iter()
                .any(|c| (c.x as f64 - x).hypot(c.y as f64 - y) <= tolerance)
        })
        .count();
    found as f64 / truth.len() as f64
}

fn as_f32(
    image: &image::GrayImage,
    a: f32,
    b: f32,
) -> image::ImageBuffer<image::Luma<f32>, Vec<f32>> {
    image::ImageBuffer::from_fn(image.width(), image.height(), |x, y| {
        image::Luma([a * image.get_pixel(x, y)[0] as f32 / 255.0 + b])
    })
}

fn assert_same_corners(a: &[Corner], b: &[Corner], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: corner counts");
    for c in a {
        let twin = b
            .iter()
            .find(|d| d.corner_type == c.corner_type && (d.x - c.x).hypot(d.y - c.y) <= 0.05);
        assert!(
            twin.is_some(),
            "{what}: no corner of type {} near ({}, {})",
            c.corner_type,
            c.x,
            c.y
        );
    }
}

#[test]
fn scaling_and_offsetting_a_float_image_changes_no_corner() {
    for detector in detectors() {
        for (name, image) in [
            ("sample", sample()),
            ("polygons", scene(100.0, 0.0, 4.0, 3).0),
        ] {
            let original = detector.detect(&as_f32(&image, 1.0, 0.0)).unwrap();
            assert!(original.len() >= 6, "{name}: corners to compare");
            for (a, b) in [
                (0.05, 0.0),
                (0.05, 0.7),
                (0.25, -0.1),
                (4.0, 0.0),
                (4.0, -2.5),
            ] {
                let changed = detector.detect(&as_f32(&image, a, b)).unwrap();
                let what = format!("{name}, {a}·I + {b}, {:?}", detector.backend());
                assert_same_corners(&original, &changed, &what);
            }
        }
    }
}

#[test]
fn lowering_the_contrast_of_an_8_bit_image_keeps_its_corners() {
    for detector in detectors() {
        let image = sample();
        let original = detector.detect(&image).unwrap();
        for k in [0.15, 0.3] {
            let dim = image::GrayImage::from_fn(image.width(), image.height(), |x, y| {
                let v = image.get_pixel(x, y)[0] as f64;
                image::Luma([(k * v + (1.0 - k) * 128.0).round() as u8])
            });
            let found = detector.detect(&dim).unwrap();
            let kept = original
                .iter()
                .filter(|c| found.iter().any(|d| (d.x - c.x).hypot(d.y - c.y) <= 1.0))
                .count() as f64
                / original.len() as f64;
            println!(
                "{:?}: contrast ×{k}: {} of {} corners kept ({kept:.3})",
                detector.backend(),
                (kept * original.len() as f64).round(),
                original.len()
            );
            assert!(
                kept >= 0.9,
                "{:?}: contrast ×{k} keeps {kept:.3}",
                detector.backend()
            );
        }
    }
}

#[test]
fn noise_alone_gives_almost_no_corners() {
    for detector in detectors() {
        for sigma in [2.0, 8.0, 32.0] {
            let image = to_u8(&vec![128.0; 512 * 512], 512, 512, sigma, sigma as u64);
            let corners = detector.detect(&image).unwrap();
            println!(
                "{:?}: noise σ {sigma}: {} corners",
                detector.backend(),
                corners.len()
            );
            assert!(
                corners.len() <= 5,
                "{:?}: noise σ {sigma} gives {} corners",
                detector.backend(),
                corners.len()
            );
        }
    }
}

#[test]
fn a_dim_soft_scene_keeps_its_corners() {
    for detector in detectors() {
        for seed in [1, 2, 3] {
            let (image, truth) = scene(20.0, 1.5, 2.0, seed);
            let corners = detector.detect(&image).unwrap();
            let r = recall(&corners, &truth, 2.0);
            println!(
                "{:?}: dim scene {seed}: recall {r:.3} with {} corners",
                detector.backend(),
                corners.len()
            );
            assert!(
                r >= 0.9,
                "{:?}: dim scene {seed}: recall {r:.3}",
                detector.backend()
            );
        }
    }
}

/// The noise level is the sensor noise, read in the units of Canny's
/// gradient: on flat grey and on a smooth texture of 40 grey levels'
/// amplitude, each with Gaussian noise σ added, `noise_level /
/// gradient_noise_gain` reads σ within 6 %. The median |g| read the
/// texture (there σ 2 read about 30 times too high).
#[test]
fn the_noise_level_is_the_noise_not_the_texture() {
    let gain = DetectorConfig::default().gradient_noise_gain();
    let (width, height) = (256usize, 256usize);
    for detector in detectors() {
        for textured in [false, true] {
            let values: Vec<f64> = (0..width * height)
                .map(|i| {
                    let (x, y) = ((i % width) as f64, (i / width) as f64);
                    let texture = 40.0 * (x / 3.0).sin() * (y / 4.0).sin();
                    128.0 + if textured { texture } else { 0.0 }
                })
                .collect();
            for sigma in [2.0, 8.0, 32.0] {
                let image = to_u8(
                    &values,
                    width as u32,
                    height as u32,
                    sigma,
                    40 + sigma as u64,
                );
                let (_, used) = detector.detect_with_thresholds(&image).unwrap();
                let read = used.noise_level.expect("adaptive thresholds") / gain;
                println!(
                    "{:?}: textured {textured}, σ {sigma}: reads {read:.3}",
                    detector.backend()
                );
                assert!(
                    (read / sigma - 1.0).abs() <= 0.06,
                    "{:?}: textured {textured}, σ {sigma}: noise read as {read}",
                    detector.backend()
                );
            }
        }
    }
}

/// The gain from pixel noise to the noise of one component of Canny's
/// gradient is the kernels' L2 norm: on white noise, the σ of the f64
/// gradient's components over the interior is it within 2 %.
#[test]
fn the_gradient_noise_gain_is_the_gradient_noise_per_pixel_noise() {
    let config = DetectorConfig::default();
    let (width, height) = (300usize, 300usize);
    let mut rng = common::rng(5);
    let mut gauss = move || {
        use rand::Rng;
        let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-12), rng.random());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let data = (0..width * height).map(|_| gauss()).collect();
    let image = optcorner::plane::Plane::new(width, height, data);
    let gradient =
        optcorner::reference::sobel::smoothed_gradient(&image, &config.gaussian_kernel());
    let margin = 10;
    let mut sum = 0.0;
    let mut count = 0.0;
    for r in margin..height - margin {
        for c in margin..width - margin {
            let g = gradient.data[r * width + c];
            sum += g[0] * g[0] + g[1] * g[1];
            count += 2.0;
        }
    }
    let measured = (sum / count).sqrt();
    let gain = config.gradient_noise_gain();
    assert!(
        (measured / gain - 1.0).abs() <= 0.02,
        "gradient noise {measured} per unit pixel noise, gain {gain}"
    );
}
