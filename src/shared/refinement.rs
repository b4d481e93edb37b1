//! The constants of sub-pixel refinement and of the opening angle, one
//! place for both backends: the f64 twins (`reference::refine`,
//! `reference::angle`) read them here, and `shaders/refine.wgsl` gets them
//! as override constants (`gpu::stages::refine`).

/// `det(A) ≥ this · trace(A)²`: the window must hold two edge directions.
/// Two directions 30° apart (a 150° corner) give 0.0625.
pub const MIN_CONDITION: f64 = 0.01;

/// Weighted solves from the detection: each one weights a pixel's line by
/// its distance from the point the solve before it found (the first, from
/// the detection itself), `1 / (1 + d² / ROBUST_SCALE²)`.
///
/// A plain least-squares point is pulled by every line in the window, and
/// in a photograph the window holds other structures beside the corner,
/// more or fewer as the image is zoomed or turned, so the point moves with
/// them. Lines far from the point count less, so it follows the lines that
/// pass near it, and a few solves from the detection let a blurred corner's
/// point walk out to its apex (issue 9, reference backend, radius 5:
/// photos at 2 px 0.869 → 0.876, tuning / held-out photos 0.875 / 0.860 →
/// 0.883 / 0.866; `blur` AP at σ = 0 / 4 / 8 0.984 / 0.979 / 0.970 →
/// 0.991 / 0.983 / 0.973; BENCHMARKS.md, issue 9).
pub const ROBUST_ITERATIONS: u32 = 3;
/// px: a line this far from the point counts half (see
/// [`ROBUST_ITERATIONS`]).
pub const ROBUST_SCALE: f64 = 2.0;

/// The opening angle: pixels this close to the apex (pixels), where the
/// smoothed gradients of the two edges blend, do not vote for an edge's
/// direction.
pub const APEX_ZONE: f64 = 2.0;
/// The opening angle's 2-means iterations.
pub const ANGLE_ITERATIONS: u32 = 4;
/// Each edge must carry at least this share of the window's |g|².
pub const MIN_SHARE: f64 = 0.1;
/// The two edges' doubled angles must differ by more than this (cosine of
/// 20°: edge orientations at least 10° apart).
pub const MAX_DOUBLED_COSINE: f64 = 0.939_692_620_785_908_4;

/// The opening's side: where the bisector between the rays lies this close
/// to square with the type's bright direction (|cos| at most this), the
/// type does not say which side is bright, and the edges' mean gradients
/// decide (see `reference::angle`).
pub const SIDE_TOLERANCE: f64 = 0.01;

/// The override constants of `shaders/refine.wgsl`, by name.
pub fn shader_constants() -> [(&'static str, f64); 8] {
    [
        ("MIN_CONDITION", MIN_CONDITION),
        ("ROBUST_ITERATIONS", ROBUST_ITERATIONS as f64),
        ("ROBUST_SCALE", ROBUST_SCALE),
        ("APEX_ZONE", APEX_ZONE),
        ("ANGLE_ITERATIONS", ANGLE_ITERATIONS as f64),
        ("MIN_SHARE", MIN_SHARE),
        ("MAX_DOUBLED_COSINE", MAX_DOUBLED_COSINE),
        ("SIDE_TOLERANCE", SIDE_TOLERANCE),
    ]
}
