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

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> plane_a: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> plane_b: array<vec4<f32>>;
// Per type, one vec4 of weights for each of the 8 vec4 reads below.
@group(0) @binding(3) var<uniform> coefficients: array<vec4<f32>, 96>;
@group(0) @binding(4) var<storage, read_write> cornerness: array<f32>;
@group(0) @binding(5) var<storage, read_write> corner_type: array<u32>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let w = params.half_size + 1u;
    let extended_width = params.width + w;
    // Positions p, p − (W, 0), p − (0, W), p − (W, W) in the extended planes.
    let here = (id.y + w) * extended_width + id.x + w;
    let left = here - w;
    let up = here - w * extended_width;
    let up_left = up - w;
    let v0 = plane_a[here];
    let v1 = plane_b[here];
    let v2 = plane_a[left];
    let v3 = plane_b[left];
    let v4 = plane_a[up];
    let v5 = plane_b[up];
    let v6 = plane_a[up_left];
    let v7 = plane_b[up_left];
    var best = 0.0;
    var best_type = 0u;
    for (var t = 0u; t < TYPES; t++) {
        let k = t * 8u;
        let response = dot(coefficients[k], v0) + dot(coefficients[k + 1u], v1)
            + dot(coefficients[k + 2u], v2) + dot(coefficients[k + 3u], v3)
            + dot(coefficients[k + 4u], v4) + dot(coefficients[k + 5u], v5)
            + dot(coefficients[k + 6u], v6) + dot(coefficients[k + 7u], v7);
        if t == 0u || response > best {
            best = response;
            best_type = t + 1u;
        }
    }
    let pixel = id.y * params.width + id.x;
    cornerness[pixel] = best;
    corner_type[pixel] = best_type;
}
