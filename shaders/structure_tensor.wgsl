// Corner evidence, first half (issue 9): the products of the Canny gradient,
// (gx², gx·gy, gy²), under the normalised Gaussian window along rows, over
// clamped pixels, into `rows`. evidence.wgsl sums them along columns.
// Twin: `reference::structure_tensor::structure_tensor_rows`.

// The window's radius and the pixels each invocation writes along its row
// (the host writes both, and the window's weights: one window of loads
// serves OUTPUTS pixels, as in gaussian.wgsl).
const RADIUS: u32 = 4u;
const OUTPUTS: u32 = 4u;
const SPAN: u32 = OUTPUTS + 2u * RADIUS;
const WINDOW = array<f32, 9>(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);

@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> rows: array<vec4<f32>>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let first = id.x * OUTPUTS;
    if first >= params.width || id.y >= params.height {
        return;
    }
    let row = id.y * params.width;
    var products: array<vec3<f32>, SPAN>;
    for (var k = 0u; k < SPAN; k++) {
        let x = u32(clamp(i32(first + k) - i32(RADIUS), 0, i32(params.width) - 1));
        let g = gradient[row + x];
        products[k] = vec3<f32>(g.x * g.x, g.x * g.y, g.y * g.y);
    }
    for (var o = 0u; o < OUTPUTS; o++) {
        if first + o < params.width {
            var sum = vec3<f32>(0.0);
            for (var j = 0u; j <= 2u * RADIUS; j++) {
                sum += WINDOW[j] * products[o + j];
            }
            rows[row + first + o] = vec4<f32>(sum, 0.0);
        }
    }
}
