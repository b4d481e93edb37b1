//! The opening angle is measured through the bright side, the side the
//! corner's type faces: the tips of thin slivers and small spots, bright on
//! dark, are bright corners (under 180°); the same scene inverted gives dark
//! corners (over 180°). In doubled-angle form both sides of a thin line, or
//! of a spot, fall into one edge, whose mean gradient cancels: the side
//! taken from its sign was noise. Both backends.

mod common;

use common::both_backends;
use common::scenes::{inside_polygon, render, to_u8};
use optcorner::DetectorConfig;

const WIDTH: u32 = 240;
const HEIGHT: u32 = 160;
const DARK: f64 = 50.0;
const BRIGHT: f64 = 200.0;

type Polygon = Vec<(f64, f64)>;

/// Slivers: thin triangles (openings 14–26°, 30 px long, at angles off the
/// axes), whose tips the blur turns into thin lines, and 3×3 px spots; and
/// the points a corner should be found at: each tip, each spot's centre.
fn scene() -> (Vec<Polygon>, Vec<(f64, f64)>) {
    let (mut shapes, mut points) = (Vec::new(), Vec::new());
    let directions = [7.0f64, 33.0, 61.0, 98.0, 124.0, 152.0, 191.0, 259.0];
    for (i, degrees) in directions.iter().enumerate() {
        let (tx, ty) = (30.0 + 52.0 * (i % 4) as f64, 38.0 + 70.0 * (i / 4) as f64);
        let half = (14.0 + 4.0 * (i % 4) as f64).to_radians() / 2.0;
        let point = |a: f64| {
            let a = degrees.to_radians() + a;
            (
                tx + 30.0 * a.cos() / half.cos(),
                ty - 30.0 * a.sin() / half.cos(),
            )
        };
        shapes.push(vec![(tx, ty), point(half), point(-half)]);
        points.push((tx, ty));
    }
    for i in 0..4 {
        let (x, y) = (30.0 + 52.0 * i as f64 + 26.0, 73.0);
        shapes.push(vec![
            (x - 1.5, y - 1.5),
            (x + 1.5, y - 1.5),
            (x + 1.5, y + 1.5),
            (x - 1.5, y + 1.5),
        ]);
        points.push((x, y));
    }
    (shapes, points)
}

fn image(background: f64, foreground: f64) -> image::GrayImage {
    let (shapes, _) = scene();
    let values = render(WIDTH, HEIGHT, background, foreground, |x, y| {
        shapes.iter().any(|p| inside_polygon(p, x, y))
    });
    to_u8(&values, WIDTH, HEIGHT, 2.0, 11)
}

#[test]
fn sliver_tips_and_spots_open_through_the_bright_side_on_both_backends() {
    let (_, points) = scene();
    for detector in both_backends(DetectorConfig::default()) {
        for (bright_shapes, image) in [(true, image(DARK, BRIGHT)), (false, image(BRIGHT, DARK))] {
            let corners = detector.detect(&image).unwrap();
            let mut checked = 0;
            for &(x, y) in &points {
                for c in corners
                    .iter()
                    .filter(|c| (c.x as f64 - x).hypot(c.y as f64 - y) <= 3.0)
                {
                    let Some(angle) = c.angle else { continue };
                    checked += 1;
                    let opening = angle.opening_degrees;
                    assert_eq!(
                        opening < 180.0,
                        bright_shapes,
                        "{:?}, {} shapes: corner at ({}, {}) near ({x:.1}, {y:.1}), type {}, opening {opening}°",
                        detector.backend(),
                        if bright_shapes { "bright" } else { "dark" },
                        c.x,
                        c.y,
                        c.corner_type,
                    );
                }
            }
            // Most tips and spots have a corner with an angle: the test
            // reads more than a few.
            assert!(
                checked >= points.len() / 2,
                "{:?}: only {checked} corners with an angle near {} points",
                detector.backend(),
                points.len()
            );
        }
    }
}

/// Overlapping blocks make T-junctions and clutter, where the window holds
/// more than one corner's two edges: no listed angle says the other side
/// of 180° from its type (one bright quadrant under, three over), on both
/// backends; the corners there keep their types and lose only the angle.
#[test]
fn no_listed_angle_contradicts_its_type() {
    for detector in both_backends(DetectorConfig::default()) {
        let (mut with_angle, mut without) = (0, 0);
        for seed in 0..4 {
            let image = common::random_blocks(257, 193, 40 + seed);
            for c in detector.detect(&image).unwrap() {
                let Some(angle) = c.angle else {
                    without += 1;
                    continue;
                };
                with_angle += 1;
                assert!(
                    optcorner::corner::angle_fits_type(angle, c.corner_type),
                    "{:?}: type {} at ({}, {}) opens {}°",
                    detector.backend(),
                    c.corner_type.number(),
                    c.x,
                    c.y,
                    angle.opening_degrees
                );
            }
        }
        assert!(
            with_angle > 50,
            "{:?}: {with_angle} angles",
            detector.backend()
        );
        assert!(
            without > 0,
            "{:?}: no corner without an angle",
            detector.backend()
        );
    }
}
