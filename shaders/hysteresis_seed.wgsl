// Canny, step 4, first half: list the weak edge pixels (1), the only ones
// hysteresis can change. The list's order follows scheduling; hysteresis
// reaches the same fixed point in any order.

const WEAK: u32 = 1u;

@group(0) @binding(1) var<storage, read> classes: array<u32>;
@group(0) @binding(2) var<storage, read_write> weak_count: atomic<u32>;
@group(0) @binding(3) var<storage, read_write> weak_pixels: array<u32>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let pixel = id.y * params.width + id.x;
    if classes[pixel] == WEAK {
        weak_pixels[atomicAdd(&weak_count, 1u)] = pixel;
    }
}
