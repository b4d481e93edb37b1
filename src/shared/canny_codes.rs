//! What the GPU stages and their f64 twins must agree on for Canny's part
//! (paper §7): how edge classes are stored and how the histogram of
//! gradient magnitudes is keyed. Both backends read these; neither owns them.

/// Edge classes as the shaders store them.
pub const NOT_EDGE: u32 = 0;
pub const WEAK_EDGE: u32 = 1;
pub const STRONG_EDGE: u32 = 2;

/// `|g|²`'s f32 bits shifted right by this give its histogram bin (the top
/// 16 bits: sign, exponent, 7 mantissa bits: bins 0.8% wide, relative).
pub const KEY_SHIFT: u32 = 16;
/// Bins of the histogram: every key of a non-negative f32.
pub const BINS: usize = 1 << (31 - KEY_SHIFT);
