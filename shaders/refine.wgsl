// Sub-pixel corner positions and corner angles (see `reference::refine` and
// `reference::angle` for the why). Positions: the weighted least-squares
// meeting point of the lines g · (x − q) = 0 through every pixel q of a
// round window around the detection (within radius + ½), each
// perpendicular to its gradient g and weighted by its distance from the
// point the solve before found, solved ROBUST_ITERATIONS times from the
// detection. An ill-conditioned window (one edge direction) or a point
// beyond twice the window's radius, in the plain (unweighted) solve, keeps
// the detection, and in a weighted one, the solve before.
// One invocation a listed corner.

struct Corner {
    x: f32,
    y: f32,
    response: f32,
    corner_type: u32,
}

// The constants of `crate::refinement`, which the host sets: det(A) ≥
// MIN_CONDITION · trace(A)² (two edge directions in the window); the
// weighted solves and the distance at which a line counts half; the angle
// estimate's apex zone, 2-means iterations, least share of |g|² an edge
// and largest cosine between the two edges' doubled angles; the side rule's
// tolerance.
override MIN_CONDITION: f32;
override ROBUST_ITERATIONS: u32;
override ROBUST_SCALE: f32;
override APEX_ZONE: f32;
override ANGLE_ITERATIONS: u32;
override MIN_SHARE: f32;
override MAX_DOUBLED_COSINE: f32;
// Where the rays' bisector is this close to square with the type's bright
// direction (|cos|), the edges' mean gradients pick the bright side.
override SIDE_TOLERANCE: f32;

@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> count: array<u32>;
@group(0) @binding(3) var<storage, read_write> corners: array<Corner>;
// Per corner: (opening, bisector) in degrees; opening −1 where unknown.
@group(0) @binding(4) var<storage, read_write> angles: array<vec2<f32>>;

const DEGREES: f32 = 57.29577951308232;

fn gradient_at(column: i32, row: i32) -> vec2<f32> {
    if column < 0 || row < 0 || column >= i32(params.width) || row >= i32(params.height) {
        return vec2<f32>(0.0);
    }
    return gradient[u32(row) * params.width + u32(column)];
}

fn doubled(g: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(g.x * g.x - g.y * g.y, 2.0 * g.x * g.y);
}

fn unit(v: vec2<f32>) -> vec2<f32> {
    let n = length(v);
    if n > 0.0 {
        return v / n;
    }
    return vec2<f32>(0.0);
}

// The normal equations of the window's lines: Σ w g gᵀ and Σ w g gᵀ q.
struct Lines {
    a00: f32,
    a01: f32,
    a11: f32,
    b0: f32,
    b1: f32,
}

fn add_line(lines: ptr<function, Lines>, g: vec2<f32>, q: vec2<f32>, weight: f32) {
    let xx = weight * g.x * g.x;
    let xy = weight * g.x * g.y;
    let yy = weight * g.y * g.y;
    (*lines).a00 += xx;
    (*lines).a01 += xy;
    (*lines).a11 += yy;
    (*lines).b0 += xx * q.x + xy * q.y;
    (*lines).b1 += xy * q.x + yy * q.y;
}

// The point where the lines meet, as an offset from the detection, in
// `point`; false where the window is ill-conditioned or it lands too far.
fn meeting_point(lines: Lines, point: ptr<function, vec2<f32>>) -> bool {
    let det = lines.a00 * lines.a11 - lines.a01 * lines.a01;
    let trace = lines.a00 + lines.a11;
    if !(det > MIN_CONDITION * trace * trace) {
        return false;
    }
    let offset = vec2<f32>(lines.a11 * lines.b0 - lines.a01 * lines.b1, lines.a00 * lines.b1 - lines.a01 * lines.b0) / det;
    let reach = 2.0 * f32(params.refine_radius);
    if dot(offset, offset) > reach * reach {
        return false;
    }
    *point = offset;
    return true;
}

// One pass over the window: its lines each weighted by its distance from
// `start` (an offset from the detection) into `weighted`, and where
// `with_plain` unweighted into `plain` as well (the first pass sums both,
// since its loads are the cost).
fn sum_lines(column: i32, row: i32, start: vec2<f32>, weighted: ptr<function, Lines>, with_plain: bool, plain: ptr<function, Lines>) {
    let r = i32(params.refine_radius);
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            if dx * dx + dy * dy > r * r + r {
                continue;
            }
            let g = gradient_at(column + dx, row + dy);
            let length_squared = dot(g, g);
            if length_squared == 0.0 {
                continue;
            }
            let q = vec2<f32>(f32(dx), f32(dy));
            let along_gradient = dot(g, start - q);
            let distance_squared = along_gradient * along_gradient / length_squared;
            add_line(weighted, g, q, 1.0 / (1.0 + distance_squared / (ROBUST_SCALE * ROBUST_SCALE)));
            if with_plain {
                add_line(plain, g, q, 1.0);
            }
        }
    }
}

