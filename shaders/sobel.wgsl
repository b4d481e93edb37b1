// Canny, steps 1 and 2 in one pass: the separable Gaussian smoothing over
// clamped pixels, along rows then along columns, and the Sobel gradient
// (∂/∂column, ∂/∂row) of the smoothed image, divided by 8 so that it is in
// grey levels per pixel. Twin: `reference::sobel::smoothed_gradient`.
//
// Each invocation walks down a strip of STRIP rows, eight columns wide. At
// each image row it smooths the row along it for its eight columns and the
// one either side that Sobel reads, adds that to a ring of the last 2r + 1
// rows (r the kernel's radius), smooths the ring down the columns, and with
// the last three smoothed rows writes one row of its eight gradients. Neither
// smoothed plane reaches memory: on lavapipe the three passes that wrote
// and read them took 1.7–2 times as long at 1080p (BENCHMARKS.md, Speed).
// The sums are added in the order of the twin's passes, and a smoothed
// pixel outside the plane is the clamped one's, as the twin's Sobel reads
// it. Eight columns rather than four: lavapipe loads lane by lane, and a
// row's ten smoothed columns read four vec4s where two walks of four read
// six (1080p: the stage about 30 % faster).
//
// The image is laid out four pixels to a vec4, rows `padded_width` long,
// the padding repeating each row's last pixel (see decode.wgsl); the
// gradient is a vec2 a pixel, rows `width` long.

// The kernel's radius, and the rows of the strip an invocation walks (the
// host writes both, and the kernel).
const RADIUS: u32 = 3u;
const STRIP: u32 = 64u;
const TAPS: u32 = 2u * RADIUS + 1u;
// The vec4s left of an invocation's first and right of its last that
// smoothing a row reads, for its eight columns and one more either side.
const QUAD_RADIUS: u32 = (RADIUS + 4u) / 4u;
const ROW_WINDOW: u32 = 4u * (2u * QUAD_RADIUS + 2u);
// The columns an invocation walks (the host writes it). The layout below
// (`low`, `high`, SMOOTHED) is for eight.
const COLUMNS: u32 = 8u;
const_assert COLUMNS == 8u;
// The smoothed columns of a row an invocation keeps: its eight and one
// either side.
const SMOOTHED: u32 = 10u;

@group(0) @binding(1) var<storage, read> image: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> gradient: array<vec2<f32>>;

// The kernel (here σ = 1, radius 3); the host writes the configuration's.
const KERNEL = array<f32, 7>(0.004433048, 0.054005582, 0.24203622, 0.39905027, 0.24203622, 0.054005582, 0.004433048);

// Ten columns of one row, x0 − 1 ..= x0 + 8: the eight of an invocation in
// `low` and `high`, the one left and the one right of them in `sides`.
struct Columns {
    low: vec4<f32>,
    high: vec4<f32>,
    sides: vec2<f32>,
}

// Row `row` smoothed along it at columns x0 − 1 ..= x0 + 8 (x0 the first
// pixel of vec4 `quad`), each the clamped column's.
fn along_row(row: u32, quad: u32, quads: u32) -> Columns {
    var window: array<f32, ROW_WINDOW>;
    for (var k = 0u; k < 2u * QUAD_RADIUS + 2u; k++) {
        let at = i32(quad + k) - i32(QUAD_RADIUS);
        let v = image[row * quads + u32(clamp(at, 0, i32(quads) - 1))];
        // Left of the row its first pixel, right of it its last (which
        // the padding repeats).
        var clamped = select(v, vec4<f32>(v.x), at < 0);
        clamped = select(clamped, vec4<f32>(v.w), at >= i32(quads));
        for (var c = 0u; c < 4u; c++) {
            window[4u * k + c] = clamped[c];
        }
    }
    // sums[o] is column x0 − 1 + o.
    var sums: array<f32, SMOOTHED>;
    for (var o = 0u; o < SMOOTHED; o++) {
        var sum = 0.0;
        for (var j = 0u; j < TAPS; j++) {
            sum += KERNEL[j] * window[o + j + 4u * QUAD_RADIUS - 1u - RADIUS];
        }
        sums[o] = sum;
    }
    let x0 = 4u * quad;
    if x0 == 0u {
        sums[0] = sums[1];
    }
    // Columns past the row's end are its last.
    let last = params.width - x0;
    for (var o = 1u; o < SMOOTHED; o++) {
        if o > last {
            sums[o] = sums[last];
        }
    }
    return Columns(
        vec4<f32>(sums[1], sums[2], sums[3], sums[4]),
        vec4<f32>(sums[5], sums[6], sums[7], sums[8]),
        vec2<f32>(sums[0], sums[9]),
    );
}

