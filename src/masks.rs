//! The optimal corner masks (paper §4.2–4.3 and §5, Figs. 2, 4 and 5).
//!
//! Coordinates are the paper's: `x` to the right, `y` up. A mask of half-size
//! `n` covers offsets `-n..=n` on both axes and is applied by correlation:
//! `R(p) = Σ g(d) · I(p + d)`, where offset `(x, y)` is image column `+x` and
//! image row `-y`. `W = n + 1`, so every sine below vanishes on the mask's centre
//! lines and is positive on `1..=n`.
//!
//! ```
//! use optcorner::masks::{CornerType, TypeMask};
//! let mask = TypeMask::new(CornerType::QuadrantI, 4, 0.2);
//! // Fig. 5 of the paper: the row just right of the centre carries 12 20 20 12.
//! let row: Vec<i64> = (1..=4).map(|x| (20.0 * mask.at(x, 0)).trunc() as i64).collect();
//! assert_eq!(row, [12, 20, 20, 12]);
//! ```

use std::fmt;

/// The paper's mask half-size (a 9×9 mask).
pub const PAPER_HALF_SIZE: usize = 4;
/// The paper's exponential constant `z`.
pub const PAPER_Z: f64 = 0.2;

/// The sine profile `sin(π s / W)` shared by the cone and non-cone solutions.
pub fn sine(s: f64, half_size: usize) -> f64 {
    let w = (half_size + 1) as f64;
    (std::f64::consts::PI * s / w).sin()
}

/// The exponential (cosh) profile of the cone solution, Eq. (6) with `m = −1`:
/// `2 (cosh(z W) − cosh(z t))`, positive for `|t| < W`.
pub fn cone_profile(t: f64, half_size: usize, z: f64) -> f64 {
    let w = (half_size + 1) as f64;
    2.0 * ((z * w).cosh() - (z * t).cosh())
}

/// The cone portion, Eq. (6): `s` along the cone's reference half-axis, `t`
/// away from it.
pub fn cone(s: f64, t: f64, half_size: usize, z: f64) -> f64 {
    sine(s, half_size) * cone_profile(t, half_size, z)
}

/// The non-cone portion, Eq. (7) with `n1 = 1`, `n2 = −1`: always ≤ 0.
pub fn non_cone(x: f64, y: f64, half_size: usize) -> f64 {
    -sine(x.abs(), half_size) * sine(y.abs(), half_size)
}

/// One of the four quadrants, counter-clockwise from `+x/+y`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quadrant {
    I = 0,
    II = 1,
    III = 2,
    IV = 3,
}

impl Quadrant {
    pub const ALL: [Quadrant; 4] = [Quadrant::I, Quadrant::II, Quadrant::III, Quadrant::IV];

    /// Signs of `x` and `y` inside the quadrant.
    pub fn signs(self) -> (i32, i32) {
        match self {
            Quadrant::I => (1, 1),
            Quadrant::II => (-1, 1),
            Quadrant::III => (-1, -1),
            Quadrant::IV => (1, -1),
        }
    }

    pub fn index(self) -> usize {
        self as usize
    }

    fn from_index(i: usize) -> Quadrant {
        Quadrant::ALL[i % 4]
    }

    /// The quadrant's two bounding half-axes, counter-clockwise first.
    pub fn half_axes(self) -> [HalfAxis; 2] {
        [
            HalfAxis::from_index(self.index()),
            HalfAxis::from_index(self.index() + 1),
        ]
    }
}

/// A half-axis of the mask: the rays between quadrants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HalfAxis {
    PlusX = 0,
    PlusY = 1,
    MinusX = 2,
    MinusY = 3,
}

impl HalfAxis {
    pub const ALL: [HalfAxis; 4] = [
        HalfAxis::PlusX,
        HalfAxis::PlusY,
        HalfAxis::MinusX,
        HalfAxis::MinusY,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    fn from_index(i: usize) -> HalfAxis {
        HalfAxis::ALL[i % 4]
    }

    /// Whether the half-axis lies along `x` (then `s` runs along `x`).
    pub fn is_horizontal(self) -> bool {
        matches!(self, HalfAxis::PlusX | HalfAxis::MinusX)
    }

    /// Unit step along the half-axis in mask coordinates.
    pub fn direction(self) -> (i32, i32) {
        match self {
            HalfAxis::PlusX => (1, 0),
            HalfAxis::PlusY => (0, 1),
            HalfAxis::MinusX => (-1, 0),
            HalfAxis::MinusY => (0, -1),
        }
    }

    /// The two quadrants that share this half-axis.
    pub fn neighbours(self) -> [Quadrant; 2] {
        [
            Quadrant::from_index(self.index() + 3),
            Quadrant::from_index(self.index()),
        ]
    }
}

/// The twelve corner types of Fig. 4, numbered 1..=12.
///
/// A type is a run of consecutive quadrants that hold the cone (the bright side
/// of the corner). 1–4: one quadrant (convex corners of bright objects up to
/// 90°); 5–8: two quadrants (up to 180°); 9–12: three quadrants (reflex corners,
/// equivalently convex corners of dark objects on bright ground), named after
/// the one dark quadrant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CornerType {
    QuadrantI = 1,
    QuadrantII = 2,
    QuadrantIII = 3,
    QuadrantIV = 4,
    QuadrantsIAndII = 5,
    QuadrantsIIAndIII = 6,
    QuadrantsIIIAndIV = 7,
    QuadrantsIVAndI = 8,
    AllButIV = 9,
    AllButI = 10,
    AllButII = 11,
    AllButIII = 12,
}

