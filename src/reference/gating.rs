//! f64 twin of `shaders/gate.wgsl`: threshold, non-maximum suppression, edge
//! and gradient-angle gating (paper §7 steps 2–5).

use crate::corner::Corner;
use crate::masks::CornerType;
use crate::plane::Plane;
use crate::reference::canny::STRONG_EDGE;

/// The gate's parameters, as the shader receives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GateParams {
    pub threshold_relative: f64,
    pub threshold_absolute: f64,
    pub edge_radius: u32,
    /// `cos²` of the angle tolerance.
    pub angle_cos2: f64,
    pub nms_radius: u32,
}

impl GateParams {
    pub fn new(config: &crate::DetectorConfig) -> GateParams {
        let cos = config.angle_tolerance_degrees.to_radians().cos();
        GateParams {
            threshold_relative: config.threshold_relative,
            threshold_absolute: config.threshold_absolute,
            edge_radius: config.edge_radius,
            angle_cos2: cos * cos,
            nms_radius: config.nms_radius,
        }
    }
}

/// Whether two gradients point within the tolerance of each other.
pub fn similar_direction(a: [f64; 2], b: [f64; 2], angle_cos2: f64) -> bool {
    let dot = a[0] * b[0] + a[1] * b[1];
    let (na, nb) = (a[0] * a[0] + a[1] * a[1], b[0] * b[0] + b[1] * b[1]);
    dot > 0.0 && dot * dot >= angle_cos2 * na * nb
}

/// The corners that pass every gate, unsorted.
pub fn gate(
    cornerness: &Plane<f64>,
    types: &Plane<u32>,
    max_response: f64,
    gradient: &Plane<[f64; 2]>,
    edges: &Plane<u32>,
    params: &GateParams,
) -> Vec<Corner> {
    let threshold = f64::max(params.threshold_relative * max_response, params.threshold_absolute);
    let window = |c: i64, r: i64, radius: u32| {
        let radius = radius as i64;
        (-radius..=radius)
            .flat_map(move |dr| (-radius..=radius).map(move |dc| (c + dc, r + dr)))
            .filter(|&(x, y)| cornerness.contains(x, y))
    };
    let mut corners = Vec::new();
    for (c, r) in cornerness.coordinates() {
        let response = cornerness.get(c, r);
        if !(max_response > 0.0 && response > 0.0 && response >= threshold) {
            continue;
        }
        let index = |x: i64, y: i64| y * cornerness.width as i64 + x;
        let beaten = window(c, r, params.nms_radius).any(|(x, y)| {
            let other = cornerness.get(x, y);
            other > response || (other == response && index(x, y) < index(c, r))
        });
        if beaten {
            continue;
        }
        if !window(c, r, params.edge_radius).any(|(x, y)| edges.get(x, y) == STRONG_EDGE) {
            continue;
        }
        let own = gradient.get(c, r);
        let straight = window(c, r, 1)
            .filter(|&(x, y)| (x, y) != (c, r) && edges.get(x, y) == STRONG_EDGE)
            .filter(|&(x, y)| similar_direction(own, gradient.get(x, y), params.angle_cos2))
            .count();
        if straight >= 2 {
            continue;
        }
        corners.push(Corner {
            x: c as f32,
            y: r as f32,
            response: response as f32,
            corner_type: CornerType::from_number(types.get(c, r)).expect("type 1..=12"),
        });
    }
    corners
}
