// Paper §7 step 5 and what every user expects beyond it: non-maximum
// suppression among the gate's survivors over a square radius (ties go to
// the earlier pixel in row-major order), then compaction into a list with an
// atomic counter. The list's order depends on scheduling; the host sorts it.

struct Params {
    width: u32,
    height: u32,
    _pad: u32,
    capacity: u32,
}

struct Corner {
    x: u32,
    y: u32,
    response: f32,
    corner_type: u32,
}

// Suppression radius.
override NMS_RADIUS: u32;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> survivors: array<f32>;
@group(0) @binding(2) var<storage, read> corner_type: array<u32>;
@group(0) @binding(3) var<storage, read_write> count: atomic<u32>;
@group(0) @binding(4) var<storage, read_write> corners: array<Corner>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let me = id.y * params.width + id.x;
    let response = survivors[me];
    if response <= 0.0 {
        return;
    }
    let radius = i32(NMS_RADIUS);
    let p = vec2<i32>(id.xy);
    for (var dy = -radius; dy <= radius; dy++) {
        for (var dx = -radius; dx <= radius; dx++) {
            let q = p + vec2<i32>(dx, dy);
            if q.x >= 0 && q.y >= 0 && q.x < i32(params.width) && q.y < i32(params.height) {
                let other_index = u32(q.y) * params.width + u32(q.x);
                let other = survivors[other_index];
                if other > response || (other == response && other_index < me) {
                    return;
                }
            }
        }
    }
    let slot = atomicAdd(&count, 1u);
    if slot < params.capacity {
        corners[slot] = Corner(id.x, id.y, response, corner_type[me]);
    }
}
