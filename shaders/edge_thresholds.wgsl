// Canny's adaptive thresholds and the noise level, second half
// (`EdgeThresholds::Adaptive`, twin `reference::edge_thresholds::edge_thresholds`):
// the 99th percentile of |g|² from the first histogram, and the median of
// (N * I)² from the second (see gradient_histogram.wgsl), interpolated
// inside their bins. The pixel noise is median |N * I| / (6 · 0.6745)
// (Immerkær's mask has gain 6 on white noise, and 0.6745 σ is the median
// of |x| for x of σ); the noise level is that times the σ of one component
// of Canny's gradient per unit of pixel noise (the Gaussian and Sobel
// kernels' L2 norm, `DetectorConfig::gradient_noise_gain`), so that on pure
// noise it is the σ of the gradient's components, the rules' unit; the
// host folds both factors into NOISE_SCALE.
// high = max(NOISE_MULTIPLE · noise, CONTRAST_FRACTION · |g|₉₉), low =
// LOW_RATIO · high. With absolute thresholds (ADAPTIVE false) it runs only
// for the evidence floor, which follows the noise level: the host's low and
// high stay. One invocation: the histograms are small, and this runs once
// an image.

override ADAPTIVE: bool;

override NOISE_MULTIPLE: f32;
override CONTRAST_FRACTION: f32;
override LOW_RATIO: f32;
// gradient_noise_gain / (6 · Φ⁻¹(3/4)): from median |N * I| to the
// noise level.
override NOISE_SCALE: f32;

@group(0) @binding(1) var<storage, read> histogram: array<u32>;
// (low, high, noise level, 0)
@group(0) @binding(2) var<storage, read_write> thresholds: vec4<f32>;

fn bin_low(key: u32) -> f32 {
    return bitcast<f32>(key << KEY_SHIFT);
}

// The value of rank `rank` inside bin `key`, `below` values lying lower.
fn interpolated(key: u32, below: u32, count: u32, rank: u32) -> f32 {
    let low = bin_low(key);
    let high = bin_low(key + 1u);
    let fraction = f32(rank - below) / f32(count);
    return low + fraction * (high - low);
}

// Two walks over the bins, no more: on lavapipe (Mesa, wgpu's loop
// bounding off) we saw this shader's loads read zeros once its loops had
// run about 65536 iterations in all (three walks of 32768 did), so the rank
// searches of both histograms share the second walk.
//
// The noise's rank is spread over its bin's share of the gaps to the
// occupied bins either side: for an image of whole grey levels N * I is
// whole, each value a bin with empty bins between, and spreading only
// inside the bin would read the median as a whole number (6 % off at σ 2).
@compute @workgroup_size(1)
fn main() {
    var total = 0u;
    var noise_total = 0u;
    for (var k = 0u; k < BINS; k++) {
        total += histogram[k];
        noise_total += histogram[BINS + k];
    }
    let upper_rank = max(total - total / 100u, 1u) - 1u;
    let noise_rank = noise_total / 2u;
    var upper = 0.0;
    var below = 0u;
    // The noise's walk: the bin holding its rank, the occupied ones either
    // side, the count below it.
    var noise_below = 0u;
    var previous = BINS;
    var key = BINS;
    var key_below = 0u;
    var key_count = 1u;
    var next = BINS;
    for (var k = 0u; k < BINS; k++) {
        let count = histogram[k];
        if below <= upper_rank && upper_rank < below + count {
            upper = interpolated(k, below, count, upper_rank);
        }
        below += count;
        let noise_count = histogram[BINS + k];
        if noise_count != 0u {
            if key < BINS {
                if next == BINS {
                    next = k;
                }
            } else if noise_rank < noise_below + noise_count {
                key = k;
                key_below = noise_below;
                key_count = noise_count;
            } else {
                noise_below += noise_count;
                previous = k;
            }
        }
    }
    var noise = 0.0;
    if key < BINS {
        var low = bin_low(key);
        if previous < BINS {
            low = 0.5 * (bin_low(previous + 1u) + low);
        }
        var high = bin_low(key + 1u);
        if next < BINS {
            high = 0.5 * (high + bin_low(next));
        }
        let fraction = (f32(noise_rank - key_below) + 0.5) / f32(key_count);
        noise = NOISE_SCALE * sqrt(low + fraction * (high - low));
    }
    if !ADAPTIVE {
        thresholds = vec4<f32>(thresholds.x, thresholds.y, noise, 0.0);
        return;
    }
    let high = max(NOISE_MULTIPLE * noise, CONTRAST_FRACTION * sqrt(upper));
    thresholds = vec4<f32>(LOW_RATIO * high, high, noise, 0.0);
}
