//! End to end on drawn scenes, on both backends: the corners the paper's
//! detector should find, and none where there are none.

mod common;

use common::scenes::{render, to_u8, wedge};
use optcorner::{AsGrayInput, Backend, Corner, CornerType, Detector, DetectorConfig};

const SIZE: u32 = 64;

fn detectors() -> Vec<Detector> {
    common::both_backends(DetectorConfig::default())
}

fn scene(
    background: f64,
    foreground: f64,
    sigma: f64,
    seed: u64,
    inside: impl Fn(f64, f64) -> bool,
) -> image::GrayImage {
    let values = render(SIZE, SIZE, background, foreground, inside);
    to_u8(&values, SIZE, SIZE, sigma, seed)
}

fn assert_found(
    corners: &[Corner],
    x: f32,
    y: f32,
    tolerance: f32,
    expected: CornerType,
    what: &str,
) {
    let hit = corners
        .iter()
        .find(|c| (c.x - x).abs() <= tolerance && (c.y - y).abs() <= tolerance);
    let hit = hit.unwrap_or_else(|| {
        panic!("{what}: no corner within {tolerance} px of ({x}, {y}) in {corners:?}")
    });
    assert_eq!(
        hit.corner_type, expected,
        "{what}: type at ({}, {})",
        hit.x, hit.y
    );
}

#[test]
fn bright_right_angle_in_each_quadrant_is_found_with_its_type() {
    let cases = [
        (45.0, CornerType::QuadrantI),
        (135.0, CornerType::QuadrantII),
        (225.0, CornerType::QuadrantIII),
        (315.0, CornerType::QuadrantIV),
    ];
    for detector in detectors() {
        for (bisector, expected) in cases {
            let image = scene(40.0, 200.0, 0.0, 1, wedge(32.0, 32.0, bisector, 90.0));
            let corners = detector.detect(&image).unwrap();
            let what = format!("{:?} bisector {bisector}°", detector.backend());
            assert_eq!(corners.len(), 1, "{what}: {corners:?}");
            assert_found(&corners, 32.0, 32.0, 1.0, expected, &what);
        }
    }
}

#[test]
fn figure_3_sixty_degree_corner_with_noise_gives_one_corner() {
    // Paper Fig. 3: a 60° corner, additive Gaussian noise σ = 4.
    for detector in detectors() {
        for seed in 0..3 {
            let image = scene(50.0, 150.0, 4.0, seed, wedge(20.0, 32.0, 0.0, 60.0));
            let corners = detector.detect(&image).unwrap();
            let what = format!("{:?} seed {seed}", detector.backend());
            assert_eq!(corners.len(), 1, "{what}: {corners:?}");
            // The two-quadrant mask that fits an acute corner peaks up to the
            // mask half-size inside it; refinement moves it back to the apex.
            let c = corners[0];
            assert!(
                (c.x - 20.0).abs() <= 1.0 && (c.y - 32.0).abs() <= 1.0,
                "{what}: {c:?}"
            );
            assert_eq!(c.corner_type, CornerType::QuadrantsIVAndI, "{what}");
        }
    }
}

#[test]
fn corners_of_dark_and_bright_squares_have_their_types() {
    let square = |x: f64, y: f64| (20.0..=44.0).contains(&x) && (20.0..=44.0).contains(&y);
    for detector in detectors() {
        let what = format!("{:?}", detector.backend());
        let dark = detector
            .detect(&scene(200.0, 50.0, 2.0, 3, square))
            .unwrap();
        assert_eq!(dark.len(), 4, "{what} dark square: {dark:?}");
        assert_found(&dark, 20.0, 20.0, 1.5, CornerType::AllButIV, &what);
        assert_found(&dark, 44.0, 20.0, 1.5, CornerType::AllButIII, &what);
        assert_found(&dark, 44.0, 44.0, 1.5, CornerType::AllButII, &what);
        assert_found(&dark, 20.0, 44.0, 1.5, CornerType::AllButI, &what);
        let bright = detector
            .detect(&scene(50.0, 200.0, 2.0, 4, square))
            .unwrap();
        assert_eq!(bright.len(), 4, "{what} bright square: {bright:?}");
        assert_found(&bright, 20.0, 20.0, 1.5, CornerType::QuadrantIV, &what);
        assert_found(&bright, 44.0, 20.0, 1.5, CornerType::QuadrantIII, &what);
        assert_found(&bright, 44.0, 44.0, 1.5, CornerType::QuadrantII, &what);
        assert_found(&bright, 20.0, 44.0, 1.5, CornerType::QuadrantI, &what);
    }
}

