// Paper §6–7 in one pass: the two separable sub-mask passes and the
// combination of their sums into the twelve type responses, the cornerness
// (the largest response) and its type.
//
// Each invocation walks down a strip of STRIP rows. For the combination at
// pixel p it needs the vertical pass at p, p − (W, 0), p − (0, W) and
// p − (W, W) (W = n + 1), so it keeps the sums of columns W apart: `here`
// (the column of p), `left` (W columns to its left), and `right` (W to its
// right), whose combination reads `here` as its left. At each row it
// adds one row of the horizontal pass (ring of the 2n + 1 rows a vertical sum
// reads), then one row of the vertical pass (ring of the W + 1 rows the
// combination reads), then writes two pixels. No intermediate plane reaches
// memory: on lavapipe the loads were the cost of the three-pass version (its
// horizontal, vertical and combine passes took 3.4 times as long at 1080p),
// and the rings live in registers, since every index into them is a
// constant once the short loops unroll (on lavapipe up to n = 6; see
// config::MAX_HALF_SIZE).
//
// The sums are those of `reference::submask::{horizontal_pass,
// vertical_pass, type_responses}` in the same order: pixels outside the
// plane are clamped (replicated borders), rows and columns alike.

// The mask half-size n, and the rows of the strip an invocation walks: the
// host writes both (gpu::shaders::with_const_u32).
const HALF_SIZE: u32 = 4u;
const STRIP: u32 = 64u;

const W: u32 = HALF_SIZE + 1u;
const WINDOW: u32 = 2u * HALF_SIZE + 1u;

@group(0) @binding(1) var<storage, read> image: array<f32>;
@group(0) @binding(2) var<storage, read_write> cornerness: array<f32>;
@group(0) @binding(3) var<storage, read_write> corner_type: array<u32>;

// The profiles for j = 1..n (here the paper's n = 4, z = 0.2); the host
// writes the configuration's (gpu::shaders::with_const_array).
const SINE = array<f32, 4>(0.58778524, 0.95105654, 0.95105654, 0.58778524);
const CONE = array<f32, 4>(1.0460278, 0.9240165, 0.71523083, 0.41129138);
const CONE_REVERSED = array<f32, 4>(0.41129138, 0.71523083, 0.9240165, 1.0460278);

// The features a pixel's combination reads (CombineTable's order).
const FEATURES: u32 = 17u;

// One column's running sums, oldest row first.
struct ColumnSums {
    // The horizontal pass (sine, cosh and reversed-cosh forward sums, and
    // the centred box sum) of the last 2n + 1 rows, and the pixel itself.
    horizontal: array<vec4<f32>, WINDOW>,
    pixel: array<f32, WINDOW>,
    // The vertical pass of the last W + 1 rows:
    //   plane_a = (NC, SF, SFr, FS), plane_b = (FrS, CX, SH, BOX)
    // (profile along x, then along y; S sine, F cosh, Fr reversed cosh; CX
    // the vertical sine over the raw image; SH the horizontal sine itself;
    // BOX the (2n+1)² box sum).
    plane_a: array<vec4<f32>, W + 1u>,
    plane_b: array<vec4<f32>, W + 1u>,
}

fn image_at(column: i32, row: u32) -> f32 {
    let c = clamp(column, 0, i32(params.width) - 1);
    return image[row * params.padded_width + u32(c)];
}

// Paper §6, first pass: the sums along `row` forward of `column`.
fn add_horizontal_row(s: ptr<function, ColumnSums>, column: i32, row: u32) {
    for (var k = 0u; k + 1u < WINDOW; k++) {
        (*s).horizontal[k] = (*s).horizontal[k + 1u];
        (*s).pixel[k] = (*s).pixel[k + 1u];
    }
    var sums = vec4<f32>(0.0);
    var centre = 0.0;
    for (var j = -i32(HALF_SIZE); j <= i32(HALF_SIZE); j++) {
        let value = image_at(column + j, row);
        if j == 0 {
            centre = value;
        }
        if j > 0 {
            let k = u32(j) - 1u;
            sums.x += SINE[k] * value;
            sums.y += CONE[k] * value;
            sums.z += CONE_REVERSED[k] * value;
        }
        sums.w += value;
    }
    (*s).horizontal[WINDOW - 1u] = sums;
    (*s).pixel[WINDOW - 1u] = centre;
}

// Paper §6, second pass: the sums down the column forward of the middle row
// of the horizontal ring.
fn add_vertical_row(s: ptr<function, ColumnSums>) {
    for (var k = 0u; k < W; k++) {
        (*s).plane_a[k] = (*s).plane_a[k + 1u];
        (*s).plane_b[k] = (*s).plane_b[k + 1u];
    }
    var a = vec4<f32>(0.0);
    var b = vec4<f32>(0.0);
    for (var j = 1u; j <= HALF_SIZE; j++) {
        let h = (*s).horizontal[HALF_SIZE + j];
        let sine = SINE[j - 1u];
        let cone = CONE[j - 1u];
        let cone_reversed = CONE_REVERSED[j - 1u];
        a += vec4<f32>(sine * h.x, cone * h.x, cone_reversed * h.x, sine * h.y);
        b.x += sine * h.z;
        b.y += sine * (*s).pixel[HALF_SIZE + j];
    }
    b.z = (*s).horizontal[HALF_SIZE].x;
    for (var k = 0u; k < WINDOW; k++) {
        b.w += (*s).horizontal[k].w;
    }
    (*s).plane_a[W] = a;
    (*s).plane_b[W] = b;
}

