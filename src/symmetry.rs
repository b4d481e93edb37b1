//! The eight symmetries of the pixel grid (the dihedral group of the square:
//! four rotations and four reflections), and how each moves a point, a
//! direction, a quadrant and a corner type.
//!
//! The default detector commutes with every one of them: detecting on a
//! transformed image gives the transformed corners of the original, with
//! types mapped by [`CornerType::transformed`], bisectors by
//! [`Symmetry::map_degrees`] and opening angles unchanged. The paper preset
//! does not: its one-quadrant masks take the counter-clockwise half-axis as
//! the cone's reference (Fig. 5), so a mask and its mirror image are not
//! mirrors of each other.
//!
//! ```
//! use optcorner::{CornerType, Symmetry};
//! // Mirroring left to right swaps the bright quadrant I (up-right) and II (up-left).
//! assert_eq!(CornerType::QuadrantI.transformed(Symmetry::FlipHorizontal), CornerType::QuadrantII);
//! // A bisector pointing up-right (45°, y up) points up-left after the mirror.
//! assert_eq!(Symmetry::FlipHorizontal.map_degrees(45.0), 135.0);
//! // A 10×4 image rotated by 90° is 4×10; its top-left pixel goes to the top-right.
//! assert_eq!(Symmetry::Rotate90.map_point(0.0, 0.0, 10, 4), (3.0, 0.0));
//! ```

use crate::masks::{CornerType, Quadrant};

/// The tie rule under which a mirrored image's values, which differ from
/// the original's by rounding, compare equal ([`crate::shared::tie`]).
pub use crate::shared::tie::{beats, TIE_TOLERANCE};

/// One symmetry of the pixel grid, as the image is seen (rows grow
/// downward). Rotations are clockwise on screen, like
/// `image::imageops::rotate90`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Symmetry {
    Identity,
    /// 90° clockwise: pixel (column, row) of a W×H image goes to
    /// (H − 1 − row, column) of an H×W one.
    Rotate90,
    Rotate180,
    /// 270° clockwise (90° counter-clockwise).
    Rotate270,
    /// Mirror left to right: column → W − 1 − column.
    FlipHorizontal,
    /// Mirror top to bottom: row → H − 1 − row.
    FlipVertical,
    /// Across the main diagonal: (column, row) → (row, column).
    Transpose,
    /// Across the other diagonal: (column, row) → (H − 1 − row, W − 1 − column).
    AntiTranspose,
}

impl Symmetry {
    pub const ALL: [Symmetry; 8] = [
        Symmetry::Identity,
        Symmetry::Rotate90,
        Symmetry::Rotate180,
        Symmetry::Rotate270,
        Symmetry::FlipHorizontal,
        Symmetry::FlipVertical,
        Symmetry::Transpose,
        Symmetry::AntiTranspose,
    ];

    /// The linear part in the masks' axes (x right, y up), as the images of
    /// the unit vectors: `(x, y) → (m[0][0]·x + m[0][1]·y, m[1][0]·x + m[1][1]·y)`.
    fn matrix(self) -> [[i32; 2]; 2] {
        match self {
            Symmetry::Identity => [[1, 0], [0, 1]],
            Symmetry::Rotate90 => [[0, 1], [-1, 0]],
            Symmetry::Rotate180 => [[-1, 0], [0, -1]],
            Symmetry::Rotate270 => [[0, -1], [1, 0]],
            Symmetry::FlipHorizontal => [[-1, 0], [0, 1]],
            Symmetry::FlipVertical => [[1, 0], [0, -1]],
            Symmetry::Transpose => [[0, -1], [-1, 0]],
            Symmetry::AntiTranspose => [[0, 1], [1, 0]],
        }
    }

    /// Whether it reverses orientation (a mirror): angles then run the
    /// other way round.
    pub fn is_reflection(self) -> bool {
        let m = self.matrix();
        m[0][0] * m[1][1] - m[0][1] * m[1][0] < 0
    }

    /// Whether it exchanges width and height.
    pub fn swaps_axes(self) -> bool {
        self.matrix()[0][0] == 0
    }

    /// The size of a `width × height` image after the symmetry.
    pub fn transformed_size(self, width: u32, height: u32) -> (u32, u32) {
        if self.swaps_axes() {
            (height, width)
        } else {
            (width, height)
        }
    }

    /// Where the point (column `x`, row `y`, pixel centres from 0) of a
    /// `width × height` image lands.
    pub fn map_point(self, x: f64, y: f64, width: u32, height: u32) -> (f64, f64) {
        let (last_x, last_y) = (width as f64 - 1.0, height as f64 - 1.0);
        match self {
            Symmetry::Identity => (x, y),
            Symmetry::Rotate90 => (last_y - y, x),
            Symmetry::Rotate180 => (last_x - x, last_y - y),
            Symmetry::Rotate270 => (y, last_x - x),
            Symmetry::FlipHorizontal => (last_x - x, y),
            Symmetry::FlipVertical => (x, last_y - y),
            Symmetry::Transpose => (y, x),
            Symmetry::AntiTranspose => (last_y - y, last_x - x),
        }
    }

