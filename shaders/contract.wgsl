// What the stages and their f64 twins agree on (`src/shared/`), after the
// constants that the host writes ahead of this file from the Rust ones
// (`contract` in `src/gpu/shaders.rs`): the edge classes NOT_EDGE,
// WEAK_EDGE and STRONG_EDGE, the histogram's KEY_SHIFT and BINS, the list
// walks' LIST_GROUP and the TIE_TOLERANCE of the tie rule below.

// The tie rule of `shared::tie::beats`: `a` exceeds `b` by more than the
// tie tolerance, so values that differ by rounding alone are equal.
fn beats(a: f32, b: f32) -> bool {
    return a > b * (1.0 + TIE_TOLERANCE);
}

