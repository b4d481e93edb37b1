//! f64 twin of the angle half of `shaders/refine.wgsl`: each corner's
//! opening angle and bisector, from the gradients of its two edges.
//!
//! The window's gradients, in doubled-angle form (`(gx² − gy², 2 gx gy)`, so
//! that both sides of an edge agree and the weight is |g|²), split into two
//! clusters by 2-means, started from their split along the axis of largest
//! spread: the two edges. Each edge's mean gradient `n` points
//! to its bright side; its ray runs from the apex along the edge's
//! orientation, the mean of its doubled gradients weighted by |g|⁶ (its
//! strongest pixels, on the edge's line, outweigh the blurred ones near
//! the apex), the way of the edge pixels' weighted centroid. The opening
//! is the angle between the rays,
//! measured through the bright side (over 180° for a reflex corner, a dark
//! object's corner), and the bisector points into the bright side. Angles are
//! in degrees, counter-clockwise from +x with y up, as the masks are.
//!
//! Which side is bright is the corner's type's: of the two bisectors, the
//! convex one between the rays and its opposite, the one that faces the
//! type's bright quadrants ([`CornerType::bright_direction_degrees`]). The
//! edges' mean gradients decide only where the bisector lies square to
//! that direction (within [`SIDE_TOLERANCE`]): they are the weaker
//! witness, because in doubled-angle form both sides of a thin line, or of
//! a small spot, fall into one edge, whose gradients then cancel and whose
//! mean's sign is noise; the type's mask compares the quadrants' grey
//! levels over the whole mask. (Five photos, both backends: the mean-gradient rule put
//! 57 of 146 one-quadrant corners over 180° and 18 of 247 three-quadrant
//! ones under it, mostly bright spots and line ends; BENCHMARKS.md.)

use crate::corner::CornerAngle;
use crate::masks::CornerType;
use crate::plane::Plane;
use crate::shared::refinement::{
    ANGLE_ITERATIONS, APEX_ZONE, MAX_DOUBLED_COSINE, MIN_SHARE, SIDE_TOLERANCE,
};
use crate::shared::tie::TIE_TOLERANCE;

/// A window pixel with a gradient.
struct WindowPixel {
    gradient: [f64; 2],
    /// |g|², the pixel's weight.
    weight: f64,
    /// `(gx² − gy², 2 gx gy)`: both sides of an edge agree.
    doubled: [f64; 2],
    /// From the apex, pixels (image axes).
    offset: [f64; 2],
}

