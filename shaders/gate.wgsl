// Paper §7 steps 2–5: relative (and absolute) threshold, non-maximum
// suppression of the cornerness, edge gating, gradient-angle gating, then
// compaction of the survivors into a list with an atomic counter. The list's
// order depends on scheduling; the host sorts it.

struct Params {
    width: u32,
    height: u32,
    edge_radius: u32,
    nms_radius: u32,
    threshold_relative: f32,
    threshold_absolute: f32,
    // cos² of the angle tolerance
    angle_cos2: f32,
    capacity: u32,
}

struct Corner {
    x: u32,
    y: u32,
    response: f32,
    corner_type: u32,
}

const STRONG_EDGE: u32 = 2u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> cornerness: array<f32>;
@group(0) @binding(2) var<storage, read> corner_type: array<u32>;
// The order-preserving encoding written by reduce_max.wgsl.
@group(0) @binding(3) var<storage, read> maximum: array<u32>;
@group(0) @binding(4) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> edges: array<u32>;
@group(0) @binding(6) var<storage, read_write> count: atomic<u32>;
@group(0) @binding(7) var<storage, read_write> corners: array<Corner>;

fn decode_ordered(encoded: u32) -> f32 {
    if (encoded & 0x80000000u) != 0u {
        return bitcast<f32>(encoded & 0x7fffffffu);
    }
    return bitcast<f32>(~encoded);
}

fn inside(p: vec2<i32>) -> bool {
    return p.x >= 0 && p.y >= 0 && p.x < i32(params.width) && p.y < i32(params.height);
}

fn index(p: vec2<i32>) -> u32 {
    return u32(p.y) * params.width + u32(p.x);
}

fn is_edge(p: vec2<i32>) -> bool {
    return inside(p) && edges[index(p)] == STRONG_EDGE;
}

fn similar_direction(a: vec2<f32>, b: vec2<f32>) -> bool {
    let d = dot(a, b);
    return d > 0.0 && d * d >= params.angle_cos2 * dot(a, a) * dot(b, b);
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let encoded = maximum[0];
    if encoded == 0u {
        return;
    }
    let max_response = decode_ordered(encoded);
    let p = vec2<i32>(id.xy);
    let me = index(p);
    let response = cornerness[me];
    let threshold = max(params.threshold_relative * max_response, params.threshold_absolute);
    if !(max_response > 0.0 && response > 0.0 && response >= threshold) {
        return;
    }
    let nms = i32(params.nms_radius);
    for (var dy = -nms; dy <= nms; dy++) {
        for (var dx = -nms; dx <= nms; dx++) {
            let q = p + vec2<i32>(dx, dy);
            if inside(q) {
                let other = cornerness[index(q)];
                if other > response || (other == response && index(q) < me) {
                    return;
                }
            }
        }
    }
    let er = i32(params.edge_radius);
    var near_edge = false;
    for (var dy = -er; dy <= er; dy++) {
        for (var dx = -er; dx <= er; dx++) {
            near_edge = near_edge || is_edge(p + vec2<i32>(dx, dy));
        }
    }
    if !near_edge {
        return;
    }
    let own = gradient[me];
    var straight = 0u;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = p + vec2<i32>(dx, dy);
            if (dx != 0 || dy != 0) && is_edge(q) && similar_direction(own, gradient[index(q)]) {
                straight += 1u;
            }
        }
    }
    if straight >= 2u {
        return;
    }
    let slot = atomicAdd(&count, 1u);
    if slot < params.capacity {
        corners[slot] = Corner(id.x, id.y, response, corner_type[me]);
    }
}
