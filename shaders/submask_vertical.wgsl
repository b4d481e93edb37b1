// Paper §6, second separable pass: down each column of the horizontal pass,
// the forward sums that complete every block and ray of the twelve masks.
//   plane_a = (NC, SF, SFr, FS), plane_b = (FrS, CX, SH, BOX)
// (profile along x, then along y; S sine, F cosh, Fr reversed cosh; CX the
// vertical sine over the raw image; SH the horizontal sine itself; BOX the
// (2n+1)² box sum). Output covers columns and rows −W..size; rows outside the
// image are clamped, which is exact because each row of the horizontal pass
// depends on that image row alone.

// The mask half-size n.
override HALF_SIZE: u32;

@group(0) @binding(1) var<storage, read> horizontal: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> image: array<f32>;
@group(0) @binding(3) var<storage, read_write> plane_a: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> plane_b: array<vec4<f32>>;

// As in submask_horizontal.wgsl: the host writes the configuration's profiles.
const SINE = array<f32, 4>(0.58778524, 0.95105654, 0.95105654, 0.58778524);
const CONE = array<f32, 4>(1.0460278, 0.9240165, 0.71523083, 0.41129138);
const CONE_REVERSED = array<f32, 4>(0.41129138, 0.71523083, 0.9240165, 1.0460278);

fn clamp_row(row: i32) -> u32 {
    return u32(clamp(row, 0, i32(params.height) - 1));
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = HALF_SIZE;
    let w = n + 1u;
    let extended_width = params.width + w;
    if id.x >= extended_width || id.y >= params.height + w {
        return;
    }
    let row = i32(id.y) - i32(w);
    let image_column = u32(clamp(i32(id.x) - i32(w), 0, i32(params.width) - 1));
    var a = vec4<f32>(0.0);
    var b = vec4<f32>(0.0);
    for (var j = 1u; j <= n; j++) {
        let r = clamp_row(row + i32(j));
        let h = horizontal[r * extended_width + id.x];
        let s = SINE[j - 1u];
        let f = CONE[j - 1u];
        let fr = CONE_REVERSED[j - 1u];
        a += vec4<f32>(s * h.x, f * h.x, fr * h.x, s * h.y);
        b.x += s * h.z;
        b.y += s * image[r * params.width + image_column];
    }
    b.z = horizontal[clamp_row(row) * extended_width + id.x].x;
    for (var j = -i32(n); j <= i32(n); j++) {
        b.w += horizontal[clamp_row(row + j) * extended_width + id.x].w;
    }
    let i = id.y * extended_width + id.x;
    plane_a[i] = a;
    plane_b[i] = b;
}