fn as_array(c: Columns) -> array<f32, SMOOTHED> {
    return array<f32, SMOOTHED>(
        c.sides.x, c.low.x, c.low.y, c.low.z, c.low.w,
        c.high.x, c.high.y, c.high.z, c.high.w, c.sides.y,
    );
}

fn sobel_at(above: array<f32, SMOOTHED>, at: array<f32, SMOOTHED>, below: array<f32, SMOOTHED>, k: u32) -> vec2<f32> {
    let gx = (above[k + 2u] + 2.0 * at[k + 2u] + below[k + 2u])
        - (above[k] + 2.0 * at[k] + below[k]);
    let gy = (below[k] + 2.0 * below[k + 1u] + below[k + 2u])
        - (above[k] + 2.0 * above[k + 1u] + above[k + 2u]);
    return vec2<f32>(gx, gy) / 8.0;
}

// Row `y` of the gradient at the eight columns from x0.
fn write_gradient(above: Columns, at: Columns, below: Columns, x0: u32, y: u32) {
    let a = as_array(above);
    let b = as_array(at);
    let c = as_array(below);
    let out = y * params.width + x0;
    for (var k = 0u; k < 8u; k++) {
        if x0 + k < params.width {
            gradient[out + k] = sobel_at(a, b, c, k);
        }
    }
}

@compute @workgroup_size(64, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let quads = params.padded_width / 4u;
    let x0 = COLUMNS * id.x;
    let first_row = i32(id.y * STRIP);
    let end_row = min(first_row + i32(STRIP), i32(params.height));
    if x0 >= params.width || first_row >= end_row {
        return;
    }
    let last_row = i32(params.height) - 1;
    // The smoothed rows Sobel reads: the strip's and one either side, each
    // the clamped row's (so the first and last are not smoothed twice).
    let first_smoothed = max(first_row - 1, 0);
    let last_smoothed = min(end_row, last_row);
    var low: array<vec4<f32>, TAPS>;
    var high: array<vec4<f32>, TAPS>;
    var sides: array<vec2<f32>, TAPS>;
    var above: Columns;
    var at: Columns;
    let r = i32(RADIUS);
    for (var t = first_smoothed - r; t <= last_smoothed + r; t++) {
        for (var k = 0u; k + 1u < TAPS; k++) {
            low[k] = low[k + 1u];
            high[k] = high[k + 1u];
            sides[k] = sides[k + 1u];
        }
        let row = along_row(u32(clamp(t, 0, last_row)), x0 / 4u, quads);
        low[TAPS - 1u] = row.low;
        high[TAPS - 1u] = row.high;
        sides[TAPS - 1u] = row.sides;
        let s = t - r;
        if s < first_smoothed {
            continue;
        }
        var smoothed = Columns(vec4<f32>(0.0), vec4<f32>(0.0), vec2<f32>(0.0));
        for (var j = 0u; j < TAPS; j++) {
            smoothed.low += KERNEL[j] * low[j];
            smoothed.high += KERNEL[j] * high[j];
            smoothed.sides += KERNEL[j] * sides[j];
        }
        if s == first_smoothed {
            // The row above the strip's first, or for row 0 row 0 itself.
            above = smoothed;
            at = smoothed;
            if first_row > 0 {
                continue;
            }
        }
        if s == first_row {
            at = smoothed;
            continue;
        }
        // Row s − 1 of the gradient, from rows s − 2, s − 1 and s.
        write_gradient(above, at, smoothed, x0, u32(s - 1));
        above = at;
        at = smoothed;
    }
    // The last row's row below is itself.
    if end_row - 1 == last_row {
        write_gradient(above, at, at, x0, u32(last_row));
    }
}
