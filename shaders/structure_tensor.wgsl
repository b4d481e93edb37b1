// Corner evidence, first half (issue 9): the products of the Canny gradient,
// (gx², gx·gy, gy²), under the normalised Gaussian window along rows, over
// clamped pixels, into `rows`. evidence.wgsl sums them along columns.
// Twin: `reference::structure_tensor::structure_tensor_rows`.
//
// `rows` holds four pixels to a group of three vec4s, (xx, xy, yy) of
// pixels x0 … x0 + 3, in rows of `padded_width / 4` groups; each invocation
// writes one group from one window of gradient loads: on CPU drivers a pass
// costs its invocations and its loads and stores, lane by lane, and a vec4
// costs about what one pixel did.

// The window's radius (the host writes it, and the window's weights).
const RADIUS: u32 = 4u;
const SPAN: u32 = 4u + 2u * RADIUS;
const WINDOW = array<f32, 9>(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);

@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> rows: array<vec4<f32>>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let quads = params.padded_width / 4u;
    let x0 = 4u * id.x;
    if id.x >= quads || id.y >= params.height {
        return;
    }
    let row = id.y * params.width;
    var products: array<vec3<f32>, SPAN>;
    for (var k = 0u; k < SPAN; k++) {
        let x = u32(clamp(i32(x0 + k) - i32(RADIUS), 0, i32(params.width) - 1));
        let g = gradient[row + x];
        products[k] = vec3<f32>(g.x * g.x, g.x * g.y, g.y * g.y);
    }
    var xx = vec4<f32>(0.0);
    var xy = vec4<f32>(0.0);
    var yy = vec4<f32>(0.0);
    for (var o = 0u; o < 4u; o++) {
        var sum = vec3<f32>(0.0);
        for (var j = 0u; j <= 2u * RADIUS; j++) {
            sum += WINDOW[j] * products[o + j];
        }
        xx[o] = sum.x;
        xy[o] = sum.y;
        yy[o] = sum.z;
    }
    let group = 3u * (id.y * quads + id.x);
    rows[group] = xx;
    rows[group + 1u] = xy;
    rows[group + 2u] = yy;
}
