//! A small version of the quality benchmark (`examples/bench.rs`): a few
//! anti-aliased scenes with exact ground truth, generated here, detected by
//! the reference backend and scored by the benchmark's own scorer. The bounds
//! sit a little under what these scenes measure (precision and recall 1.000,
//! mean error 0.21 px; the benchmark's σ = 4 set gives about 0.97), so a
//! real regression fails.

mod common;

#[allow(dead_code)]
#[path = "../examples/bench/families.rs"]
mod families;
#[allow(dead_code)]
#[path = "../examples/bench/metrics.rs"]
mod metrics;
#[allow(dead_code)]
#[path = "../examples/bench/scenes.rs"]
mod scenes;

use metrics::{Accumulator, Detection};
use optcorner::{Backend, Detector, DetectorConfig};
use scenes::{Polarity, Scene, Shape};

fn rotated(v: &[(f64, f64)], theta_degrees: f64, cx: f64, cy: f64) -> Vec<(f64, f64)> {
    let (s, c) = theta_degrees.to_radians().sin_cos();
    let (mx, my) = v.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (mx / v.len() as f64, my / v.len() as f64);
    v.iter()
        .map(|&(x, y)| {
            let (x, y) = (x - mx, y - my);
            (cx + c * x - s * y, cy + s * x + c * y)
        })
        .collect()
}

/// Right-angled shapes only (rectangles, an L, a cross) plus a disc, rotated
/// by `turn` degrees: every true corner is 90° or 270°.
fn right_angle_scene(polarity: Polarity, turn: f64) -> Scene {
    let rect = [(0.0, 0.0), (70.0, 0.0), (70.0, 45.0), (0.0, 45.0)];
    let l = [
        (0.0, 0.0),
        (70.0, 0.0),
        (70.0, 24.0),
        (24.0, 24.0),
        (24.0, 70.0),
        (0.0, 70.0),
    ];
    let (a, r) = (13.0, 40.0);
    let cross = [
        (a, a),
        (a, r),
        (-a, r),
        (-a, a),
        (-r, a),
        (-r, -a),
        (-a, -a),
        (-a, -r),
        (a, -r),
        (a, -a),
        (r, -a),
        (r, a),
    ];
    Scene {
        width: 256,
        height: 256,
        polarity,
        shapes: vec![
            Shape::Polygon(rotated(&rect, turn, 63.5, 63.5)),
            Shape::Polygon(rotated(&l, turn + 17.0, 191.5, 63.5)),
            Shape::Polygon(rotated(&cross, turn + 8.0, 63.5, 191.5)),
            Shape::Ellipse {
                cx: 191.5,
                cy: 191.5,
                a: 35.0,
                b: 22.0,
                theta: 0.4,
            },
        ],
    }
}

fn detections(corners: &[optcorner::Corner]) -> Vec<Detection> {
    corners
        .iter()
        .map(|c| Detection {
            x: c.x as f64,
            y: c.y as f64,
            score: c.response as f64,
        })
        .collect()
}

