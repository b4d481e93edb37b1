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
// With max_corners (src/shared/strongest.rs): COUNT true adds each pixel
// that passes to the histogram of responses (keyed as the gradient
// histogram is: the f32 bits shifted right by KEY_SHIFT, so keys order as
// the floats do) instead of listing it, for strongest.wgsl to find the cut
// from; COUNT false lists only the pixels at or above the cut (0: all).
override COUNT: bool;
@group(0) @binding(6) var<storage, read_write> response_histogram: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read> cut: array<f32>;

struct Passing {
    listed: vec4<bool>,
    response: vec4<f32>,
}

// Which of the four pixels of row `y` from column `x0` pass, given the
// strongest response and the threshold that follows from it. The four are
// judged side by side, without a loop or a branch: on CPU drivers a loop
// whose bound varies keeps its per-pixel results in memory, and a branch
// costs both sides.
fn candidates_of(x0: u32, y: u32, max_response: f32, threshold: f32) -> Passing {
    let wanted = vec4<u32>(x0) + vec4<u32>(0u, 1u, 2u, 3u);
    let last = params.width - 1u;
    // Columns past the row's end read its last pixel, and are dropped.
    let columns = min(wanted, vec4<u32>(last));
    let row = y * params.width;
    let i = vec4<u32>(row) + columns;
    let response = vec4<f32>(cornerness[i.x], cornerness[i.y], cornerness[i.z], cornerness[i.w]);
    var listed = (wanted <= vec4<u32>(last)) & (response > vec4<f32>(0.0)) & (response >= vec4<f32>(threshold));
    listed &= vec4<bool>(max_response > 0.0);
    let margin = i32(params.border_margin);
    let image_x = vec4<i32>(columns) + vec4<i32>(i32(params.origin_x));
    let image_y = i32(y) + i32(params.origin_y);
    listed &= (image_x >= vec4<i32>(margin)) & (image_x < vec4<i32>(i32(params.image_width) - margin));
    listed &= vec4<bool>(image_y >= margin && image_y < i32(params.image_height) - margin);
    if params.masked != 0u {
        let allowed = vec4<bool>(
            roi_allows(roi[i.x / 4u], i.x),
            roi_allows(roi[i.y / 4u], i.y),
            roi_allows(roi[i.z / 4u], i.z),
            roi_allows(roi[i.w / 4u], i.w),
        );
        listed &= allowed;
    }
    return Passing(listed, response);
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
    var threshold = max(params.threshold_relative * max_response, params.threshold_absolute);
    if !COUNT {
        threshold = max(threshold, cut[0]);
    }
    let first = id.y * params.width + x0;
    let passing = candidates_of(x0, id.y, max_response, threshold);
    let listed = passing.listed;
    if COUNT {
        for (var k = 0u; k < 4u; k++) {
            if listed[k] {
                atomicAdd(&response_histogram[bitcast<u32>(passing.response[k]) >> KEY_SHIFT], 1u);
            }
        }
        return;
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