// The refined position as an offset from the detection: zero where the
// plain solve fails, else the last weighted solve that succeeded.
fn refined_offset(column: i32, row: i32) -> vec2<f32> {
    let none = Lines(0.0, 0.0, 0.0, 0.0, 0.0);
    var offset = vec2<f32>(0.0);
    var next = vec2<f32>(0.0);
    var plain = none;
    var weighted = none;
    sum_lines(column, row, offset, &weighted, true, &plain);
    if !meeting_point(plain, &next) {
        return offset;
    }
    for (var k = 0u; k < ROBUST_ITERATIONS; k++) {
        if k > 0u {
            weighted = none;
            sum_lines(column, row, offset, &weighted, false, &plain);
        }
        if !meeting_point(weighted, &next) {
            break;
        }
        offset = next;
    }
    return offset;
}

// The direction along an edge whose doubled gradients sum to `orientation`,
// pointing the way of `toward`.
fn along_edge(orientation: vec2<f32>, toward: vec2<f32>) -> vec2<f32> {
    let normal = 0.5 * atan2(orientation.y, orientation.x);
    let along = vec2<f32>(-sin(normal), cos(normal));
    if dot(along, toward) >= 0.0 {
        return along;
    }
    return -along;
}

// Which edge (cluster centres u1, u2, unit) the doubled gradient v belongs
// to: 0, 1, or 2 where it lies as close to both (a pixel on a symmetric
// corner's bisector), which then counts for neither.
fn edge_of(v: vec2<f32>, u1: vec2<f32>, u2: vec2<f32>) -> u32 {
    let to_first = dot(v, u1);
    let to_second = dot(v, u2);
    let tolerance = TIE_TOLERANCE * length(v);
    if to_first > to_second + tolerance {
        return 0u;
    }
    if to_second > to_first + tolerance {
        return 1u;
    }
    return 2u;
}

// The way a type's bright quadrants face, image axes (rows grow downward):
// the middle of their run (`CornerType::bright_direction_degrees`).
fn bright_direction(corner_type: u32) -> vec2<f32> {
    let k = corner_type - 1u;
    let first = f32(k % 4u);
    let count = f32(k / 4u + 1u);
    let angle = (45.0 + 90.0 * first + 45.0 * (count - 1.0)) / DEGREES;
    return vec2<f32>(cos(angle), -sin(angle));
}

