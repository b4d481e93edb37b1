// Canny, step 4: hysteresis. Weak edges (1) 8-connected to strong ones (2)
// become strong. A workgroup whose 16×16 pixels hold no weak edge returns at
// once; the others load their tile with a one-pixel halo, propagate inside it
// until nothing changes, write back and raise `changed`. The host dispatches
// again until a pass changes nothing: the result is the unique fixed point
// whatever the order, so there is no iteration cap.
//
// Tiles read their halo while neighbouring tiles may promote it: a race, but
// only ever from 1 to 2 on whole words, so a read sees either value and a
// missed promotion is caught by the next pass.

struct Params {
    width: u32,
    height: u32,
    _pad0: u32,
    _pad1: u32,
}

const SIDE: u32 = 18u;
const TILE_LEN: u32 = 324u;
const WEAK: u32 = 1u;
const STRONG: u32 = 2u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read_write> classes: array<u32>;
@group(0) @binding(2) var<storage, read_write> changed: atomic<u32>;

var<workgroup> tile: array<u32, TILE_LEN>;
var<workgroup> flag: u32;

@compute @workgroup_size(16, 16)
fn main(
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(local_invocation_id) local: vec3<u32>,
    @builtin(local_invocation_index) local_index: u32,
) {
    let pixel = group.xy * 16u + local.xy;
    let inside = pixel.x < params.width && pixel.y < params.height;
    let me_global = pixel.y * params.width + pixel.x;
    var mine = 0u;
    if inside {
        mine = classes[me_global];
    }
    if local_index == 0u {
        flag = 0u;
    }
    workgroupBarrier();
    if mine == WEAK {
        flag = 1u;
    }
    if workgroupUniformLoad(&flag) == 0u {
        return;
    }

    let origin = vec2<i32>(group.xy * 16u) - vec2<i32>(1, 1);
    for (var k = local_index; k < TILE_LEN; k += 256u) {
        let p = origin + vec2<i32>(i32(k % SIDE), i32(k / SIDE));
        var value = 0u;
        if p.x >= 0 && p.y >= 0 && p.x < i32(params.width) && p.y < i32(params.height) {
            value = classes[u32(p.y) * params.width + u32(p.x)];
        }
        tile[k] = value;
    }
    let me = (local.y + 1u) * SIDE + local.x + 1u;
    var promoted = false;
    loop {
        workgroupBarrier();
        if local_index == 0u {
            flag = 0u;
        }
        workgroupBarrier();
        if inside && tile[me] == WEAK {
            let strong = tile[me - SIDE - 1u] == STRONG || tile[me - SIDE] == STRONG
                || tile[me - SIDE + 1u] == STRONG || tile[me - 1u] == STRONG
                || tile[me + 1u] == STRONG || tile[me + SIDE - 1u] == STRONG
                || tile[me + SIDE] == STRONG || tile[me + SIDE + 1u] == STRONG;
            if strong {
                tile[me] = STRONG;
                flag = 1u;
                promoted = true;
            }
        }
        if workgroupUniformLoad(&flag) == 0u {
            break;
        }
    }
    if promoted {
        classes[me_global] = STRONG;
        atomicStore(&changed, 1u);
    }
}