#[test]
fn right_angles_at_noise_4_are_found_and_located() {
    let detector = Detector::new(DetectorConfig::default(), Backend::Reference).unwrap();
    // 3 px to count a match; the mean-error bound below checks localisation.
    let mut acc = Accumulator::with_tolerance(3.0);
    for (k, (polarity, turn)) in [
        (Polarity::BrightOnDark, 0.0),
        (Polarity::DarkOnBright, 25.0),
        (Polarity::BrightOnDark, 52.0),
    ]
    .into_iter()
    .enumerate()
    {
        let scene = right_angle_scene(polarity, turn);
        let image = scene.render_between(
            &scene.coverage(),
            (scenes::DARK, scenes::BRIGHT),
            4.0,
            99 + k as u64,
        );
        let truth: Vec<(f64, f64, f64)> = scene
            .ground_truth()
            .iter()
            .map(|c| (c.x, c.y, c.angle))
            .collect();
        assert!(truth
            .iter()
            .all(|t| (t.2 - 90.0).abs() < 1e-6 || (t.2 - 270.0).abs() < 1e-6));
        let found = detections(&detector.detect(&image).unwrap());
        acc.add(&truth, &found, &found, 256, 256);
    }
    let s = acc.finish();
    let convex_90 = s.default_bucket_recall[2];
    eprintln!(
        "σ=4 right angles: P {:.3} R {:.3} (90°: {:.3}, reflex: {:.3}), error {:.2} px, {} corners for {} true",
        s.default_precision,
        s.default_recall,
        convex_90,
        s.default_bucket_recall[4],
        s.default_error,
        s.default_count,
        s.n_truth
    );
    // Measured: 1.000 everywhere and 0.24 px over 66 true corners (51 at
    // 90°, 15 at 270°); the bounds allow two misses, two false corners, one
    // missed reflex corner and 0.1 px.
    let reflex = s.default_bucket_recall[4];
    assert!(convex_90 >= 0.95, "recall on 90° corners {convex_90:.3}");
    assert!(reflex >= 0.9, "recall on 270° corners {reflex:.3}");
    assert!(s.default_recall >= 0.97, "recall {:.3}", s.default_recall);
    assert!(
        s.default_precision >= 0.97,
        "precision {:.3}",
        s.default_precision
    );
    assert!(
        s.default_error <= 0.3,
        "mean error {:.2} px",
        s.default_error
    );
}

#[test]
fn generator_ground_truth_is_consistent() {
    // Every vertex is a counted corner, at least 10 px from the border and
    // from every other vertex, and coverage is full inside and empty outside.
    for seed in 0..6 {
        let scene = scenes::random_scene(1000 + seed, 256, Polarity::BrightOnDark);
        let truth = scene.ground_truth();
        assert!(truth.len() >= 6, "seed {seed}: {} corners", truth.len());
        for (i, a) in truth.iter().enumerate() {
            assert!(
                (30.0..=150.0).contains(&a.angle) || (210.0..=330.0).contains(&a.angle),
                "angle {}",
                a.angle
            );
            assert!(a.x >= 9.5 && a.y >= 9.5 && a.x <= 245.5 && a.y <= 245.5);
            for b in &truth[i + 1..] {
                assert!((a.x - b.x).hypot(a.y - b.y) >= scenes::MIN_VERTEX_GAP - 1e-9);
            }
        }
        let cov = scene.coverage();
        assert!(cov.iter().all(|c| (0.0..=1.0).contains(c)));
        assert_eq!(cov[0], 0.0);
    }
    // Interior angles of an axis-aligned L: five 90° and one 270°.
    let l = [
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 1.0),
        (1.0, 1.0),
        (1.0, 4.0),
        (0.0, 4.0),
    ];
    let mut angles = scenes::interior_angles(&l);
    angles.sort_by(f64::total_cmp);
    for (got, want) in angles.iter().zip([90.0, 90.0, 90.0, 90.0, 90.0, 270.0]) {
        assert!((got - want).abs() < 1e-9, "{angles:?}");
    }
}

#[test]
fn scorer_counts_matches_greedily() {
    let truth = [(10.0, 10.0, 90.0), (30.0, 10.0, 45.0)];
    let d = |x, y, score| Detection { x, y, score };
    // Strongest first: the first takes (10,10); the second, 1.5 px from it,
    // finds it taken and is a false positive; the third misses by 2.5 px.
    let ranked = [d(11.0, 10.0, 3.0), d(10.0, 11.5, 2.0), d(32.5, 10.0, 1.0)];
    let mut acc = Accumulator::with_tolerance(2.0);
    acc.add(&truth, &ranked, &ranked, 64, 64);
    let s = acc.finish();
    assert_eq!(s.default_count, 3);
    assert!((s.default_precision - 1.0 / 3.0).abs() < 1e-12);
    assert!((s.default_recall - 0.5).abs() < 1e-12);
    assert!((s.default_error - 1.0).abs() < 1e-12);
    // AP: precision 1 up to recall 0.5, then nothing more.
    assert!((s.ap - 0.5).abs() < 1e-12);
    assert!((s.best_f1 - 2.0 / 3.0).abs() < 1e-12);
}

