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
/// the plane.
pub fn histogram(gradient: &Plane<[f64; 2]>) -> Vec<u32> {
    let mut bins = vec![0u32; BINS];
    for g in &gradient.data {
        bins[key(g[0] as f32, g[1] as f32)] += 1;
    }
    bins
}
