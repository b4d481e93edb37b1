//! Scene families beyond the standard polygons (issue 9): junctions, corners
//! beside another edge. Each scene is four 128×128 cells, as the standard
//! ones, drawn from a seeded ChaCha8 generator; grey levels are
//! area-sampled 8×8 per pixel.
//!
//! - **junctions**: a convex polygon split by 3 or 4 rays from an interior
//!   point into sectors of different grey levels: a T (two of the rays
//!   collinear), a Y (three rays, every sector 60°–180°) or an X (two
//!   crossing lines). Ground truth: the centre (a junction), every ray's end
//!   on the polygon's boundary (a T-junction) and the polygon's vertices
//!   (two-level corners).
//! - **adjacent**: a triangle or convex polygon with a bar (12–16 px wide,
//!   50–70 px long, same polarity) 3–6 px beyond one of its vertices,
//!   across the vertex's bisector: a corner next to another edge. Ground
//!   truth: the polygon's vertices and the bar's four corners.
//!
//! A junction's `angle` is its smallest sector (so it falls in the angle
//! buckets as a corner of that opening would); `kind` says what it is.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

use crate::scenes::{
    inside_polygon, interior_angles, TrueCorner, CELL_MARGIN, MIN_VERTEX_GAP, SUPERSAMPLE,
};

/// A true point and what it is: `corner` (two grey levels) or `junction`.
#[derive(Clone, Copy, Debug)]
pub struct TruePoint {
    pub corner: TrueCorner,
    pub junction: bool,
}

/// One cell's content: grey level at a point (None: the ground).
type Painter = Box<dyn Fn(f64, f64) -> Option<f64>>;

/// A scene of one of these families: grey levels (before noise) and its truth.
pub struct FamilyScene {
    pub levels: Vec<f64>,
    pub truth: Vec<TruePoint>,
}

fn convex(rng: &mut ChaCha8Rng, k: usize, radius: f64, cx: f64, cy: f64) -> Vec<(f64, f64)> {
    let phase = rng.random_range(0.0..2.0 * PI);
    let mut t: Vec<f64> = (0..k)
        .map(|i| phase + (i as f64 + rng.random_range(-0.15..0.15)) * 2.0 * PI / k as f64)
        .collect();
    t.sort_by(f64::total_cmp);
    t.iter()
        .map(|&t| {
            let r = radius * rng.random_range(0.85..1.0);
            (cx + r * t.cos(), cy + r * t.sin())
        })
        .collect()
}

/// Where the ray from `p` along angle `t` leaves the convex polygon `v`,
/// and the angle between the ray and that edge (≤ 90°).
fn ray_exit(v: &[(f64, f64)], p: (f64, f64), t: f64) -> Option<((f64, f64), f64)> {
    let d = (t.cos(), t.sin());
    let n = v.len();
    let mut best: Option<(f64, f64)> = None;
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        let e = (b.0 - a.0, b.1 - a.1);
        let den = d.0 * e.1 - d.1 * e.0;
        if den.abs() < 1e-12 {
            continue;
        }
        let w = (a.0 - p.0, a.1 - p.1);
        let s = (w.0 * e.1 - w.1 * e.0) / den;
        let u = (w.0 * d.1 - w.1 * d.0) / den;
        if s > 0.0 && (0.0..=1.0).contains(&u) && best.is_none_or(|(bs, _)| s < bs) {
            let cos = (d.0 * e.0 + d.1 * e.1).abs() / e.0.hypot(e.1);
            best = Some((s, cos.clamp(0.0, 1.0).acos().to_degrees()));
        }
    }
    best.map(|(s, a)| ((p.0 + s * d.0, p.1 + s * d.1), a))
}

fn far_enough(points: &[TruePoint], x: f64, y: f64) -> bool {
    points
        .iter()
        .all(|q| (q.corner.x - x).hypot(q.corner.y - y) >= MIN_VERTEX_GAP)
}

