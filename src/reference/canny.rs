//! f64 twins of the Canny stages (smoothing, Sobel, non-maximum suppression,
//! hysteresis) used for edge and gradient-angle gating (paper §7).

use crate::plane::Plane;
use crate::symmetry::beats;

pub use crate::canny_codes::{NOT_EDGE, STRONG_EDGE, WEAK_EDGE};

/// `tan(22.5°)`: the gradient direction is quantised to 4 sectors.
pub const TAN_22_5: f64 = 0.414_213_562_373_095_1;

/// Twin of `shaders/gaussian.wgsl` along rows (`vertical = false`) or columns.
pub fn gaussian_pass(image: &Plane<f64>, kernel: &[f64], vertical: bool) -> Plane<f64> {
    let radius = (kernel.len() / 2) as i64;
    let mut out = image.clone();
    for (c, r) in image.coordinates() {
        let sum = (-radius..=radius)
            .map(|j| {
                let (x, y) = if vertical { (c, r + j) } else { (c + j, r) };
                kernel[(j + radius) as usize] * image.get_clamped(x, y)
            })
            .sum();
        out.set(c, r, sum);
    }
    out
}

/// Twin of `shaders/sobel.wgsl`: (∂/∂column, ∂/∂row) in grey levels per pixel
/// (Sobel divided by 8), over clamped pixels.
pub fn sobel(smoothed: &Plane<f64>) -> Plane<[f64; 2]> {
    let mut out = Plane::filled(0, 0, smoothed.width, smoothed.height, [0.0; 2]);
    for (c, r) in smoothed.coordinates() {
        let p = |dc: i64, dr: i64| smoothed.get_clamped(c + dc, r + dr);
        let gx = (p(1, -1) + 2.0 * p(1, 0) + p(1, 1)) - (p(-1, -1) + 2.0 * p(-1, 0) + p(-1, 1));
        let gy = (p(-1, 1) + 2.0 * p(0, 1) + p(1, 1)) - (p(-1, -1) + 2.0 * p(0, -1) + p(1, -1));
        out.set(c, r, [gx / 8.0, gy / 8.0]);
    }
    out
}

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
/// one of them ([`crate::symmetry::beats`]: two equal pixels astride an edge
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

/// Twin of `shaders/hysteresis.wgsl`: every weak edge 8-connected to a strong
/// one becomes strong. The GPU iterates to the same fixed point; this walks it.
pub fn hysteresis(classes: &Plane<u32>) -> Plane<u32> {
    let mut out = classes.clone();
    let mut stack: Vec<(i64, i64)> = out
        .coordinates()
        .filter(|&(c, r)| out.get(c, r) == STRONG_EDGE)
        .collect();
    while let Some((c, r)) = stack.pop() {
        for dr in -1..=1 {
            for dc in -1..=1 {
                let (x, y) = (c + dc, r + dr);
                if out.contains(x, y) && out.get(x, y) == WEAK_EDGE {
                    out.set(x, y, STRONG_EDGE);
                    stack.push((x, y));
                }
            }
        }
    }
    out
}