    /// Where the direction `degrees` (counter-clockwise from +x, y up, as
    /// bisectors are reported) points afterwards, in [0, 360).
    pub fn map_degrees(self, degrees: f64) -> f64 {
        let (x, y) = (degrees.to_radians().cos(), degrees.to_radians().sin());
        let m = self.matrix();
        let (mx, my) = (
            m[0][0] as f64 * x + m[0][1] as f64 * y,
            m[1][0] as f64 * x + m[1][1] as f64 * y,
        );
        let mapped = my.atan2(mx).to_degrees().rem_euclid(360.0);
        // Snap the round-off of exact multiples of 45° (cos 90° is 6e-17).
        let snapped = (mapped * 1e9).round() / 1e9;
        if snapped >= 360.0 {
            0.0
        } else {
            snapped
        }
    }

    /// The quadrant (of the masks' axes) that `quadrant` becomes.
    pub fn map_quadrant(self, quadrant: Quadrant) -> Quadrant {
        let (sx, sy) = quadrant.signs();
        let m = self.matrix();
        let signs = (m[0][0] * sx + m[0][1] * sy, m[1][0] * sx + m[1][1] * sy);
        Quadrant::ALL
            .into_iter()
            .find(|q| q.signs() == signs)
            .expect("the matrix permutes the sign patterns")
    }

    /// The symmetry that undoes this one.
    pub fn inverse(self) -> Symmetry {
        match self {
            Symmetry::Rotate90 => Symmetry::Rotate270,
            Symmetry::Rotate270 => Symmetry::Rotate90,
            other => other,
        }
    }

    /// The image after the symmetry.
    pub fn apply<P: image::Pixel>(
        self,
        image: &image::ImageBuffer<P, Vec<P::Subpixel>>,
    ) -> image::ImageBuffer<P, Vec<P::Subpixel>> {
        let (width, height) = image.dimensions();
        let (new_width, new_height) = self.transformed_size(width, height);
        let back = self.inverse();
        image::ImageBuffer::from_fn(new_width, new_height, |x, y| {
            let (sx, sy) = back.map_point(x as f64, y as f64, new_width, new_height);
            *image.get_pixel(sx as u32, sy as u32)
        })
    }
}