/// A junction cell, or None if the draw broke a spacing rule (draw again).
fn junction_cell(
    rng: &mut ChaCha8Rng,
    x0: f64,
    y0: f64,
    size: f64,
    ground: f64,
) -> Option<(Painter, Vec<TruePoint>)> {
    let room = size / 2.0 - CELL_MARGIN;
    let (cx, cy) = (x0 + size / 2.0 - 0.5, y0 + size / 2.0 - 0.5);
    let k = rng.random_range(4..=7usize);
    let radius = room * rng.random_range(0.8..1.0);
    let poly = convex(rng, k, radius, cx, cy);
    let p = (
        cx + rng.random_range(-8.0..8.0),
        cy + rng.random_range(-8.0..8.0),
    );
    let base = rng.random_range(0.0..2.0 * PI);
    let kind = rng.random_range(0..3u32);
    let rays: Vec<f64> = match kind {
        // T: a straight line and a stem at 60°–120° to it.
        0 => vec![
            base,
            base + PI,
            base + rng.random_range(60f64..120.0).to_radians(),
        ],
        // Y: sectors of 60°–180°.
        1 => loop {
            let a = rng.random_range(60f64..180.0).to_radians();
            let b = rng.random_range(60f64..180.0).to_radians();
            if 2.0 * PI - a - b >= 60f64.to_radians() && 2.0 * PI - a - b <= PI {
                break vec![base, base + a, base + a + b];
            }
        },
        // X: two lines crossing at 45°–90°.
        _ => {
            let a = rng.random_range(45f64..90.0).to_radians();
            vec![base, base + a, base + PI, base + PI + a]
        }
    };
    let mut rays: Vec<f64> = rays.iter().map(|t| t.rem_euclid(2.0 * PI)).collect();
    rays.sort_by(f64::total_cmp);
    let sectors: Vec<f64> = (0..rays.len())
        .map(|i| (rays[(i + 1) % rays.len()] - rays[i]).rem_euclid(2.0 * PI))
        .collect();
    // Grey levels: every sector differs from its neighbours and the ground
    // by at least 40.
    let palette = [40.0, 90.0, 140.0, 190.0, 240.0];
    let mut levels: Vec<f64> = Vec::new();
    for i in 0..rays.len() {
        let choices: Vec<f64> = palette
            .iter()
            .copied()
            .filter(|&g| (g - ground).abs() >= 40.0)
            .filter(|&g| i == 0 || (g - levels[i - 1]).abs() >= 40.0)
            .filter(|&g| i + 1 < rays.len() || (g - levels[0]).abs() >= 40.0)
            .collect();
        if choices.is_empty() {
            return None;
        }
        levels.push(choices[rng.random_range(0..choices.len())]);
    }
    let min_sector = sectors
        .iter()
        .copied()
        .fold(f64::MAX, f64::min)
        .to_degrees();
    let mut truth = vec![TruePoint {
        corner: TrueCorner {
            x: p.0,
            y: p.1,
            angle: min_sector,
        },
        junction: true,
    }];
    for &t in &rays {
        let (q, a) = ray_exit(&poly, p, t)?;
        if a < 30.0 || !far_enough(&truth, q.0, q.1) {
            return None;
        }
        truth.push(TruePoint {
            corner: TrueCorner {
                x: q.0,
                y: q.1,
                angle: a,
            },
            junction: true,
        });
    }
    let angles = interior_angles(&poly);
    for (&(x, y), &angle) in poly.iter().zip(&angles) {
        if !far_enough(&truth, x, y) {
            return None;
        }
        truth.push(TruePoint {
            corner: TrueCorner { x, y, angle },
            junction: false,
        });
    }
    let painter: Painter = Box::new(move |x, y| {
        if !inside_polygon(&poly, x, y) {
            return None;
        }
        let t = (y - p.1).atan2(x - p.0).rem_euclid(2.0 * PI);
        let i = rays.iter().rposition(|&r| r <= t).unwrap_or(rays.len() - 1);
        Some(levels[i])
    });
    Some((painter, truth))
}

