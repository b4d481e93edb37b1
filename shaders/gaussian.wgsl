// Canny, step 1: one direction of the separable Gaussian smoothing, over
// clamped pixels. The host runs it along rows, then along columns.
//
// Input and output are laid out four pixels to a vec4, rows `padded_width`
// long, and each invocation writes one vec4 along rows, or OUTPUTS vec4s down
// a column of them: on CPU drivers a pass costs its invocations and its
// loads and stores, each lane by lane, and a vec4 costs about what one pixel
// did. Pixels past a row's end repeat its last pixel, in the input (see
// decode.wgsl) and in the output, so that every reader sees the clamped
// border there without testing for it.

// The kernel's radius, and the rows an invocation writes along columns
// (the host writes both).
const RADIUS: u32 = 3u;
const OUTPUTS: u32 = 4u;
// The vec4s either side of an invocation's own that the row pass reads.
const QUAD_RADIUS: u32 = (RADIUS + 3u) / 4u;
const ROW_WINDOW: u32 = 4u * (2u * QUAD_RADIUS + 1u);
// false: along rows; true: along columns (a pipeline each, so that no
// invocation evaluates both sides of the choice, as CPU drivers would).
override VERTICAL: bool;

@group(0) @binding(1) var<storage, read> source: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> destination: array<vec4<f32>>;

// The kernel (here σ = 1, radius 3); the host writes the configuration's.
const KERNEL = array<f32, 7>(0.004433048, 0.054005582, 0.24203622, 0.39905027, 0.24203622, 0.054005582, 0.004433048);

// Pixels x0 … x0 + 3 of one row, from the vec4s around them.
fn along_row(row: u32, quad: u32, quads: u32) -> vec4<f32> {
    var window: array<f32, ROW_WINDOW>;
    for (var k = 0u; k <= 2u * QUAD_RADIUS; k++) {
        let at = i32(quad + k) - i32(QUAD_RADIUS);
        let v = source[row + u32(clamp(at, 0, i32(quads) - 1))];
        // Left of the row its first pixel, right of it its last (which
        // the padding repeats).
        var clamped = select(v, vec4<f32>(v.x), at < 0);
        clamped = select(clamped, vec4<f32>(v.w), at >= i32(quads));
        for (var c = 0u; c < 4u; c++) {
            window[4u * k + c] = clamped[c];
        }
    }
    var sums = vec4<f32>(0.0);
    for (var o = 0u; o < 4u; o++) {
        for (var j = 0u; j <= 2u * RADIUS; j++) {
            sums[o] += KERNEL[j] * window[o + j + 4u * QUAD_RADIUS - RADIUS];
        }
    }
    // The padding repeats the row's last pixel.
    let x0 = 4u * quad;
    let last = vec4<f32>(sums[min(params.width - 1u - x0, 3u)]);
    let past_end = vec4<u32>(x0) + vec4<u32>(0u, 1u, 2u, 3u) >= vec4<u32>(params.width);
    return select(sums, last, past_end);
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let quads = params.padded_width / 4u;
    if !VERTICAL {
        if id.x >= quads || id.y >= params.height {
            return;
        }
        let row = id.y * quads;
        destination[row + id.x] = along_row(row, id.x, quads);
        return;
    }
    let first = id.y * OUTPUTS;
    if id.x >= quads || first >= params.height {
        return;
    }
    var window: array<vec4<f32>, OUTPUTS + 2u * RADIUS>;
    for (var k = 0u; k < OUTPUTS + 2u * RADIUS; k++) {
        let y = u32(clamp(i32(first + k) - i32(RADIUS), 0, i32(params.height) - 1));
        window[k] = source[y * quads + id.x];
    }
    for (var o = 0u; o < OUTPUTS; o++) {
        if first + o < params.height {
            var sum = vec4<f32>(0.0);
            for (var j = 0u; j <= 2u * RADIUS; j++) {
                sum += KERNEL[j] * window[o + j];
            }
            destination[(first + o) * quads + id.x] = sum;
        }
    }
}
