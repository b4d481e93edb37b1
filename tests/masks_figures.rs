//! The explicit masks against the paper's printed tables (Figs. 2 and 5).

use optcorner::masks::{symmetric_model_mask, CornerType, TypeMask};

/// Fig. 5 of the paper, "approximate optimal mask" (Type-1), top row first.
const FIG_5: [[i64; 9]; 9] = [
    [-6, -11, -11, -6, 0, 4, 7, 7, 4],
    [-11, -18, -18, -11, 0, 8, 13, 13, 8],
    [-11, -18, -18, -11, 0, 10, 17, 17, 10],
    [-6, -11, -11, -6, 0, 12, 19, 19, 12],
    [0, 0, 0, 0, 0, 12, 20, 20, 12],
    [-6, -11, -11, -6, 0, -6, -11, -11, -6],
    [-11, -18, -18, -11, 0, -11, -18, -18, -11],
    [-11, -18, -18, -11, 0, -11, -18, -18, -11],
    [-6, -11, -11, -6, 0, -6, -11, -11, -6],
];

/// Fig. 2 of the paper, "optimal masks for 60°", top row first.
const FIG_2: [[i64; 9]; 9] = [
    [-3, -5, -5, -3, 0, -3, -5, -5, -3],
    [-5, -9, -9, -5, 0, -5, -9, -9, -5],
    [-5, -9, -9, -5, 0, -5, -9, 8, 5],
    [-3, -5, -5, -3, 0, 6, 9, 9, 6],
    [0, 0, 0, 0, 0, 6, 10, 10, 6],
    [-3, -5, -5, -3, 0, 6, 9, 9, 6],
    [-5, -9, -9, -5, 0, -5, -9, 8, 5],
    [-5, -9, -9, -5, 0, -5, -9, -9, -5],
    [-3, -5, -5, -3, 0, -3, -5, -5, -3],
];

fn as_rows(table: &[[i64; 9]; 9]) -> Vec<Vec<i64>> {
    table.iter().map(|r| r.to_vec()).collect()
}

#[test]
fn quadrant_one_type_scaled_by_20_is_fig_5() {
    let mask = TypeMask::new(CornerType::QuadrantI, 4, 0.2);
    assert_eq!(mask.mask.scaled_truncated(20.0), as_rows(&FIG_5));
}

#[test]
fn symmetric_60_degree_mask_scaled_by_10_is_fig_2() {
    let mask = symmetric_model_mask(60.0, 4, 0.2);
    assert_eq!(mask.scaled_truncated(10.0), as_rows(&FIG_2));
}

#[test]
fn other_sizes_keep_zero_centre_lines_and_positive_cone() {
    for n in [1usize, 2, 3, 5, 7] {
        let mask = TypeMask::new(CornerType::QuadrantI, n, 0.2);
        let n = n as i32;
        for k in -n..=n {
            assert_eq!(mask.at(0, k), 0.0, "centre column, n = {n}");
            if k < 0 {
                assert_eq!(mask.at(k, 0), 0.0, "row left of centre, n = {n}");
            }
        }
        for x in 1..=n {
            for y in 0..=n {
                assert!(mask.at(x, y) > 0.0, "cone at ({x}, {y}), n = {n}");
            }
        }
        assert!(mask.at(-1, -1) < 0.0);
    }
}
