//! Synthetic scenes with exact ground truth: anti-aliased polygons (convex
//! corners 30°–150°, reflex corners of L shapes, crosses and stars), discs and
//! ellipses as distractors, both polarities, Gaussian noise.
//!
//! Coordinates are pixel centres: pixel (c, r) covers [c−½, c+½]×[r−½, r+½],
//! x is the column and y the row. Everything is drawn from a seeded ChaCha8
//! generator, so a seed gives the same scene on every machine.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Grey level of the dark side.
pub const DARK: f64 = 78.0;
/// Grey level of the bright side (contrast 100).
pub const BRIGHT: f64 = 178.0;
/// Supersampling per axis (8×8 samples per pixel).
pub const SUPERSAMPLE: usize = 8;
/// Smallest distance between any two vertices of a polygon, pixels.
pub const MIN_VERTEX_GAP: f64 = 10.0;
/// Smallest distance of any shape point from the border of its cell, pixels.
pub const CELL_MARGIN: f64 = 10.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Polarity {
    /// Bright shapes on a dark ground.
    BrightOnDark,
    /// Dark shapes on a bright ground.
    DarkOnBright,
}

impl Polarity {
    pub fn name(self) -> &'static str {
        match self {
            Polarity::BrightOnDark => "bright-on-dark",
            Polarity::DarkOnBright => "dark-on-bright",
        }
    }

    pub fn parse(s: &str) -> Option<Polarity> {
        match s {
            "bright-on-dark" => Some(Polarity::BrightOnDark),
            "dark-on-bright" => Some(Polarity::DarkOnBright),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrueCorner {
    pub x: f64,
    pub y: f64,
    /// Interior angle of the polygon at the vertex, degrees (> 180: reflex).
    pub angle: f64,
}

#[derive(Clone, Debug)]
pub enum Shape {
    /// Vertices in image coordinates, either orientation, simple polygon.
    Polygon(Vec<(f64, f64)>),
    /// Centre, half-axes, rotation (radians).
    Ellipse {
        cx: f64,
        cy: f64,
        a: f64,
        b: f64,
        theta: f64,
    },
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub width: u32,
    pub height: u32,
    pub polarity: Polarity,
    pub shapes: Vec<Shape>,
}

/// Interior angles (degrees) of a simple polygon, one per vertex.
pub fn interior_angles(v: &[(f64, f64)]) -> Vec<f64> {
    let n = v.len();
    let area2: f64 = (0..n)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum();
    let orient = area2.signum();
    (0..n)
        .map(|i| {
            let p = v[(i + n - 1) % n];
            let c = v[i];
            let q = v[(i + 1) % n];
            let d1 = (c.0 - p.0, c.1 - p.1);
            let d2 = (q.0 - c.0, q.1 - c.1);
            let cross = d1.0 * d2.1 - d1.1 * d2.0;
            let dot = d1.0 * d2.0 + d1.1 * d2.1;
            let turn = cross.atan2(dot).to_degrees() * orient;
            180.0 - turn
        })
        .collect()
}

/// Whether every angle is a corner the benchmark counts: convex 30°–150° or
/// reflex 210°–330°.
fn angles_ok(angles: &[f64]) -> bool {
    angles
        .iter()
        .all(|&a| (30.0..=150.0).contains(&a) || (210.0..=330.0).contains(&a))
}

fn gaps_ok(v: &[(f64, f64)]) -> bool {
    for i in 0..v.len() {
        for j in i + 1..v.len() {
            if (v[i].0 - v[j].0).hypot(v[i].1 - v[j].1) < MIN_VERTEX_GAP {
                return false;
            }
        }
    }
    true
}

/// Centres a local polygon on its bounding box and scales it to `radius`
/// (largest distance from the centre).
fn normalise(v: Vec<(f64, f64)>, radius: f64) -> Vec<(f64, f64)> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in &v {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let r = v
        .iter()
        .map(|&(x, y)| (x - cx).hypot(y - cy))
        .fold(0.0, f64::max);
    v.into_iter()
        .map(|(x, y)| ((x - cx) * radius / r, (y - cy) * radius / r))
        .collect()
}

fn triangle(rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    let a: f64 = rng.random_range(30.0..120.0);
    let b: f64 = rng.random_range(30.0..(150.0 - a));
    let c = 180.0 - a - b;
    // A at origin, B on +x; C from the law of sines (side AB opposite C).
    let ab = 1.0;
    let ac = ab * b.to_radians().sin() / c.to_radians().sin();
    vec![
        (0.0, 0.0),
        (ab, 0.0),
        (ac * a.to_radians().cos(), ac * a.to_radians().sin()),
    ]
}

fn convex_polygon(rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    let k = rng.random_range(4..=8usize);
    let jitter = if k > 5 { 0.15 } else { 0.3 };
    let mut t: Vec<f64> = (0..k)
        .map(|i| (i as f64 + rng.random_range(-jitter..jitter)) * 2.0 * PI / k as f64)
        .collect();
    t.sort_by(f64::total_cmp);
    t.iter()
        .map(|&t| {
            let r = if k > 5 {
                rng.random_range(0.85..1.0)
            } else {
                rng.random_range(0.65..1.0)
            };
            (r * t.cos(), r * t.sin())
        })
        .collect()
}

fn l_shape(rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    let w: f64 = rng.random_range(50.0..90.0);
    let h: f64 = rng.random_range(50.0..90.0);
    let t: f64 = rng.random_range(18.0..32.0);
    vec![(0.0, 0.0), (w, 0.0), (w, t), (t, t), (t, h), (0.0, h)]
}

fn cross_shape(rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    let a: f64 = rng.random_range(10.0..16.0); // half arm width
    let l: f64 = rng.random_range(36.0..48.0); // arm reach
    vec![
        (a, a),
        (a, l),
        (-a, l),
        (-a, a),
        (-l, a),
        (-l, -a),
        (-a, -a),
        (-a, -l),
        (a, -l),
        (a, -a),
        (l, -a),
        (l, a),
    ]
}

fn star(rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    let k = rng.random_range(4..=6usize);
    let ratio: f64 = rng.random_range(0.45..0.7);
    (0..2 * k)
        .map(|i| {
            let t = i as f64 * PI / k as f64;
            let r = if i % 2 == 0 { 1.0 } else { ratio };
            (r * t.cos(), r * t.sin())
        })
        .collect()
}

fn rotate_translate(v: &[(f64, f64)], theta: f64, cx: f64, cy: f64) -> Vec<(f64, f64)> {
    let (s, c) = theta.sin_cos();
    v.iter()
        .map(|&(x, y)| (cx + c * x - s * y, cy + s * x + c * y))
        .collect()
}

/// One shape inside the cell `[x0, x0+size)×[y0, y0+size)` (in pixel-edge
/// coordinates: the cell's pixels are x0..x0+size).
fn random_shape(rng: &mut ChaCha8Rng, x0: f64, y0: f64, size: f64) -> Shape {
    let room = size / 2.0 - CELL_MARGIN;
    // Pixel-centre coordinates of the cell centre.
    let (ccx, ccy) = (x0 + size / 2.0 - 0.5, y0 + size / 2.0 - 0.5);
    let kind = rng.random_range(0..100u32);
    if kind < 18 {
        // Distractor: a disc or an ellipse.
        let a = rng.random_range(14.0..room * 0.9);
        let b = if rng.random_bool(0.5) {
            a
        } else {
            a * rng.random_range(0.4..0.85)
        };
        let jitter = room - a;
        return Shape::Ellipse {
            cx: ccx + rng.random_range(-jitter..=jitter),
            cy: ccy + rng.random_range(-jitter..=jitter),
            a,
            b,
            theta: rng.random_range(0.0..PI),
        };
    }
    loop {
        let local = match kind {
            18..=33 => triangle(rng),
            34..=59 => convex_polygon(rng),
            60..=72 => l_shape(rng),
            73..=82 => cross_shape(rng),
            _ => star(rng),
        };
        let radius = rng.random_range(room * 0.6..room);
        let local = normalise(local, radius);
        let jitter = room - radius;
        let v = rotate_translate(
            &local,
            rng.random_range(0.0..2.0 * PI),
            ccx + rng.random_range(-jitter..=jitter),
            ccy + rng.random_range(-jitter..=jitter),
        );
        if angles_ok(&interior_angles(&v)) && gaps_ok(&v) {
            return Shape::Polygon(v);
        }
    }
}

/// A scene of `cells × cells` cells, one shape per cell.
pub fn random_scene(seed: u64, size: u32, polarity: Polarity) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cells = (size / 128).max(1);
    let cell = size as f64 / cells as f64;
    let mut shapes = Vec::new();
    for cy in 0..cells {
        for cx in 0..cells {
            shapes.push(random_shape(
                &mut rng,
                cx as f64 * cell,
                cy as f64 * cell,
                cell,
            ));
        }
    }
    Scene {
        width: size,
        height: size,
        polarity,
        shapes,
    }
}

impl Scene {
    pub fn ground_truth(&self) -> Vec<TrueCorner> {
        let mut out = Vec::new();
        for shape in &self.shapes {
            if let Shape::Polygon(v) = shape {
                for (&(x, y), angle) in v.iter().zip(interior_angles(v)) {
                    out.push(TrueCorner { x, y, angle });
                }
            }
        }
        out
    }

    /// Area coverage of the shapes per pixel, in [0, 1], row-major.
    pub fn coverage(&self) -> Vec<f64> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut cov = vec![0.0f64; w * h];
        let ss = SUPERSAMPLE;
        let weight = 1.0 / (ss * ss) as f64;
        for shape in &self.shapes {
            let (bx0, by0, bx1, by1) = shape.bounds();
            let c0 = (bx0.floor() as i64 - 1).max(0) as usize;
            let r0 = (by0.floor() as i64 - 1).max(0) as usize;
            let c1 = ((bx1.ceil() as i64 + 1).max(0) as usize).min(w - 1);
            let r1 = ((by1.ceil() as i64 + 1).max(0) as usize).min(h - 1);
            for r in r0..=r1 {
                for c in c0..=c1 {
                    let mut inside = 0usize;
                    for sy in 0..ss {
                        let py = r as f64 - 0.5 + (sy as f64 + 0.5) / ss as f64;
                        for sx in 0..ss {
                            let px = c as f64 - 0.5 + (sx as f64 + 0.5) / ss as f64;
                            if shape.contains(px, py) {
                                inside += 1;
                            }
                        }
                    }
                    let v = &mut cov[r * w + c];
                    *v = (*v + inside as f64 * weight).min(1.0);
                }
            }
        }
        cov
    }

    /// The 8-bit image with the dark and bright levels `levels`, and
    /// Gaussian noise of standard deviation `sigma`.
    pub fn render_between(
        &self,
        coverage: &[f64],
        (dark, bright): (f64, f64),
        sigma: f64,
        noise_seed: u64,
    ) -> image::GrayImage {
        let mut rng = ChaCha8Rng::seed_from_u64(noise_seed);
        let (ground, object) = match self.polarity {
            Polarity::BrightOnDark => (dark, bright),
            Polarity::DarkOnBright => (bright, dark),
        };
        let mut img = image::GrayImage::new(self.width, self.height);
        for (p, &c) in img.pixels_mut().zip(coverage) {
            let mut v = ground + (object - ground) * c;
            if sigma > 0.0 {
                v += sigma * gaussian(&mut rng);
            }
            p.0[0] = v.round().clamp(0.0, 255.0) as u8;
        }
        img
    }
}

