// Sub-pixel corner positions (see `reference::refine` for the why): the
// least-squares meeting point of the lines g · (x − q) = 0 through every
// pixel q of a window around the detection, each perpendicular to its
// gradient g. Ill-conditioned windows (one edge direction) and points beyond
// twice the window's radius keep the detection. One invocation a listed corner.

struct Params {
    // this run's plane and its place in the whole image
    width: u32,
    height: u32,
    origin_x: u32,
    origin_y: u32,
    capacity: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct Corner {
    x: f32,
    y: f32,
    response: f32,
    corner_type: u32,
}

// Window radius, pixels.
override REFINE_RADIUS: u32;
// det(A) ≥ MIN_CONDITION · trace(A)²: two edge directions in the window.
const MIN_CONDITION: f32 = 0.01;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> count: array<u32>;
@group(0) @binding(3) var<storage, read_write> corners: array<Corner>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= min(count[0], params.capacity) {
        return;
    }
    let corner = corners[id.x];
    let column = i32(corner.x) - i32(params.origin_x);
    let row = i32(corner.y) - i32(params.origin_y);
    let r = i32(REFINE_RADIUS);
    var a00 = 0.0;
    var a01 = 0.0;
    var a11 = 0.0;
    var b0 = 0.0;
    var b1 = 0.0;
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let x = column + dx;
            let y = row + dy;
            if x >= 0 && y >= 0 && x < i32(params.width) && y < i32(params.height) {
                let g = gradient[u32(y) * params.width + u32(x)];
                let xx = g.x * g.x;
                let xy = g.x * g.y;
                let yy = g.y * g.y;
                let qx = f32(dx);
                let qy = f32(dy);
                a00 += xx;
                a01 += xy;
                a11 += yy;
                b0 += xx * qx + xy * qy;
                b1 += xy * qx + yy * qy;
            }
        }
    }
    let det = a00 * a11 - a01 * a01;
    let trace = a00 + a11;
    if !(det > MIN_CONDITION * trace * trace) {
        return;
    }
    let offset = vec2<f32>(a11 * b0 - a01 * b1, a00 * b1 - a01 * b0) / det;
    let reach = 2.0 * f32(REFINE_RADIUS);
    if dot(offset, offset) > reach * reach {
        return;
    }
    corners[id.x].x = corner.x + offset.x;
    corners[id.x].y = corner.y + offset.y;
}
