// Paper §6–7: the twelve type responses from the vertical-pass planes read
// at p, p − (W, 0), p − (0, W) and p − (W, W). Those reads give seventeen
// features (per quadrant the non-cone block and the cone blocks along x and
// along y; four rays; the box sum: `submask::feature_reads` on the host), and
// each type is a weighted sum of them (the host's CombineTable). The
// cornerness is the largest response, its type the arg-max (lowest number on
// a tie). Weights are vec4s over types and every read is spelled out, so all
// indices are constants.

struct Params {
    width: u32,
    height: u32,
    _pad0: u32,
    _pad1: u32,
}

// The mask half-size n.
override HALF_SIZE: u32;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> plane_a: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> plane_b: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> cornerness: array<f32>;
@group(0) @binding(4) var<storage, read_write> corner_type: array<u32>;

// For feature f, WEIGHTS[3f + k] holds types 4k+1 ..= 4k+4. Here the default
// configuration's table; the host writes the configuration's
// (CombineTable::to_gpu through gpu::shaders::with_const_array).
const WEIGHTS = array<vec4<f32>, 51>(vec4<f32>(0.0, 1.0, 1.0, 1.0), vec4<f32>(0.0, 1.0, 1.0, 0.0), vec4<f32>(0.0, 1.0, 0.0, 0.0), vec4<f32>(1.0, 0.0, 1.0, 1.0), vec4<f32>(0.0, 0.0, 1.0, 1.0), vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(1.0, 1.0, 0.0, 1.0), vec4<f32>(1.0, 0.0, 0.0, 1.0), vec4<f32>(0.0, 0.0, 0.0, 1.0), vec4<f32>(1.0, 1.0, 1.0, 0.0), vec4<f32>(1.0, 1.0, 0.0, 0.0), vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0), vec4<f32>(0.0, 0.0, 1.0, 0.5), vec4<f32>(0.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 1.0, 0.0, 0.0), vec4<f32>(0.5, 1.0, 0.0, 0.0), vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(0.0, 1.0, 0.0, 0.0), vec4<f32>(1.0, 0.5, 0.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0), vec4<f32>(0.0, 0.0, 0.5, 1.0), vec4<f32>(0.0, 0.0, 0.0, 0.0), vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(1.0, 0.0, 0.0, 0.5), vec4<f32>(0.0, 1.0, 0.0, 0.0), vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(0.5, 0.0, 0.0, 1.0), vec4<f32>(0.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(0.0, 0.5, 1.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0), vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(0.0, 1.0, 0.5, 0.0), vec4<f32>(1.0861613, 0.0, 0.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0861613), vec4<f32>(0.0, 0.0, 1.0861613, 1.0861613), vec4<f32>(0.0, 1.0861613, 0.0, 0.0), vec4<f32>(1.0861613, 0.0, 0.0, 0.0), vec4<f32>(1.0861613, 0.0, 0.0, 1.0861613), vec4<f32>(0.0, 0.0, 1.0861613, 0.0), vec4<f32>(0.0, 1.0861613, 0.0, 0.0), vec4<f32>(1.0861613, 1.0861613, 0.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0861613), vec4<f32>(0.0, 0.0, 1.0861613, 0.0), vec4<f32>(0.0, 1.0861613, 1.0861613, 0.0), vec4<f32>(0.19189253, 0.19189253, 0.19189253, 0.19189253), vec4<f32>(-0.042704843, -0.042704843, -0.042704843, -0.042704843), vec4<f32>(-0.3185721, -0.3185721, -0.3185721, -0.3185721));

struct Responses {
    types_1_4: vec4<f32>,
    types_5_8: vec4<f32>,
    types_9_12: vec4<f32>,
}

fn add(r: ptr<function, Responses>, feature: u32, value: f32) {
    (*r).types_1_4 += value * WEIGHTS[3u * feature];
    (*r).types_5_8 += value * WEIGHTS[3u * feature + 1u];
    (*r).types_9_12 += value * WEIGHTS[3u * feature + 2u];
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

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let w = HALF_SIZE + 1u;
    let extended_width = params.width + w;
    let here = (id.y + w) * extended_width + id.x + w;
    let left = here - w;
    let up = here - w * extended_width;
    let up_left = up - w;
    // Quadrant I reads at `up`, II at `up_left`, III at `left`, IV at `here`.
    let a_here = plane_a[here];
    let b_here = plane_b[here];
    let a_left = plane_a[left];
    let b_left = plane_b[left];
    let a_up = plane_a[up];
    let b_up = plane_b[up];
    let a_up_left = plane_a[up_left];
    let b_up_left = plane_b[up_left];

    var r = Responses(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    // Non-cone blocks: −(sine ⊗ sine).
    add(&r, 0u, -a_up.x);
    add(&r, 1u, -a_up_left.x);
    add(&r, 2u, -a_left.x);
    add(&r, 3u, -a_here.x);
    // Cone blocks along x: sine along x, cosh along y (reversed looking up).
    add(&r, 4u, a_up.z);
    add(&r, 5u, a_up_left.z);
    add(&r, 6u, a_left.y);
    add(&r, 7u, a_here.y);
    // Cone blocks along y: cosh along x (reversed looking left), sine along y.
    add(&r, 8u, a_up.w);
    add(&r, 9u, b_up_left.x);
    add(&r, 10u, b_left.x);
    add(&r, 11u, a_here.w);
    // Rays +x, +y, −x, −y.
    add(&r, 12u, b_here.z);
    add(&r, 13u, b_up.y);
    add(&r, 14u, b_left.z);
    add(&r, 15u, b_here.y);
    // Box sum (zero-mean correction).
    add(&r, 16u, b_here.w);

    var best = Best(r.types_1_4.x, 1u);
    keep_best(&best, r.types_1_4, 1u);
    keep_best(&best, r.types_5_8, 5u);
    keep_best(&best, r.types_9_12, 9u);
    let pixel = id.y * params.width + id.x;
    cornerness[pixel] = best.response;
    corner_type[pixel] = best.number;
}
