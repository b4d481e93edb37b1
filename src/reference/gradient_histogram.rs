//! f64 twin of `shaders/gradient_histogram.wgsl`: the histograms from which
//! Canny's hysteresis thresholds and the image's noise level come
//! ([`EdgeThresholds::Adaptive`], and the evidence floor; the rule is
//! [`super::edge_thresholds`]).
//!
//! Two histograms side by side, each of [`BINS`] bins keyed by the top 16
//! bits of a non-negative f32's pattern (sign, exponent, 7 mantissa bits:
//! bins 0.8% wide, relative, at every scale): first `|g|²`, then `(N * I)²`,
//! `N` Immerkær's Laplacian difference ([`laplacian_difference`]). Bins of
//! equal relative width make a scaled image's quantiles the scaled
//! quantiles, and the histograms add up across tiles.
//!
//! [`EdgeThresholds::Adaptive`]: crate::config::EdgeThresholds::Adaptive

use crate::plane::Plane;

pub use crate::shared::canny_codes::{BINS, KEY_SHIFT};

/// The bin of a squared gradient magnitude (finite, ≥ 0), as the GPU
/// computes it: in f32.
pub fn key(gx: f32, gy: f32) -> usize {
    ((gx * gx + gy * gy).to_bits() >> KEY_SHIFT) as usize
}

/// Immerkær's 3×3 mask `[[1, -2, 1], [-2, 4, -2], [1, -2, 1]]` (1996) at
/// pixel `(c, r)` of `image`, in f32 in the shader's order: each row's
/// `[1, -2, 1]`, then `[1, -2, 1]` down the three. It is 0 on every plane
/// and quadric patch, and on white noise of σ its output has σ · 6.
/// `None` where the window leaves the plane.
pub fn laplacian_difference(image: &Plane<f64>, c: usize, r: usize) -> Option<f32> {
    if c == 0 || r == 0 || c + 1 >= image.width || r + 1 >= image.height {
        return None;
    }
    let p = |dc: usize, dr: usize| image.data[(r + dr - 1) * image.width + c + dc - 1] as f32;
    let row = |dr: usize| p(0, dr) - 2.0 * p(1, dr) + p(2, dr);
    Some(row(0) - 2.0 * row(1) + row(2))
}

/// Twin of `gradient_histogram.wgsl` over a whole image's `gradient` and
/// decoded `image` (the same size): the `|g|²` keys and, after them, the
/// `(N * I)²` keys, over every other pixel along rows and down columns
/// (even column, even row): a quarter of the GPU's atomics, for quantiles
/// close to those of every pixel. `N` counts at every other one of those
/// (column and row multiples of 4), where its window lies inside the
/// image.
pub fn histogram(gradient: &Plane<[f64; 2]>, image: &Plane<f64>) -> Vec<u32> {
    let mut bins = vec![0u32; 2 * BINS];
    let odd = |origin: i64| origin.rem_euclid(2) as usize;
    let rows = gradient.data.chunks(gradient.width.max(1)).enumerate();
    for (r, row) in rows.skip(odd(gradient.origin_row)).step_by(2) {
        let columns = row.iter().enumerate().skip(odd(gradient.origin_column));
        for (c, g) in columns.step_by(2) {
            bins[key(g[0] as f32, g[1] as f32)] += 1;
            let at = |i: usize, origin: i64| (i as i64 + origin).rem_euclid(4) == 0;
            if !(at(c, gradient.origin_column) && at(r, gradient.origin_row)) {
                continue;
            }
            if let Some(n) = laplacian_difference(image, c, r) {
                bins[BINS + ((n * n).to_bits() >> KEY_SHIFT) as usize] += 1;
            }
        }
    }
    bins
}
