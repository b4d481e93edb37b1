//! f64 twin of `shaders/hysteresis.wgsl` (over the weak pixels that
//! `shaders/canny_nms.wgsl` lists): Canny, step 4 (paper §7).

use crate::plane::Plane;
use crate::shared::canny_codes::{STRONG_EDGE, WEAK_EDGE};

/// Twin of `shaders/hysteresis.wgsl`: every weak edge 8-connected to a strong
/// one becomes strong. The GPU iterates to the same fixed point; this walks it.
pub fn hysteresis(classes: &Plane<u32>) -> Plane<u32> {
    let mut out = classes.clone();
    let mut stack: Vec<(i64, i64)> = out
        .coordinates()
        .filter(|&(c, r)| out.get(c, r) == STRONG_EDGE)
        .collect();
    while let Some((c, r)) = stack.pop() {
        for dr in -1..=1 {
            for dc in -1..=1 {
                let (x, y) = (c + dc, r + dr);
                if out.contains(x, y) && out.get(x, y) == WEAK_EDGE {
                    out.set(x, y, STRONG_EDGE);
                    stack.push((x, y));
                }
            }
        }
    }
    out
}
