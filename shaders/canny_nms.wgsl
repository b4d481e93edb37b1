// Canny, step 3: non-maximum suppression across the edge and the double
// threshold, into the edge classes of the prelude (NOT_EDGE, WEAK_EDGE,
// STRONG_EDGE). The gradient direction is quantised to 0°, 45°, 90°, 135°;
// neither neighbour across the edge may beat a pixel (the prelude's tie
// rule), and it must beat one of them. Neighbours outside the image count
// as 0.
//
// It also lists the weak pixels, the only ones hysteresis can change (the
// list's order follows scheduling; hysteresis reaches the same fixed point in
// any order). Each invocation judges 4 pixels of a row and takes their places
// in the list with one atomic: on CPU drivers a pass costs its invocations
// and its atomics, lane by lane, and one counter for the whole plane is
// contended by every core. With CLASSIFY false it only lists the weak pixels
// of the classes as they are: for tiles, whose classes the host writes, and
// for runs that go on from the host, where the candidates have taken the
// list's place.

// true: classify, then list; false: list the classes as they are (a
// pipeline each).
override CLASSIFY: bool;

const TAN_22_5: f32 = 0.41421356237;

@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> classes: array<u32>;
// (low, high, …): edge_thresholds.wgsl's, or the absolute ones the host wrote.
@group(0) @binding(3) var<storage, read> thresholds: vec4<f32>;
@group(0) @binding(4) var<storage, read_write> weak_count: atomic<u32>;
@group(0) @binding(5) var<storage, read_write> weak_pixels: array<u32>;

fn magnitude_squared(column: i32, row: i32) -> f32 {
    if column < 0 || row < 0 || column >= i32(params.width) || row >= i32(params.height) {
        return 0.0;
    }
    let g = gradient[u32(row) * params.width + u32(column)];
    return g.x * g.x + g.y * g.y;
}

// The class of pixel `p`.
fn edge_class(p: vec2<i32>) -> u32 {
    let g = gradient[u32(p.y) * params.width + u32(p.x)];
    let m = g.x * g.x + g.y * g.y;
    let ax = abs(g.x);
    let ay = abs(g.y);
    var step: vec2<i32>;
    if ay <= TAN_22_5 * ax {
        step = vec2<i32>(1, 0);
    } else if ax <= TAN_22_5 * ay {
        step = vec2<i32>(0, 1);
    } else if g.x * g.y > 0.0 {
        step = vec2<i32>(1, 1);
    } else {
        step = vec2<i32>(1, -1);
    }
    let before = magnitude_squared(p.x - step.x, p.y - step.y);
    let after = magnitude_squared(p.x + step.x, p.y + step.y);
    // A local maximum across the edge, above at least one side: two equal
    // pixels astride an edge both count, whichever way the image is mirrored.
    if !beats(before, m) && !beats(after, m) && (beats(m, before) || beats(m, after)) {
        if m >= thresholds.y * thresholds.y {
            return STRONG_EDGE;
        } else if m >= thresholds.x * thresholds.x {
            return WEAK_EDGE;
        }
    }
    return NOT_EDGE;
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let x0 = 4u * id.x;
    if x0 >= params.width || id.y >= params.height {
        return;
    }
    let first = id.y * params.width + x0;
    let pixels = min(params.width - x0, 4u);
    var weak = vec4<bool>(false);
    for (var k = 0u; k < pixels; k++) {
        var found: u32;
        if CLASSIFY {
            found = edge_class(vec2<i32>(i32(x0 + k), i32(id.y)));
            classes[first + k] = found;
        } else {
            found = classes[first + k];
        }
        weak[k] = found == WEAK_EDGE;
    }
    let count = dot(select(vec4<u32>(0u), vec4<u32>(1u), weak), vec4<u32>(1u));
    if count == 0u {
        return;
    }
    var at = atomicAdd(&weak_count, count);
    for (var k = 0u; k < 4u; k++) {
        if weak[k] {
            weak_pixels[at] = first + k;
            at++;
        }
    }
}