/// `values` (row-major, `width` wide) blurred by a Gaussian of `sigma`
/// pixels, borders replicated.
pub fn blur(values: &[f64], width: usize, sigma: f64) -> Vec<f64> {
    let height = values.len() / width;
    let radius = (3.0 * sigma).ceil() as i64;
    let kernel: Vec<f64> = (-radius..=radius)
        .map(|j| (-(j * j) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let total: f64 = kernel.iter().sum();
    let (w, h) = (width as i64, height as i64);
    let pass = |input: &[f64], along_rows: bool| -> Vec<f64> {
        let mut out = vec![0.0; input.len()];
        for r in 0..h {
            for c in 0..w {
                let mut sum = 0.0;
                for (i, k) in kernel.iter().enumerate() {
                    let j = i as i64 - radius;
                    let (x, y) = if along_rows {
                        ((c + j).clamp(0, w - 1), r)
                    } else {
                        (c, (r + j).clamp(0, h - 1))
                    };
                    sum += k * input[(y * w + x) as usize];
                }
                out[(r * w + c) as usize] = sum / total;
            }
        }
        out
    };
    pass(&pass(values, true), false)
}

/// A standard normal deviate (Box–Muller).
pub fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

impl Shape {
    fn bounds(&self) -> (f64, f64, f64, f64) {
        match self {
            Shape::Polygon(v) => v.iter().fold(
                (f64::MAX, f64::MAX, f64::MIN, f64::MIN),
                |(a, b, c, d), &(x, y)| (a.min(x), b.min(y), c.max(x), d.max(y)),
            ),
            Shape::Ellipse { cx, cy, a, b, .. } => {
                let r = a.max(*b);
                (cx - r, cy - r, cx + r, cy + r)
            }
        }
    }

    fn contains(&self, px: f64, py: f64) -> bool {
        match self {
            Shape::Polygon(v) => inside_polygon(v, px, py),
            Shape::Ellipse {
                cx,
                cy,
                a,
                b,
                theta,
            } => {
                let (s, c) = theta.sin_cos();
                let (dx, dy) = (px - cx, py - cy);
                let u = c * dx + s * dy;
                let v = -s * dx + c * dy;
                (u / a).powi(2) + (v / b).powi(2) <= 1.0
            }
        }
    }
}

/// Whether `(px, py)` is inside the polygon `v` (even-odd crossing test).
pub fn inside_polygon(v: &[(f64, f64)], px: f64, py: f64) -> bool {
    let mut inside = false;
    let n = v.len();
    let mut j = n - 1;
    for i in 0..n {
        let (xi, yi) = v[i];
        let (xj, yj) = v[j];
        if (yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}
