//! f64 twin of `shaders/edge_thresholds.wgsl`: Canny's hysteresis thresholds
//! from the image's own gradient magnitudes ([`EdgeThresholds::Adaptive`]).
//!
//! The quantiles come from the histogram of `|g|²` keys
//! ([`super::gradient_histogram`]), interpolated linearly inside the bin.

use crate::config::{EdgeThresholds, EdgeThresholdsUsed};

use super::gradient_histogram::KEY_SHIFT;

/// The median of the magnitude of a 2-D Gaussian vector, per unit of its
/// components' σ: `sqrt(2 ln 2)`.
pub const RAYLEIGH_MEDIAN: f64 = 1.177_410_022_515_474_7;

/// The `|g|²` of rank `rank` (0-based, in increasing order) of the
/// histogram, interpolated inside its bin.
fn ranked(bins: &[u32], rank: u64) -> f64 {
    let mut below = 0u64;
    for (k, &count) in bins.iter().enumerate() {
        let count = count as u64;
        if below + count > rank {
            let low = f32::from_bits((k as u32) << KEY_SHIFT) as f64;
            let high = f32::from_bits((k as u32 + 1) << KEY_SHIFT) as f64;
            let fraction = (rank - below) as f64 / count as f64;
            return low + fraction * (high - low);
        }
        below += count;
    }
    0.0
}

/// The median's and the 99th percentile's ranks among `total` values.
pub fn ranks(total: u64) -> [u64; 2] {
    [total / 2, (total - total / 100).saturating_sub(1)]
}

/// Twin of `edge_thresholds.wgsl`: the thresholds `rule` gives for an image
/// whose `|g|²` histogram is `bins`.
pub fn edge_thresholds(bins: &[u32], rule: &EdgeThresholds) -> EdgeThresholdsUsed {
    match *rule {
        EdgeThresholds::Absolute { low, high } => EdgeThresholdsUsed {
            low,
            high,
            noise_level: None,
        },
        EdgeThresholds::Adaptive {
            noise_multiple,
            contrast_fraction,
            low_ratio,
        } => {
            let total: u64 = bins.iter().map(|&c| c as u64).sum();
            let [median, upper] = ranks(total);
            let noise = ranked(bins, median).sqrt() / RAYLEIGH_MEDIAN;
            let strong = ranked(bins, upper).sqrt();
            let high = f64::max(noise_multiple * noise, contrast_fraction * strong);
            EdgeThresholdsUsed {
                low: low_ratio * high,
                high,
                noise_level: Some(noise),
            }
        }
    }
}
