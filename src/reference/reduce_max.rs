//! f64 twin of `shaders/reduce_max.wgsl`: the maximum cornerness, for the
//! relative threshold (paper §7 step 2), over the plane or over a region of
//! interest's allowed pixels.

use crate::plane::Plane;
use crate::roi::Roi;

/// Twin of `shaders/reduce_max.wgsl`.
pub fn max_response(cornerness: &Plane<f64>) -> f64 {
    max_response_within(cornerness, None)
}

/// Twin of `shaders/reduce_max.wgsl` with a region of interest of the
/// plane's size: the maximum over its allowed pixels (−∞ when none is).
pub fn max_response_within(cornerness: &Plane<f64>, roi: Option<&Roi>) -> f64 {
    cornerness
        .data
        .iter()
        .enumerate()
        .filter(|&(i, _)| roi.is_none_or(|m| m.data()[i] != 0))
        .map(|(_, &v)| v)
        .fold(f64::NEG_INFINITY, f64::max)
}
