// Canny, step 1: one direction of the separable Gaussian smoothing, over
// clamped pixels. The host runs it along rows, then along columns.

// The kernel's radius, and the pixels each invocation writes along the
// pass (the host writes both; an invocation loads one window of
// OUTPUTS + 2·RADIUS pixels for its outputs: CPU drivers run every load as
// scalar loads lane by lane, so loads are what a pass costs there).
const RADIUS: u32 = 3u;
const OUTPUTS: u32 = 4u;
const WINDOW: u32 = OUTPUTS + 2u * RADIUS;
// false: along rows; true: along columns (a pipeline each, so that no
// invocation evaluates both sides of the choice, as CPU drivers would).
override VERTICAL: bool;

@group(0) @binding(1) var<storage, read> source: array<f32>;
@group(0) @binding(2) var<storage, read_write> destination: array<f32>;

// The kernel (here σ = 1, radius 3); the host writes the configuration's.
const KERNEL = array<f32, 7>(0.004433048, 0.054005582, 0.24203622, 0.39905027, 0.24203622, 0.054005582, 0.004433048);

// The pixel `offset` along the pass from `first`.
fn along_pass(first: vec2<u32>, offset: u32) -> vec2<u32> {
    if VERTICAL {
        return vec2<u32>(first.x, first.y + offset);
    }
    return vec2<u32>(first.x + offset, first.y);
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    var first = vec2<u32>(id.x * OUTPUTS, id.y);
    var length = params.width;
    if VERTICAL {
        first = vec2<u32>(id.x, id.y * OUTPUTS);
        length = params.height;
    }
    if first.x >= params.width || first.y >= params.height {
        return;
    }
    let start = select(first.x, first.y, VERTICAL);
    // The row (or column) being smoothed, at its start.
    let line = select(vec2<u32>(0u, first.y), vec2<u32>(first.x, 0u), VERTICAL);
    var window: array<f32, WINDOW>;
    for (var k = 0u; k < WINDOW; k++) {
        let at = u32(clamp(i32(start + k) - i32(RADIUS), 0, i32(length) - 1));
        let p = along_pass(line, at);
        window[k] = source[p.y * params.width + p.x];
    }
    for (var o = 0u; o < OUTPUTS; o++) {
        if start + o < length {
            var sum = 0.0;
            for (var j = 0u; j <= 2u * RADIUS; j++) {
                sum += KERNEL[j] * window[o + j];
            }
            let p = along_pass(first, o);
            destination[p.y * params.width + p.x] = sum;
        }
    }
}
