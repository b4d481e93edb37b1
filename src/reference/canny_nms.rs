//! f64 twin of `shaders/canny_nms.wgsl`: Canny, step 3 (paper §7),
//! non-maximum suppression across the edge and the double threshold, into
//! edge classes.

use crate::plane::Plane;
use crate::shared::tie::beats;

pub use crate::shared::canny_codes::{NOT_EDGE, STRONG_EDGE, WEAK_EDGE};

/// `tan(22.5°)`: the gradient direction is quantised to 4 sectors.
pub const TAN_22_5: f64 = 0.414_213_562_373_095_1;

/// The two neighbours across the edge, the one with the lower column (or row)
/// first: the direction of the gradient quantised to 0°, 45°, 90° or 135°.
pub fn across_edge(gx: f64, gy: f64) -> [(i64, i64); 2] {
    let (ax, ay) = (gx.abs(), gy.abs());
    if ay <= TAN_22_5 * ax {
        [(-1, 0), (1, 0)]
    } else if ax <= TAN_22_5 * ay {
        [(0, -1), (0, 1)]
    } else if gx * gy > 0.0 {
        [(-1, -1), (1, 1)]
    } else {
        [(-1, 1), (1, -1)]
    }
}

/// Twin of `shaders/canny_nms.wgsl`: a pixel is a (weak or strong) edge when
/// neither neighbour across the edge beats its squared gradient and it beats
/// one of them ([`crate::shared::tie::beats`]: two equal pixels astride an edge
/// both count, since a rule that kept one would depend on the scan's
/// direction) and it reaches the threshold.
/// Neighbours outside the image count as 0.
pub fn non_maximum_suppression(gradient: &Plane<[f64; 2]>, low: f64, high: f64) -> Plane<u32> {
    let magnitude2 = |c: i64, r: i64| {
        if gradient.contains(c, r) {
            let [gx, gy] = gradient.get(c, r);
            gx * gx + gy * gy
        } else {
            0.0
        }
    };
    let mut out = Plane::filled(0, 0, gradient.width, gradient.height, NOT_EDGE);
    for (c, r) in gradient.coordinates() {
        let [gx, gy] = gradient.get(c, r);
        let m = gx * gx + gy * gy;
        let [before, after] = across_edge(gx, gy);
        let (before, after) = (
            magnitude2(c + before.0, r + before.1),
            magnitude2(c + after.0, r + after.1),
        );
        let is_max = !beats(before, m) && !beats(after, m) && (beats(m, before) || beats(m, after));
        let class = if !is_max {
            NOT_EDGE
        } else if m >= high * high {
            STRONG_EDGE
        } else if m >= low * low {
            WEAK_EDGE
        } else {
            NOT_EDGE
        };
        out.set(c, r, class);
    }
    out
}
