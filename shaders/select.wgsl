// Paper §7 step 5 and what every user expects beyond it: non-maximum
// suppression among the gate's survivors over a square radius (a survivor
// falls only to one that beats it: equal responses do not suppress each
// other, so no tie depends on the scan's direction), then compaction into a list with an atomic counter. The list's
// order depends on scheduling; the host sorts it. On a tile, only the core is
// listed and coordinates are the whole image's, so tiles add up to the
// untiled result.

struct Params {
    // this run's plane (the whole image, or a tile with its apron)
    width: u32,
    height: u32,
    // the plane's place in the whole image
    origin_x: u32,
    origin_y: u32,
    image_width: u32,
    capacity: u32,
    // the part of the plane whose corners are listed: [x0, x1) × [y0, y1)
    core_x0: u32,
    core_y0: u32,
    core_x1: u32,
    core_y1: u32,
    _pad0: u32,
    _pad1: u32,
}

struct Corner {
    x: f32,
    y: f32,
    response: f32,
    corner_type: u32,
}

// Suppression radius.
override NMS_RADIUS: u32;

// The tie rule of `symmetry::beats`: `a` exceeds `b` by more than the tie
// tolerance, so values that differ by rounding alone are equal.
override TIE_TOLERANCE: f32;

fn beats(a: f32, b: f32) -> bool {
    return a > b * (1.0 + TIE_TOLERANCE);
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> survivors: array<f32>;
@group(0) @binding(2) var<storage, read> corner_type: array<u32>;
@group(0) @binding(3) var<storage, read_write> count: atomic<u32>;
@group(0) @binding(4) var<storage, read_write> corners: array<Corner>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x < params.core_x0 || id.y < params.core_y0 || id.x >= params.core_x1 || id.y >= params.core_y1 {
        return;
    }
    let local_index = id.y * params.width + id.x;
    let response = survivors[local_index];
    if response <= 0.0 {
        return;
    }
    let radius = i32(NMS_RADIUS);
    let p = vec2<i32>(id.xy);
    for (var dy = -radius; dy <= radius; dy++) {
        for (var dx = -radius; dx <= radius; dx++) {
            let q = p + vec2<i32>(dx, dy);
            if q.x >= 0 && q.y >= 0 && q.x < i32(params.width) && q.y < i32(params.height) {
                let other = survivors[u32(q.y) * params.width + u32(q.x)];
                if beats(other, response) {
                    return;
                }
            }
        }
    }
    let slot = atomicAdd(&count, 1u);
    if slot < params.capacity {
        let x = f32(id.x + params.origin_x);
        let y = f32(id.y + params.origin_y);
        corners[slot] = Corner(x, y, response, corner_type[local_index]);
    }
}
