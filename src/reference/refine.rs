//! f64 twin of `shaders/refine.wgsl`: sub-pixel corner positions.
//!
//! The integer maximum of the cornerness is biased: the two-quadrant masks
//! that fit an acute corner peak inside it. Each pixel's gradient `g` says
//! that the edge through it lies on the line `g · (x − q) = 0`; the corner is
//! where the edges meet, the least-squares point of all those lines in a
//! window around the detection: `(Σ w g gᵀ) x = Σ w g gᵀ q`, each line
//! weighted by its distance from the point, solved a few times from the
//! detection ([`ROBUST_ITERATIONS`], with the why). Where the window holds
//! only one edge direction (the system is ill-conditioned), or the point
//! lands farther than twice the window's radius (the edges' lines may meet
//! beyond the window: a narrow corner peaks far inside), the plain solve
//! keeps the detection and a weighted one the solve before it.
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
use crate::shared::refinement::{MIN_CONDITION, ROBUST_ITERATIONS, ROBUST_SCALE};

/// Whether the offset `(dx, dy)` lies in the round window of `radius`:
/// within `radius + ½`, so `dx² + dy² ≤ radius² + radius` in whole numbers.
pub fn in_window(dx: i64, dy: i64, radius: u32) -> bool {
    let r = radius as i64;
    dx * dx + dy * dy <= r * r + r
}

/// The point where the window's lines meet, each line weighted by its
/// distance from `from` (an offset from the detection; `None`: every line
/// weighs 1), as an offset from the detection; `None` where the window is
/// ill-conditioned or the point lands farther than twice the radius.
fn meeting_point(
    gradient: &Plane<[f64; 2]>,
    column: i64,
    row: i64,
    radius: u32,
    from: Option<(f64, f64)>,
) -> Option<(f64, f64)> {
    let r = radius as i64;
    let (mut a00, mut a01, mut a11, mut b0, mut b1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for dy in -r..=r {
        for dx in -r..=r {
            let (x, y) = (column + dx, row + dy);
            if !in_window(dx, dy, radius) || !gradient.contains(x, y) {
                continue;
            }
            let [gx, gy] = gradient.get(x, y);
            let length_squared = gx * gx + gy * gy;
            if length_squared == 0.0 {
                continue;
            }
            // Offsets from the detection keep the sums small and exact.
            let (qx, qy) = (dx as f64, dy as f64);
            let weight = from.map_or(1.0, |(fx, fy)| {
                let along_gradient = gx * (fx - qx) + gy * (fy - qy);
                let distance_squared = along_gradient * along_gradient / length_squared;
                1.0 / (1.0 + distance_squared / (ROBUST_SCALE * ROBUST_SCALE))
            });
            let (xx, xy, yy) = (weight * gx * gx, weight * gx * gy, weight * gy * gy);
            a00 += xx;
            a01 += xy;
            a11 += yy;
            b0 += xx * qx + xy * qy;
            b1 += xy * qx + yy * qy;
        }
    }
    let det = a00 * a11 - a01 * a01;
    let trace = a00 + a11;
    // NaN sums (none expected: pixels are finite) also fail.
    let well_conditioned = det > MIN_CONDITION * trace * trace;
    if !well_conditioned {
        return None;
    }
    let offset = ((a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det);
    let reach = 2.0 * radius as f64;
    (offset.0 * offset.0 + offset.1 * offset.1 <= reach * reach).then_some(offset)
}

/// The refined position of a corner detected at pixel (column, row): the
/// detection where the plain (unweighted) solve fails, else the last of
/// [`ROBUST_ITERATIONS`] weighted solves that succeeded. (Without the plain
/// solve's test, weighted solves move corners whose lines meet beyond
/// reach: photos at 2 px 0.873 against 0.876.)
pub fn refine_point(gradient: &Plane<[f64; 2]>, column: i64, row: i64, radius: u32) -> (f64, f64) {
    let mut offset = (0.0, 0.0);
    if meeting_point(gradient, column, row, radius, None).is_none() {
        return (column as f64, row as f64);
    }
    for _ in 0..ROBUST_ITERATIONS {
        match meeting_point(gradient, column, row, radius, Some(offset)) {
            Some(next) => offset = next,
            None => break,
        }
    }
    (column as f64 + offset.0, row as f64 + offset.1)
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
        c.angle = super::angle::corner_angle(gradient, column, row, radius, apex, c.corner_type);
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
    fn lines_far_from_the_point_pull_it_less() {
        // Two edges meeting at (11, 10): the row y = 10 right of it and the
        // column x = 11 above it, each pixel on its own line. Beside them a
        // third edge, y = 13, whose line passes 3 px from the apex.
        let mut gradient = Plane::new(21, 21, vec![[0.0, 0.0]; 21 * 21]);
        for x in 11..=15 {
            gradient.set(x, 10, [0.0, 1.0]);
        }
        for y in 5..=9 {
            gradient.set(11, y, [1.0, 0.0]);
        }
        for x in 6..=8 {
            gradient.set(x, 13, [0.0, 1.0]);
        }
        // Plain least squares: y = (5 · 10 + 3 · 13) / 8.
        let (x, y) = meeting_point(&gradient, 10, 10, 5, None)
            .map(|(ox, oy)| (10.0 + ox, 10.0 + oy))
            .unwrap();
        assert!((x - 11.0).abs() < 1e-12 && (y - 11.125).abs() < 1e-12);
        // Weighted by their distance, the third edge's lines count less.
        let (x, y) = refine_point(&gradient, 10, 10, 5);
        assert!((x - 11.0).abs() < 1e-12, "{x}");
        assert!(y > 10.0 && y < 10.7, "{y}");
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
