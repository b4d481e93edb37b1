//! f64 twin of `shaders/gate.wgsl`: edge gating, gradient-angle gating
//! (paper §7 step 4) of the candidates ([`super::candidates`]).

use crate::plane::Plane;
use crate::reference::candidates::candidates;
use crate::roi::Roi;
use crate::shared::canny_codes::STRONG_EDGE;
use crate::shared::tie::beats;

pub use crate::config::GateParams;

/// Whether two gradients are within the tolerance of each other as
/// orientations (modulo 180°: the two sides of a thin line count as one).
pub fn similar_orientation(a: [f64; 2], b: [f64; 2], angle_cos2: f64) -> bool {
    let dot = a[0] * b[0] + a[1] * b[1];
    let (na, nb) = (a[0] * a[0] + a[1] * a[1], b[0] * b[0] + b[1] * b[1]);
    dot * dot >= angle_cos2 * na * nb
}

/// The cornerness (or score) where a pixel passes the threshold, the border
/// margin, the edge gate and the angle gate (each where switched on); 0
/// elsewhere (every survivor has a positive response).
pub fn gate(
    cornerness: &Plane<f64>,
    max_response: f64,
    gradient: &Plane<[f64; 2]>,
    edges: &Plane<u32>,
    params: &GateParams,
) -> Plane<f64> {
    gate_within(cornerness, max_response, gradient, edges, params, None)
}

/// [`gate`] within a region of interest of the plane's size: a masked
/// pixel never survives, so [`select`](super::select::select) neither
/// lists it nor lets it suppress an allowed neighbour.
pub fn gate_within(
    cornerness: &Plane<f64>,
    max_response: f64,
    gradient: &Plane<[f64; 2]>,
    edges: &Plane<u32>,
    params: &GateParams,
    roi: Option<&Roi>,
) -> Plane<f64> {
    let mut survivors = cornerness.map(|_| 0.0);
    for (c, r) in candidates(cornerness, max_response, params, roi) {
        if (!params.edge_gate || near_edge(edges, c, r, params.edge_radius as i64))
            && (!params.angle_gate || spans_two_orientations(gradient, edges, c, r, params))
        {
            survivors.set(c, r, cornerness.get(c, r));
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
///   turn away from a strongest one by more than the tolerance (every edge
///   pixel of the window's largest magnitude is tried: ties do not depend on
///   the scan's direction). This drops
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
    let strongest = window
        .iter()
        .map(|(_, g)| g[0] * g[0] + g[1] * g[1])
        .fold(0.0, f64::max);
    // Every edge pixel that ties with the strongest is tried, so a tie does
    // not depend on the scan's direction.
    let spans = window
        .iter()
        .filter(|(_, s)| !beats(strongest, s[0] * s[0] + s[1] * s[1]))
        .any(|&(_, s)| {
            let turned = window
                .iter()
                .filter(|&&(_, g)| !similar_orientation(s, g, params.angle_cos2))
                .count();
            turned >= 2
        });
    along_own < 2 && spans
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3×3 window whose two strongest edge pixels tie: A (at 0°) and B
    /// (at 90°), with two more edge pixels near 0°. Against A only B turns
    /// away (one pixel, not enough); against B three do. Turned by 180°,
    /// B comes first in the scan instead of A; the gate must decide the
    /// same both ways.
    #[test]
    fn a_tie_for_the_strongest_edge_does_not_depend_on_the_scan() {
        let params = GateParams {
            threshold_relative: 0.5,
            threshold_absolute: 0.0,
            edge_radius: 1,
            angle_cos2: 10f64.to_radians().cos().powi(2),
            nms_radius: 1,
            border_margin: 0,
            edge_gate: true,
            angle_gate: true,
        };
        let none = [0.0, 0.0];
        let own = [1.0, 1.0];
        let (a, b) = ([2.0, 0.0], [0.0, 2.0]);
        let (c, d) = ([1.0, 0.05], [1.0, -0.05]);
        let upright = [a, c, none, d, own, none, none, none, b];
        let turned: Vec<[f64; 2]> = upright.iter().rev().map(|g| [-g[0], -g[1]]).collect();
        for (what, gradients) in [("upright", upright.to_vec()), ("turned by 180°", turned)] {
            let edges: Vec<u32> = gradients
                .iter()
                .map(|g| {
                    if *g == none || *g == own || *g == [-1.0, -1.0] {
                        0
                    } else {
                        STRONG_EDGE
                    }
                })
                .collect();
            let mut cornerness = Plane::new(3, 3, vec![0.0; 9]);
            cornerness.set(1, 1, 1.0);
            let survivors = gate(
                &cornerness,
                1.0,
                &Plane::new(3, 3, gradients),
                &Plane::new(3, 3, edges),
                &params,
            );
            assert_eq!(survivors.get(1, 1), 1.0, "{what}: the candidate survives");
        }
    }
}
