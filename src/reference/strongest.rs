//! f64 twin of `shaders/strongest.wgsl` (and of `candidates.wgsl`'s
//! counting): with `max_corners`, the cut below which candidates are not
//! listed (why: `shared::strongest`).
//!
//! The reference backend lists every candidate (it needs no cut to list
//! the same corners); this is the stage tests' twin.

use crate::shared::canny_codes::{BINS, KEY_SHIFT};

/// The lower edge of the highest response key whose bin and those above
/// hold at least `wanted` of the candidates' `responses` (each `> 0`),
/// keyed in f32 as the GPU keys them; 0 where `wanted` is 0, where the
/// candidates are fewer, or where none lies below.
pub fn cut(responses: impl IntoIterator<Item = f32>, wanted: u32) -> f32 {
    if wanted == 0 {
        return 0.0;
    }
    let mut histogram = vec![0u64; BINS];
    for response in responses {
        histogram[(response.to_bits() >> KEY_SHIFT) as usize] += 1;
    }
    let mut above = 0;
    let Some(key) = (0..BINS).rev().find(|&k| {
        above += histogram[k];
        above >= u64::from(wanted)
    }) else {
        return 0.0;
    };
    if histogram[..key].iter().all(|&n| n == 0) {
        return 0.0;
    }
    f32::from_bits((key as u32) << KEY_SHIFT)
}

#[cfg(test)]
mod tests {
    use super::cut;

    #[test]
    fn the_cut_keeps_at_least_wanted_and_the_highest_such_key() {
        // Responses 1..=10, each in a bin of its own.
        let responses = || (1..=10).map(|v| v as f32);
        assert_eq!(cut(responses(), 3), 8.0);
        assert_eq!(cut(responses(), 10), 0.0, "none below");
        assert_eq!(cut(responses(), 11), 0.0, "fewer than wanted");
        assert_eq!(cut(responses(), 0), 0.0, "none wanted");
        // Two in one bin: the cut keeps both.
        let tied = [1.0, 2.0, 5.0, 5.0001];
        assert_eq!(cut(tied, 1), 5.0);
    }
}
