// Paper §6–7: the twelve type responses from the vertical-pass planes read
// at p, p − (W, 0), p − (0, W) and p − (W, W). Those reads give seventeen
// features (per quadrant the non-cone block and the cone blocks along x and
// along y; four rays; the box sum: `submask::feature_reads` on the host), and
// each type is a weighted sum of them (the host's CombineTable). The
// cornerness is the largest response, its type the arg-max (lowest number on
// a tie). Weights are vec4s over types and every read is spelled out, so all
// indices are constants.

// The mask half-size n.
override HALF_SIZE: u32;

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

// The weights come as constant indices into WEIGHTS, which WGSL folds into
// literals: indexed by a variable, the array was copied into a local for
// each feature, and compiling that took 80-110 ms on lavapipe.
fn add(r: ptr<function, Responses>, value: f32, types_1_4: vec4<f32>, types_5_8: vec4<f32>, types_9_12: vec4<f32>) {
    (*r).types_1_4 += value * types_1_4;
    (*r).types_5_8 += value * types_5_8;
    (*r).types_9_12 += value * types_9_12;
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
    add(&r, -a_up.x, WEIGHTS[0], WEIGHTS[1], WEIGHTS[2]);
    add(&r, -a_up_left.x, WEIGHTS[3], WEIGHTS[4], WEIGHTS[5]);
    add(&r, -a_left.x, WEIGHTS[6], WEIGHTS[7], WEIGHTS[8]);
    add(&r, -a_here.x, WEIGHTS[9], WEIGHTS[10], WEIGHTS[11]);
    // Cone blocks along x: sine along x, cosh along y (reversed looking up).
    add(&r, a_up.z, WEIGHTS[12], WEIGHTS[13], WEIGHTS[14]);
    add(&r, a_up_left.z, WEIGHTS[15], WEIGHTS[16], WEIGHTS[17]);
    add(&r, a_left.y, WEIGHTS[18], WEIGHTS[19], WEIGHTS[20]);
    add(&r, a_here.y, WEIGHTS[21], WEIGHTS[22], WEIGHTS[23]);
    // Cone blocks along y: cosh along x (reversed looking left), sine along y.
    add(&r, a_up.w, WEIGHTS[24], WEIGHTS[25], WEIGHTS[26]);
    add(&r, b_up_left.x, WEIGHTS[27], WEIGHTS[28], WEIGHTS[29]);
    add(&r, b_left.x, WEIGHTS[30], WEIGHTS[31], WEIGHTS[32]);
    add(&r, a_here.w, WEIGHTS[33], WEIGHTS[34], WEIGHTS[35]);
    // Rays +x, +y, −x, −y.
    add(&r, b_here.z, WEIGHTS[36], WEIGHTS[37], WEIGHTS[38]);
    add(&r, b_up.y, WEIGHTS[39], WEIGHTS[40], WEIGHTS[41]);
    add(&r, b_left.z, WEIGHTS[42], WEIGHTS[43], WEIGHTS[44]);
    add(&r, b_here.y, WEIGHTS[45], WEIGHTS[46], WEIGHTS[47]);
    // Box sum (zero-mean correction).
    add(&r, b_here.w, WEIGHTS[48], WEIGHTS[49], WEIGHTS[50]);

    var best = Best(r.types_1_4.x, 1u);
    keep_best(&best, r.types_1_4, 1u);
    keep_best(&best, r.types_5_8, 5u);
    keep_best(&best, r.types_9_12, 9u);
    let pixel = id.y * params.width + id.x;
    cornerness[pixel] = best.response;
    corner_type[pixel] = best.number;
}
