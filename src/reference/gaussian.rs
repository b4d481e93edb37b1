//! [`sobel`](super::sobel)'s helper, the first half of `shaders/sobel.wgsl`:
//! Canny, step 1 (paper §7), one direction of the separable Gaussian
//! smoothing, over clamped pixels.

use crate::plane::Plane;

/// The smoothing along rows (`vertical = false`) or columns, as
/// `shaders/sobel.wgsl` adds it.
pub fn gaussian_pass(image: &Plane<f64>, kernel: &[f64], vertical: bool) -> Plane<f64> {
    let radius = (kernel.len() / 2) as i64;
    let mut out = image.clone();
    for (c, r) in image.coordinates() {
        let sum = (-radius..=radius)
            .map(|j| {
                let (x, y) = if vertical { (c, r + j) } else { (c + j, r) };
                kernel[(j + radius) as usize] * image.get_clamped(x, y)
            })
            .sum();
        out.set(c, r, sum);
    }
    out
}
