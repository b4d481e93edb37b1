// Paper §6, first separable pass: along each image row, the forward sums
// Σ_{j=1..n} k(j)·I(c + j) for the sine, cosh and reversed-cosh profiles, and a
// centred box sum for the zero-mean correction. The output covers columns
// −W..width (W = n + 1) so that later reads at c − W stay inside it; pixels
// outside the image are clamped (replicated borders).

// The mask half-size n.
override HALF_SIZE: u32;

@group(0) @binding(1) var<storage, read> image: array<f32>;
@group(0) @binding(2) var<storage, read_write> horizontal: array<vec4<f32>>;

// The profiles for j = 1..n (here the paper's n = 4, z = 0.2); the host
// writes the configuration's (gpu::shaders::with_const_array).
const SINE = array<f32, 4>(0.58778524, 0.95105654, 0.95105654, 0.58778524);
const CONE = array<f32, 4>(1.0460278, 0.9240165, 0.71523083, 0.41129138);
const CONE_REVERSED = array<f32, 4>(0.41129138, 0.71523083, 0.9240165, 1.0460278);

fn pixel(column: i32, row: u32) -> f32 {
    let c = clamp(column, 0, i32(params.width) - 1);
    return image[row * params.width + u32(c)];
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = HALF_SIZE;
    let extended_width = params.width + n + 1u;
    if id.x >= extended_width || id.y >= params.height {
        return;
    }
    let column = i32(id.x) - i32(n + 1u);
    var sums = vec4<f32>(0.0);
    for (var j = 1u; j <= n; j++) {
        let value = pixel(column + i32(j), id.y);
        sums.x += SINE[j - 1u] * value;
        sums.y += CONE[j - 1u] * value;
        sums.z += CONE_REVERSED[j - 1u] * value;
    }
    for (var j = -i32(n); j <= i32(n); j++) {
        sums.w += pixel(column + j, id.y);
    }
    horizontal[id.y * extended_width + id.x] = sums;
}
