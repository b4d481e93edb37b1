//! f64 twin of `shaders/gradient_histogram.wgsl`: the histogram of `|g|²`
//! from which Canny's hysteresis thresholds come when they follow the
//! image's own gradient magnitudes ([`EdgeThresholds::Adaptive`]; the rule
//! is [`super::edge_thresholds`]).
//!
//! The histogram of `|g|²` is keyed by the top 16 bits of its f32 pattern
//! (sign, exponent, 7 mantissa bits: bins 0.8% wide, relative, at every
//! scale). Bins of equal relative width make a scaled image's quantiles the
//! scaled quantiles, and the histogram adds up across tiles.
//!
//! [`EdgeThresholds::Adaptive`]: crate::config::EdgeThresholds::Adaptive

use crate::plane::Plane;

pub use crate::canny_codes::{BINS, KEY_SHIFT};

/// The bin of a squared gradient magnitude (finite, ≥ 0), as the GPU
/// computes it: in f32.
pub fn key(gx: f32, gy: f32) -> usize {
    ((gx * gx + gy * gy).to_bits() >> KEY_SHIFT) as usize
}

/// Twin of `gradient_histogram.wgsl`: the histogram of `|g|²` keys over
/// every other pixel along rows and down columns (even column, even row,
/// counted from the image's first): a quarter of the GPU's atomics, for a
/// median and a 99th percentile close to those of every pixel.
pub fn histogram(gradient: &Plane<[f64; 2]>) -> Vec<u32> {
    let mut bins = vec![0u32; BINS];
    let odd = |origin: i64| origin.rem_euclid(2) as usize;
    let rows = gradient.data.chunks(gradient.width.max(1));
    for row in rows.skip(odd(gradient.origin_row)).step_by(2) {
        for g in row.iter().skip(odd(gradient.origin_column)).step_by(2) {
            bins[key(g[0] as f32, g[1] as f32)] += 1;
        }
    }
    bins
}
