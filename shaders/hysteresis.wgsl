// Canny, step 4: hysteresis. Weak edges (1) 8-connected to strong ones (2)
// become strong. Each workgroup loads its 16×16 tile with a one-pixel halo,
// propagates inside it until nothing changes, then writes back and raises
// `changed`. The host dispatches again until a pass changes nothing: the
// result is the unique fixed point whatever the order, so there is no cap.

struct Params {
    width: u32,
    height: u32,
    _pad0: u32,
    _pad1: u32,
}

const SIDE: u32 = 18u;
const TILE_LEN: u32 = 324u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read_write> classes: array<atomic<u32>>;
@group(0) @binding(2) var<storage, read_write> changed: atomic<u32>;

var<workgroup> tile: array<atomic<u32>, TILE_LEN>;
var<workgroup> tile_changed: u32;
var<workgroup> tile_has_weak: u32;

@compute @workgroup_size(16, 16)
fn main(
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(local_invocation_id) local: vec3<u32>,
    @builtin(local_invocation_index) local_index: u32,
) {
    let origin = vec2<i32>(group.xy * 16u) - vec2<i32>(1, 1);
    if local_index == 0u {
        tile_has_weak = 0u;
    }
    workgroupBarrier();
    for (var k = local_index; k < TILE_LEN; k += 256u) {
        let p = origin + vec2<i32>(i32(k % SIDE), i32(k / SIDE));
        var value = 0u;
        if p.x >= 0 && p.y >= 0 && p.x < i32(params.width) && p.y < i32(params.height) {
            value = atomicLoad(&classes[u32(p.y) * params.width + u32(p.x)]);
        }
        atomicStore(&tile[k], value);
        if value == 1u {
            tile_has_weak = 1u;
        }
    }
    // Most tiles hold no weak edge at all: nothing to propagate.
    if workgroupUniformLoad(&tile_has_weak) == 0u {
        return;
    }
    let me = (local.y + 1u) * SIDE + local.x + 1u;
    let pixel = group.xy * 16u + local.xy;
    let inside = pixel.x < params.width && pixel.y < params.height;
    var promoted = false;
    loop {
        workgroupBarrier();
        if local_index == 0u {
            tile_changed = 0u;
        }
        workgroupBarrier();
        if inside && atomicLoad(&tile[me]) == 1u {
            var strong = false;
            for (var dy = 0u; dy < 3u; dy++) {
                for (var dx = 0u; dx < 3u; dx++) {
                    let k = me + dy * SIDE + dx - SIDE - 1u;
                    strong = strong || atomicLoad(&tile[k]) == 2u;
                }
            }
            if strong {
                atomicStore(&tile[me], 2u);
                tile_changed = 1u;
                promoted = true;
            }
        }
        if workgroupUniformLoad(&tile_changed) == 0u {
            break;
        }
    }
    if promoted {
        atomicStore(&classes[pixel.y * params.width + pixel.x], 2u);
        atomicStore(&changed, 1u);
    }
}
