//! f64 twin of `shaders/sobel.wgsl`: Canny, step 2 (paper §7), the Sobel
//! gradient of the smoothed image.

use crate::plane::Plane;

/// Twin of `shaders/sobel.wgsl`: (∂/∂column, ∂/∂row) in grey levels per pixel
/// (Sobel divided by 8), over clamped pixels.
pub fn sobel(smoothed: &Plane<f64>) -> Plane<[f64; 2]> {
    let mut out = Plane::filled(0, 0, smoothed.width, smoothed.height, [0.0; 2]);
    for (c, r) in smoothed.coordinates() {
        let p = |dc: i64, dr: i64| smoothed.get_clamped(c + dc, r + dr);
        let gx = (p(1, -1) + 2.0 * p(1, 0) + p(1, 1)) - (p(-1, -1) + 2.0 * p(-1, 0) + p(-1, 1));
        let gy = (p(-1, 1) + 2.0 * p(0, 1) + p(1, 1)) - (p(-1, -1) + 2.0 * p(0, -1) + p(1, -1));
        out.set(c, r, [gx / 8.0, gy / 8.0]);
    }
    out
}