impl CornerType {
    pub const ALL: [CornerType; 12] = [
        CornerType::QuadrantI,
        CornerType::QuadrantII,
        CornerType::QuadrantIII,
        CornerType::QuadrantIV,
        CornerType::QuadrantsIAndII,
        CornerType::QuadrantsIIAndIII,
        CornerType::QuadrantsIIIAndIV,
        CornerType::QuadrantsIVAndI,
        CornerType::AllButIV,
        CornerType::AllButI,
        CornerType::AllButII,
        CornerType::AllButIII,
    ];

    /// The type's number, 1..=12 (1 is the paper's "Type-1").
    pub fn number(self) -> u32 {
        self as u32
    }

    /// The type with number `k` (1..=12).
    pub fn from_number(k: u32) -> Option<CornerType> {
        CornerType::ALL.get((k as usize).checked_sub(1)?).copied()
    }

    /// How many quadrants hold the cone: 1 (types 1–4), 2 (5–8) or 3 (9–12).
    pub fn quadrant_count(self) -> u32 {
        (self.number() - 1) / 4 + 1
    }

    /// Whether quadrant `q` holds the cone in this type.
    pub fn is_cone(self, q: Quadrant) -> bool {
        let k = self.number() as usize - 1;
        let (first, count) = (k % 4, k / 4 + 1);
        (0..count).any(|i| (first + i) % 4 == q.index())
    }

    /// The direction its bright quadrants face: the middle of their run,
    /// in degrees counter-clockwise from `+x` with `y` up (type 1: 45°,
    /// type 5: 90°, type 9, all but IV: 135°). `shaders/refine.wgsl`
    /// computes the same from the type's number.
    pub fn bright_direction_degrees(self) -> f64 {
        let k = self.number() - 1;
        let (first, count) = (k % 4, k / 4 + 1);
        45.0 + 90.0 * first as f64 + 45.0 * (count - 1) as f64
    }

    /// A short stable name, used in JSON output and CLI listings.
    pub fn name(self) -> &'static str {
        match self {
            CornerType::QuadrantI => "quadrant-I",
            CornerType::QuadrantII => "quadrant-II",
            CornerType::QuadrantIII => "quadrant-III",
            CornerType::QuadrantIV => "quadrant-IV",
            CornerType::QuadrantsIAndII => "quadrants-I-II",
            CornerType::QuadrantsIIAndIII => "quadrants-II-III",
            CornerType::QuadrantsIIIAndIV => "quadrants-III-IV",
            CornerType::QuadrantsIVAndI => "quadrants-IV-I",
            CornerType::AllButIV => "all-but-IV",
            CornerType::AllButI => "all-but-I",
            CornerType::AllButII => "all-but-II",
            CornerType::AllButIII => "all-but-III",
        }
    }
}

impl fmt::Display for CornerType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How a one-quadrant type picks the reference half-axis of its cone, which
/// the paper leaves open (SPEC.md §1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ConeReference {
    /// The counter-clockwise-first half-axis (quadrant I → `+x`), which
    /// reproduces Fig. 5; the paper preset's.
    Paper,
    /// The mean of both half-axes: a mask symmetric about the diagonal, and
    /// twelve masks closed under mirrors; the default detector's.
    #[default]
    Symmetric,
}

/// How one quadrant of a type mask is made: weights of the three possible
/// interior blocks. The cone block "along x" is `cone(|x|, |y|)`, the one
/// "along y" is `cone(|y|, |x|)`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct QuadrantRecipe {
    pub non_cone: f64,
    pub cone_along_x: f64,
    pub cone_along_y: f64,
}

