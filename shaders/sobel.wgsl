// Canny, step 2: the Sobel gradient (∂/∂column, ∂/∂row) of the smoothed
// image, divided by 8 so that it is in grey levels per pixel.
//
// Each invocation writes OUTPUTS consecutive rows of one column from one
// window of loads (3 columns by OUTPUTS + 2 rows): CPU drivers run every
// load as scalar loads lane by lane, so loads are what a pass costs there.

const OUTPUTS: u32 = 4u;
const WINDOW: u32 = OUTPUTS + 2u;

@group(0) @binding(1) var<storage, read> smoothed: array<f32>;
@group(0) @binding(2) var<storage, read_write> gradient: array<vec2<f32>>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let x = id.x;
    let first = id.y * OUTPUTS;
    if x >= params.width || first >= params.height {
        return;
    }
    let last_column = i32(params.width) - 1;
    let left = u32(clamp(i32(x) - 1, 0, last_column));
    let right = u32(clamp(i32(x) + 1, 0, last_column));
    // Rows first − 1 ..= first + OUTPUTS, clamped.
    var west: array<f32, WINDOW>;
    var centre: array<f32, WINDOW>;
    var east: array<f32, WINDOW>;
    for (var k = 0u; k < WINDOW; k++) {
        let row = u32(clamp(i32(first + k) - 1, 0, i32(params.height) - 1)) * params.width;
        west[k] = smoothed[row + left];
        centre[k] = smoothed[row + x];
        east[k] = smoothed[row + right];
    }
    for (var o = 0u; o < OUTPUTS; o++) {
        if first + o < params.height {
            // Window rows o, o + 1, o + 2: above, at and below the output.
            let gx = (east[o] + 2.0 * east[o + 1u] + east[o + 2u])
                - (west[o] + 2.0 * west[o + 1u] + west[o + 2u]);
            let gy = (west[o + 2u] + 2.0 * centre[o + 2u] + east[o + 2u])
                - (west[o] + 2.0 * centre[o] + east[o]);
            gradient[(first + o) * params.width + x] = vec2<f32>(gx, gy) / 8.0;
        }
    }
}