#[test]
fn straight_edges_a_disc_and_a_constant_image_give_no_corners() {
    let disc = |x: f64, y: f64| (x - 32.0).powi(2) + (y - 30.0).powi(2) < 400.0;
    let scenes = [
        ("vertical edge", scene(50.0, 150.0, 4.0, 5, |x, _| x > 30.3)),
        (
            "slanted edge",
            scene(50.0, 150.0, 4.0, 6, |x, y| x > 0.4 * y + 10.0),
        ),
        // Noise-free: no noise floor, only the ratio of the eigenvalues
        // tells this edge's staircase from a corner.
        (
            "slanted edge without noise",
            scene(50.0, 150.0, 0.0, 6, |x, y| x > 0.13 * y + 20.0),
        ),
        ("constant", scene(128.0, 128.0, 0.0, 8, |_, _| false)),
    ];
    let mut all = detectors();
    all.extend(common::both_backends(common::gated_cornerness()));
    for detector in &all {
        for (name, image) in &scenes {
            let corners = detector.detect(image).unwrap();
            assert!(
                corners.is_empty(),
                "{:?} {name}: {corners:?}",
                detector.backend()
            );
        }
    }
    // A disc of radius 20 turns its edge by 25° over the evidence window,
    // as much as a 155° corner: the gates drop it; the evidence score ranks
    // it well below a square's corners of the same contrast, and alone the
    // relative threshold lets it through.
    for detector in common::both_backends(common::gated_cornerness()) {
        let corners = detector.detect(&scene(50.0, 150.0, 4.0, 7, disc)).unwrap();
        assert!(
            corners.is_empty(),
            "{:?} disc: {corners:?}",
            detector.backend()
        );
    }
    let wide = |f: &dyn Fn(f64, f64) -> bool| {
        let values = render(2 * SIZE, SIZE, 50.0, 150.0, f);
        to_u8(&values, 2 * SIZE, SIZE, 4.0, 7)
    };
    let beside =
        wide(&|x, y| disc(x, y) || ((84.0..=108.0).contains(&x) && (20.0..=44.0).contains(&y)));
    for detector in detectors() {
        let corners = detector.detect(&beside).unwrap();
        assert_eq!(
            corners.len(),
            4,
            "{:?} disc and square: {corners:?}",
            detector.backend()
        );
        assert!(corners.iter().all(|c| c.x > 80.0), "{corners:?}");
    }
    let scenes: Vec<(&str, image::GrayImage)> = scenes
        .into_iter()
        .chain([("disc", scene(50.0, 150.0, 4.0, 7, disc))])
        .collect();
    // No NaN anywhere in the GPU's cornerness or gradient for these scenes.
    if let Some(gpu) = common::gpu_detector(DetectorConfig::default()) {
        for (name, image) in &scenes {
            let stages = gpu.run_stages(&image.as_gray_input()).unwrap();
            assert!(
                stages.cornerness.data.iter().all(|v| v.is_finite()),
                "{name}: cornerness"
            );
            assert!(
                stages.gradient.data.iter().flatten().all(|v| v.is_finite()),
                "{name}: gradient"
            );
        }
    }
}

