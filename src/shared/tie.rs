//! The tie rule: when one value beats another in a comparison of two
//! pixels. The shaders get the same rule with the same tolerance (written
//! into their prelude by `gpu::shaders`).

/// Values this close, relative to the smaller, are equal to every decision
/// that compares two pixels (edge and corner non-maximum suppression, the
/// angle gate's strongest edge). The image's symmetries only permute the
/// terms of each sum, so a mirrored pixel's value can differ from the
/// original's by rounding; a tie broken by scan order or by rounding would
/// move corners under a mirror. Far above f32 rounding, far below any
/// difference a corner makes.
pub const TIE_TOLERANCE: f64 = 1e-4;

/// Whether `a` exceeds `b` by more than the tie tolerance (both ≥ 0).
pub fn beats(a: f64, b: f64) -> bool {
    a > b * (1.0 + TIE_TOLERANCE)
}
