//! A mirrored image gives mirrored corners: under each of the eight
//! symmetries of the grid the default detector's corners move with the
//! image (within 1e-3 px), their types follow `CornerType::transformed`,
//! bisectors follow `Symmetry::map_degrees` and opening angles stay, on
//! both backends.

mod common;

use common::{both_backends as detectors, bundled_sample};

use common::scenes::{render, to_u8};
use optcorner::plane::Plane;
use optcorner::reference::{self, ReferenceDetector};
use optcorner::{AsGrayInput, Backend, Corner, Detector, DetectorConfig, Symmetry};

const POSITION_TOLERANCE: f32 = 1e-3;
const DEGREES_TOLERANCE: f32 = 1e-2;

/// Polygons at angles off the axes, both polarities, with noise: 151×103.
fn synthetic_scene() -> image::GrayImage {
    let (width, height) = (151, 103);
    let triangle = [(20.0, 80.0), (60.0, 14.0), (75.0, 70.0)];
    let quadrilateral = [(95.0, 20.0), (140.0, 30.0), (128.0, 88.0), (88.0, 60.0)];
    let inside_polygon = common::scenes::inside_polygon;
    let bright = render(width, height, 110.0, 210.0, |x, y| {
        inside_polygon(&triangle, x, y)
    });
    let dark = render(width, height, 0.0, -95.0, |x, y| {
        inside_polygon(&quadrilateral, x, y)
    });
    let values: Vec<f64> = bright.iter().zip(&dark).map(|(a, b)| a + b).collect();
    to_u8(&values, width, height, 4.0, 7)
}

fn distance(a: &Corner, x: f32, y: f32) -> f32 {
    ((a.x - x).powi(2) + (a.y - y).powi(2)).sqrt()
}

fn nearest<'a>(corners: impl Iterator<Item = &'a Corner>, x: f32, y: f32) -> Option<&'a Corner> {
    corners.min_by(|a, b| distance(a, x, y).total_cmp(&distance(b, x, y)))
}

fn angle_difference(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// Whether detecting on each transformed image gives the transformed
/// corners; the first difference, or the number of corners compared.
fn commutes(detector: &Detector, image: &image::GrayImage, what: &str) -> Result<usize, String> {
    let original = detector.detect(image).unwrap();
    assert!(!original.is_empty(), "{what}: no corners to compare");
    let (width, height) = image.dimensions();
    for symmetry in Symmetry::ALL {
        let context = format!("{what}, {symmetry:?}, {:?}", detector.backend());
        let transformed = detector.detect(&symmetry.apply(image)).unwrap();
        if transformed.len() != original.len() {
            return Err(format!(
                "{context}: {} corners, then {}",
                original.len(),
                transformed.len()
            ));
        }
        for corner in &original {
            let (x, y) = symmetry.map_point(corner.x as f64, corner.y as f64, width, height);
            let (x, y) = (x as f32, y as f32);
            let at = format!("{context}: the corner at ({}, {})", corner.x, corner.y);
            // Coincident corners of different types (an X-junction) are
            // told apart by type.
            let mapped_type = corner.corner_type.transformed(symmetry);
            let found = nearest(
                transformed.iter().filter(|c| c.corner_type == mapped_type),
                x,
                y,
            )
            .filter(|c| distance(c, x, y) <= POSITION_TOLERANCE);
            let Some(found) = found else {
                let any = nearest(transformed.iter(), x, y).unwrap();
                return Err(format!(
                    "{at}, type {}, should be at ({x}, {y}) with type {mapped_type}; \
                     the nearest is at ({}, {}), type {}",
                    corner.corner_type, any.x, any.y, any.corner_type
                ));
            };
            let relative = (found.response - corner.response).abs() / corner.response;
            if relative >= 1e-4 {
                return Err(format!(
                    "{at}: response {} became {}",
                    corner.response, found.response
                ));
            }
            match (corner.angle, found.angle) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    if (a.opening_degrees - b.opening_degrees).abs() > DEGREES_TOLERANCE {
                        return Err(format!(
                            "{at}: opening {} became {}",
                            a.opening_degrees, b.opening_degrees
                        ));
                    }
                    let expected = symmetry.map_degrees(a.bisector_degrees as f64) as f32;
                    if angle_difference(b.bisector_degrees, expected) > DEGREES_TOLERANCE {
                        return Err(format!(
                            "{at}: bisector {} should map to {expected}, got {}",
                            a.bisector_degrees, b.bisector_degrees
                        ));
                    }
                }
                (a, b) => return Err(format!("{at}: angle {a:?} became {b:?}")),
            }
        }
    }
    Ok(original.len())
}

