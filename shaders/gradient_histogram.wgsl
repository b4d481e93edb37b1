// Canny's adaptive thresholds and the noise level, first half: two
// histograms over the plane's core, keyed by the top bits of their values'
// f32 patterns (bins of equal relative width, see
// `reference::gradient_histogram`), side by side in one buffer: bins
// [0, BINS) count |g|², bins [BINS, 2 BINS) count (N * I)², N Immerkær's
// 3×3 Laplacian difference [[1, -2, 1], [-2, 4, -2], [1, -2, 1]] over the
// decoded image. N cancels every plane and quadric patch of the image, so
// what it leaves is mostly the sensor noise, where |g|'s median on
// texture is the texture (BENCHMARKS.md, "Issue 27"). N is counted at the
// pixels whose image coordinates are multiples of 4 and whose 3×3 window
// lies inside the image.
// Counts add up across calls until the host clears them, so the tiles of
// one image build one pair of histograms.
//
// It counts every other pixel along rows and down columns, those at even
// coordinates of the whole image: its cost is one atomic per histogram a
// pixel counted (on lavapipe 10–18 ns each, the pass's whole cost), and
// the quantiles of a quarter of the pixels are close to those of all of
// them (the benchmark's F1 at default moved by at most 0.002: BENCHMARKS.md,
// Speed).

// Laid out four pixels to a vec4, rows `padded_width` long (decode.wgsl).
@group(0) @binding(1) var<storage, read> image: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> histogram: array<atomic<u32>>;

fn pixel(x: u32, y: u32) -> f32 {
    let i = y * params.padded_width + x;
    return image[i / 4u][i % 4u];
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let x = params.core_x0 + (params.origin_x + params.core_x0) % 2u + 2u * id.x;
    let y = params.core_y0 + (params.origin_y + params.core_y0) % 2u + 2u * id.y;
    if x >= params.core_x1 || y >= params.core_y1 {
        return;
    }
    let g = gradient[y * params.width + x];
    let key = bitcast<u32>(g.x * g.x + g.y * g.y) >> KEY_SHIFT;
    atomicAdd(&histogram[key], 1u);
    let ix = params.origin_x + x;
    let iy = params.origin_y + y;
    // Immerkær's mask at every other one of those pixels along rows and
    // down columns (image coordinates multiples of 4): its nine loads cost
    // more than the atomic (1080p: 94 against 90 ms for Sobel's on a busy
    // lavapipe, counting at every even pixel), and 130 000 values at 1080p
    // still give its median within a fraction of a percent.
    let counted = (ix % 4u) == 0u && (iy % 4u) == 0u;
    let inside = counted && ix >= 1u && iy >= 1u && ix + 1u < params.image_width
        && iy + 1u < params.image_height && x >= 1u && y >= 1u
        && x + 1u < params.width && y + 1u < params.height;
    if !inside {
        return;
    }
    // The twin's order: the three rows' [1, -2, 1] sums, then [1, -2, 1]
    // down them.
    let above = pixel(x - 1u, y - 1u) - 2.0 * pixel(x, y - 1u) + pixel(x + 1u, y - 1u);
    let middle = pixel(x - 1u, y) - 2.0 * pixel(x, y) + pixel(x + 1u, y);
    let below = pixel(x - 1u, y + 1u) - 2.0 * pixel(x, y + 1u) + pixel(x + 1u, y + 1u);
    let n = above - 2.0 * middle + below;
    atomicAdd(&histogram[BINS + (bitcast<u32>(n * n) >> KEY_SHIFT)], 1u);
}
