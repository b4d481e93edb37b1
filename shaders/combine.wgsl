// Paper §6–7: the twelve type responses as sparse sums of the vertical-pass
// planes read at p, p − (W, 0), p − (0, W) and p − (W, W); the cornerness is
// their maximum and the type its arg-max (lowest number on a tie). Which
// values each type sums, and with what weight, is the host's CombineTable.

struct Params {
    width: u32,
    height: u32,
    half_size: u32,
    _pad: u32,
}

const TYPES: u32 = 12u;
const TERMS: u32 = 8u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> plane_a: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> plane_b: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> term_indices: array<u32>;
@group(0) @binding(4) var<storage, read> term_coefficients: array<f32>;
@group(0) @binding(5) var<storage, read_write> cornerness: array<f32>;
@group(0) @binding(6) var<storage, read_write> corner_type: array<u32>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let w = params.half_size + 1u;
    let extended_width = params.width + w;
    var values: array<f32, 32>;
    for (var position = 0u; position < 4u; position++) {
        let column = id.x + w - w * (position & 1u);
        let row = id.y + w - w * ((position >> 1u) & 1u);
        let i = row * extended_width + column;
        let a = plane_a[i];
        let b = plane_b[i];
        let base = position * 8u;
        values[base + 0u] = a.x;
        values[base + 1u] = a.y;
        values[base + 2u] = a.z;
        values[base + 3u] = a.w;
        values[base + 4u] = b.x;
        values[base + 5u] = b.y;
        values[base + 6u] = b.z;
        values[base + 7u] = b.w;
    }
    var best = 0.0;
    var best_type = 0u;
    for (var t = 0u; t < TYPES; t++) {
        var response = 0.0;
        for (var k = 0u; k < TERMS; k++) {
            let term = t * TERMS + k;
            response += term_coefficients[term] * values[term_indices[term]];
        }
        if t == 0u || response > best {
            best = response;
            best_type = t + 1u;
        }
    }
    let pixel = id.y * params.width + id.x;
    cornerness[pixel] = best;
    corner_type[pixel] = best_type;
}