struct Responses {
    types_1_4: vec4<f32>,
    types_5_8: vec4<f32>,
    types_9_12: vec4<f32>,
}

// Paper §7: the twelve type responses from a pixel's features, each the
// sum of its table's non-zero weights times their features, in feature
// order. The host writes the configuration's table in as this code
// (gpu::stages::submask::responses_function); here the paper's. Weights of
// 0 are left out and weights of ±1 are additions: on CPU drivers a multiply
// by 0 costs what any other does, since no float optimisation may assume it
// away, and two thirds of the table's weights are 0.
fn responses(f: array<f32, FEATURES>) -> Responses {
    return Responses(
        vec4<f32>(
            f[1] + f[2] + f[3] + f[4] + 1.0861613 * f[12],
            f[0] + f[2] + f[3] + f[9] + 1.0861613 * f[13],
            f[0] + f[1] + f[3] + f[6] + 1.0861613 * f[14],
            f[0] + f[1] + f[2] + f[11] + 1.0861613 * f[15],
        ),
        vec4<f32>(
            f[2] + f[3] + f[8] + f[9] + 1.0861613 * f[13],
            f[0] + f[3] + f[5] + f[6] + 1.0861613 * f[14],
            f[0] + f[1] + f[10] + f[11] + 1.0861613 * f[15],
            f[1] + f[2] + f[4] + f[7] + 1.0861613 * f[12],
        ),
        vec4<f32>(
            f[3] + 0.5 * f[5] + f[6] + f[8] + 0.5 * f[9] + 1.0861613 * f[13] + 1.0861613 * f[14],
            f[0] + f[5] + 0.5 * f[6] + 0.5 * f[10] + f[11] + 1.0861613 * f[14] + 1.0861613 * f[15],
            f[1] + f[4] + 0.5 * f[7] + f[10] + 0.5 * f[11] + 1.0861613 * f[12] + 1.0861613 * f[15],
            f[2] + 0.5 * f[4] + f[7] + 0.5 * f[8] + f[9] + 1.0861613 * f[12] + 1.0861613 * f[13],
        ),
    );
}

struct Best {
    response: f32,
    number: u32,
}

fn keep_best(best: ptr<function, Best>, responses: vec4<f32>, first_number: u32) {
    for (var i = 0u; i < 4u; i++) {
        if responses[i] > (*best).response {
            (*best).response = responses[i];
            (*best).number = first_number + i;
        }
    }
}

// The combination at `column` of row `y`, from the sums of its column and
// of the column W to its left (pixels past the row's end are not written).
fn combine(here: ptr<function, ColumnSums>, left: ptr<function, ColumnSums>, column: u32, y: u32) {
    if column >= params.width {
        return;
    }
    // Quadrant I reads at `up`, II at `up_left`, III at `left`, IV at `here`.
    let a_here = (*here).plane_a[W];
    let b_here = (*here).plane_b[W];
    let a_left = (*left).plane_a[W];
    let b_left = (*left).plane_b[W];
    let a_up = (*here).plane_a[0];
    let b_up = (*here).plane_b[0];
    let a_up_left = (*left).plane_a[0];
    let b_up_left = (*left).plane_b[0];

    let r = responses(array<f32, FEATURES>(
        // Non-cone blocks: −(sine ⊗ sine).
        -a_up.x, -a_up_left.x, -a_left.x, -a_here.x,
        // Cone blocks along x: sine along x, cosh along y (reversed looking up).
        a_up.z, a_up_left.z, a_left.y, a_here.y,
        // Cone blocks along y: cosh along x (reversed looking left), sine along y.
        a_up.w, b_up_left.x, b_left.x, a_here.w,
        // Rays +x, +y, −x, −y.
        b_here.z, b_up.y, b_left.z, b_here.y,
        // Box sum (zero-mean correction).
        b_here.w,
    ));

    var best = Best(r.types_1_4.x, 1u);
    keep_best(&best, r.types_1_4, 1u);
    keep_best(&best, r.types_5_8, 5u);
    keep_best(&best, r.types_9_12, 9u);
    let pixel = y * params.width + column;
    cornerness[pixel] = best.response;
    corner_type[pixel] = best.number;
}

// Invocation i walks columns p − W, p and p + W, with p = 2W·(i / W) + i % W,
// and writes p (from p and p − W) and p + W (from p + W and p): three
// columns' sums for two outputs, where a walk of one output column and its
// left one sums two for one.
@compute @workgroup_size(64, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let p = 2u * W * (id.x / W) + id.x % W;
    let first_row = i32(id.y * STRIP);
    let end_row = min(first_row + i32(STRIP), i32(params.height));
    if p >= params.width || first_row >= end_row {
        return;
    }
    var left: ColumnSums;
    var here: ColumnSums;
    var right: ColumnSums;
    let n = i32(HALF_SIZE);
    // Row t of the horizontal pass completes the vertical pass at t − n;
    // the first combination reads the vertical pass W rows above the strip.
    let first_t = first_row - i32(W) - n;
    for (var t = first_t; t < end_row + n; t++) {
        let row = u32(clamp(t, 0, i32(params.height) - 1));
        add_horizontal_row(&left, i32(p) - i32(W), row);
        add_horizontal_row(&here, i32(p), row);
        add_horizontal_row(&right, i32(p + W), row);
        if t < first_t + 2 * n {
            continue;
        }
        add_vertical_row(&left);
        add_vertical_row(&here);
        add_vertical_row(&right);
        let y = t - n;
        if y < first_row {
            continue;
        }
        combine(&here, &left, p, u32(y));
        combine(&right, &here, p + W, u32(y));
    }
}
