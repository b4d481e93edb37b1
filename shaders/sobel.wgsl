// Canny, step 2: the Sobel gradient (∂/∂column, ∂/∂row) of the smoothed
// image, divided by 8 so that it is in grey levels per pixel.
//
// The smoothed image is laid out four pixels to a vec4 (rows `padded_width`
// long, the padding repeating each row's last pixel; see gaussian.wgsl); the
// gradient a vec2 a pixel, rows `width` long. Each invocation writes 4
// columns of OUTPUTS consecutive rows, from 3 vec4 loads a row: on CPU
// drivers a pass costs its invocations and its loads, lane by lane.

const OUTPUTS: u32 = 4u;

@group(0) @binding(1) var<storage, read> smoothed: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> gradient: array<vec2<f32>>;

// Columns x0 − 1 ..= x0 + 4 of row `y`, clamped to the plane.
fn columns(y: i32, quad: u32, quads: u32) -> array<f32, 6> {
    let row = u32(clamp(y, 0, i32(params.height) - 1)) * quads;
    let centre = smoothed[row + quad];
    let west = smoothed[row + max(quad, 1u) - 1u].w;
    let east = smoothed[row + min(quad + 1u, quads - 1u)].x;
    // Past the row's end the padding already repeats its last pixel.
    return array<f32, 6>(
        select(west, centre.x, quad == 0u),
        centre.x,
        centre.y,
        centre.z,
        centre.w,
        select(east, centre.w, quad + 1u >= quads),
    );
}

fn sobel_at(above: array<f32, 6>, at: array<f32, 6>, below: array<f32, 6>, k: u32) -> vec2<f32> {
    let gx = (above[k + 2u] + 2.0 * at[k + 2u] + below[k + 2u])
        - (above[k] + 2.0 * at[k] + below[k]);
    let gy = (below[k] + 2.0 * below[k + 1u] + below[k + 2u])
        - (above[k] + 2.0 * above[k + 1u] + above[k + 2u]);
    return vec2<f32>(gx, gy) / 8.0;
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let quads = params.padded_width / 4u;
    let x0 = 4u * id.x;
    let first = id.y * OUTPUTS;
    if id.x >= quads || first >= params.height {
        return;
    }
    var above = columns(i32(first) - 1, id.x, quads);
    var at = columns(i32(first), id.x, quads);
    for (var o = 0u; o < OUTPUTS; o++) {
        let below = columns(i32(first + o) + 1, id.x, quads);
        if first + o < params.height {
            let out = (first + o) * params.width + x0;
            if x0 + 3u < params.width {
                for (var k = 0u; k < 4u; k++) {
                    gradient[out + k] = sobel_at(above, at, below, k);
                }
            } else {
                for (var k = 0u; x0 + k < params.width; k++) {
                    gradient[out + k] = sobel_at(above, at, below, k);
                }
            }
        }
        above = at;
        at = below;
    }
}
