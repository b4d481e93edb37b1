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
//! A type's response at `p` is then a sparse sum of the two planes read at the
//! four positions `p`, `p − (W, 0)`, `p − (0, W)` and `p − (W, W)` (in image
//! column/row units): the [`CombineTable`]. The planes cover columns and rows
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
/// The most terms any type needs (5 blocks, 2 rays, the box).
pub const MAX_TERMS: usize = 8;

/// Index into the 32 values read at a pixel: position (0..4) × 8 + channel.
/// Position bit 0 means "column − W", bit 1 "row − W".
fn value_index(shift_column: bool, shift_row: bool, channel: usize) -> u32 {
    ((shift_column as usize + 2 * shift_row as usize) * 8 + channel) as u32
}

/// One type's response as `Σ coefficient · value[index]`.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeTerms {
    pub corner_type: CornerType,
    pub terms: Vec<(u32, f64)>,
}

/// The recipe for all twelve responses from the vertical-pass planes.
#[derive(Clone, Debug, PartialEq)]
pub struct CombineTable {
    pub types: Vec<TypeTerms>,
}

impl CombineTable {
    /// With `zero_mean`, each type's mask mean is subtracted (via the box sum)
    /// so that a constant image gives a zero response.
    pub fn new(half_size: usize, z: f64, reference: ConeReference, zero_mean: bool) -> Self {
        let profiles = SubMaskProfiles::new(half_size, z);
        let types = CornerType::ALL
            .iter()
            .map(|&t| {
                let recipe = TypeRecipe::new(t, reference);
                let mut terms = quadrant_terms(&recipe);
                for axis in HalfAxis::ALL {
                    let weight = recipe.rays[axis.index()];
                    if weight != 0.0 {
                        terms.push((ray_index(axis), weight * profiles.cone_on_axis));
                    }
                }
                if zero_mean {
                    let mask = TypeMask::with_reference(t, half_size, z, reference).mask;
                    let mean = mask.sum() / (mask.side() * mask.side()) as f64;
                    terms.push((value_index(false, false, PlaneB::Box as usize), -mean));
                }
                debug_assert!(terms.len() <= MAX_TERMS);
                TypeTerms {
                    corner_type: t,
                    terms,
                }
            })
            .collect();
        CombineTable { types }
    }

    /// The table as the combine shader reads it: dense, per type 8 vec4s, one
    /// per vec4 read (position × plane), zeros where a type reads nothing.
    pub fn to_gpu(&self) -> Vec<[f32; 4]> {
        let mut dense = vec![[0f32; 4]; 12 * VALUES_PER_PIXEL / 4];
        for (t, tt) in self.types.iter().enumerate() {
            for &(i, c) in &tt.terms {
                let i = i as usize;
                dense[t * VALUES_PER_PIXEL / 4 + i / 4][i % 4] += c as f32;
            }
        }
        dense
    }
}

/// The interior blocks of each quadrant. In image units the sine profile along
/// an axis reads forward (offset 0) on the `+column`/`+row` side and at `−W`
/// on the other; `+row` is the mask's `−y`.
fn quadrant_terms(recipe: &TypeRecipe) -> Vec<(u32, f64)> {
    let mut terms = Vec::new();
    for q in Quadrant::ALL {
        let r = recipe.quadrants[q.index()];
        let (sx, sy) = q.signs();
        let (left, up) = (sx < 0, sy > 0);
        if r.non_cone != 0.0 {
            terms.push((value_index(left, up, PlaneA::NonCone as usize), -r.non_cone));
        }
        if r.cone_along_x != 0.0 {
            let channel = if up {
                PlaneA::SineConeReversed as usize
            } else {
                PlaneA::SineCone as usize
            };
            terms.push((value_index(left, up, channel), r.cone_along_x));
        }
        if r.cone_along_y != 0.0 {
            let channel = if left {
                PlaneB::ConeReversedSine as usize
            } else {
                PlaneA::ConeSine as usize
            };
            terms.push((value_index(left, up, channel), r.cone_along_y));
        }
    }
    terms
}

fn ray_index(axis: HalfAxis) -> u32 {
    match axis {
        HalfAxis::PlusX => value_index(false, false, PlaneB::HorizontalRay as usize),
        HalfAxis::MinusX => value_index(true, false, PlaneB::HorizontalRay as usize),
        HalfAxis::PlusY => value_index(false, true, PlaneB::VerticalRay as usize),
        HalfAxis::MinusY => value_index(false, false, PlaneB::VerticalRay as usize),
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
    fn every_type_fits_the_shader_term_budget() {
        for reference in [ConeReference::Paper, ConeReference::Symmetric] {
            let table = CombineTable::new(4, 0.2, reference, true);
            assert!(table.types.iter().all(|t| t.terms.len() <= MAX_TERMS));
            assert!(table.types.iter().all(|t| t
                .terms
                .iter()
                .all(|&(i, _)| (i as usize) < VALUES_PER_PIXEL)));
        }
    }
}
