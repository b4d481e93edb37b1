// Corner evidence (issue 9): the structure tensor M of the Canny gradient,
// the products (gx², gx·gy, gy²) under the normalised Gaussian window along
// rows and then along columns (clamped pixels); its smaller eigenvalue λ₂ is
// the evidence, √λ₂ in grey levels per pixel; the score
// S = C₊^(1−w) · √λ₂^w replaces the cornerness in place, 0 where C ≤ 0 or
// √λ₂ ≤ the floor (FLOOR_MULTIPLE times the gradient's noise level, which
// edge_thresholds.wgsl wrote) or √(λ₂/λ₁) < MIN_RATIO. The maximum, the
// threshold, the suppression and the refinement then run on S.
// Twin: `reference::evidence::evidence`.
//
// It also takes the maximum of S over the plane's core (and the region of
// interest), one atomicMax an invocation, as reduce_max.wgsl would (twin
// `reference::reduce_max::max_response_within`), which then does not run:
// a pass over the score plane fewer.
//
// Each invocation walks down a strip of STRIP rows, COLUMNS wide. At each
// row it adds the row's sums along rows to a ring of the last 2r + 1 (r the
// window's radius), then sums the ring down the columns for the row r
// above, so the rows' sums never reach memory: on lavapipe the pass that
// wrote them and the pass that read them back took 1.5–2 times as long
// (BENCHMARKS.md, Speed). Every sum is added in the order of the twin's two
// passes. Eight columns rather than four: lavapipe loads lane by lane, and
// a row's sums for eight columns read 16 gradients where two walks of four
// read 24 (1080p: the stage 11–19 % faster; sixteen columns overflow the
// registers, 3.8 times as slow).