// Opening angle and bisector from two clusters of the window's gradients;
// the bright side is the one the corner's type faces (see
// `reference::angle`), the edges' mean gradients deciding only where it
// faces neither.
fn corner_angle(column: i32, row: i32, apex: vec2<f32>, corner_type: u32) -> vec2<f32> {
    let none = vec2<f32>(-1.0, 0.0);
    let r = i32(params.refine_radius);
    // 2-means' start: the doubled gradients (unit vectors weighted by |g|²)
    // split across their mean along the axis of largest spread (see
    // `reference::angle::initial_split`): nothing picks one of two near-equal
    // pixels, so a mirrored window starts mirrored.
    var doubled_sum = vec2<f32>(0.0);
    var total_weight = 0.0;
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let g = gradient_at(column + dx, row + dy);
            doubled_sum += doubled(g);
            total_weight += dot(g, g);
        }
    }
    if total_weight <= 0.0 {
        return none;
    }
    let mean = doubled_sum / total_weight;
    var spread = vec3<f32>(0.0);
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let g = gradient_at(column + dx, row + dy);
            let m = dot(g, g);
            if m > 0.0 {
                let d = unit(doubled(g)) - mean;
                spread += m * vec3<f32>(d.x * d.x, d.x * d.y, d.y * d.y);
            }
        }
    }
    let axis_angle = 0.5 * atan2(2.0 * spread.y, spread.x - spread.z);
    let axis = vec2<f32>(cos(axis_angle), sin(axis_angle));
    var first = vec2<f32>(0.0);
    var second = vec2<f32>(0.0);
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let g = gradient_at(column + dx, row + dy);
            if dot(g, g) > 0.0 {
                let v = doubled(g);
                let along = dot(unit(v) - mean, axis);
                if along > TIE_TOLERANCE {
                    first += v;
                } else if along < -TIE_TOLERANCE {
                    second += v;
                }
            }
        }
    }
    for (var i = 0u; i < ANGLE_ITERATIONS; i++) {
        var s1 = vec2<f32>(0.0);
        var s2 = vec2<f32>(0.0);
        let u1 = unit(first);
        let u2 = unit(second);
        for (var dy = -r; dy <= r; dy++) {
            for (var dx = -r; dx <= r; dx++) {
                let g = gradient_at(column + dx, row + dy);
                if dot(g, g) > 0.0 {
                    let v = doubled(g);
                    let edge = edge_of(v, u1, u2);
                    if edge == 0u {
                        s1 += v;
                    } else if edge == 1u {
                        s2 += v;
                    }
                }
            }
        }
        first = s1;
        second = s2;
    }
    var gradients = array<vec2<f32>, 2>(vec2<f32>(0.0), vec2<f32>(0.0));
    var sides = array<vec2<f32>, 2>(vec2<f32>(0.0), vec2<f32>(0.0));
    var weights = vec2<f32>(0.0);
    let u1 = unit(first);
    let u2 = unit(second);
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let g = gradient_at(column + dx, row + dy);
            let m = dot(g, g);
            let from_apex = vec2<f32>(f32(dx), f32(dy)) - apex;
            if m > 0.0 && dot(from_apex, from_apex) > APEX_ZONE * APEX_ZONE {
                let v = doubled(g);
                let side = m * from_apex;
                let edge = edge_of(v, u1, u2);
                if edge == 0u {
                    gradients[0] += g;
                    sides[0] += side;
                    weights.x += m;
                } else if edge == 1u {
                    gradients[1] += g;
                    sides[1] += side;
                    weights.y += m;
                }
            }
        }
    }
    let total = weights.x + weights.y;
    let separated = dot(u1, u2) <= MAX_DOUBLED_COSINE;
    if !(weights.x >= MIN_SHARE * total && weights.y >= MIN_SHARE * total && separated) {
        return none;
    }
    let n1 = unit(gradients[0]);
    let n2 = unit(gradients[1]);
    // Rays from the apex along each edge's orientation (its doubled
    // gradients weighted by |g|⁶), the way of its weighted centroid, counting
    // only the pixels ahead of a first estimate (the tip's pixels behind the
    // apex pull a centroid off its edge).
    let first_ray1 = unit(sides[0]);
    let first_ray2 = unit(sides[1]);
    var ahead1 = vec2<f32>(0.0);
    var ahead2 = vec2<f32>(0.0);
    var orientation1 = vec2<f32>(0.0);
    var orientation2 = vec2<f32>(0.0);
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let g = gradient_at(column + dx, row + dy);
            let m = dot(g, g);
            let from_apex = vec2<f32>(f32(dx), f32(dy)) - apex;
            if m > 0.0 && dot(from_apex, from_apex) > APEX_ZONE * APEX_ZONE {
                let v = doubled(g);
                let edge = edge_of(v, u1, u2);
                // |g|⁶ as shares of the window's |g|², which stay in range.
                let share = m / total;
                let w = share * share / total;
                if edge == 0u {
                    orientation1 += w * v;
                    if dot(from_apex, first_ray1) > 0.0 {
                        ahead1 += m * from_apex;
                    }
                } else if edge == 1u {
                    orientation2 += w * v;
                    if dot(from_apex, first_ray2) > 0.0 {
                        ahead2 += m * from_apex;
                    }
                }
            }
        }
    }
    let ray1 = along_edge(orientation1, unit(ahead1));
    let ray2 = along_edge(orientation2, unit(ahead2));
    let between = acos(clamp(dot(ray1, ray2), -1.0, 1.0)) * DEGREES;
    let sum = ray1 + ray2;
    if dot(sum, sum) < 1e-12 {
        return none;
    }
    var b = unit(sum);
    var opening = between;
    let facing = dot(b, bright_direction(corner_type));
    var convex = facing > 0.0;
    if abs(facing) <= SIDE_TOLERANCE {
        convex = dot(n1, b) > 0.0 && dot(n2, b) > 0.0;
    }
    if !convex {
        opening = 360.0 - between;
        b = -b;
    }
    // Image rows grow downward; the angle is measured with y up.
    var bisector = atan2(-b.y, b.x) * DEGREES;
    if bisector < 0.0 {
        bisector += 360.0;
    }
    return vec2<f32>(opening, bisector);
}

@compute @workgroup_size(LIST_GROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let listed = min(count[0], params.corner_capacity);
    for (var k = id.x; k < listed; k += groups.x * LIST_GROUP) {
        let corner = corners[k];
        let column = i32(corner.x) - i32(params.origin_x);
        let row = i32(corner.y) - i32(params.origin_y);
        let offset = refined_offset(column, row);
        angles[k] = corner_angle(column, row, offset, corner.corner_type);
        corners[k].x = corner.x + offset.x;
        corners[k].y = corner.y + offset.y;
    }
}
