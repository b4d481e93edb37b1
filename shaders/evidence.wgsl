// Corner evidence, second half (issue 9): the window along columns over the
// rows' sums gives the structure tensor M; its smaller eigenvalue λ₂ is the
// evidence, √λ₂ in grey levels per pixel; the score
// S = C₊^(1−w) · √λ₂^w replaces the cornerness in place, 0 where C ≤ 0 or
// √λ₂ ≤ the floor (FLOOR_MULTIPLE times the gradient's noise level, which
// edge_thresholds.wgsl wrote) or √(λ₂/λ₁) < MIN_RATIO. The maximum, the threshold, the suppression
// and the refinement then run on S. Twin: `reference::evidence::evidence`.

const RADIUS: u32 = 4u;
const OUTPUTS: u32 = 4u;
const SPAN: u32 = OUTPUTS + 2u * RADIUS;
const WINDOW = array<f32, 9>(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);

// `evidence_weight` and `evidence_noise_multiple`.
override WEIGHT: f32;
override FLOOR_MULTIPLE: f32;
// `evidence_min_ratio`.
override MIN_RATIO: f32;

@group(0) @binding(1) var<storage, read> rows: array<vec4<f32>>;
// (low, high, noise level, 0)
@group(0) @binding(2) var<storage, read> thresholds: vec4<f32>;
@group(0) @binding(3) var<storage, read_write> cornerness: array<f32>;

// (λ₁, λ₂), λ₁ ≥ λ₂ ≥ 0.
fn eigenvalues(m: vec3<f32>) -> vec2<f32> {
    let half_trace = 0.5 * (m.x + m.z);
    let spread = sqrt(0.25 * (m.x - m.z) * (m.x - m.z) + m.y * m.y);
    return vec2<f32>(half_trace + spread, max(half_trace - spread, 0.0));
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let first = id.y * OUTPUTS;
    if id.x >= params.width || first >= params.height {
        return;
    }
    // With no floor the noise level is never read: absolute Canny
    // thresholds leave it unwritten.
    var noise_floor = 0.0;
    if FLOOR_MULTIPLE > 0.0 {
        noise_floor = FLOOR_MULTIPLE * thresholds.z;
    }
    // √λ₂ > floor, compared squared (the floor is ≥ 0).
    let floor_squared = noise_floor * noise_floor;
    var column: array<vec3<f32>, SPAN>;
    for (var k = 0u; k < SPAN; k++) {
        let y = u32(clamp(i32(first + k) - i32(RADIUS), 0, i32(params.height) - 1));
        column[k] = rows[y * params.width + id.x].xyz;
    }
    for (var o = 0u; o < OUTPUTS; o++) {
        if first + o < params.height {
            var m = vec3<f32>(0.0);
            for (var j = 0u; j <= 2u * RADIUS; j++) {
                m += WINDOW[j] * column[o + j];
            }
            let lambda = eigenvalues(m);
            let both_directions = lambda.y >= MIN_RATIO * MIN_RATIO * lambda.x;
            let i = (first + o) * params.width + id.x;
            let response = cornerness[i];
            var score = 0.0;
            if response > 0.0 && lambda.y > 0.0 && lambda.y > floor_squared && both_directions {
                // C^(1−w) · (√λ₂)^w as one exp2: the pass's cost on CPU
                // drivers is its transcendental calls.
                score = exp2((1.0 - WEIGHT) * log2(response) + 0.5 * WEIGHT * log2(lambda.y));
            }
            cornerness[i] = score;
        }
    }
}
