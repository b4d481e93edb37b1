//! The sub-mask algebra of paper §6: why twelve 2-D masks cost a few 1-D passes.
//!
//! Every interior block of every type mask is separable: a sine profile along
//! one axis times a sine or cosh profile along the other. The sine profile is
//! mirror-symmetric on `1..=n` (`S(j) = S(W − j)`), so a *forward* 1-D sum
//! `Σ_{j=1..n} k(j) · X(p + j)` read at `p − W` is the *backward* sum with the
//! profile reversed. Two passes therefore give every block and ray:
//!
//! 1. horizontal, over the image: sine, cosh, reversed cosh and a box sum;
//! 2. vertical, over those: [`PlaneA`] = (NC, SF, SFr, FS) and [`PlaneB`] =
//!    (FrS, CX, SH, BOX), where the first letter is the profile along `x` and
//!    the second along `y` (`S` sine, `F` cosh, `Fr` reversed cosh), `CX` is the
//!    vertical sine over the raw image (the paper's CX sub-mask, vertical rays)
//!    and `SH` the horizontal sine itself (horizontal rays).
//!
//! The planes read at the four positions `p`, `p − (W, 0)`, `p − (0, W)` and
//! `p − (W, W)` (in image column/row units) give seventeen features (each
//! quadrant's three possible blocks, four rays, a box sum): see
//! [`feature_reads`]. A type's response is a weighted sum of them: the
//! [`CombineTable`]. The planes cover columns and rows
//! `−W..size`, so the shifted reads never leave them and borders agree with a
//! direct correlation over clamped pixels exactly.

use crate::masks::{self, ConeReference, CornerType, HalfAxis, Quadrant, TypeMask, TypeRecipe};

/// The 1-D profiles the passes need, for offsets `j = 1..=n`.
#[derive(Clone, Debug, PartialEq)]
pub struct SubMaskProfiles {
    pub half_size: usize,
    /// `S(j) = sin(π j / W)`.
    pub sine: Vec<f64>,
    /// `F(j) = 2 (cosh(zW) − cosh(zj))`.
    pub cone: Vec<f64>,
    /// `F(W − j)`: the cosh profile seen from the far end.
    pub cone_reversed: Vec<f64>,
    /// `F(0)`, the cosh factor on the half-axis rays.
    pub cone_on_axis: f64,
}

impl SubMaskProfiles {
    pub fn new(half_size: usize, z: f64) -> SubMaskProfiles {
        let w = half_size + 1;
        let js = 1..=half_size;
        SubMaskProfiles {
            half_size,
            sine: js
                .clone()
                .map(|j| masks::sine(j as f64, half_size))
                .collect(),
            cone: js
                .clone()
                .map(|j| masks::cone_profile(j as f64, half_size, z))
                .collect(),
            cone_reversed: js
                .map(|j| masks::cone_profile((w - j) as f64, half_size, z))
                .collect(),
            cone_on_axis: masks::cone_profile(0.0, half_size, z),
        }
    }
}

/// Channels of the first vertical-pass plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneA {
    NonCone = 0,
    SineCone = 1,
    SineConeReversed = 2,
    ConeSine = 3,
}

/// Channels of the second vertical-pass plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneB {
    ConeReversedSine = 4,
    VerticalRay = 5,
    HorizontalRay = 6,
    Box = 7,
}

/// Channels of the horizontal-pass plane.
pub mod horizontal_channel {
    pub const SINE: usize = 0;
    pub const CONE: usize = 1;
    pub const CONE_REVERSED: usize = 2;
    pub const BOX: usize = 3;
}

/// Reads per pixel: 4 positions × 8 channels (planes A and B).
pub const VALUES_PER_PIXEL: usize = 32;

/// The blocks and rays every type is a weighted sum of: per quadrant
/// (I..IV) the non-cone block, the cone block along x (`cone(|x|, |y|)`) and
/// along y (`cone(|y|, |x|)`); the four half-axis rays `S(s)` (+x, +y, −x,
/// −y); and the (2n+1)² box sum.
pub const FEATURES: usize = 17;
pub const FEATURE_NON_CONE: usize = 0;
pub const FEATURE_CONE_ALONG_X: usize = 4;
pub const FEATURE_CONE_ALONG_Y: usize = 8;
pub const FEATURE_RAY: usize = 12;
pub const FEATURE_BOX: usize = 16;

/// Index into the 32 values read at a pixel: position (0..4) × 8 + channel.
/// Position bit 0 means "column − W", bit 1 "row − W".
fn value_index(shift_column: bool, shift_row: bool, channel: usize) -> usize {
    (shift_column as usize + 2 * shift_row as usize) * 8 + channel
}

