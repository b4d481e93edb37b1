//! What the detector returns.

use crate::masks::CornerType;

/// A detected corner. Coordinates are pixel centres: `x` is the column, `y`
/// the row (rows grow downward), both from 0 at the top-left pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    pub x: f32,
    pub y: f32,
    /// The cornerness `C = max_T R_T` at the corner, in response units.
    pub response: f32,
    pub corner_type: CornerType,
    /// The corner's opening angle and bisector, where the refinement window
    /// holds two distinct edges (`None` otherwise, or with refinement off).
    pub angle: Option<CornerAngle>,
}

/// A corner's shape, from the gradients of its two edges. Degrees,
/// counter-clockwise from +x with y up (as the masks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerAngle {
    /// The angle between the two edges, through the bright side: under 180°
    /// for a bright object's corner, over 180° for a dark object's.
    pub opening_degrees: f32,
    /// The direction from the apex into the bright side, halfway between
    /// the edges, in [0, 360).
    pub bisector_degrees: f32,
}

/// The order every backend returns: strongest first, then top to bottom,
/// left to right, so equal inputs give equal lists.
pub(crate) fn sort_corners(corners: &mut [Corner]) {
    corners.sort_by(|a, b| {
        b.response
            .total_cmp(&a.response)
            .then(a.y.total_cmp(&b.y))
            .then(a.x.total_cmp(&b.x))
    });
}
