// The global maximum of the cornerness, for the relative threshold (paper §7
// step 2), over a rectangle of the plane (all of it, or a tile's core): a tree
// reduction per workgroup, then one atomicMax per workgroup on an
// order-preserving u32 encoding of f32 (`ordered`, 0 means "no value yet").
// With a region of interest, over its allowed pixels only (OpenCV's mask
// semantics: the relative threshold follows the strongest response where
// corners may be); a workgroup that sees none writes −∞. Where the evidence
// stage runs, it takes the maximum of its score itself, and this stage does
// not run.

const WORKGROUP: u32 = 256u;

@group(0) @binding(1) var<storage, read> cornerness: array<f32>;
@group(0) @binding(2) var<storage, read_write> maximum: atomic<u32>;
// The region of interest over the plane, a byte a pixel, four to a word.
@group(0) @binding(3) var<storage, read> roi: array<u32>;

var<workgroup> partial: array<f32, WORKGROUP>;

@compute @workgroup_size(256)
fn main(
    @builtin(global_invocation_id) global_id: vec3<u32>,
    @builtin(local_invocation_index) local: u32,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let stride = groups.x * WORKGROUP;
    // −∞, from a variable: WGSL rejects an infinity its constant
    // evaluation makes (the browser holds it to that; naga does not).
    var negative_infinity = 0xff800000u;
    var best = bitcast<f32>(negative_infinity);
    let core_width = params.core_x1 - params.core_x0;
    let count = core_width * (params.core_y1 - params.core_y0);
    for (var i = global_id.x; i < count; i += stride) {
        let x = params.core_x0 + i % core_width;
        let y = params.core_y0 + i / core_width;
        let pixel = y * params.width + x;
        if params.masked == 0u || roi_allows(roi[pixel / 4u], pixel) {
            best = max(best, cornerness[pixel]);
        }
    }
    partial[local] = best;
    workgroupBarrier();
    for (var half = WORKGROUP / 2u; half > 0u; half /= 2u) {
        if local < half {
            partial[local] = max(partial[local], partial[local + half]);
        }
        workgroupBarrier();
    }
    if local == 0u && count > 0u {
        atomicMax(&maximum, ordered(partial[0]));
    }
}
