// With `max_corners`, only the strongest candidates go on to the gates,
// suppression and refinement (why, and the fallback:
// `src/shared/strongest.rs`). candidates.wgsl, counting, has filled the
// histogram of the candidates' responses; one invocation finds the highest
// key whose bin and those above hold at least `params.strongest_wanted`
// candidates and writes that key's lower edge as the cut below which
// candidates.wgsl, listing, leaves pixels out. The cut is 0 (nothing cut)
// where the candidates are fewer than wanted or where none lies below (and,
// as a guard, where nothing is wanted: the host asks for at least one).

@group(0) @binding(1) var<storage, read_write> response_histogram: array<atomic<u32>>;
@group(0) @binding(2) var<storage, read_write> cut: array<f32>;

fn find_cut() -> f32 {
    let wanted = params.strongest_wanted;
    if wanted == 0u {
        return 0.0;
    }
    var above = 0u;
    var key = BINS;
    for (var k = BINS; k > 0u; k--) {
        above += atomicLoad(&response_histogram[k - 1u]);
        if above >= wanted {
            key = k - 1u;
            break;
        }
    }
    if key == BINS {
        return 0.0;
    }
    for (var k = 0u; k < key; k++) {
        if atomicLoad(&response_histogram[k]) > 0u {
            return bitcast<f32>(key << KEY_SHIFT);
        }
    }
    return 0.0;
}

@compute @workgroup_size(1)
fn main() {
    cut[0] = find_cut();
}
