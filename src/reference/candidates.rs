//! f64 twin of `shaders/candidates.wgsl`: threshold, border margin, region
//! of interest (paper §7 steps 2–3), the cheap half of the gate.

use crate::config::GateParams;
use crate::plane::Plane;
use crate::roi::Roi;

/// The pixels that pass the threshold, the border margin and the region of
/// interest, in row-major order: the cheap half of the gate, which the edge
/// and angle gates then judge.
pub fn candidates(
    cornerness: &Plane<f64>,
    max_response: f64,
    params: &GateParams,
    roi: Option<&Roi>,
) -> Vec<(i64, i64)> {
    let threshold = f64::max(
        params.threshold_relative * max_response,
        params.threshold_absolute,
    );
    let (width, height) = (cornerness.width as i64, cornerness.height as i64);
    let margin = params.border_margin as i64;
    cornerness
        .coordinates()
        .filter(|&(c, r)| {
            let response = cornerness.get(c, r);
            roi.is_none_or(|m| m.allows(c as u32, r as u32))
                && max_response > 0.0
                && response > 0.0
                && response >= threshold
                && c >= margin
                && r >= margin
                && c < width - margin
                && r < height - margin
        })
        .collect()
}
