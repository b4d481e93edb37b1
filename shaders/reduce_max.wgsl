// The global maximum of the cornerness, for the relative threshold (paper §7
// step 2): a tree reduction per workgroup, then one atomicMax per workgroup on
// an order-preserving u32 encoding of f32 (0 means "no value yet").

struct Params {
    count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

const WORKGROUP: u32 = 256u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> cornerness: array<f32>;
@group(0) @binding(2) var<storage, read_write> maximum: atomic<u32>;

var<workgroup> partial: array<f32, WORKGROUP>;

// Larger floats map to larger unsigned integers; every float maps above 0.
fn ordered(value: f32) -> u32 {
    let bits = bitcast<u32>(value);
    if (bits & 0x80000000u) != 0u {
        return ~bits;
    }
    return bits | 0x80000000u;
}

@compute @workgroup_size(256)
fn main(
    @builtin(global_invocation_id) global_id: vec3<u32>,
    @builtin(local_invocation_index) local: u32,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let stride = groups.x * WORKGROUP;
    var best = bitcast<f32>(0xff800000u); // −∞
    for (var i = global_id.x; i < params.count; i += stride) {
        best = max(best, cornerness[i]);
    }
    partial[local] = best;
    workgroupBarrier();
    for (var half = WORKGROUP / 2u; half > 0u; half /= 2u) {
        if local < half {
            partial[local] = max(partial[local], partial[local + half]);
        }
        workgroupBarrier();
    }
    if local == 0u && params.count > 0u {
        atomicMax(&maximum, ordered(partial[0]));
    }
}
