// Paper §7 steps 2–3, the cheap half of the gate: the relative (and
// absolute) threshold, a margin at the border (replicated borders turn edges
// that leave the image at a slant into false corners) and the region of
// interest. Lists the pixels that pass, for gate.wgsl to judge by the edges
// (the host clears the survivors plane it writes into).
//
// The costly edge and angle gates run over this list, not over the plane:
// CPU drivers such as lavapipe run both sides of a branch under a lane mask,
// so a dense gate paid for its windows at every pixel. The list's order
// follows scheduling; no later stage depends on it. Each invocation judges 4
// pixels of a row and takes their places in the list with one atomic: on
// CPU drivers a pass costs its invocations and its atomics, lane by lane, and
// one counter for the whole plane is contended by every core.

@group(0) @binding(1) var<storage, read> cornerness: array<f32>;
// The maximum, as `ordered` (params.wgsl) encodes it.
@group(0) @binding(2) var<storage, read> maximum: array<u32>;
// The region of interest over the plane, a byte a pixel, four to a word.
@group(0) @binding(3) var<storage, read> roi: array<u32>;
@group(0) @binding(4) var<storage, read_write> candidate_count: atomic<u32>;
@group(0) @binding(5) var<storage, read_write> candidates: array<u32>;

// Whether pixel `p` (index `i`) passes, given the strongest response and
// the threshold that follows from it.
fn is_candidate(p: vec2<u32>, i: u32, max_response: f32, threshold: f32) -> bool {
    if params.masked != 0u && !roi_allows(roi[i / 4u], i) {
        return false;
    }
    let response = cornerness[i];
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
    let x0 = 4u * id.x;
    if x0 >= params.width || id.y >= params.height {
        return;
    }
    // 0: the reduction saw no pixel.
    let encoded = maximum[0];
    if encoded == 0u {
        return;
    }
    let max_response = decode_ordered(encoded);
    let threshold = max(params.threshold_relative * max_response, params.threshold_absolute);
    let first = id.y * params.width + x0;
    let pixels = min(params.width - x0, 4u);
    var listed = vec4<bool>(false);
    for (var k = 0u; k < pixels; k++) {
        listed[k] = is_candidate(vec2<u32>(x0 + k, id.y), first + k, max_response, threshold);
    }
    let count = dot(select(vec4<u32>(0u), vec4<u32>(1u), listed), vec4<u32>(1u));
    if count == 0u {
        return;
    }
    var at = atomicAdd(&candidate_count, count);
    for (var k = 0u; k < 4u; k++) {
        if listed[k] {
            candidates[at] = first + k;
            at++;
        }
    }
}
