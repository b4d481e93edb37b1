// Canny, step 4: hysteresis. A weak edge pixel next to a strong one becomes
// strong, in place, and the invocation that promoted it walks on
// along the chain of weak pixels, so one pass carries strength far. The
// host repeats passes over the weak pixels listed by canny_nms.wgsl,
// alternating the direction through the list, recorded ahead, all in one
// submit: a pass runs only if the one before it changed something (`go`,
// copied from `changed` before the pass), and the host adds passes only when
// the last one still changed something.
// The result is the unique fixed point whatever the order, so there is no
// iteration cap.
//
// Pixels read neighbours that other invocations may be promoting: a race,
// but only ever from 1 to 2 on whole words, so a read sees either value and a
// missed promotion is made by a later pass. No workgroup memory and no
// barriers: those are costly on CPU drivers.

// true: walk the list backwards (a pipeline each way).
override BACKWARDS: bool;

// The longest chain one invocation follows in a pass.
const WALK: u32 = 256u;
const NEIGHBOURS = array<vec2<i32>, 8>(
    vec2<i32>(-1, -1), vec2<i32>(0, -1), vec2<i32>(1, -1), vec2<i32>(-1, 0),
    vec2<i32>(1, 0), vec2<i32>(-1, 1), vec2<i32>(0, 1), vec2<i32>(1, 1),
);

@group(0) @binding(1) var<storage, read_write> classes: array<u32>;
@group(0) @binding(2) var<storage, read> weak_count: array<u32>;
@group(0) @binding(3) var<storage, read> weak_pixels: array<u32>;
@group(0) @binding(4) var<storage, read_write> changed: atomic<u32>;
// Whether the pass before this one changed anything (else: converged).
@group(0) @binding(5) var<storage, read> go: array<u32>;

fn is_strong(x: i32, y: i32) -> bool {
    if x < 0 || y < 0 || x >= i32(params.width) || y >= i32(params.height) {
        return false;
    }
    return classes[u32(y) * params.width + u32(x)] == STRONG_EDGE;
}

fn is_weak(p: vec2<i32>) -> bool {
    if p.x < 0 || p.y < 0 || p.x >= i32(params.width) || p.y >= i32(params.height) {
        return false;
    }
    return classes[u32(p.y) * params.width + u32(p.x)] == WEAK_EDGE;
}

// From a pixel just promoted, follow the chain of weak pixels for up to
// WALK steps, promoting each: a pass then carries strength along a chain
// whatever order the list is in. Where the chain branches, the other branch
// is left to other invocations and later passes.
fn walk_from(start: vec2<i32>) {
    var p = start;
    for (var step = 0u; step < WALK; step++) {
        var next = vec2<i32>(-1, -1);
        for (var k = 0u; k < 8u; k++) {
            let q = p + NEIGHBOURS[k];
            if next.x < 0 && is_weak(q) {
                next = q;
            }
        }
        if next.x < 0 {
            return;
        }
        classes[u32(next.y) * params.width + u32(next.x)] = STRONG_EDGE;
        p = next;
    }
}

@compute @workgroup_size(LIST_GROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    if go[0] == 0u {
        return;
    }
    let count = weak_count[0];
    let stride = groups.x * LIST_GROUP;
    for (var i = id.x; i < count; i += stride) {
        var k = i;
        if BACKWARDS {
            k = count - 1u - i;
        }
        let pixel = weak_pixels[k];
        if classes[pixel] == WEAK_EDGE {
            let x = i32(pixel % params.width);
            let y = i32(pixel / params.width);
            if is_strong(x - 1, y - 1) || is_strong(x, y - 1) || is_strong(x + 1, y - 1)
                || is_strong(x - 1, y) || is_strong(x + 1, y)
                || is_strong(x - 1, y + 1) || is_strong(x, y + 1) || is_strong(x + 1, y + 1) {
                classes[pixel] = STRONG_EDGE;
                atomicStore(&changed, 1u);
                walk_from(vec2<i32>(x, y));
            }
        }
    }
}
