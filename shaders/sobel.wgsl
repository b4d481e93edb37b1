// Canny, step 2: the Sobel gradient (∂/∂column, ∂/∂row) of the smoothed
// image, divided by 8 so that it is in grey levels per pixel.

@group(0) @binding(1) var<storage, read> smoothed: array<f32>;
@group(0) @binding(2) var<storage, read_write> gradient: array<vec2<f32>>;

fn at(x: u32, y: u32, dx: i32, dy: i32) -> f32 {
    let c = clamp(i32(x) + dx, 0, i32(params.width) - 1);
    let r = clamp(i32(y) + dy, 0, i32(params.height) - 1);
    return smoothed[u32(r) * params.width + u32(c)];
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let x = id.x;
    let y = id.y;
    let gx = (at(x, y, 1, -1) + 2.0 * at(x, y, 1, 0) + at(x, y, 1, 1))
        - (at(x, y, -1, -1) + 2.0 * at(x, y, -1, 0) + at(x, y, -1, 1));
    let gy = (at(x, y, -1, 1) + 2.0 * at(x, y, 0, 1) + at(x, y, 1, 1))
        - (at(x, y, -1, -1) + 2.0 * at(x, y, 0, -1) + at(x, y, 1, -1));
    gradient[y * params.width + x] = vec2<f32>(gx, gy) / 8.0;
}
