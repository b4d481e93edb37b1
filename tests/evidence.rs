//! The corner-evidence score and the gates as switches (issue 9), on the
//! reference backend; and the GPU backend's refusal of them.

use optcorner::{Backend, Detector, DetectorConfig, Error};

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
        threshold_relative: 0.0,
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
fn weight_zero_with_the_gates_on_is_the_default_detector() {
    let (img, _) = square(24.0, 30.0);
    let plain = Detector::new(DetectorConfig::default(), Backend::Reference).unwrap();
    let same = Detector::new(
        DetectorConfig {
            evidence_sigma: 1.5,
            evidence_weight: 0.0,
            ..DetectorConfig::default()
        },
        Backend::Reference,
    )
    .unwrap();
    assert_eq!(plain.detect(&img).unwrap(), same.detect(&img).unwrap());
}

#[test]
fn the_gpu_backend_refuses_the_reference_only_knobs() {
    let cases = [
        (
            "evidence_weight",
            DetectorConfig {
                evidence_weight: 0.5,
                ..Default::default()
            },
        ),
        (
            "evidence_sigma",
            DetectorConfig {
                evidence_sigma: 2.0,
                ..Default::default()
            },
        ),
        (
            "evidence_noise_multiple",
            DetectorConfig {
                evidence_noise_multiple: 2.0,
                ..Default::default()
            },
        ),
        (
            "edge_gate",
            DetectorConfig {
                edge_gate: false,
                ..Default::default()
            },
        ),
        (
            "angle_gate",
            DetectorConfig {
                angle_gate: false,
                ..Default::default()
            },
        ),
    ];
    for (knob, config) in cases {
        // Refused before any adapter is opened, so this holds without a GPU.
        match Detector::new(config, Backend::Gpu) {
            Err(Error::Config { field, reason }) => {
                assert_eq!(field, knob);
                assert!(reason.contains("reference backend"), "{reason}");
            }
            Err(e) => panic!("{knob}: {e}"),
            Ok(_) => panic!("{knob}: the GPU backend took it"),
        }
        assert!(config.check_gpu_support().is_err());
        Detector::new(config, Backend::Reference).unwrap();
    }
    assert!(DetectorConfig::default().check_gpu_support().is_ok());
    assert!(DetectorConfig::paper().check_gpu_support().is_ok());
}