#[test]
fn same_input_gives_the_same_output_bit_for_bit() {
    let image = common::random_blocks(257, 129, 11);
    for detector in detectors() {
        let first = detector.detect(&image).unwrap();
        assert!(!first.is_empty());
        assert!(first.iter().any(|c| c.angle.is_some()), "angles to compare");
        for _ in 0..3 {
            let again = detector.detect(&image).unwrap();
            type Bits = (u32, u32, u32, u32, Option<(u32, u32)>);
            let bits = |cs: &[Corner]| -> Vec<Bits> {
                cs.iter()
                    .map(|c| {
                        (
                            c.x.to_bits(),
                            c.y.to_bits(),
                            c.response.to_bits(),
                            c.corner_type.number(),
                            c.angle.map(|a| {
                                (a.opening_degrees.to_bits(), a.bisector_degrees.to_bits())
                            }),
                        )
                    })
                    .collect()
            };
            assert_eq!(bits(&first), bits(&again), "{:?}", detector.backend());
        }
    }
}

/// Angles in degrees apart, the short way round.
fn degrees_apart(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

#[test]
fn gpu_and_reference_agree_on_structured_random_scenes() {
    if common::gpu_detector(DetectorConfig::default()).is_none() {
        return;
    }
    let gpu = Detector::new(DetectorConfig::default(), Backend::Gpu).unwrap();
    let reference = Detector::new(DetectorConfig::default(), Backend::Reference).unwrap();
    // f32 on the GPU against f64: positions within 1e-3 px, responses within
    // a relative 1e-4, angles within 0.01°; types and angle presence equal.
    let (position, response, degrees) = (1e-3f32, 1e-4f32, 0.01f32);
    for (i, (w, h)) in [(257, 129), (131, 211)].into_iter().enumerate() {
        let image = common::random_blocks(w, h, 20 + i as u64);
        let (g, r) = (
            gpu.detect(&image).unwrap(),
            reference.detect(&image).unwrap(),
        );
        assert!(g.len() > 10, "{w}×{h}: {} corners", g.len());
        assert!(
            g.iter().any(|c| c.angle.is_some()),
            "{w}×{h}: angles to compare"
        );
        assert_eq!(g.len(), r.len(), "{w}×{h}: GPU {g:?}\nreference {r:?}");
        for a in &g {
            let b = r
                .iter()
                .find(|b| {
                    b.corner_type == a.corner_type
                        && (a.x - b.x).abs() <= position
                        && (a.y - b.y).abs() <= position
                })
                .unwrap_or_else(|| {
                    panic!("{w}×{h}: no reference corner within {position} px of {a:?}")
                });
            let what = format!("{w}×{h}: GPU {a:?}, reference {b:?}");
            assert_eq!(a.corner_type, b.corner_type, "{what}");
            assert!(
                (a.response - b.response).abs() <= response * b.response.abs(),
                "{what}: response"
            );
            match (a.angle, b.angle) {
                (None, None) => {}
                (Some(x), Some(y)) => {
                    assert!(
                        (x.opening_degrees - y.opening_degrees).abs() <= degrees,
                        "{what}: opening"
                    );
                    assert!(
                        degrees_apart(x.bisector_degrees, y.bisector_degrees) <= degrees,
                        "{what}: bisector"
                    );
                }
                _ => panic!("{what}: angle on one backend only"),
            }
        }
    }
}

#[test]
fn max_corners_keeps_the_strongest() {
    let image = common::random_blocks(257, 129, 12);
    let all = Detector::new(DetectorConfig::default(), Backend::Reference)
        .unwrap()
        .detect(&image)
        .unwrap();
    assert!(all.len() > 5);
    let config = DetectorConfig {
        max_corners: Some(5),
        ..DetectorConfig::default()
    };
    let few = Detector::new(config, Backend::Reference)
        .unwrap()
        .detect(&image)
        .unwrap();
    assert_eq!(few, all[..5]);
    assert!(all.windows(2).all(|w| w[0].response >= w[1].response));
}

#[test]
fn non_finite_float_pixels_count_as_zero() {
    // A bright square in f32 with NaN and ±∞ sprinkled over the dark ground.
    let mut image = image::ImageBuffer::<image::Luma<f32>, Vec<f32>>::from_fn(64, 64, |x, y| {
        let inside = (20..=44).contains(&x) && (20..=44).contains(&y);
        image::Luma([if inside { 0.8 } else { 0.0 }])
    });
    for (i, v) in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        image.put_pixel(5 + 20 * i as u32, 60, image::Luma([v]));
    }
    let clean = image::ImageBuffer::<image::Luma<f32>, Vec<f32>>::from_fn(64, 64, |x, y| {
        let v = image.get_pixel(x, y).0[0];
        image::Luma([if v.is_finite() { v } else { 0.0 }])
    });
    for detector in detectors() {
        let corners = detector.detect(&image).unwrap();
        assert_eq!(corners.len(), 4, "{:?}: {corners:?}", detector.backend());
        assert!(corners.iter().all(|c| c.response.is_finite()));
        assert_eq!(corners, detector.detect(&clean).unwrap());
    }
}

