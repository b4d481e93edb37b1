// Canny, step 3: non-maximum suppression across the edge and the double
// threshold. Classes: 0 not an edge, 1 weak, 2 strong. The gradient direction
// is quantised to 0°, 45°, 90°, 135°; neither neighbour across the edge may
// beat a pixel, and it must beat one of them. Neighbours outside the
// image count as 0.

const TAN_22_5: f32 = 0.41421356237;

// The tie rule of `symmetry::beats`: `a` exceeds `b` by more than the tie
// tolerance, so values that differ by rounding alone are equal.
override TIE_TOLERANCE: f32;

fn beats(a: f32, b: f32) -> bool {
    return a > b * (1.0 + TIE_TOLERANCE);
}

@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> classes: array<u32>;
// (low, high, …): edge_thresholds.wgsl's, or the absolute ones the host wrote.
@group(0) @binding(3) var<storage, read> thresholds: vec4<f32>;

fn magnitude_squared(column: i32, row: i32) -> f32 {
    if column < 0 || row < 0 || column >= i32(params.width) || row >= i32(params.height) {
        return 0.0;
    }
    let g = gradient[u32(row) * params.width + u32(column)];
    return g.x * g.x + g.y * g.y;
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let g = gradient[id.y * params.width + id.x];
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
    let p = vec2<i32>(id.xy);
    let before = magnitude_squared(p.x - step.x, p.y - step.y);
    let after = magnitude_squared(p.x + step.x, p.y + step.y);
    var edge_class = 0u;
    // A local maximum across the edge, above at least one side: two equal
    // pixels astride an edge both count, whichever way the image is mirrored.
    if !beats(before, m) && !beats(after, m) && (beats(m, before) || beats(m, after)) {
        if m >= thresholds.y * thresholds.y {
            edge_class = 2u;
        } else if m >= thresholds.x * thresholds.x {
            edge_class = 1u;
        }
    }
    classes[id.y * params.width + id.x] = edge_class;
}
