// Paper §7 step 4 and the edge gate, over the candidates that
// candidates.wgsl listed (threshold, border margin and region of interest
// already passed): edge gating and gradient-angle gating (see
// `reference::gate` for why the gate judges the window's edge pixels, not
// the candidate's own gradient). Writes the cornerness of every candidate
// that passes into the survivors plane (which the host cleared);
// select.wgsl then suppresses non-maxima among the survivors.

// A candidate needs an edge pixel within this Chebyshev radius.
override EDGE_RADIUS: u32;
// Whether the edge gate and the angle gate judge (`edge_gate`,
// `angle_gate`): with both off every candidate survives.
override EDGE_GATE: bool;
override ANGLE_GATE: bool;

@group(0) @binding(1) var<storage, read> cornerness: array<f32>;
@group(0) @binding(2) var<storage, read> gradient: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read> edges: array<u32>;
@group(0) @binding(4) var<storage, read> candidate_count: array<u32>;
@group(0) @binding(5) var<storage, read> candidates: array<u32>;
@group(0) @binding(6) var<storage, read_write> survivors: array<f32>;

fn inside(p: vec2<i32>) -> bool {
    return p.x >= 0 && p.y >= 0 && p.x < i32(params.width) && p.y < i32(params.height);
}

fn index(p: vec2<i32>) -> u32 {
    return u32(p.y) * params.width + u32(p.x);
}

// Beyond the border the image replicates, as for the filters.
fn clamped(p: vec2<i32>) -> u32 {
    return index(clamp(p, vec2<i32>(0), vec2<i32>(i32(params.width) - 1, i32(params.height) - 1)));
}

// Orientations modulo 180°: the two sides of a thin line count as one.
fn similar_orientation(a: vec2<f32>, b: vec2<f32>) -> bool {
    let d = dot(a, b);
    return d * d >= params.angle_cos2 * dot(a, a) * dot(b, b);
}

// The edge gate and both tests of `reference::gate`'s angle gate, over one
// window of radius max(EDGE_RADIUS, 1): an edge pixel within EDGE_RADIUS;
// fewer than two edge pixels sharing the candidate's own orientation (the
// paper's test); and edge pixels spanning two orientations (at least two turn
// away from a strongest one by more than the tolerance).
fn passes_edge_and_angle_gates(p: vec2<i32>) -> bool {
    if !EDGE_GATE && !ANGLE_GATE {
        return true;
    }
    let radius = i32(EDGE_RADIUS);
    let window = max(radius, 1);
    let own = gradient[index(p)];
    var near_edge = false;
    var strongest = 0.0;
    var along_own = 0u;
    for (var dy = -window; dy <= window; dy++) {
        for (var dx = -window; dx <= window; dx++) {
            let raw = p + vec2<i32>(dx, dy);
            let q = clamped(raw);
            if edges[q] == STRONG_EDGE {
                near_edge = near_edge || (inside(raw) && abs(dx) <= radius && abs(dy) <= radius);
                let g = gradient[q];
                strongest = max(strongest, dot(g, g));
                if (dx != 0 || dy != 0) && similar_orientation(own, g) {
                    along_own += 1u;
                }
            }
        }
    }
    if (EDGE_GATE && !near_edge) || (ANGLE_GATE && along_own >= 2u) {
        return false;
    }
    if !ANGLE_GATE {
        return true;
    }
    // Every edge pixel that ties with the strongest is tried, so a tie does
    // not depend on the scan's direction.
    for (var sy = -window; sy <= window; sy++) {
        for (var sx = -window; sx <= window; sx++) {
            let s = clamped(p + vec2<i32>(sx, sy));
            let reference = gradient[s];
            if edges[s] != STRONG_EDGE || beats(strongest, dot(reference, reference)) {
                continue;
            }
            var turned = 0u;
            for (var dy = -window; dy <= window; dy++) {
                for (var dx = -window; dx <= window; dx++) {
                    let q = clamped(p + vec2<i32>(dx, dy));
                    if edges[q] == STRONG_EDGE && !similar_orientation(reference, gradient[q]) {
                        turned += 1u;
                    }
                }
            }
            if turned >= 2u {
                return true;
            }
        }
    }
    return false;
}

@compute @workgroup_size(LIST_GROUP)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let count = candidate_count[0];
    for (var k = id.x; k < count; k += groups.x * LIST_GROUP) {
        let i = candidates[k];
        let p = vec2<i32>(i32(i % params.width), i32(i / params.width));
        if passes_edge_and_angle_gates(p) {
            survivors[i] = cornerness[i];
        }
    }
}
