//! [`evidence`](super::evidence)'s helper, the first half of
//! `shaders/evidence.wgsl`: the structure tensor of the Canny gradient,
//! `M = Σ w(d) g gᵀ` under a Gaussian window `w` of σ
//! [`evidence_sigma`](crate::DetectorConfig::evidence_sigma) (truncated at
//! `ceil(2.5 σ)`, clamped borders), by two separable passes: along rows,
//! then along columns over the rows' sums, in the order the shader adds
//! them.

use crate::plane::Plane;

pub use crate::config::evidence_window_radius as window_radius;

/// The window's weights, `2r + 1` of them for radius `r`, summing to 1, so
/// that `√λ₂` is a gradient magnitude (grey levels per pixel).
pub fn window(sigma: f64) -> Vec<f64> {
    crate::config::gaussian_weights(sigma, window_radius(sigma))
}

/// One direction of the window over clamped borders.
fn window_pass(input: &Plane<[f64; 3]>, sigma: f64, along_rows: bool) -> Plane<[f64; 3]> {
    let kernel = window(sigma);
    let radius = (kernel.len() / 2) as i64;
    let mut out = input.clone();
    for (c, r) in input.coordinates().collect::<Vec<_>>() {
        let mut sum = [0.0; 3];
        for (k, w) in kernel.iter().enumerate() {
            let j = k as i64 - radius;
            let v = if along_rows {
                input.get_clamped(c + j, r)
            } else {
                input.get_clamped(c, r + j)
            };
            for (s, v) in sum.iter_mut().zip(v) {
                *s += w * v;
            }
        }
        out.set(c, r, sum);
    }
    out
}

/// The structure tensor `(Σ w gx², Σ w gx gy, Σ w gy²)` at every pixel:
/// the gradient's products `(gx², gx gy, gy²)` under the window along rows,
/// then along columns.
pub fn structure_tensor(gradient: &Plane<[f64; 2]>, sigma: f64) -> Plane<[f64; 3]> {
    let products = gradient.map(|g| [g[0] * g[0], g[0] * g[1], g[1] * g[1]]);
    window_pass(&window_pass(&products, sigma, true), sigma, false)
}
