//! f64 twin of `shaders/select.wgsl`: non-maximum suppression among the
//! survivors of the gate ([`super::gate`]) and compaction (paper §7 step 5).
//!
//! Suppression runs after the gates, among survivors only: a straight edge
//! responds more strongly than a corner on it (a half-plane fills a
//! two-quadrant mask), so suppressing over the raw cornerness would let the
//! edges beside a corner, which the angle gate removes anyway, erase it.
//!
//! The neighbourhood is a disc, not a square: a square of radius 3 reaches
//! 4.2 px along its diagonals, so it erased corners that a shrink or a
//! rotation brought within that distance of a stronger one, and which way
//! the square faced decided which (issue 9: repeatability on the photos
//! 0.863 → 0.871 with the disc alone, 0.868 with the spacing of
//! `corner::keep_strongest` too, which the junctions need).

use crate::corner::Corner;
use crate::masks::CornerType;
use crate::plane::Plane;
use crate::shared::tie::beats;

/// Survivors that no other survivor within `nms_radius` (Euclidean) beats
/// ([`crate::shared::tie::beats`]), as corners in row-major order. Equal
/// responses do not suppress each other: any rule that picks one of them
/// (the first in scan order, say) would depend on the scan's direction, and
/// so on whether the image was mirrored.
pub fn select(survivors: &Plane<f64>, types: &Plane<u32>, nms_radius: u32) -> Vec<Corner> {
    let radius = nms_radius as i64;
    let within = |dc: i64, dr: i64| dc * dc + dr * dr <= radius * radius;
    let mut corners = Vec::new();
    for (c, r) in survivors.coordinates() {
        let response = survivors.get(c, r);
        if response <= 0.0 {
            continue;
        }
        let beaten = (-radius..=radius).any(|dr| {
            (-radius..=radius).any(|dc| {
                let (x, y) = (c + dc, r + dr);
                within(dc, dr) && survivors.contains(x, y) && beats(survivors.get(x, y), response)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A 16×16 plane of survivors: a peak of 10 at (4, 4) and weaker ones
    /// at the given places.
    fn peaks(others: &[((i64, i64), f64)]) -> Vec<(f32, f32)> {
        let mut survivors = Plane::new(16, 16, vec![0.0; 256]);
        survivors.set(4, 4, 10.0);
        for &((c, r), v) in others {
            survivors.set(c, r, v);
        }
        let types = Plane::new(16, 16, vec![1; 256]);
        select(&survivors, &types, 3)
            .iter()
            .map(|c| (c.x, c.y))
            .collect()
    }

    #[test]
    fn suppression_reaches_the_radius_in_every_direction_and_no_further() {
        // 3 px along a row, and (2, 2) at 2.8 px: inside the disc.
        assert_eq!(peaks(&[((7, 4), 5.0), ((6, 6), 5.0)]), vec![(4.0, 4.0)]);
        // (3, 3) and (3, 1) lie in the square of radius 3, at 4.2 and 3.2
        // px: outside the disc, so both stay.
        assert_eq!(
            peaks(&[((7, 7), 5.0), ((7, 5), 5.0)]),
            vec![(4.0, 4.0), (7.0, 5.0), (7.0, 7.0)]
        );
        // Equal responses do not suppress each other.
        assert_eq!(peaks(&[((5, 4), 10.0)]), vec![(4.0, 4.0), (5.0, 4.0)]);
    }
}
