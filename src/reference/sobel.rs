//! f64 twin of `shaders/sobel.wgsl`: Canny, steps 1 and 2 (paper §7), the
//! Gaussian smoothing ([`super::gaussian`], along rows then along columns)
//! and the Sobel gradient of the smoothed image.

use crate::plane::Plane;

use super::gaussian::gaussian_pass;

/// Twin of `shaders/sobel.wgsl`: the gradient of `image` smoothed by the
/// separable Gaussian `kernel`.
pub fn smoothed_gradient(image: &Plane<f64>, kernel: &[f64]) -> Plane<[f64; 2]> {
    let rows = gaussian_pass(image, kernel, false);
    sobel(&gaussian_pass(&rows, kernel, true))
}

/// The Sobel gradient (∂/∂column, ∂/∂row) in grey levels per pixel (Sobel
/// divided by 8), over clamped pixels.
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