/// Within 0.5 px of the apex, and 0.75 px for a 40° corner at any
/// orientation: its maximum lies farthest inside. Measured with the round
/// window of radius 5: 0.62–0.70 px at 40° (bisector 0°, 45°, 130°), 0.31
/// at 60°, 0.21 at 90°, 0.10 at 120°. The square window of radius 4 before
/// it gave 0.48 at 40° along an axis but 0.82–0.84 between the axes.
#[test]
fn refined_positions_sit_on_the_apex_for_acute_and_obtuse_corners() {
    for detector in detectors() {
        for (angle, bisector) in [
            (40.0, 0.0),
            (40.0, 45.0),
            (40.0, 130.0),
            (60.0, 100.0),
            (90.0, 200.0),
            (120.0, 300.0),
        ] {
            let (ax, ay) = (32.3, 31.6);
            let image = scene(50.0, 170.0, 0.0, 9, wedge(ax, ay, bisector, angle));
            let corners = detector.detect(&image).unwrap();
            let what = format!("{:?} {angle}° at {bisector}°", detector.backend());
            let best = corners
                .iter()
                .map(|c| ((c.x as f64 - ax).powi(2) + (c.y as f64 - ay).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            let bound = if angle < 45.0 { 0.75 } else { 0.5 };
            assert!(
                best <= bound,
                "{what}: nearest corner {best:.2} px from the apex in {corners:?}"
            );
        }
    }
}

#[test]
fn opening_angle_and_bisector_are_measured_from_the_edges() {
    // Bright wedges of known opening (and their dark complements, reflex
    // from the bright side), with noise σ = 4.
    for detector in detectors() {
        for (angle, bisector) in [(45.0, 20.0), (70.0, 135.0), (90.0, 240.0), (120.0, 300.0)] {
            for dark in [false, true] {
                let (ax, ay) = (32.0, 32.0);
                let inside = wedge(ax, ay, bisector, angle);
                let image = if dark {
                    scene(170.0, 50.0, 4.0, 11, inside)
                } else {
                    scene(50.0, 170.0, 4.0, 11, inside)
                };
                let (want_opening, want_bisector) = if dark {
                    (360.0 - angle, (bisector + 180.0) % 360.0)
                } else {
                    (angle, bisector)
                };
                let corners = detector.detect(&image).unwrap();
                let what = format!(
                    "{:?} {angle}° at {bisector}° dark={dark}",
                    detector.backend()
                );
                let c = corners
                    .iter()
                    .find(|c| (c.x - ax as f32).abs() <= 1.5 && (c.y - ay as f32).abs() <= 1.5)
                    .unwrap_or_else(|| panic!("{what}: no corner at the apex in {corners:?}"));
                let a = c
                    .angle
                    .unwrap_or_else(|| panic!("{what}: no angle for {c:?}"));
                let turn = (a.bisector_degrees as f64 - want_bisector).abs();
                // Measured: openings within 0.5–4.0° on both backends (with
                // rays through the edges' centroids instead of along their
                // orientations: 1.5–7.7°), bisectors within 1.1°.
                assert!(
                    (a.opening_degrees as f64 - want_opening).abs() <= 5.0,
                    "{what}: {a:?}"
                );
                assert!(turn.min(360.0 - turn) <= 2.0, "{what}: {a:?}");
            }
        }
    }
}
