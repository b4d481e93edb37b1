// Canny's adaptive thresholds, first half: the histogram of |g|² over the
// plane's core, keyed by the top bits of its f32 pattern (bins of equal
// relative width, see `reference::gradient_histogram`). Counts add up
// across calls until the host clears them, so the tiles of one image build
// one histogram.
//
// It counts every other pixel along rows and down columns, those at even
// coordinates of the whole image: its cost is one atomic a pixel counted
// (on lavapipe 10–18 ns each, the pass's whole cost), and the quantiles of
// a quarter of the pixels are close to those of all of them (the
// benchmark's F1 at default moved by at most 0.002: BENCHMARKS.md, Speed).

const KEY_SHIFT: u32 = 16u;

@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> histogram: array<atomic<u32>>;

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
}
