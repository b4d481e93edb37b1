// Canny's adaptive thresholds, second half (`EdgeThresholds::Adaptive`, twin
// `reference::edge_thresholds::edge_thresholds`): the median and the 99th
// percentile of |g|² from the histogram, interpolated inside their bins;
// the noise level is the median |g| over sqrt(2 ln 2); high =
// max(NOISE_MULTIPLE · noise, CONTRAST_FRACTION · |g|₉₉), low = LOW_RATIO ·
// high. With absolute thresholds (ADAPTIVE false) it runs only for the
// evidence floor, which follows the noise level: the host's low and high
// stay. One invocation: the histogram is small, and this runs once an image.

override ADAPTIVE: bool;

override NOISE_MULTIPLE: f32;
override CONTRAST_FRACTION: f32;
override LOW_RATIO: f32;

const KEY_SHIFT: u32 = 16u;
const BINS: u32 = 32768u;
const RAYLEIGH_MEDIAN: f32 = 1.1774100225;

@group(0) @binding(1) var<storage, read> histogram: array<u32>;
// (low, high, noise level, 0)
@group(0) @binding(2) var<storage, read_write> thresholds: vec4<f32>;

// The value of rank `rank` inside bin `key`, `below` values lying lower.
fn interpolated(key: u32, below: u32, count: u32, rank: u32) -> f32 {
    let low = bitcast<f32>(key << KEY_SHIFT);
    let high = bitcast<f32>((key + 1u) << KEY_SHIFT);
    let fraction = f32(rank - below) / f32(count);
    return low + fraction * (high - low);
}

@compute @workgroup_size(1)
fn main() {
    var total = 0u;
    for (var k = 0u; k < BINS; k++) {
        total += histogram[k];
    }
    let median_rank = total / 2u;
    let upper_rank = max(total - total / 100u, 1u) - 1u;
    var median = 0.0;
    var upper = 0.0;
    var below = 0u;
    for (var k = 0u; k < BINS; k++) {
        let count = histogram[k];
        if count == 0u {
            continue;
        }
        if below <= median_rank && median_rank < below + count {
            median = interpolated(k, below, count, median_rank);
        }
        if below <= upper_rank && upper_rank < below + count {
            upper = interpolated(k, below, count, upper_rank);
            break;
        }
        below += count;
    }
    let noise = sqrt(median) / RAYLEIGH_MEDIAN;
    if !ADAPTIVE {
        thresholds = vec4<f32>(thresholds.x, thresholds.y, noise, 0.0);
        return;
    }
    let high = max(NOISE_MULTIPLE * noise, CONTRAST_FRACTION * sqrt(upper));
    thresholds = vec4<f32>(LOW_RATIO * high, high, noise, 0.0);
}