/// How a type mask is assembled from blocks and rays (SPEC.md §1): the one
/// description both the explicit masks and the separable passes use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TypeRecipe {
    pub corner_type: CornerType,
    /// Indexed by [`Quadrant::index`].
    pub quadrants: [QuadrantRecipe; 4],
    /// Weight of `cone(s, 0)` on each half-axis, indexed by [`HalfAxis::index`].
    pub rays: [f64; 4],
}

impl TypeRecipe {
    pub fn new(corner_type: CornerType, reference: ConeReference) -> TypeRecipe {
        let mut quadrants = [QuadrantRecipe::default(); 4];
        let mut rays = [0.0f64; 4];
        for q in Quadrant::ALL {
            if !corner_type.is_cone(q) {
                quadrants[q.index()].non_cone = 1.0;
                continue;
            }
            // A half-axis is a reference when the quadrant across it is cone too.
            let axes = q.half_axes();
            let shared: Vec<HalfAxis> = axes
                .iter()
                .copied()
                .filter(|a| a.neighbours().iter().all(|&nq| corner_type.is_cone(nq)))
                .collect();
            let references: Vec<HalfAxis> = match (shared.len(), reference) {
                (0, ConeReference::Paper) => vec![axes[0]],
                (0, ConeReference::Symmetric) => axes.to_vec(),
                _ => shared,
            };
            let weight = 1.0 / references.len() as f64;
            for axis in references {
                let recipe = &mut quadrants[q.index()];
                if axis.is_horizontal() {
                    recipe.cone_along_x += weight;
                } else {
                    recipe.cone_along_y += weight;
                }
                rays[axis.index()] = f64::max(rays[axis.index()], weight);
            }
        }
        TypeRecipe {
            corner_type,
            quadrants,
            rays,
        }
    }

    /// The mask value at offset `(x, y)`.
    pub fn value(&self, x: i32, y: i32, half_size: usize, z: f64) -> f64 {
        let (ax, ay) = (x.unsigned_abs() as f64, y.unsigned_abs() as f64);
        match (x, y) {
            (0, 0) => 0.0,
            (_, 0) | (0, _) => {
                let axis = match (x.signum(), y.signum()) {
                    (1, _) => HalfAxis::PlusX,
                    (-1, _) => HalfAxis::MinusX,
                    (_, 1) => HalfAxis::PlusY,
                    _ => HalfAxis::MinusY,
                };
                self.rays[axis.index()] * cone(ax.max(ay), 0.0, half_size, z)
            }
            _ => {
                let q = match (x > 0, y > 0) {
                    (true, true) => Quadrant::I,
                    (false, true) => Quadrant::II,
                    (false, false) => Quadrant::III,
                    (true, false) => Quadrant::IV,
                };
                let r = self.quadrants[q.index()];
                r.non_cone * non_cone(ax, ay, half_size)
                    + r.cone_along_x * cone(ax, ay, half_size, z)
                    + r.cone_along_y * cone(ay, ax, half_size, z)
            }
        }
    }
}

/// A square mask of side `2n + 1`, stored top row (`y = +n`) first.
#[derive(Clone, Debug, PartialEq)]
pub struct Mask {
    pub half_size: usize,
    /// Row-major, `values[(n - y) * (2n + 1) + (x + n)]`.
    pub values: Vec<f64>,
}

impl Mask {
    fn from_fn(half_size: usize, f: impl Fn(i32, i32) -> f64) -> Mask {
        let n = half_size as i32;
        let mut values = Vec::with_capacity((2 * half_size + 1).pow(2));
        for y in (-n..=n).rev() {
            for x in -n..=n {
                values.push(f(x, y));
            }
        }
        Mask { half_size, values }
    }

    pub fn side(&self) -> usize {
        2 * self.half_size + 1
    }

    /// The value at offset `(x, y)` in mask coordinates (`y` up).
    pub fn at(&self, x: i32, y: i32) -> f64 {
        let n = self.half_size as i32;
        let row = (n - y) as usize;
        self.values[row * self.side() + (x + n) as usize]
    }

    /// Rows top first, each left to right.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks(self.side())
    }

    pub fn sum(&self) -> f64 {
        self.values.iter().sum()
    }

    /// The mask scaled by `scale` and truncated toward zero, as the paper prints.
    pub fn scaled_truncated(&self, scale: f64) -> Vec<Vec<i64>> {
        self.rows()
            .map(|row| row.iter().map(|v| (v * scale).trunc() as i64).collect())
            .collect()
    }
}

/// The explicit mask of one of the twelve types (Fig. 4, Fig. 5 for type 1).
#[derive(Clone, Debug, PartialEq)]
pub struct TypeMask {
    pub corner_type: CornerType,
    pub mask: Mask,
}

