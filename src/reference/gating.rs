//! f64 twins of `shaders/gate.wgsl` (threshold, edge gating, gradient-angle
//! gating: paper §7 steps 2–4) and `shaders/select.wgsl` (non-maximum
//! suppression among the survivors and compaction: step 5).
//!
//! Suppression runs after the gates, among survivors only: a straight edge
//! responds more strongly than a corner on it (a half-plane fills a
//! two-quadrant mask), so suppressing over the raw cornerness would let the
//! edges beside a corner, which the angle gate removes anyway, erase it.

use crate::corner::Corner;
use crate::masks::CornerType;
use crate::plane::Plane;
use crate::reference::canny::STRONG_EDGE;

/// The gates' parameters, as the shaders receive them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GateParams {
    pub threshold_relative: f64,
    pub threshold_absolute: f64,
    pub edge_radius: u32,
    /// `cos²` of the angle tolerance.
    pub angle_cos2: f64,
    pub nms_radius: u32,
    pub border_margin: u32,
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
            border_margin: config.border_margin,
        }
    }
}

/// Whether two gradients are within the tolerance of each other as
/// orientations (modulo 180°: the two sides of a thin line count as one).
pub fn similar_orientation(a: [f64; 2], b: [f64; 2], angle_cos2: f64) -> bool {
    let dot = a[0] * b[0] + a[1] * b[1];
    let (na, nb) = (a[0] * a[0] + a[1] * a[1], b[0] * b[0] + b[1] * b[1]);
    dot * dot >= angle_cos2 * na * nb
}

/// The cornerness where a pixel passes the threshold, the border margin, the
/// edge gate and the angle gate; 0 elsewhere (every survivor has a positive
/// response).
pub fn gate(
    cornerness: &Plane<f64>,
    max_response: f64,
    gradient: &Plane<[f64; 2]>,
    edges: &Plane<u32>,
    params: &GateParams,
) -> Plane<f64> {
    let threshold = f64::max(
        params.threshold_relative * max_response,
        params.threshold_absolute,
    );
    let mut survivors = cornerness.map(|_| 0.0);
    let (width, height) = (cornerness.width as i64, cornerness.height as i64);
    let margin = params.border_margin as i64;
    for (c, r) in cornerness.coordinates() {
        let response = cornerness.get(c, r);
        if !(max_response > 0.0 && response > 0.0 && response >= threshold) {
            continue;
        }
        if c < margin || r < margin || c >= width - margin || r >= height - margin {
            continue;
        }
        if !near_edge(edges, c, r, params.edge_radius as i64) {
            continue;
        }
        if spans_two_orientations(gradient, edges, c, r, params) {
            survivors.set(c, r, response);
        }
    }
    survivors
}

fn near_edge(edges: &Plane<u32>, c: i64, r: i64, radius: i64) -> bool {
    (-radius..=radius).any(|dr| {
        (-radius..=radius).any(|dc| {
            let (x, y) = (c + dc, r + dr);
            edges.contains(x, y) && edges.get(x, y) == STRONG_EDGE
        })
    })
}

/// The angle gate (paper §7 step 4) over the edge gate's window (at least
/// 3×3; beyond the border pixels replicate). Two tests, both needed:
///
/// - the paper's: fewer than two edge pixels (other than the candidate) share
///   the candidate's own gradient orientation. This drops pixels on or beside
///   a straight stretch of edge next to a corner;
/// - the window's edge pixels span two orientations: at least two of them
///   turn away from the strongest one by more than the tolerance. This drops
///   candidates beside a noisy straight edge, whose own gradient is weak and
///   noisy and so passes the first test by chance.
fn spans_two_orientations(
    gradient: &Plane<[f64; 2]>,
    edges: &Plane<u32>,
    c: i64,
    r: i64,
    params: &GateParams,
) -> bool {
    let radius = (params.edge_radius as i64).max(1);
    let window: Vec<((i64, i64), [f64; 2])> = (-radius..=radius)
        .flat_map(|dr| (-radius..=radius).map(move |dc| (dc, dr)))
        .filter(|&(dc, dr)| edges.get_clamped(c + dc, r + dr) == STRONG_EDGE)
        .map(|(dc, dr)| ((dc, dr), gradient.get_clamped(c + dc, r + dr)))
        .collect();
    let own = gradient.get(c, r);
    let along_own = window
        .iter()
        .filter(|&&(d, g)| d != (0, 0) && similar_orientation(own, g, params.angle_cos2))
        .count();
    let mut strongest = [0.0, 0.0];
    for (_, g) in &window {
        if g[0] * g[0] + g[1] * g[1] > strongest[0] * strongest[0] + strongest[1] * strongest[1] {
            strongest = *g;
        }
    }
    let turned = window
        .iter()
        .filter(|&&(_, g)| !similar_orientation(strongest, g, params.angle_cos2))
        .count();
    along_own < 2 && turned >= 2
}

/// Survivors that are the strongest within `nms_radius` (ties go to the
/// earlier pixel in row-major order), as corners in row-major order.
pub fn select(survivors: &Plane<f64>, types: &Plane<u32>, nms_radius: u32) -> Vec<Corner> {
    let radius = nms_radius as i64;
    let index = |x: i64, y: i64| y * survivors.width as i64 + x;
    let mut corners = Vec::new();
    for (c, r) in survivors.coordinates() {
        let response = survivors.get(c, r);
        if response <= 0.0 {
            continue;
        }
        let beaten = (-radius..=radius).any(|dr| {
            (-radius..=radius).any(|dc| {
                let (x, y) = (c + dc, r + dr);
                survivors.contains(x, y) && {
                    let other = survivors.get(x, y);
                    other > response || (other == response && index(x, y) < index(c, r))
                }
            })
        });
        if !beaten {
            corners.push(Corner {
                x: c as f32,
                y: r as f32,
                response: response as f32,
                corner_type: CornerType::from_number(types.get(c, r)).expect("type 1..=12"),
                angle: None,
            });
        }
    }
    corners
}
