//! Paper §6: the separable passes give exactly what direct 2-D correlation
//! with the twelve explicit masks gives, borders included.

mod common;

use optcorner::masks::{ConeReference, CornerType, TypeMask};
use optcorner::plane::Plane;
use optcorner::reference::{decode::decode, submask};
use optcorner::submask::{CombineTable, SubMaskProfiles};
use optcorner::AsGrayInput;

fn check(
    width: u32,
    height: u32,
    half_size: usize,
    z: f64,
    reference: ConeReference,
    zero_mean: bool,
) {
    let image =
        decode(&common::random_u8(width, height, (width * 31 + height) as u64).as_gray_input());
    let profiles = SubMaskProfiles::new(half_size, z);
    let horizontal = submask::horizontal_pass(&image, &profiles);
    let (a, b) = submask::vertical_pass(&horizontal, &image, &profiles);
    let table = CombineTable::new(half_size, z, reference, zero_mean);
    let fast = submask::type_responses(&a, &b, &table, image.width, image.height);
    for (t, corner_type) in CornerType::ALL.iter().enumerate() {
        let mut mask = TypeMask::with_reference(*corner_type, half_size, z, reference).mask;
        if zero_mean {
            let mean = mask.sum() / mask.values.len() as f64;
            mask.values.iter_mut().for_each(|v| *v -= mean);
        }
        let direct: Plane<f64> = submask::correlate(&image, &mask);
        let scale = common::max_abs(direct.data.iter().copied()).max(1.0);
        let error = common::max_error(fast.data.iter().map(|r| r[t]), direct.data.iter().copied());
        assert!(
            error <= 1e-10 * scale,
            "type {corner_type} {width}×{height} n={half_size} {reference:?} zero_mean={zero_mean}: \
             error {error} (scale {scale})"
        );
    }
}

#[test]
fn separable_passes_equal_direct_correlation_for_all_twelve_types() {
    for (w, h) in [(1, 1), (1, 17), (31, 7), (23, 41)] {
        check(w, h, 4, 0.2, ConeReference::Paper, false);
    }
}

#[test]
fn zero_mean_and_symmetric_variants_equal_direct_correlation() {
    check(29, 13, 4, 0.2, ConeReference::Paper, true);
    check(29, 13, 4, 0.2, ConeReference::Symmetric, false);
    check(13, 29, 4, 0.35, ConeReference::Symmetric, true);
}

#[test]
fn other_mask_sizes_equal_direct_correlation() {
    for n in [1, 2, 3, 6] {
        check(19, 11, n, 0.2, ConeReference::Paper, true);
    }
}
