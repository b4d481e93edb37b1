//! f64 twin of `shaders/edge_thresholds.wgsl`: Canny's hysteresis thresholds
//! from the image's own gradient magnitudes ([`EdgeThresholds::Adaptive`]),
//! and the image's noise level, which they and the evidence floor read.
//!
//! The quantiles come from the histograms of `|g|²` and `(N * I)²` keys
//! ([`super::gradient_histogram`]), interpolated linearly inside the bin.

use crate::config::{EdgeThresholds, EdgeThresholdsUsed};
use crate::shared::canny_codes::{BINS, KEY_SHIFT};

/// The median of `|x|` for Immerkær's mask on white noise of unit σ:
/// `6 Φ⁻¹(3/4)` (the mask's L2 norm is 6).
pub const LAPLACIAN_MAD: f64 = 6.0 * 0.674_489_750_196_081_7;

fn bin_low(k: usize) -> f64 {
    f32::from_bits((k as u32) << KEY_SHIFT) as f64
}

/// The `|g|²` of rank `rank` (0-based, in increasing order) of the
/// histogram, interpolated inside its bin.
fn ranked(bins: &[u32], rank: u64) -> f64 {
    let mut below = 0u64;
    for (k, &count) in bins.iter().enumerate() {
        let count = count as u64;
        if below + count > rank {
            let fraction = (rank - below) as f64 / count as f64;
            return bin_low(k) + fraction * (bin_low(k + 1) - bin_low(k));
        }
        below += count;
    }
    0.0
}

/// The value of rank `rank` of a histogram, spread over its bin and the
/// bin's half of the gaps to the occupied bins either side: an image of
/// whole grey levels gives whole `N * I`, one bin each with empty bins
/// between, and spreading inside the bin alone would read a median as a
/// whole number (6 % off at σ 2).
fn ranked_across_gaps(bins: &[u32], rank: u64) -> f64 {
    let mut below = 0u64;
    let mut previous = None;
    for (k, &count) in bins.iter().enumerate() {
        let count = count as u64;
        if count == 0 {
            continue;
        }
        if below + count > rank {
            let low = previous.map_or(bin_low(k), |p: usize| 0.5 * (bin_low(p + 1) + bin_low(k)));
            let next = (k + 1..bins.len()).find(|&n| bins[n] != 0);
            let high = next.map_or(bin_low(k + 1), |n| 0.5 * (bin_low(k + 1) + bin_low(n)));
            let fraction = ((rank - below) as f64 + 0.5) / count as f64;
            return low + fraction * (high - low);
        }
        below += count;
        previous = Some(k);
    }
    0.0
}

/// The 99th percentile's rank among `total` values.
pub fn upper_rank(total: u64) -> u64 {
    (total - total / 100).saturating_sub(1)
}

/// The pixel noise the histograms `bins` (both, as
/// [`super::gradient_histogram::histogram`] lays them out) show, in grey
/// levels: median `|N * I|` / [`LAPLACIAN_MAD`].
pub fn pixel_noise(bins: &[u32]) -> f64 {
    let noise = &bins[BINS..2 * BINS];
    let total: u64 = noise.iter().map(|&c| c as u64).sum();
    ranked_across_gaps(noise, total / 2).sqrt() / LAPLACIAN_MAD
}

/// The noise level the rules read: [`pixel_noise`] times `noise_gain`
/// ([`crate::config::DetectorConfig::gradient_noise_gain`]), the σ of one
/// component of Canny's gradient on pure noise.
pub fn noise_level(bins: &[u32], noise_gain: f64) -> f64 {
    noise_gain * pixel_noise(bins)
}

/// Twin of `edge_thresholds.wgsl`: the thresholds `rule` gives for an image
/// whose histograms are `bins`, its noise level read with `noise_gain`.
pub fn edge_thresholds(bins: &[u32], rule: &EdgeThresholds, noise_gain: f64) -> EdgeThresholdsUsed {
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
            let gradient = &bins[..BINS];
            let total: u64 = gradient.iter().map(|&c| c as u64).sum();
            let noise = noise_level(bins, noise_gain);
            let strong = ranked(gradient, upper_rank(total)).sqrt();
            let high = f64::max(noise_multiple * noise, contrast_fraction * strong);
            EdgeThresholdsUsed {
                low: low_ratio * high,
                high,
                noise_level: Some(noise),
            }
        }
    }
}
