//! The corner-evidence score and the gates as switches (issue 9): what the
//! score ranks first, and both backends agreeing on it.

mod common;

use optcorner::{Backend, Detector, DetectorConfig};

/// A bright square (contrast 100 on 78) of half-side `half` about (64, 64)
/// in a 128×128 image, turned by `degrees`, area-sampled 8×8; and its
/// vertices.
fn square(half: f64, degrees: f64) -> (image::GrayImage, Vec<(f64, f64)>) {
    let (s, c) = degrees.to_radians().sin_cos();
    let vertices: Vec<(f64, f64)> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(x, y)| (64.0 + half * (c * x - s * y), 64.0 + half * (s * x + c * y)))
        .collect();
    let inside = |px: f64, py: f64| {
        let (dx, dy) = (px - 64.0, py - 64.0);
        let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
        u.abs() <= half && v.abs() <= half
    };
    let img = image::GrayImage::from_fn(128, 128, |col, row| {
        let mut n = 0;
        for sy in 0..8 {
            for sx in 0..8 {
                let px = col as f64 - 0.5 + (sx as f64 + 0.5) / 8.0;
                let py = row as f64 - 0.5 + (sy as f64 + 0.5) / 8.0;
                n += inside(px, py) as u32;
            }
        }
        image::Luma([(78.0 + 100.0 * n as f64 / 64.0).round() as u8])
    });
    (img, vertices)
}

fn evidence_config() -> DetectorConfig {
    DetectorConfig {
        evidence_weight: 0.9,
        edge_gate: false,
        angle_gate: false,
        refine_radius: 3,
        threshold_relative: Some(0.0),
        ..DetectorConfig::default()
    }
}

#[test]
fn the_strongest_four_are_the_vertices_at_every_orientation() {
    let detector = Detector::new(evidence_config(), Backend::Reference).unwrap();
    let mut vertex_scores = Vec::new();
    for degrees in [0.0, 10.0, 22.5, 30.0, 45.0] {
        let (img, vertices) = square(24.0, degrees);
        let corners = detector.detect(&img).unwrap();
        assert!(corners.len() >= 4, "{degrees}°: {} corners", corners.len());
        for c in &corners[..4] {
            let nearest = vertices
                .iter()
                .map(|&(x, y)| (c.x as f64 - x).hypot(c.y as f64 - y))
                .fold(f64::MAX, f64::min);
            assert!(
                nearest <= 1.0,
                "{degrees}°: corner {c:?} is {nearest:.2} px from a vertex"
            );
        }
        // Nothing else on the square's edges comes near a vertex's score.
        let weakest_vertex = corners[..4]
            .iter()
            .map(|c| c.response)
            .fold(f32::MAX, f32::min);
        if let Some(fifth) = corners.get(4) {
            assert!(
                fifth.response < 0.5 * weakest_vertex,
                "{degrees}°: fifth {} against {weakest_vertex}",
                fifth.response
            );
        }
        vertex_scores.push(weakest_vertex);
    }
    // The ranking hardly depends on the orientation: a vertex scores within
    // 25 % of an upright one at every angle.
    let upright = vertex_scores[0];
    for s in &vertex_scores {
        assert!((s / upright - 1.0).abs() < 0.25, "{vertex_scores:?}");
    }
}

#[test]
fn weight_zero_with_the_gates_on_is_the_cornerness_detector() {
    // The detector before issue 9: the cornerness, gated.
    let gated = DetectorConfig {
        evidence_weight: 0.0,
        evidence_noise_multiple: 0.0,
        edge_gate: true,
        angle_gate: true,
        ..DetectorConfig::default()
    };
    let (img, _) = square(24.0, 30.0);
    let plain = Detector::new(gated, Backend::Reference).unwrap();
    // The window's σ and the floor do nothing without the evidence.
    let same = Detector::new(
        DetectorConfig {
            evidence_sigma: 2.5,
            evidence_noise_multiple: 3.0,
            ..gated
        },
        Backend::Reference,
    )
    .unwrap();
    let corners = plain.detect(&img).unwrap();
    assert_eq!(corners.len(), 4, "{corners:?}");
    assert_eq!(corners, same.detect(&img).unwrap());
}

/// The evidence knobs and the gate switches on both backends: the same
/// corners on a photograph-like scene (the bundled sample) and on turned
/// squares, for each knob away from its default, with absolute Canny
/// thresholds too (the floor then still follows the noise level).
#[test]
fn both_backends_give_the_same_corners_with_the_evidence_knobs() {
    use optcorner::EdgeThresholds;
    let absolute = DetectorConfig {
        canny: optcorner::CannyConfig {
            thresholds: EdgeThresholds::Absolute {
                low: 4.0,
                high: 10.0,
            },
            ..DetectorConfig::default().canny
        },
        evidence_noise_multiple: 2.0,
        threshold_relative: Some(0.1),
        ..evidence_config()
    };
    // Above the weakest scores, where f32 rounding can reorder near-ties
    // or flip a suppression between them.
    let evidence = DetectorConfig {
        threshold_relative: Some(0.1),
        ..evidence_config()
    };
    let configs = [
        evidence,
        DetectorConfig {
            evidence_weight: 1.0,
            evidence_sigma: 2.2,
            evidence_min_ratio: 0.1,
            evidence_noise_multiple: 2.0,
            threshold_relative: Some(0.2),
            ..evidence
        },
        DetectorConfig {
            edge_gate: false,
            ..DetectorConfig::default()
        },
        DetectorConfig {
            angle_gate: false,
            ..DetectorConfig::default()
        },
        absolute,
    ];
    let sample = common::bundled_sample();
    let (turned, _) = square(24.0, 30.0);
    let mut compared = 0;
    for config in configs {
        let backends = common::both_backends(config);
        let [reference, gpu] = &backends[..] else {
            return;
        };
        for img in [&sample, &turned] {
            // In position order: near-equal scores may rank either way.
            let by_position = |mut v: Vec<optcorner::Corner>| {
                v.sort_by(|p, q| p.y.total_cmp(&q.y).then(p.x.total_cmp(&q.x)));
                v
            };
            let r = by_position(reference.detect(img).unwrap());
            let g = by_position(gpu.detect(img).unwrap());
            assert!(!r.is_empty(), "{config:?}: no corners");
            assert_eq!(r.len(), g.len(), "{config:?}");
            // √λ₂ cancels in f32 where a window holds one direction: judge
            // the scores by the strongest one.
            let strongest = r.iter().map(|c| c.response).fold(0.0, f32::max);
            for (a, b) in r.iter().zip(&g) {
                assert_eq!(a.corner_type, b.corner_type, "{config:?}");
                assert!(
                    (a.x - b.x).abs() <= 1e-3 && (a.y - b.y).abs() <= 1e-3,
                    "{config:?}: reference {a:?}, GPU {b:?}"
                );
                assert!(
                    (a.response - b.response).abs() <= 1e-4 * strongest,
                    "{config:?}: reference {a:?}, GPU {b:?}"
                );
            }
            compared += r.len();
        }
    }
    assert!(compared > 50, "only {compared} corners compared");
}
