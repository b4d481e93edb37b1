// With `max_corners`, only the strongest of the gate's survivors go on to
// suppression and refinement (why, and the fallback: `src/shared/strongest.rs`).
// Two passes of this file, by FIND_CUT:
// - false: each survivor on the candidates' list within the core adds one
//   to the histogram of responses, keyed as the gradient histogram is (the
//   f32 bits shifted right by KEY_SHIFT: keys order as the floats do).
// - true: one invocation finds the highest key whose bin and those above
//   hold at least `params.strongest_wanted` survivors and writes that key's
//   lower edge as the cut select.wgsl reads. The cut is 0 (nothing cut)
//   where nothing is wanted (tiles, and a run again without it), where all
//   the survivors are fewer than wanted, or where no survivor lies below.

override FIND_CUT: bool;

@group(0) @binding(1) var<storage, read> survivors: array<f32>;
@group(0) @binding(2) var<storage, read> candidate_count: array<u32>;
@group(0) @binding(3) var<storage, read> candidates: array<u32>;
@group(0) @binding(4) var<storage, read_write> histogram: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> cut: array<f32>;

fn find_cut() -> f32 {
    let wanted = params.strongest_wanted;
    if wanted == 0u {
        return 0.0;
    }
    var above = 0u;
    var key = BINS;
    for (var k = BINS; k > 0u; k--) {
        above += atomicLoad(&histogram[k - 1u]);
        if above >= wanted {
            key = k - 1u;
            break;
        }
    }
    if key == BINS {
        return 0.0;
    }
    for (var k = 0u; k < key; k++) {
        if atomicLoad(&histogram[k]) > 0u {
            return bitcast<f32>(key << KEY_SHIFT);
        }
    }
    return 0.0;
}

@compute @workgroup_size(LIST_GROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    if FIND_CUT {
        if id.x == 0u {
            cut[0] = find_cut();
        }
        return;
    }
    let listed = candidate_count[0];
    for (var k = id.x; k < listed; k += groups.x * LIST_GROUP) {
        let i = candidates[k];
        let p = vec2<u32>(i % params.width, i / params.width);
        let in_core = p.x >= params.core_x0 && p.y >= params.core_y0 && p.x < params.core_x1 && p.y < params.core_y1;
        let response = survivors[i];
        if in_core && response > 0.0 {
            atomicAdd(&histogram[bitcast<u32>(response) >> KEY_SHIFT], 1u);
        }
    }
}
