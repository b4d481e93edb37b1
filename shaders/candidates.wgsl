// Paper §7 steps 2–3, the cheap half of the gate: the relative (and
// absolute) threshold, a margin at the border (replicated borders turn edges
// that leave the image at a slant into false corners) and the region of
// interest. Lists the pixels that pass, for gate.wgsl to judge by the edges
// (the host clears the survivors plane it writes into).
//
// The costly edge and angle gates run over this list, not over the plane:
// CPU drivers such as lavapipe run both sides of a branch under a lane mask,
// so a dense gate paid for its windows at every pixel. The list's order
// follows scheduling; no later stage depends on it.

@group(0) @binding(1) var<storage, read> cornerness: array<f32>;
// The order-preserving encoding written by reduce_max.wgsl.
@group(0) @binding(2) var<storage, read> maximum: array<u32>;
// The region of interest over the plane, a byte a pixel, four to a word.
@group(0) @binding(3) var<storage, read> roi: array<u32>;
@group(0) @binding(4) var<storage, read_write> candidate_count: atomic<u32>;
@group(0) @binding(5) var<storage, read_write> candidates: array<u32>;

fn allowed(i: u32) -> bool {
    return ((roi[i / 4u] >> ((i % 4u) * 8u)) & 0xffu) != 0u;
}

fn decode_ordered(encoded: u32) -> f32 {
    if (encoded & 0x80000000u) != 0u {
        return bitcast<f32>(encoded & 0x7fffffffu);
    }
    return bitcast<f32>(~encoded);
}

fn is_candidate(p: vec2<u32>, i: u32) -> bool {
    if params.masked != 0u && !allowed(i) {
        return false;
    }
    let encoded = maximum[0];
    if encoded == 0u {
        return false;
    }
    let max_response = decode_ordered(encoded);
    let response = cornerness[i];
    let threshold = max(params.threshold_relative * max_response, params.threshold_absolute);
    if !(max_response > 0.0 && response > 0.0 && response >= threshold) {
        return false;
    }
    let margin = i32(params.border_margin);
    let in_image = vec2<i32>(p) + vec2<i32>(i32(params.origin_x), i32(params.origin_y));
    let image_size = vec2<i32>(i32(params.image_width), i32(params.image_height));
    return all(in_image >= vec2<i32>(margin)) && all(in_image < image_size - margin);
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let i = id.y * params.width + id.x;
    if is_candidate(id.xy, i) {
        candidates[atomicAdd(&candidate_count, 1u)] = i;
    }
}
