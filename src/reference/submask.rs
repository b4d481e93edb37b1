//! f64 twin of `shaders/submask.wgsl` (paper §6–7), [`submask`], in the
//! steps the shader fuses: the horizontal pass, the vertical pass, the type
//! responses and their maximum; and the direct 2-D correlation they are
//! checked against.

use crate::masks::Mask;
use crate::plane::Plane;
use crate::shared::submask::{
    feature_reads, CombineTable, SubMaskProfiles, FEATURES, VALUES_PER_PIXEL,
};

/// The first separable pass: over columns `−W..width` and the image rows,
/// (sine, cosh, reversed cosh) forward sums and a centred box.
pub fn horizontal_pass(image: &Plane<f64>, profiles: &SubMaskProfiles) -> Plane<[f64; 4]> {
    let n = profiles.half_size as i64;
    let w = n + 1;
    let mut out = Plane::filled(-w, 0, image.width + w as usize, image.height, [0.0; 4]);
    for (c, r) in out.coordinates().collect::<Vec<_>>() {
        let mut v = [0.0; 4];
        for j in 1..=n {
            let x = image.get_clamped(c + j, r);
            let k = (j - 1) as usize;
            v[0] += profiles.sine[k] * x;
            v[1] += profiles.cone[k] * x;
            v[2] += profiles.cone_reversed[k] * x;
        }
        v[3] = (-n..=n).map(|j| image.get_clamped(c + j, r)).sum();
        out.set(c, r, v);
    }
    out
}

/// The second separable pass: planes A and B of
/// [`crate::shared::submask`] over columns and rows `−W..size`.
pub fn vertical_pass(
    horizontal: &Plane<[f64; 4]>,
    image: &Plane<f64>,
    profiles: &SubMaskProfiles,
) -> (Plane<[f64; 4]>, Plane<[f64; 4]>) {
    let n = profiles.half_size as i64;
    let w = n + 1;
    let (width, height) = (image.width + w as usize, image.height + w as usize);
    let mut a = Plane::filled(-w, -w, width, height, [0.0; 4]);
    let mut b = a.clone();
    for (c, r) in a.coordinates().collect::<Vec<_>>() {
        let (mut va, mut vb) = ([0.0; 4], [0.0; 4]);
        for j in 1..=n {
            let h = horizontal.get_clamped(c, r + j);
            let k = (j - 1) as usize;
            let (s, f, fr) = (
                profiles.sine[k],
                profiles.cone[k],
                profiles.cone_reversed[k],
            );
            va[0] += s * h[0];
            va[1] += f * h[0];
            va[2] += fr * h[0];
            va[3] += s * h[1];
            vb[0] += s * h[2];
            vb[1] += s * image.get_clamped(c, r + j);
        }
        vb[2] = horizontal.get_clamped(c, r)[0];
        vb[3] = (-n..=n).map(|j| horizontal.get_clamped(c, r + j)[3]).sum();
        a.set(c, r, va);
        b.set(c, r, vb);
    }
    (a, b)
}

/// Twin of `shaders/submask.wgsl`: the cornerness and type at every pixel,
/// through both separable passes.
pub fn submask(
    image: &Plane<f64>,
    profiles: &SubMaskProfiles,
    table: &CombineTable,
) -> (Plane<f64>, Plane<u32>) {
    let horizontal = horizontal_pass(image, profiles);
    let (a, b) = vertical_pass(&horizontal, image, profiles);
    combine(&type_responses(&a, &b, table, image.width, image.height))
}

/// The 32 values the combine step reads at image pixel (c, r).
pub fn gather(a: &Plane<[f64; 4]>, b: &Plane<[f64; 4]>, w: i64, c: i64, r: i64) -> [f64; 32] {
    let mut v = [0.0; VALUES_PER_PIXEL];
    for position in 0..4 {
        let dc = if position & 1 != 0 { -w } else { 0 };
        let dr = if position & 2 != 0 { -w } else { 0 };
        let (pa, pb) = (a.get(c + dc, r + dr), b.get(c + dc, r + dr));
        v[position * 8..position * 8 + 4].copy_from_slice(&pa);
        v[position * 8 + 4..position * 8 + 8].copy_from_slice(&pb);
    }
    v
}

/// The twelve type responses at every pixel, from the vertical-pass planes.
pub fn type_responses(
    a: &Plane<[f64; 4]>,
    b: &Plane<[f64; 4]>,
    table: &CombineTable,
    width: usize,
    height: usize,
) -> Plane<[f64; 12]> {
    let w = -a.origin_column;
    let reads = feature_reads();
    let mut out = Plane::filled(0, 0, width, height, [0.0; 12]);
    for (c, r) in out.coordinates().collect::<Vec<_>>() {
        let v = gather(a, b, w, c, r);
        let features: [f64; FEATURES] = std::array::from_fn(|f| reads[f].1 * v[reads[f].0]);
        let responses = table
            .weights
            .map(|weights| weights.iter().zip(&features).map(|(w, f)| w * f).sum());
        out.set(c, r, responses);
    }
    out
}

/// The cornerness `max_T R_T` and its type number (1..=12; the lowest
/// number wins a tie).
pub fn combine(responses: &Plane<[f64; 12]>) -> (Plane<f64>, Plane<u32>) {
    let best = responses.map(|rs| {
        let mut k = 0;
        for t in 1..12 {
            if rs[t] > rs[k] {
                k = t;
            }
        }
        (rs[k], k as u32 + 1)
    });
    (best.map(|(c, _)| c), best.map(|(_, t)| t))
}

/// The oracle: a mask correlated directly over clamped pixels,
/// `R(p) = Σ g(x, y) · I(column + x, row − y)`.
pub fn correlate(image: &Plane<f64>, mask: &Mask) -> Plane<f64> {
    let n = mask.half_size as i64;
    let mut out = Plane::filled(0, 0, image.width, image.height, 0.0);
    for (c, r) in out.coordinates().collect::<Vec<_>>() {
        let mut sum = 0.0;
        for y in -n..=n {
            for x in -n..=n {
                sum += mask.at(x as i32, y as i32) * image.get_clamped(c + x, r - y);
            }
        }
        out.set(c, r, sum);
    }
    out
}
