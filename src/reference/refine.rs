//! f64 twin of `shaders/refine.wgsl`: sub-pixel corner positions.
//!
//! The integer maximum of the cornerness is biased: the two-quadrant masks
//! that fit an acute corner peak inside it. Each pixel's gradient `g` says
//! that the edge through it lies on the line `g · (x − q) = 0`; the corner is
//! where the edges meet, the least-squares point of all those lines in a
//! window around the detection: `(Σ g gᵀ) x = Σ g gᵀ q`. Where the window
//! holds only one edge direction (the system is ill-conditioned), or the
//! point lands farther than twice the window's radius (the edges' lines may
//! meet beyond the window: a narrow corner peaks far inside), the detection
//! stays.

use crate::corner::Corner;
use crate::plane::Plane;

/// `det(A) ≥ this · trace(A)²`: the window must hold two edge directions.
/// Two directions 30° apart (a 150° corner) give 0.0625.
pub const MIN_CONDITION: f64 = 0.01;

/// The refined position of a corner detected at pixel (column, row).
pub fn refine_point(gradient: &Plane<[f64; 2]>, column: i64, row: i64, radius: u32) -> (f64, f64) {
    let r = radius as i64;
    let (mut a00, mut a01, mut a11, mut b0, mut b1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for dy in -r..=r {
        for dx in -r..=r {
            let (x, y) = (column + dx, row + dy);
            if !gradient.contains(x, y) {
                continue;
            }
            let [gx, gy] = gradient.get(x, y);
            let (xx, xy, yy) = (gx * gx, gx * gy, gy * gy);
            // Offsets from the detection keep the sums small and exact.
            let (qx, qy) = (dx as f64, dy as f64);
            a00 += xx;
            a01 += xy;
            a11 += yy;
            b0 += xx * qx + xy * qy;
            b1 += xy * qx + yy * qy;
        }
    }
    let det = a00 * a11 - a01 * a01;
    let trace = a00 + a11;
    // NaN sums (none expected: pixels are finite) also keep the detection.
    let well_conditioned = det > MIN_CONDITION * trace * trace;
    if !well_conditioned {
        return (column as f64, row as f64);
    }
    let (ox, oy) = ((a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det);
    let reach = 2.0 * radius as f64;
    if ox * ox + oy * oy > reach * reach {
        return (column as f64, row as f64);
    }
    (column as f64 + ox, row as f64 + oy)
}

/// Refines every corner in place, and estimates its angle (no-op for
/// radius 0).
pub fn refine(corners: &mut [Corner], gradient: &Plane<[f64; 2]>, radius: u32) {
    if radius == 0 {
        return;
    }
    for c in corners {
        let (column, row) = (c.x as i64, c.y as i64);
        let (x, y) = refine_point(gradient, column, row, radius);
        let apex = (x - column as f64, y - row as f64);
        c.angle = super::angle::corner_angle(gradient, column, row, radius, apex);
        c.x = x as f32;
        c.y = y as f32;
    }
}
