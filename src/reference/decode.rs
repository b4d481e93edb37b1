//! f64 twin of `shaders/decode.wgsl`.

use crate::input::GrayInput;
use crate::plane::Plane;

/// Twin of `shaders/decode.wgsl`: pixels on the 0–255 grey-level scale, with
/// non-finite pixels (NaN, ±∞) as 0.
pub fn decode(input: &GrayInput) -> Plane<f64> {
    let scale = input.scale();
    let data = (0..input.pixel_count())
        .map(|i| input.raw(i))
        .map(|v| if v.is_finite() { v * scale } else { 0.0 })
        .collect();
    Plane::new(input.width as usize, input.height as usize, data)
}