impl TypeMask {
    /// The type mask with the paper's cone reference (Fig. 5 for type 1).
    ///
    /// # Panics
    /// If `half_size` is 0 or `z` is not positive and finite.
    pub fn new(corner_type: CornerType, half_size: usize, z: f64) -> TypeMask {
        Self::with_reference(corner_type, half_size, z, ConeReference::Paper)
    }

    pub fn with_reference(
        corner_type: CornerType,
        half_size: usize,
        z: f64,
        reference: ConeReference,
    ) -> TypeMask {
        assert!(half_size >= 1, "mask half-size must be at least 1");
        assert!(z.is_finite() && z > 0.0, "z must be positive and finite");
        let recipe = TypeRecipe::new(corner_type, reference);
        TypeMask {
            corner_type,
            mask: Mask::from_fn(half_size, |x, y| recipe.value(x, y, half_size, z)),
        }
    }

    pub fn at(&self, x: i32, y: i32) -> f64 {
        self.mask.at(x, y)
    }
}

/// The symmetric model mask for a corner of opening angle `theta_degrees`
/// bisected by `+x` (paper §3–4, Fig. 2 for 60°): cone where `x ≥ 1` and
/// `|y| ≤ tan(θ/2)·(x + 1)`, non-cone elsewhere.
pub fn symmetric_model_mask(theta_degrees: f64, half_size: usize, z: f64) -> Mask {
    let slope = (theta_degrees.to_radians() / 2.0).tan();
    Mask::from_fn(half_size, |x, y| {
        let (xf, yf) = (x as f64, y as f64);
        if x >= 1 && yf.abs() <= slope * (xf + 1.0) {
            cone(xf, yf.abs(), half_size, z)
        } else {
            non_cone(xf, yf, half_size)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_numbers_round_trip_and_cover_runs_of_quadrants() {
        for t in CornerType::ALL {
            assert_eq!(CornerType::from_number(t.number()), Some(t));
            let cones = Quadrant::ALL.iter().filter(|&&q| t.is_cone(q)).count();
            assert_eq!(cones as u32, (t.number() - 1) / 4 + 1);
        }
        assert!(CornerType::AllButIV.is_cone(Quadrant::III));
        assert!(!CornerType::AllButIV.is_cone(Quadrant::IV));
        assert_eq!(CornerType::from_number(0), None);
        assert_eq!(CornerType::from_number(13), None);
    }

    #[test]
    fn bright_direction_is_the_middle_of_the_cone_quadrants() {
        let want = [
            45.0, 135.0, 225.0, 315.0, 90.0, 180.0, 270.0, 360.0, 135.0, 225.0, 315.0, 405.0,
        ];
        for (t, want) in CornerType::ALL.into_iter().zip(want) {
            let d = t.bright_direction_degrees();
            assert_eq!(d, want, "{t}");
            // The way the cone quadrants' middles point on the whole.
            let (mut x, mut y) = (0.0f64, 0.0f64);
            for q in Quadrant::ALL.into_iter().filter(|&q| t.is_cone(q)) {
                let middle = (45.0 + 90.0 * q.index() as f64).to_radians();
                (x, y) = (x + middle.cos(), y + middle.sin());
            }
            let (c, s) = (d.to_radians().cos(), d.to_radians().sin());
            assert!((x * s - y * c).abs() < 1e-12 && x * c + y * s > 0.0, "{t}");
        }
    }

    #[test]
    fn three_quadrant_middle_block_is_the_mean_of_both_references() {
        let r = TypeRecipe::new(CornerType::AllButIV, ConeReference::Paper);
        assert_eq!(r.quadrants[Quadrant::II.index()].cone_along_x, 0.5);
        assert_eq!(r.quadrants[Quadrant::II.index()].cone_along_y, 0.5);
        assert_eq!(r.quadrants[Quadrant::I.index()].cone_along_y, 1.0);
        assert_eq!(r.quadrants[Quadrant::III.index()].cone_along_x, 1.0);
        assert_eq!(r.rays, [0.0, 1.0, 1.0, 0.0]);
    }

    #[test]
    fn rotating_a_one_quadrant_type_rotates_its_mask() {
        // Type 2 is type 1 turned a quarter counter-clockwise: g2(x, y) = g1(y, -x).
        let t1 = TypeMask::new(CornerType::QuadrantI, 4, 0.2);
        let t2 = TypeMask::new(CornerType::QuadrantII, 4, 0.2);
        for y in -4..=4 {
            for x in -4..=4 {
                assert_eq!(t2.at(x, y), t1.at(y, -x), "at ({x}, {y})");
            }
        }
    }
}
