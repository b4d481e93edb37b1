// Canny, step 4, first half, where the edge classes come from elsewhere
// (tiles, whose classes the host writes, and runs that go on from the host):
// list the weak edge pixels (1), the only ones hysteresis can change. A
// whole run lists them in canny_nms.wgsl instead, as it classifies them. The
// list's order follows scheduling; hysteresis reaches the same fixed point in
// any order. Four pixels of a row an invocation, with one atomic, as in
// canny_nms.wgsl.

const WEAK: u32 = 1u;

@group(0) @binding(1) var<storage, read> classes: array<u32>;
@group(0) @binding(2) var<storage, read_write> weak_count: atomic<u32>;
@group(0) @binding(3) var<storage, read_write> weak_pixels: array<u32>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let x0 = 4u * id.x;
    if x0 >= params.width || id.y >= params.height {
        return;
    }
    let first = id.y * params.width + x0;
    let pixels = min(params.width - x0, 4u);
    var weak = vec4<bool>(false);
    for (var k = 0u; k < pixels; k++) {
        weak[k] = classes[first + k] == WEAK;
    }
    let count = dot(select(vec4<u32>(0u), vec4<u32>(1u), weak), vec4<u32>(1u));
    if count == 0u {
        return;
    }
    var at = atomicAdd(&weak_count, count);
    for (var k = 0u; k < 4u; k++) {
        if weak[k] {
            weak_pixels[at] = first + k;
            at++;
        }
    }
}