fn normalized(v: [f64; 2]) -> [f64; 2] {
    let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if n > 0.0 {
        [v[0] / n, v[1] / n]
    } else {
        [0.0, 0.0]
    }
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The direction along an edge whose doubled gradients sum to `orientation`
/// (the line across the mean gradient direction), pointing the way of
/// `toward`.
fn along_edge(orientation: [f64; 2], toward: [f64; 2]) -> [f64; 2] {
    let normal = 0.5 * orientation[1].atan2(orientation[0]);
    let along = [-normal.sin(), normal.cos()];
    if dot(along, toward) >= 0.0 {
        along
    } else {
        [-along[0], -along[1]]
    }
}

/// 2-means' start: the window's doubled gradients (as unit vectors weighted
/// by |g|²) split across their mean, along the axis of their largest spread,
/// which runs from one edge's orientation to the other's. Nothing here
/// depends on the order of the pixels or picks one of two near-equal ones,
/// so a mirrored window starts, and ends, mirrored.
fn initial_split(pixels: &[WindowPixel]) -> [[f64; 2]; 2] {
    let total: f64 = pixels.iter().map(|p| p.weight).sum();
    let sum = pixels
        .iter()
        .fold([0.0; 2], |s, p| [s[0] + p.doubled[0], s[1] + p.doubled[1]]);
    let mean = [sum[0] / total, sum[1] / total];
    let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
    for p in pixels {
        let u = normalized(p.doubled);
        let d = [u[0] - mean[0], u[1] - mean[1]];
        xx += p.weight * d[0] * d[0];
        xy += p.weight * d[0] * d[1];
        yy += p.weight * d[1] * d[1];
    }
    let axis = 0.5 * (2.0 * xy).atan2(xx - yy);
    let axis = [axis.cos(), axis.sin()];
    let mut halves = [[0.0; 2]; 2];
    for p in pixels {
        let u = normalized(p.doubled);
        let along = dot([u[0] - mean[0], u[1] - mean[1]], axis);
        let k = if along > TIE_TOLERANCE {
            0
        } else if along < -TIE_TOLERANCE {
            1
        } else {
            continue;
        };
        halves[k] = [halves[k][0] + p.doubled[0], halves[k][1] + p.doubled[1]];
    }
    halves
}

/// Which of the two edges (cluster centres `a`, `b`) the doubled gradient
/// `v` belongs to; `None` where it lies as close to both (up to
/// [`crate::shared::tie::TIE_TOLERANCE`]), as a pixel on a symmetric corner's
/// bisector does: giving it to either edge would depend on the scan.
fn edge_of(v: [f64; 2], a: [f64; 2], b: [f64; 2]) -> Option<usize> {
    let (to_a, to_b) = (dot(v, normalized(a)), dot(v, normalized(b)));
    let tolerance = TIE_TOLERANCE * dot(v, v).sqrt();
    if to_a > to_b + tolerance {
        Some(0)
    } else if to_b > to_a + tolerance {
        Some(1)
    } else {
        None
    }
}

/// The angle of the corner of type `corner_type` detected at pixel (column,
/// row), whose apex is at `apex` (offsets from that pixel, image axes), from
/// a window of `radius`.
pub fn corner_angle(
    gradient: &Plane<[f64; 2]>,
    column: i64,
    row: i64,
    radius: u32,
    apex: (f64, f64),
    corner_type: CornerType,
) -> Option<CornerAngle> {
    let r = radius as i64;
    let mut pixels = Vec::new();
    for dy in -r..=r {
        for dx in -r..=r {
            if !gradient.contains(column + dx, row + dy) {
                continue;
            }
            let g = gradient.get(column + dx, row + dy);
            let m = g[0] * g[0] + g[1] * g[1];
            if m > 0.0 {
                let doubled = [g[0] * g[0] - g[1] * g[1], 2.0 * g[0] * g[1]];
                pixels.push(WindowPixel {
                    gradient: g,
                    weight: m,
                    doubled,
                    offset: [dx as f64 - apex.0, dy as f64 - apex.1],
                });
            }
        }
    }
    if pixels.is_empty() {
        return None;
    }
    let [mut first, mut second] = initial_split(&pixels);
    for _ in 0..ANGLE_ITERATIONS {
        let mut sums = [[0.0; 2]; 2];
        for p in &pixels {
            if let Some(k) = edge_of(p.doubled, first, second) {
                sums[k] = [sums[k][0] + p.doubled[0], sums[k][1] + p.doubled[1]];
            }
        }
        [first, second] = sums;
    }
    let (mut gradients, mut sides, mut weights) = ([[0.0; 2]; 2], [[0.0; 2]; 2], [0.0; 2]);
    for p in pixels
        .iter()
        .filter(|p| dot(p.offset, p.offset) > APEX_ZONE * APEX_ZONE)
    {
        let Some(k) = edge_of(p.doubled, first, second) else {
            continue;
        };
        gradients[k] = [
            gradients[k][0] + p.gradient[0],
            gradients[k][1] + p.gradient[1],
        ];
        sides[k] = [
            sides[k][0] + p.weight * p.offset[0],
            sides[k][1] + p.weight * p.offset[1],
        ];
        weights[k] += p.weight;
    }
    let total = weights[0] + weights[1];
    let separated = dot(normalized(first), normalized(second)) <= MAX_DOUBLED_COSINE;
    if !(weights[0] >= MIN_SHARE * total && weights[1] >= MIN_SHARE * total && separated) {
        return None;
    }
    let (n1, n2) = (normalized(gradients[0]), normalized(gradients[1]));
    // Each edge's pixels straddle its line, so their |g|²-weighted centroid
    // lies on it, and says which way from the apex the edge runs. Pixels
    // behind the apex (at the tip of a narrow corner, where the blurred
    // gradients of both edges meet) pull a centroid off its edge: recompute
    // each centroid from the pixels ahead of its first estimate. The ray's
    // direction is the edge's orientation, not the line to the centroid,
    // which moves with every error of the apex.
    let first_rays = [normalized(sides[0]), normalized(sides[1])];
    let (mut ahead, mut orientations) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
    for p in pixels
        .iter()
        .filter(|p| dot(p.offset, p.offset) > APEX_ZONE * APEX_ZONE)
    {
        let Some(k) = edge_of(p.doubled, first, second) else {
            continue;
        };
        // |g|⁶ as shares of the window's |g|², which stay in f32's range.
        let share = p.weight / total;
        let w = share * share / total;
        orientations[k] = [
            orientations[k][0] + w * p.doubled[0],
            orientations[k][1] + w * p.doubled[1],
        ];
        if dot(p.offset, first_rays[k]) > 0.0 {
            ahead[k] = [
                ahead[k][0] + p.weight * p.offset[0],
                ahead[k][1] + p.weight * p.offset[1],
            ];
        }
    }
    let u1 = along_edge(orientations[0], normalized(ahead[0]));
    let u2 = along_edge(orientations[1], normalized(ahead[1]));
    let between = dot(u1, u2).clamp(-1.0, 1.0).acos().to_degrees();
    let sum = [u1[0] + u2[0], u1[1] + u2[1]];
    if dot(sum, sum) < 1e-12 {
        return None;
    }
    let b = normalized(sum);
    // The type's bright direction in image axes (rows grow downward).
    let bright = corner_type.bright_direction_degrees().to_radians();
    let facing = dot(b, [bright.cos(), -bright.sin()]);
    let convex = if facing.abs() > SIDE_TOLERANCE {
        facing > 0.0
    } else {
        dot(n1, b) > 0.0 && dot(n2, b) > 0.0
    };
    let (opening, bisector) = if convex {
        (between, b)
    } else {
        (360.0 - between, [-b[0], -b[1]])
    };
    // Image rows grow downward; the angle is measured with y up.
    let degrees = (-bisector[1])
        .atan2(bisector[0])
        .to_degrees()
        .rem_euclid(360.0);
    Some(CornerAngle {
        opening_degrees: opening as f32,
        bisector_degrees: degrees as f32,
    })
}
