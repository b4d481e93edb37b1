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
//!
//! The window is round: the pixels within `radius + ½` of the detection. A
//! square one reaches 1.4 times as far along its diagonals as along the
//! axes, so what it holds, and the point, change as the image turns
//! (issue 9, reference backend, repeatability on the photos at 2 px: at
//! radius 5 0.841 with the square, 0.869 with the disc; at radius 4 0.868
//! and 0.881). The disc of radius 5 is the default: blurred corners need
//! the wider window (`blur` AP at σ = 0 0.972 at radius 4, square, against
//! 0.984), and with the disc the photos keep what the square of 4 gave.

use crate::corner::Corner;
use crate::plane::Plane;

/// `det(A) ≥ this · trace(A)²`: the window must hold two edge directions.
/// Two directions 30° apart (a 150° corner) give 0.0625.
pub const MIN_CONDITION: f64 = 0.01;

/// Whether the offset `(dx, dy)` lies in the round window of `radius`:
/// within `radius + ½`, so `dx² + dy² ≤ radius² + radius` in whole numbers.
pub fn in_window(dx: i64, dy: i64, radius: u32) -> bool {
    let r = radius as i64;
    dx * dx + dy * dy <= r * r + r
}

/// The refined position of a corner detected at pixel (column, row).
pub fn refine_point(gradient: &Plane<[f64; 2]>, column: i64, row: i64, radius: u32) -> (f64, f64) {
    let r = radius as i64;
    let (mut a00, mut a01, mut a11, mut b0, mut b1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for dy in -r..=r {
        for dx in -r..=r {
            let (x, y) = (column + dx, row + dy);
            if !in_window(dx, dy, radius) || !gradient.contains(x, y) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_is_the_disc_of_radius_and_a_half() {
        let inside: Vec<(i64, i64)> = (-6..=6)
            .flat_map(|dy| (-6..=6).map(move |dx| (dx, dy)))
            .filter(|&(dx, dy)| in_window(dx, dy, 5))
            .collect();
        // Every pixel whose centre lies within 5.5 px, and no other.
        assert_eq!(inside.len(), 97);
        assert!(inside
            .iter()
            .all(|&(dx, dy)| ((dx * dx + dy * dy) as f64).sqrt() <= 5.5));
        assert!(in_window(5, 2, 5) && !in_window(4, 4, 5) && !in_window(6, 0, 5));
        assert!(in_window(0, 0, 0) && !in_window(1, 0, 0));
    }

    #[test]
    fn gradients_outside_the_disc_do_not_move_the_corner() {
        // Two edge directions, but only in the square's corners beyond the
        // disc: the window sees no gradient and the detection stays.
        let mut gradient = Plane::new(21, 21, vec![[0.0, 0.0]; 21 * 21]);
        for (dx, dy, g) in [(5, 5, [1.0, 0.0]), (-5, 5, [0.0, 1.0]), (4, -5, [1.0, 1.0])] {
            gradient.set(10 + dx, 10 + dy, g);
        }
        assert_eq!(refine_point(&gradient, 10, 10, 5), (10.0, 10.0));
        // The same gradients inside the disc do move it.
        let mut near = Plane::new(21, 21, vec![[0.0, 0.0]; 21 * 21]);
        for (dx, dy, g) in [(3, 3, [1.0, 0.0]), (-3, 3, [0.0, 1.0]), (3, -3, [1.0, 1.0])] {
            near.set(10 + dx, 10 + dy, g);
        }
        assert_ne!(refine_point(&near, 10, 10, 5), (10.0, 10.0));
    }
}