/// The map that turns a `w × h` image's pixel coordinates by `degrees`
/// about its centre, then moves them by `shift`, and its inverse.
type Map = Box<dyn Fn((f64, f64)) -> (f64, f64)>;

fn turn(w: u32, h: u32, degrees: f64, shift: (f64, f64)) -> (Map, Map) {
    let centre = ((w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0);
    let (s, c) = degrees.to_radians().sin_cos();
    let forward = move |(x, y): (f64, f64)| {
        let (dx, dy) = (x - centre.0, y - centre.1);
        (
            centre.0 + c * dx - s * dy + shift.0,
            centre.1 + s * dx + c * dy + shift.1,
        )
    };
    let back = move |(x, y): (f64, f64)| {
        let (dx, dy) = (x - shift.0 - centre.0, y - shift.1 - centre.1);
        (centre.0 + c * dx + s * dy, centre.1 - s * dx + c * dy)
    };
    (Box::new(forward), Box::new(back))
}

/// `image` resampled bilinearly through `back` (black outside, as
/// `cv2.warpPerspective` fills).
fn warped(image: &image::GrayImage, back: &Map) -> image::GrayImage {
    let (w, h) = image.dimensions();
    image::GrayImage::from_fn(w, h, |col, row| {
        let (sx, sy) = back((col as f64, row as f64));
        let (x0, y0) = (sx.floor(), sy.floor());
        if x0 < 0.0 || y0 < 0.0 || x0 + 1.0 > (w - 1) as f64 || y0 + 1.0 > (h - 1) as f64 {
            return image::Luma([0]);
        }
        let (fx, fy) = (sx - x0, sy - y0);
        let at = |dx: u32, dy: u32| image.get_pixel(x0 as u32 + dx, y0 as u32 + dy).0[0] as f64;
        let top = (1.0 - fx) * at(0, 0) + fx * at(1, 0);
        let bottom = (1.0 - fx) * at(0, 1) + fx * at(1, 1);
        image::Luma([((1.0 - fy) * top + fy * bottom).round() as u8])
    })
}

/// Schmid et al.'s repeatability at `eps` px, as `bench/repeatability.py`
/// scores it: both lists in the warped frame, each kept where the other
/// image sees it (12 px inside: the black fill's outline drops out), matched
/// one to one, nearest pairs first, over the shorter list.
fn repeatability(
    detector: &Detector,
    image: &image::GrayImage,
    degrees: f64,
    shift: (f64, f64),
    eps: f64,
) -> (usize, usize) {
    let (w, h) = image.dimensions();
    let (forward, back) = turn(w, h, degrees, shift);
    let warped_image = warped(image, &back);
    let inside =
        |(x, y): (f64, f64)| x >= 12.0 && y >= 12.0 && x <= w as f64 - 13.0 && y <= h as f64 - 13.0;
    let original: Vec<(f64, f64)> = detector
        .detect(image)
        .unwrap()
        .iter()
        .map(|c| forward((c.x as f64, c.y as f64)))
        .filter(|&p| inside(p) && inside(back(p)))
        .collect();
    let moved: Vec<(f64, f64)> = detector
        .detect(&warped_image)
        .unwrap()
        .iter()
        .map(|c| (c.x as f64, c.y as f64))
        .filter(|&p| inside(p) && inside(back(p)))
        .collect();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, p) in original.iter().enumerate() {
        for (j, q) in moved.iter().enumerate() {
            let d = (p.0 - q.0).hypot(p.1 - q.1);
            if d <= eps {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut taken_a, mut taken_b) = (vec![false; original.len()], vec![false; moved.len()]);
    let mut matched = 0;
    for (_, i, j) in pairs {
        if !taken_a[i] && !taken_b[j] {
            (taken_a[i], taken_b[j]) = (true, true);
            matched += 1;
        }
    }
    (matched, original.len().min(moved.len()))
}

/// Issue 9: the default's corners repeat under rotations between the axes
/// and a half-pixel shift (bilinear resampling), and more of them than the
/// gated cornerness (the detector before it), whose binary gates flip.
#[test]
fn corners_repeat_under_rotation_and_resampling() {
    let gated = common::gated_cornerness();
    let warps = [(0.0, (0.5, 0.5)), (30.0, (0.0, 0.0)), (45.0, (0.3, 0.0))];
    let mut rates = Vec::new();
    for config in [DetectorConfig::default(), gated] {
        let detector = Detector::new(config, Backend::Reference).unwrap();
        let (mut matched, mut possible) = (0, 0);
        for k in 0..6 {
            let polarity = [Polarity::BrightOnDark, Polarity::DarkOnBright][k % 2];
            // Seeds the benchmark's splits do not use.
            let scene = scenes::random_scene(5000 + k as u64, 256, polarity);
            let image = scene.render_between(
                &scene.coverage(),
                (scenes::DARK, scenes::BRIGHT),
                4.0,
                77 + k as u64,
            );
            for &(degrees, shift) in &warps {
                let (m, n) = repeatability(&detector, &image, degrees, shift, 2.0);
                matched += m;
                possible += n;
            }
        }
        assert!(possible >= 150, "only {possible} corners to match");
        rates.push(matched as f64 / possible as f64);
    }
    eprintln!(
        "repeatability at 2 px: default {:.3}, gated {:.3}",
        rates[0], rates[1]
    );
    // Measured: 1.000 and 0.980 over 6 scenes × 3 warps.
    assert!(rates[0] >= 0.97, "default {:.3}", rates[0]);
    assert!(
        rates[0] > rates[1],
        "default {:.3}, gated {:.3}",
        rates[0],
        rates[1]
    );
}

/// Issue 9: a junction is listed once. The evidence's ridges at a T, Y or X
/// junction hold several maxima a little over the suppression radius
/// apart, and refinement brings them to the one apex; the list's spacing
/// (`nms_radius` among the refined positions) keeps the strongest. Without
/// it, the `junctions` family's AP at σ = 0 was 0.985 and duplicates were
/// its false corners.
#[test]
fn junctions_are_listed_once() {
    let config = DetectorConfig::default();
    let detector = Detector::new(config, Backend::Reference).unwrap();
    let (mut junctions, mut repeated, mut crowded) = (0, 0, 0);
    for k in 0..4u64 {
        // Seeds the benchmark's splits do not use.
        let scene = families::family_scene("junctions", 7000 + k, 256, k % 2 == 0);
        let image = image::GrayImage::from_fn(256, 256, |c, r| {
            image::Luma([scene.levels[(r * 256 + c) as usize].round() as u8])
        });
        let corners = detector.detect(&image).unwrap();
        for point in scene.truth.iter().filter(|t| t.junction) {
            junctions += 1;
            let near = corners
                .iter()
                .filter(|c| (c.x as f64 - point.corner.x).hypot(c.y as f64 - point.corner.y) <= 2.0)
                .count();
            repeated += usize::from(near > 1);
        }
        for (i, a) in corners.iter().enumerate() {
            for b in &corners[i + 1..] {
                let close = (a.x - b.x).hypot(a.y - b.y) <= config.nms_radius as f32;
                let tie = !optcorner::symmetry::beats(a.response as f64, b.response as f64)
                    && !optcorner::symmetry::beats(b.response as f64, a.response as f64);
                crowded += usize::from(close && !tie);
            }
        }
    }
    eprintln!("{junctions} junctions, {repeated} listed more than once, {crowded} crowded pairs");
    assert!(junctions >= 30, "only {junctions} junctions");
    assert_eq!(
        crowded, 0,
        "corners closer than nms_radius to a stronger one"
    );
    assert_eq!(repeated, 0, "junctions with two corners within 2 px");
}
