//! f64 twin of `shaders/strongest.wgsl`: with `max_corners`, the cut below
//! which survivors are neither selected nor refined (why: `shared::strongest`).
//!
//! The reference backend selects and refines every survivor (it needs no
//! cut to list the same corners); this is the stage tests' twin.

use crate::plane::Plane;
use crate::shared::canny_codes::{BINS, KEY_SHIFT};

/// The lower edge of the highest response key whose bin and those above
/// hold at least `wanted` of the survivors (`> 0`) within `core`
/// (`[x0, y0, x1, y1)`), keyed in f32 as the GPU keys them; 0 where
/// `wanted` is 0, where the survivors are fewer, or where none lies below.
pub fn cut(survivors: &Plane<f64>, core: [i64; 4], wanted: u32) -> f32 {
    if wanted == 0 {
        return 0.0;
    }
    let mut histogram = vec![0u64; BINS];
    let [x0, y0, x1, y1] = core;
    for (c, r) in survivors.coordinates() {
        let response = survivors.get(c, r) as f32;
        let within = (x0..x1).contains(&c) && (y0..y1).contains(&r);
        if within && response > 0.0 {
            histogram[(response.to_bits() >> KEY_SHIFT) as usize] += 1;
        }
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
    use super::*;

    #[test]
    fn the_cut_keeps_at_least_wanted_and_the_highest_such_key() {
        // Responses 1..=10, one pixel each, each in a bin of its own.
        let plane = Plane::new(10, 1, (1..=10).map(f64::from).collect());
        let core = [0, 0, 10, 1];
        let cut = cut(&plane, core, 3);
        assert_eq!(cut, 8.0);
        assert_eq!(super::cut(&plane, core, 10), 0.0, "none below");
        assert_eq!(super::cut(&plane, core, 11), 0.0, "fewer than wanted");
        assert_eq!(super::cut(&plane, core, 0), 0.0, "none wanted");
        // Outside the core nothing counts.
        assert_eq!(super::cut(&plane, [0, 0, 5, 1], 3), 3.0);
    }
}
