// Canny, step 1: one direction of the separable Gaussian smoothing, over
// clamped pixels. The host runs it along rows, then along columns.

// The kernel's radius.
override RADIUS: u32;
// false: along rows; true: along columns (a pipeline each, so that no
// invocation evaluates both sides of the choice, as CPU drivers would).
override VERTICAL: bool;

@group(0) @binding(1) var<storage, read> source: array<f32>;
@group(0) @binding(2) var<storage, read_write> destination: array<f32>;

// The kernel (here σ = 1, radius 3); the host writes the configuration's.
const KERNEL = array<f32, 7>(0.004433048, 0.054005582, 0.24203622, 0.39905027, 0.24203622, 0.054005582, 0.004433048);

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let r = i32(RADIUS);
    var sum = 0.0;
    for (var j = -r; j <= r; j++) {
        var column = i32(id.x);
        var row = i32(id.y);
        if !VERTICAL {
            column = clamp(column + j, 0, i32(params.width) - 1);
        } else {
            row = clamp(row + j, 0, i32(params.height) - 1);
        }
        sum += KERNEL[u32(j + r)] * source[u32(row) * params.width + u32(column)];
    }
    destination[id.y * params.width + id.x] = sum;
}
