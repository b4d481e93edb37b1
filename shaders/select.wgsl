// Paper §7 step 5 and what every user expects beyond it: non-maximum
// suppression among the gate's survivors (which are all on the candidate list
// of candidates.wgsl, the list this stage walks) over a disc (a survivor
// falls only to one that beats it: equal responses do not suppress each
// other, so no tie depends on the scan's direction), then compaction into a list with an atomic counter. The list's
// order depends on scheduling; the host sorts it. On a tile, only the core is
// listed and coordinates are the whole image's, so tiles add up to the
// untiled result.

struct Corner {
    x: f32,
    y: f32,
    response: f32,
    corner_type: u32,
}

// Suppression radius.
override NMS_RADIUS: u32;

@group(0) @binding(1) var<storage, read> survivors: array<f32>;
@group(0) @binding(2) var<storage, read> corner_type: array<u32>;
@group(0) @binding(3) var<storage, read> candidate_count: array<u32>;
@group(0) @binding(4) var<storage, read> candidates: array<u32>;
@group(0) @binding(5) var<storage, read_write> count: atomic<u32>;
@group(0) @binding(6) var<storage, read_write> corners: array<Corner>;

fn is_local_maximum(p: vec2<i32>, response: f32) -> bool {
    let radius = i32(NMS_RADIUS);
    for (var dy = -radius; dy <= radius; dy++) {
        for (var dx = -radius; dx <= radius; dx++) {
            let q = p + vec2<i32>(dx, dy);
            let within = dx * dx + dy * dy <= radius * radius;
            if within && q.x >= 0 && q.y >= 0 && q.x < i32(params.width) && q.y < i32(params.height) {
                let other = survivors[u32(q.y) * params.width + u32(q.x)];
                if beats(other, response) {
                    return false;
                }
            }
        }
    }
    return true;
}

@compute @workgroup_size(LIST_GROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let listed = candidate_count[0];
    for (var k = id.x; k < listed; k += groups.x * LIST_GROUP) {
        let i = candidates[k];
        let p = vec2<u32>(i % params.width, i / params.width);
        let response = survivors[i];
        let in_core = p.x >= params.core_x0 && p.y >= params.core_y0 && p.x < params.core_x1 && p.y < params.core_y1;
        if in_core && response > 0.0 && is_local_maximum(vec2<i32>(p), response) {
            let slot = atomicAdd(&count, 1u);
            if slot < params.corner_capacity {
                let x = f32(p.x + params.origin_x);
                let y = f32(p.y + params.origin_y);
                corners[slot] = Corner(x, y, response, corner_type[i]);
            }
        }
    }
}
