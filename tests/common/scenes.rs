//! Synthetic scenes with known corners, drawn by area sampling.

use rand::Rng;

/// Renders `inside(x, y)` (pixel-centre coordinates: pixel (c, r) covers
/// [c − ½, c + ½] × [r − ½, r + ½]) with 8×8 samples per pixel.
pub fn render(
    width: u32,
    height: u32,
    background: f64,
    foreground: f64,
    inside: impl Fn(f64, f64) -> bool,
) -> Vec<f64> {
    const S: usize = 8;
    let mut out = Vec::with_capacity((width * height) as usize);
    for r in 0..height {
        for c in 0..width {
            let mut hits = 0;
            for i in 0..S {
                for j in 0..S {
                    let x = c as f64 - 0.5 + (i as f64 + 0.5) / S as f64;
                    let y = r as f64 - 0.5 + (j as f64 + 0.5) / S as f64;
                    hits += inside(x, y) as usize;
                }
            }
            let f = hits as f64 / (S * S) as f64;
            out.push(background + f * (foreground - background));
        }
    }
    out
}

/// Adds Gaussian noise of standard deviation `sigma` and quantises to u8.
pub fn to_u8(values: &[f64], width: u32, height: u32, sigma: f64, seed: u64) -> image::GrayImage {
    let mut rng = super::rng(seed);
    let mut gauss = move || {
        let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-12), rng.random());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let data = values
        .iter()
        .map(|v| (v + sigma * gauss()).round().clamp(0.0, 255.0) as u8)
        .collect();
    image::GrayImage::from_raw(width, height, data).unwrap()
}

/// A wedge with its apex at (ax, ay), bisected by the direction `bisector`
/// (degrees, counter-clockwise from +x with y up), of opening `angle` degrees.
pub fn wedge(ax: f64, ay: f64, bisector: f64, angle: f64) -> impl Fn(f64, f64) -> bool {
    let (b, half) = (bisector.to_radians(), (angle / 2.0).to_radians());
    move |x, y| {
        let (dx, dy) = (x - ax, -(y - ay));
        if dx == 0.0 && dy == 0.0 {
            return true;
        }
        let mut d = dy.atan2(dx) - b;
        while d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        }
        while d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        d.abs() <= half
    }
}

/// Whether (x, y) lies inside the polygon `poly` (even-odd rule).
pub fn inside_polygon(poly: &[(f64, f64)], x: f64, y: f64) -> bool {
    let mut inside = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a.1 > y) != (b.1 > y) && x < a.0 + (y - a.1) * (b.0 - a.0) / (b.1 - a.1) {
            inside = !inside;
        }
    }
    inside
}