impl CornerType {
    /// The type a corner of this type has in the transformed image: each
    /// cone quadrant moves by the symmetry. Rotations cycle the quadrants;
    /// reflections reverse their order.
    ///
    /// | type | Rotate90 | Rotate180 | Rotate270 | FlipHorizontal | FlipVertical | Transpose | AntiTranspose |
    /// |---|---|---|---|---|---|---|---|
    /// | 1 `quadrant-I` | 4 | 3 | 2 | 2 | 4 | 3 | 1 |
    /// | 2 `quadrant-II` | 1 | 4 | 3 | 1 | 3 | 2 | 4 |
    /// | 3 `quadrant-III` | 2 | 1 | 4 | 4 | 2 | 1 | 3 |
    /// | 4 `quadrant-IV` | 3 | 2 | 1 | 3 | 1 | 4 | 2 |
    /// | 5 `quadrants-I-II` | 8 | 7 | 6 | 5 | 7 | 6 | 8 |
    /// | 6 `quadrants-II-III` | 5 | 8 | 7 | 8 | 6 | 5 | 7 |
    /// | 7 `quadrants-III-IV` | 6 | 5 | 8 | 7 | 5 | 8 | 6 |
    /// | 8 `quadrants-IV-I` | 7 | 6 | 5 | 6 | 8 | 7 | 5 |
    /// | 9 `all-but-IV` | 12 | 11 | 10 | 12 | 10 | 9 | 11 |
    /// | 10 `all-but-I` | 9 | 12 | 11 | 11 | 9 | 12 | 10 |
    /// | 11 `all-but-II` | 10 | 9 | 12 | 10 | 12 | 11 | 9 |
    /// | 12 `all-but-III` | 11 | 10 | 9 | 9 | 11 | 10 | 12 |
    pub fn transformed(self, symmetry: Symmetry) -> CornerType {
        let mapped: Vec<Quadrant> = Quadrant::ALL
            .into_iter()
            .filter(|&q| self.is_cone(q))
            .map(|q| symmetry.map_quadrant(q))
            .collect();
        CornerType::ALL
            .into_iter()
            .find(|t| {
                Quadrant::ALL
                    .into_iter()
                    .all(|q| t.is_cone(q) == mapped.contains(&q))
            })
            .expect("a symmetry maps a run of quadrants to a run")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_maps_agree_with_the_image_crate() {
        let image = image::GrayImage::from_fn(5, 3, |x, y| image::Luma([(10 * y + x) as u8]));
        let ours = |s: Symmetry| s.apply(&image);
        assert_eq!(ours(Symmetry::Rotate90), image::imageops::rotate90(&image));
        assert_eq!(
            ours(Symmetry::Rotate180),
            image::imageops::rotate180(&image)
        );
        assert_eq!(
            ours(Symmetry::Rotate270),
            image::imageops::rotate270(&image)
        );
        assert_eq!(
            ours(Symmetry::FlipHorizontal),
            image::imageops::flip_horizontal(&image)
        );
        assert_eq!(
            ours(Symmetry::FlipVertical),
            image::imageops::flip_vertical(&image)
        );
        let transposed = ours(Symmetry::Transpose);
        assert_eq!(transposed.dimensions(), (3, 5));
        assert_eq!(transposed.get_pixel(2, 4)[0], 24);
        let anti = ours(Symmetry::AntiTranspose);
        assert_eq!(anti.get_pixel(0, 0)[0], 24);
    }

    #[test]
    fn each_symmetry_is_undone_by_its_inverse() {
        for s in Symmetry::ALL {
            let (w, h) = s.transformed_size(7, 4);
            let (x, y) = s.map_point(1.25, 2.5, 7, 4);
            assert_eq!(s.inverse().map_point(x, y, w, h), (1.25, 2.5), "{s:?}");
            for t in CornerType::ALL {
                assert_eq!(t.transformed(s).transformed(s.inverse()), t, "{s:?} {t}");
            }
        }
    }

    #[test]
    fn directions_follow_points() {
        // A step along a direction in image axes (rows down) maps to a step
        // along the mapped direction.
        for s in Symmetry::ALL {
            for degrees in [0.0, 30.0, 135.0, 290.0] {
                let (w, h) = (9, 6);
                let (dx, dy) = (
                    f64::cos(f64::to_radians(degrees)),
                    -f64::sin(f64::to_radians(degrees)),
                );
                let a = s.map_point(3.0, 2.0, w, h);
                let b = s.map_point(3.0 + dx, 2.0 + dy, w, h);
                let expected = (-(b.1 - a.1))
                    .atan2(b.0 - a.0)
                    .to_degrees()
                    .rem_euclid(360.0);
                let got = s.map_degrees(degrees);
                let diff = (got - expected).rem_euclid(360.0);
                assert!(
                    diff.min(360.0 - diff) < 1e-9,
                    "{s:?} {degrees}: {got} vs {expected}"
                );
            }
        }
    }

    /// The table in `CornerType::transformed`'s documentation, worked out by
    /// hand from the quadrants' signs.
    #[test]
    fn types_map_as_the_documented_table_says() {
        let table: [[u32; 7]; 12] = [
            [4, 3, 2, 2, 4, 3, 1],
            [1, 4, 3, 1, 3, 2, 4],
            [2, 1, 4, 4, 2, 1, 3],
            [3, 2, 1, 3, 1, 4, 2],
            [8, 7, 6, 5, 7, 6, 8],
            [5, 8, 7, 8, 6, 5, 7],
            [6, 5, 8, 7, 5, 8, 6],
            [7, 6, 5, 6, 8, 7, 5],
            [12, 11, 10, 12, 10, 9, 11],
            [9, 12, 11, 11, 9, 12, 10],
            [10, 9, 12, 10, 12, 11, 9],
            [11, 10, 9, 9, 11, 10, 12],
        ];
        for (t, row) in CornerType::ALL.into_iter().zip(table) {
            assert_eq!(t.transformed(Symmetry::Identity), t);
            for (s, expected) in Symmetry::ALL[1..].iter().zip(row) {
                assert_eq!(t.transformed(*s).number(), expected, "{t} under {s:?}");
            }
        }
    }

    #[test]
    fn reflections_reverse_and_rotations_cycle_the_types() {
        use CornerType::*;
        assert_eq!(QuadrantI.transformed(Symmetry::Rotate90), QuadrantIV);
        assert_eq!(
            QuadrantsIAndII.transformed(Symmetry::Rotate270),
            QuadrantsIIAndIII
        );
        assert_eq!(AllButIV.transformed(Symmetry::Rotate180), AllButII);
        assert_eq!(QuadrantI.transformed(Symmetry::Transpose), QuadrantIII);
        assert_eq!(QuadrantII.transformed(Symmetry::Transpose), QuadrantII);
        assert_eq!(
            QuadrantsIAndII.transformed(Symmetry::FlipVertical),
            QuadrantsIIIAndIV
        );
        assert_eq!(AllButIV.transformed(Symmetry::FlipHorizontal), AllButIII);
        assert_eq!(AllButIV.transformed(Symmetry::Transpose), AllButIV);
        assert_eq!(QuadrantII.transformed(Symmetry::AntiTranspose), QuadrantIV);
        for s in Symmetry::ALL {
            let images: std::collections::HashSet<_> =
                CornerType::ALL.iter().map(|t| t.transformed(s)).collect();
            assert_eq!(images.len(), 12, "{s:?} permutes the types");
            assert_eq!(
                s.is_reflection(),
                matches!(
                    s,
                    Symmetry::FlipHorizontal
                        | Symmetry::FlipVertical
                        | Symmetry::Transpose
                        | Symmetry::AntiTranspose
                )
            );
        }
    }
}
