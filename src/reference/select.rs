//! f64 twin of `shaders/select.wgsl`: non-maximum suppression among the
//! survivors of the gate ([`super::gate`]) and compaction (paper §7 step 5).
//!
//! Suppression runs after the gates, among survivors only: a straight edge
//! responds more strongly than a corner on it (a half-plane fills a
//! two-quadrant mask), so suppressing over the raw cornerness would let the
//! edges beside a corner, which the angle gate removes anyway, erase it.

use crate::corner::Corner;
use crate::masks::CornerType;
use crate::plane::Plane;
use crate::symmetry::beats;

/// Survivors that no other survivor within `nms_radius` beats
/// ([`crate::symmetry::beats`]), as corners in row-major order. Equal
/// responses do not suppress each other: any rule that picks one of them
/// (the first in scan order, say) would depend on the scan's direction, and
/// so on whether the image was mirrored.
pub fn select(survivors: &Plane<f64>, types: &Plane<u32>, nms_radius: u32) -> Vec<Corner> {
    let radius = nms_radius as i64;
    let mut corners = Vec::new();
    for (c, r) in survivors.coordinates() {
        let response = survivors.get(c, r);
        if response <= 0.0 {
            continue;
        }
        let beaten = (-radius..=radius).any(|dr| {
            (-radius..=radius).any(|dc| {
                let (x, y) = (c + dc, r + dr);
                survivors.contains(x, y) && beats(survivors.get(x, y), response)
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