fn assert_commutes(detector: &Detector, image: &image::GrayImage, what: &str) -> usize {
    commutes(detector, image, what).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_bundled_sample_commutes_with_every_symmetry() {
    for detector in detectors(DetectorConfig::default()) {
        assert_commutes(&detector, &bundled_sample(), "blocks.png");
    }
}

#[test]
fn a_synthetic_scene_commutes_with_every_symmetry() {
    for detector in detectors(DetectorConfig::default()) {
        let found = assert_commutes(&detector, &synthetic_scene(), "polygons");
        assert!(found >= 6, "the scene's corners are found: {found}");
    }
}

#[test]
fn random_texture_of_odd_size_commutes_with_every_symmetry() {
    for detector in detectors(DetectorConfig::default()) {
        assert_commutes(
            &detector,
            &common::random_blocks(97, 61, 11),
            "random blocks",
        );
    }
}

#[test]
fn tiles_commute_with_every_symmetry() {
    let config = DetectorConfig {
        tile_size: Some(37),
        ..DetectorConfig::default()
    };
    if common::gpu_detector(config).is_some() {
        let detector = Detector::new(config, Backend::Gpu).unwrap();
        assert_commutes(
            &detector,
            &common::random_blocks(131, 89, 5),
            "tiled random blocks",
        );
    }
}

/// The paper's one-quadrant masks are not closed under reflection (Fig. 5
/// takes the counter-clockwise half-axis): what the default's symmetric
/// reference fixes, and what the check above must be able to see.
#[test]
fn the_paper_reference_does_not_commute() {
    let config = DetectorConfig {
        cone_reference: optcorner::ConeReference::Paper,
        ..DetectorConfig::default()
    };
    let detector = Detector::new(config, Backend::Reference).unwrap();
    let image = common::random_blocks(97, 61, 11);
    let outcome = commutes(&detector, &image, "random blocks, paper reference");
    assert!(outcome.is_err(), "{outcome:?}");
}

/// Noise-free shapes whose image is its own mirror under all eight
/// symmetries: a square, a plus sign and a diamond, centred in a 71×71
/// image. Every pixel's value ties with its mirrors', up to rounding, so a
/// decision that breaks ties by scan order shows here.
fn mirror_symmetric_scene() -> image::GrayImage {
    let values = render(71, 71, 70.0, 200.0, |x, y| {
        let (dx, dy) = ((x - 35.0).abs(), (y - 35.0).abs());
        // Edges between pixels: the two pixels astride each tie.
        let square = (12.5..=18.5).contains(&dx.max(dy));
        let plus = dx.min(dy) <= 3.5 && dx.max(dy) <= 8.5;
        let diamond = (27.0..=31.0).contains(&(dx + dy)) && dx.min(dy) >= 4.0;
        square || plus || diamond
    });
    to_u8(&values, 71, 71, 0.0, 1)
}

fn transformed_plane<T: Copy>(plane: &Plane<T>, symmetry: Symmetry) -> Plane<T> {
    let (width, height) = (plane.width as u32, plane.height as u32);
    let (new_width, new_height) = symmetry.transformed_size(width, height);
    let back = symmetry.inverse();
    let data = (0..new_height)
        .flat_map(|y| (0..new_width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (sx, sy) = back.map_point(x as f64, y as f64, new_width, new_height);
            plane.get(sx as i64, sy as i64)
        })
        .collect();
    Plane::new(new_width as usize, new_height as usize, data)
}

#[test]
fn ties_do_not_depend_on_the_scan_direction() {
    let image = mirror_symmetric_scene();
    for detector in detectors(DetectorConfig::default()) {
        let found = assert_commutes(&detector, &image, "mirror-symmetric shapes");
        assert!(found >= 12, "the shapes' corners are found: {found}");
    }
}

#[test]
fn edge_maps_commute_with_every_symmetry() {
    // The GPU computes the edges only for a gate that reads them.
    let config = DetectorConfig {
        edge_gate: true,
        ..DetectorConfig::default()
    };
    let reference = ReferenceDetector::new(config).unwrap();
    let gpu = common::gpu_detector(config);
    for (image, what) in [
        (mirror_symmetric_scene(), "mirror-symmetric shapes"),
        (common::random_blocks(97, 61, 11), "random blocks"),
    ] {
        let edges = |image: &image::GrayImage| {
            let plane = reference::decode::decode(&image.as_gray_input());
            let mut out = vec![reference.edges(&plane).1];
            if let Some(gpu) = &gpu {
                out.push(gpu.run_stages(&image.as_gray_input()).unwrap().edges);
            }
            out
        };
        let original = edges(&image);
        for symmetry in Symmetry::ALL {
            let transformed = edges(&symmetry.apply(&image));
            for (backend, (a, b)) in original.iter().zip(&transformed).enumerate() {
                assert!(
                    transformed_plane(a, symmetry).data == b.data,
                    "{what}, {symmetry:?}, backend {backend}: the edge map moved"
                );
            }
        }
    }
}

/// At an X-junction of a noise-free checkerboard four pixels tie for the
/// score, two of each of a diagonal's types, and all four refine to the
/// junction, or close to it: the list holds it once per type, at every
/// refinement radius, and that under every symmetry.
#[test]
fn an_x_junction_is_one_corner_of_each_diagonal_type() {
    // The junctions lie between pixels, and the round refinement window
    // about a pixel beside one is not symmetric about it, so the two types'
    // corners refine to either side of it: measured 0.106 px off at
    // refine_radius 3, 0.012 / 0.010 / 0.009 at 4 / 5 / 6 (before the lines
    // were weighted by their distance, which starts from that pixel: 0.115
    // and 0.003–0.004; the square window gave them within 1e-3).
    let tolerance = |refine_radius: u32| if refine_radius >= 4 { 0.02 } else { 0.2 };
    let (width, height, cell_x, cell_y) = (150u32, 97u32, 23u32, 19u32);
    let board = image::GrayImage::from_fn(width, height, |x, y| {
        image::Luma([if (x / cell_x + y / cell_y) % 2 == 0 {
            40
        } else {
            210
        }])
    });
    let margin = DetectorConfig::default().border_margin as f32;
    let junctions: Vec<(f32, f32)> = (1..=width / cell_x)
        .flat_map(|i| (1..=height / cell_y).map(move |j| (i, j)))
        .map(|(i, j)| ((i * cell_x) as f32 - 0.5, (j * cell_y) as f32 - 0.5))
        .filter(|&(x, y)| x < width as f32 - margin && y < height as f32 - margin)
        .collect();
    for (refine_radius, detector) in (3..=6).flat_map(|refine_radius| {
        let config = DetectorConfig {
            refine_radius,
            ..DetectorConfig::default()
        };
        detectors(config)
            .into_iter()
            .map(move |d| (refine_radius, d))
    }) {
        let what = format!("{:?}, refine_radius {refine_radius}", detector.backend());
        let junction_tolerance = tolerance(refine_radius);
        let corners = detector.detect(&board).unwrap();
        // The board's last, partial row of cells (2 px tall) meets the
        // others in junctions cut by the border, which count as well.
        let (inner, cut): (Vec<&Corner>, Vec<&Corner>) = corners.iter().partition(|c| {
            junctions
                .iter()
                .any(|&(x, y)| distance(c, x, y) <= junction_tolerance)
        });
        let last_row = (height / cell_y * cell_y) as f32 - 0.5;
        assert_eq!(inner.len(), 2 * junctions.len(), "{what}");
        assert!(
            cut.iter().all(|c| (c.y - last_row).abs() <= 1.0),
            "{what}: {cut:?}"
        );
        for &(x, y) in &junctions {
            let mut types: Vec<u32> = corners
                .iter()
                .filter(|c| distance(c, x, y) <= junction_tolerance)
                .map(|c| c.corner_type.number())
                .collect();
            types.sort();
            // One diagonal's pair: its two bright quadrants alone (1 and 3:
            // quadrants I and III; 2 and 4), or each with one dark quadrant
            // (9 and 11 hold I and III; 10 and 12 hold II and IV), as the
            // pixel the score peaks at prefers.
            assert!(
                types.len() == 2
                    && [[1, 3], [2, 4], [9, 11], [10, 12]].contains(&[types[0], types[1]]),
                "{what}: types {types:?} at ({x}, {y})"
            );
        }
        assert_commutes(&detector, &board, "checkerboard");
    }
}