/// Where each feature is read: `feature = sign · value[index]`. In image
/// units the sine profile along an axis reads forward (offset 0) on the
/// `+column`/`+row` side and at `−W` on the other; `+row` is the mask's `−y`.
/// `shaders/submask.wgsl` spells out the same reads.
pub fn feature_reads() -> [(usize, f64); FEATURES] {
    let mut reads = [(0usize, 1.0f64); FEATURES];
    for q in Quadrant::ALL {
        let (sx, sy) = q.signs();
        let (left, up) = (sx < 0, sy > 0);
        let along_x = if up {
            PlaneA::SineConeReversed
        } else {
            PlaneA::SineCone
        } as usize;
        let along_y = if left {
            PlaneB::ConeReversedSine as usize
        } else {
            PlaneA::ConeSine as usize
        };
        reads[FEATURE_NON_CONE + q.index()] =
            (value_index(left, up, PlaneA::NonCone as usize), -1.0);
        reads[FEATURE_CONE_ALONG_X + q.index()] = (value_index(left, up, along_x), 1.0);
        reads[FEATURE_CONE_ALONG_Y + q.index()] = (value_index(left, up, along_y), 1.0);
    }
    let horizontal = PlaneB::HorizontalRay as usize;
    let vertical = PlaneB::VerticalRay as usize;
    reads[FEATURE_RAY + HalfAxis::PlusX.index()] = (value_index(false, false, horizontal), 1.0);
    reads[FEATURE_RAY + HalfAxis::MinusX.index()] = (value_index(true, false, horizontal), 1.0);
    reads[FEATURE_RAY + HalfAxis::PlusY.index()] = (value_index(false, true, vertical), 1.0);
    reads[FEATURE_RAY + HalfAxis::MinusY.index()] = (value_index(false, false, vertical), 1.0);
    reads[FEATURE_BOX] = (value_index(false, false, PlaneB::Box as usize), 1.0);
    reads
}

/// The recipe for all twelve responses: `R_t = Σ_f weights[t][f] · feature_f`.
#[derive(Clone, Debug, PartialEq)]
pub struct CombineTable {
    pub weights: [[f64; FEATURES]; 12],
}

impl CombineTable {
    /// With `zero_mean`, each type's mask mean is subtracted (via the box sum)
    /// so that a constant image gives a zero response.
    pub fn new(half_size: usize, z: f64, reference: ConeReference, zero_mean: bool) -> Self {
        let profiles = SubMaskProfiles::new(half_size, z);
        let mut weights = [[0.0; FEATURES]; 12];
        for (t, &corner_type) in CornerType::ALL.iter().enumerate() {
            let recipe = TypeRecipe::new(corner_type, reference);
            let w = &mut weights[t];
            for q in Quadrant::ALL {
                let r = recipe.quadrants[q.index()];
                w[FEATURE_NON_CONE + q.index()] = r.non_cone;
                w[FEATURE_CONE_ALONG_X + q.index()] = r.cone_along_x;
                w[FEATURE_CONE_ALONG_Y + q.index()] = r.cone_along_y;
            }
            for axis in HalfAxis::ALL {
                w[FEATURE_RAY + axis.index()] = recipe.rays[axis.index()] * profiles.cone_on_axis;
            }
            if zero_mean {
                let mask = TypeMask::with_reference(corner_type, half_size, z, reference).mask;
                w[FEATURE_BOX] = -mask.sum() / (mask.side() * mask.side()) as f64;
            }
        }
        CombineTable { weights }
    }

    /// The table as the combine shader reads it: for each feature, three
    /// vec4s of weights (types 1–4, 5–8, 9–12).
    pub fn to_gpu(&self) -> Vec<[f32; 4]> {
        (0..FEATURES)
            .flat_map(|f| {
                (0..3).map(move |k| std::array::from_fn(|i| self.weights[4 * k + i][f] as f32))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reversed_cone_profile_mirrors_the_cone_profile() {
        let p = SubMaskProfiles::new(4, 0.2);
        let mut rev = p.cone_reversed.clone();
        rev.reverse();
        // F(W − j) for j = 1..n is F(n..1) shifted by one: F(4), F(3), F(2), F(1).
        assert_eq!(rev, p.cone);
        for j in 0..4 {
            assert!((p.sine[j] - p.sine[3 - j]).abs() < 1e-15);
        }
    }

    #[test]
    fn every_feature_reads_its_own_value() {
        let reads = feature_reads();
        let mut indices: Vec<usize> = reads.iter().map(|r| r.0).collect();
        indices.sort();
        indices.dedup();
        assert_eq!(indices.len(), FEATURES);
        assert!(indices.iter().all(|&i| i < VALUES_PER_PIXEL));
    }
}