// The window's radius and weights, and the rows of the strip an invocation
// walks: the host writes all three.
const RADIUS: u32 = 4u;
const WINDOW = array<f32, 9>(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
const STRIP: u32 = 64u;

// The columns an invocation walks (the host writes it), four to a vec4.
const COLUMNS: u32 = 8u;
const_assert COLUMNS % 4u == 0u;

const TAPS: u32 = 2u * RADIUS + 1u;
const GROUPS: u32 = COLUMNS / 4u;
// The gradient a row's sums read: the invocation's columns and the radius
// each side.
const SPAN: u32 = COLUMNS + 2u * RADIUS;

// `evidence_weight` and `evidence_noise_multiple`.
override WEIGHT: f32;
override FLOOR_MULTIPLE: f32;
// `evidence_min_ratio`.
override MIN_RATIO: f32;

@group(0) @binding(1) var<storage, read> gradient: array<vec2<f32>>;
// (low, high, noise level, 0)
@group(0) @binding(2) var<storage, read> thresholds: vec4<f32>;
@group(0) @binding(3) var<storage, read_write> cornerness: array<f32>;
// The region of interest over the plane, a byte a pixel, four to a word.
@group(0) @binding(4) var<storage, read> roi: array<u32>;
// The maximum of the score, as `ordered` encodes it (the host clears it).
@group(0) @binding(5) var<storage, read_write> maximum: atomic<u32>;

// The tensor's three components for an invocation's columns.
struct Tensor {
    xx: array<vec4<f32>, GROUPS>,
    xy: array<vec4<f32>, GROUPS>,
    yy: array<vec4<f32>, GROUPS>,
}

// The rows' sums of the last TAPS rows, oldest first.
struct Ring {
    rows: array<Tensor, TAPS>,
}

// The window along `row` for the columns from `first`.
fn add_row(ring: ptr<function, Ring>, first: u32, row: u32) {
    for (var k = 0u; k + 1u < TAPS; k++) {
        (*ring).rows[k] = (*ring).rows[k + 1u];
    }
    let start = row * params.width;
    var xx: array<f32, SPAN>;
    var xy: array<f32, SPAN>;
    var yy: array<f32, SPAN>;
    for (var k = 0u; k < SPAN; k++) {
        let x = u32(clamp(i32(first + k) - i32(RADIUS), 0, i32(params.width) - 1));
        let g = gradient[start + x];
        xx[k] = g.x * g.x;
        xy[k] = g.x * g.y;
        yy[k] = g.y * g.y;
    }
    var sums: Tensor;
    for (var h = 0u; h < GROUPS; h++) {
        var sum_xx = vec4<f32>(0.0);
        var sum_xy = vec4<f32>(0.0);
        var sum_yy = vec4<f32>(0.0);
        for (var j = 0u; j < TAPS; j++) {
            let w = WINDOW[j];
            let b = 4u * h + j;
            sum_xx += w * vec4<f32>(xx[b], xx[b + 1u], xx[b + 2u], xx[b + 3u]);
            sum_xy += w * vec4<f32>(xy[b], xy[b + 1u], xy[b + 2u], xy[b + 3u]);
            sum_yy += w * vec4<f32>(yy[b], yy[b + 1u], yy[b + 2u], yy[b + 3u]);
        }
        sums.xx[h] = sum_xx;
        sums.xy[h] = sum_xy;
        sums.yy[h] = sum_yy;
    }
    (*ring).rows[TAPS - 1u] = sums;
}

@compute @workgroup_size(64, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let first = id.x * COLUMNS;
    let first_row = i32(id.y * STRIP);
    let end_row = min(first_row + i32(STRIP), i32(params.height));
    if first >= params.width || first_row >= end_row {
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
    let r = i32(RADIUS);
    var ring: Ring;
    // The largest score of the strip's pixels in the core that count.
    // −∞, from a variable: WGSL rejects an infinity its constant
    // evaluation makes (the browser holds it to that; naga does not).
    var negative_infinity = 0xff800000u;
    var best = bitcast<f32>(negative_infinity);
    var in_core = false;
    for (var t = first_row - r; t < end_row + r; t++) {
        add_row(&ring, first, u32(clamp(t, 0, i32(params.height) - 1)));
        let y = t - r;
        if y < first_row {
            continue;
        }
        let row = u32(y) * params.width;
        let core_row = u32(y) >= params.core_y0 && u32(y) < params.core_y1;
        for (var h = 0u; h < GROUPS; h++) {
            var m_xx = vec4<f32>(0.0);
            var m_xy = vec4<f32>(0.0);
            var m_yy = vec4<f32>(0.0);
            for (var j = 0u; j < TAPS; j++) {
                let w = WINDOW[j];
                m_xx += w * ring.rows[j].xx[h];
                m_xy += w * ring.rows[j].xy[h];
                m_yy += w * ring.rows[j].yy[h];
            }
            // (λ₁, λ₂) of the four pixels, λ₁ ≥ λ₂ ≥ 0.
            let half_trace = 0.5 * (m_xx + m_yy);
            let spread = sqrt(0.25 * (m_xx - m_yy) * (m_xx - m_yy) + m_xy * m_xy);
            let large = half_trace + spread;
            let small = max(half_trace - spread, vec4<f32>(0.0));
            for (var o = 0u; o < 4u; o++) {
                let x = first + 4u * h + o;
                if x < params.width {
                    let i = row + x;
                    let response = cornerness[i];
                    let both_directions = small[o] >= MIN_RATIO * MIN_RATIO * large[o];
                    var score = 0.0;
                    if response > 0.0 && small[o] > 0.0 && small[o] > floor_squared && both_directions {
                        // C^(1−w) · (√λ₂)^w as one exp2: the pass's cost on CPU
                        // drivers is its transcendental calls.
                        score = exp2((1.0 - WEIGHT) * log2(response) + 0.5 * WEIGHT * log2(small[o]));
                    }
                    cornerness[i] = score;
                    if core_row && x >= params.core_x0 && x < params.core_x1 {
                        in_core = true;
                        if params.masked == 0u || roi_allows(roi[i / 4u], i) {
                            best = max(best, score);
                        }
                    }
                }
            }
        }
    }
    // A strip that holds core pixels but none the region allows gives −∞.
    if in_core {
        atomicMax(&maximum, ordered(best));
    }
}