/// A corner with a bar beyond it, or None (draw again).
fn adjacent_cell(
    rng: &mut ChaCha8Rng,
    x0: f64,
    y0: f64,
    size: f64,
    object: f64,
) -> Option<(Painter, Vec<TruePoint>)> {
    let room = size / 2.0 - CELL_MARGIN;
    let (cx, cy) = (x0 + size / 2.0 - 0.5, y0 + size / 2.0 - 0.5);
    let k = rng.random_range(3..=5usize);
    let radius = room * rng.random_range(0.45..0.6);
    let poly = convex(rng, k, radius, cx, cy);
    let angles = interior_angles(&poly);
    if angles.iter().any(|a| !(30.0..=150.0).contains(a)) {
        return None;
    }
    let i = rng.random_range(0..k);
    let v = poly[i];
    // The outward bisector: from the centroid through the vertex is close
    // enough for a convex polygon, but use the edges' bisector exactly.
    let (a, b) = (poly[(i + k - 1) % k], poly[(i + 1) % k]);
    let unit = |d: (f64, f64)| {
        let n = d.0.hypot(d.1);
        (d.0 / n, d.1 / n)
    };
    let (ua, ub) = (unit((a.0 - v.0, a.1 - v.1)), unit((b.0 - v.0, b.1 - v.1)));
    let u = unit((-(ua.0 + ub.0), -(ua.1 + ub.1)));
    let w = (-u.1, u.0);
    let gap = rng.random_range(3.0..6.0);
    let width = rng.random_range(12.0..16.0);
    let half = rng.random_range(25.0..35.0);
    let near = (v.0 + gap * u.0, v.1 + gap * u.1);
    let far = (near.0 + width * u.0, near.1 + width * u.1);
    let bar = vec![
        (near.0 - half * w.0, near.1 - half * w.1),
        (near.0 + half * w.0, near.1 + half * w.1),
        (far.0 + half * w.0, far.1 + half * w.1),
        (far.0 - half * w.0, far.1 - half * w.1),
    ];
    let (lo_x, lo_y) = (x0 + CELL_MARGIN, y0 + CELL_MARGIN);
    let (hi_x, hi_y) = (x0 + size - CELL_MARGIN, y0 + size - CELL_MARGIN);
    if bar
        .iter()
        .any(|&(x, y)| x < lo_x || y < lo_y || x > hi_x || y > hi_y)
    {
        return None;
    }
    // The bar must not touch the polygon (it lies beyond the supporting line).
    if poly.iter().any(|&p| {
        let along = (p.0 - near.0) * u.0 + (p.1 - near.1) * u.1;
        along > -1.0 && ((p.0 - near.0) * w.0 + (p.1 - near.1) * w.1).abs() <= half + 1.0
    }) {
        return None;
    }
    let mut truth: Vec<TruePoint> = Vec::new();
    for (&(x, y), &angle) in poly.iter().zip(&angles) {
        truth.push(TruePoint {
            corner: TrueCorner { x, y, angle },
            junction: false,
        });
    }
    for &(x, y) in &bar {
        if !far_enough(&truth, x, y) {
            return None;
        }
        truth.push(TruePoint {
            corner: TrueCorner { x, y, angle: 90.0 },
            junction: false,
        });
    }
    let painter: Painter = Box::new(move |x, y| {
        (inside_polygon(&poly, x, y) || inside_polygon(&bar, x, y)).then_some(object)
    });
    Some((painter, truth))
}

/// A scene of family `junctions` or `adjacent`; `bright_on_dark` picks the
/// ground (dark 78 or bright 178) and, for `adjacent`, the object's level.
pub fn family_scene(family: &str, seed: u64, size: u32, bright_on_dark: bool) -> FamilyScene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (ground, object) = if bright_on_dark {
        (78.0, 178.0)
    } else {
        (178.0, 78.0)
    };
    let cells = (size / 128).max(1);
    let cell = size as f64 / cells as f64;
    let mut painters = Vec::new();
    let mut truth = Vec::new();
    for cy in 0..cells {
        for cx in 0..cells {
            let (x0, y0) = (cx as f64 * cell, cy as f64 * cell);
            let (p, t) = loop {
                let drawn = match family {
                    "junctions" => junction_cell(&mut rng, x0, y0, cell, ground),
                    _ => adjacent_cell(&mut rng, x0, y0, cell, object),
                };
                if let Some(d) = drawn {
                    break d;
                }
            };
            painters.push(p);
            truth.extend(t);
        }
    }
    let n = size as usize;
    let ss = SUPERSAMPLE;
    let mut levels = vec![ground; n * n];
    for r in 0..n {
        for c in 0..n {
            let mut sum = 0.0;
            for sy in 0..ss {
                let py = r as f64 - 0.5 + (sy as f64 + 0.5) / ss as f64;
                for sx in 0..ss {
                    let px = c as f64 - 0.5 + (sx as f64 + 0.5) / ss as f64;
                    sum += painters.iter().find_map(|p| p(px, py)).unwrap_or(ground);
                }
            }
            levels[r * n + c] = sum / (ss * ss) as f64;
        }
    }
    FamilyScene { levels, truth }
}
