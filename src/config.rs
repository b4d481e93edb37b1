//! The detector's configuration: what each setting means, in which unit.
//! The defaults are written once, in [`DetectorConfig::default`] (and the
//! paper's values in [`DetectorConfig::paper`]), from which the knob table
//! ([`crate::knobs`]) reads them for every interface.

use crate::masks::{ConeReference, PAPER_HALF_SIZE, PAPER_Z};

/// The largest mask half-size the GPU shaders accept (a 17×17 mask). The
/// sub-mask stage keeps 3n + 3 rows of sums a column in private arrays,
/// which a CPU driver keeps in registers only while it unrolls the loops
/// over them: larger masks compile slowly, and far larger ones have come
/// out wrong with no index out of bounds (a compiler failure on large
/// private arrays; BENCHMARKS.md, Speed, "the sub-mask stage in one
/// pass"). At this size the stage agrees with its twin, which the stage
/// test checks.
pub const MAX_HALF_SIZE: usize = 8;
/// The largest radius of any neighbourhood search (NMS, edge gating).
pub const MAX_RADIUS: u32 = 16;
/// The largest Gaussian σ for Canny, in pixels.
pub const MAX_SIGMA: f64 = 8.0;

/// Canny's edge detector (used to gate corners, paper §7 step 3).
///
/// Intensities are grey levels on a 0–255 scale whatever the input type (see
/// [`crate::GrayInput`]); gradients are in grey levels per pixel (Sobel
/// divided by 8, so a ramp of slope 1 has gradient 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CannyConfig {
    /// Standard deviation of the Gaussian smoothing, in pixels.
    pub sigma: f64,
    /// The hysteresis thresholds: fixed, or following each image's own
    /// gradients.
    pub thresholds: EdgeThresholds,
}

/// How Canny's hysteresis thresholds are set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EdgeThresholds {
    /// From the image's own gradient magnitudes |g| (after smoothing), so
    /// that `a·I + b` gives the edges of `I`:
    ///
    /// - the noise level σ̂ is the σ of one gradient component that the
    ///   image's pixel noise gives: the pixel noise is the median of
    ///   |N ∗ I| over 6·0.6745, N Immerkær's 3×3 Laplacian difference
    ///   `[[1, −2, 1], [−2, 4, −2], [1, −2, 1]]` (0 on planes and quadrics,
    ///   gain 6 on white noise, so texture and edges barely move it), times
    ///   [`DetectorConfig::gradient_noise_gain`], the smoothing and Sobel
    ///   kernels' L2 norm;
    /// - `high = max(noise_multiple · σ̂, contrast_fraction · g₉₉)`, with
    ///   g₉₉ the 99th percentile of |g| (the strong edges' scale);
    /// - `low = low_ratio · high`.
    ///
    /// The 99th percentile is taken over the pixels at even columns and
    /// rows of the image, a quarter of them (which on the GPU costs a
    /// quarter of the atomics; the benchmark's figures moved by at most
    /// 0.002); the mask's median over those at columns and rows that are
    /// multiples of 4, where its window lies inside the image.
    ///
    /// The first term keeps noise from becoming edges (on pure Gaussian
    /// noise a pixel's |g| passes 5σ̂ with probability e^(−12.5), 4 in a
    /// million); the second keeps a noise-free image's faint shading out.
    Adaptive {
        /// `high`'s floor in noise levels σ̂.
        noise_multiple: f64,
        /// `high`'s floor as a fraction of g₉₉.
        contrast_fraction: f64,
        /// `low` as a fraction of `high`.
        low_ratio: f64,
    },
    /// Fixed thresholds, grey levels per pixel.
    Absolute { low: f64, high: f64 },
}

impl EdgeThresholds {
    /// The adaptive rule with the project's defaults.
    pub const ADAPTIVE: EdgeThresholds = EdgeThresholds::Adaptive {
        noise_multiple: 5.0,
        contrast_fraction: 0.2,
        low_ratio: 0.4,
    };
    /// The absolute thresholds of the first version, kept by the paper preset.
    pub const PAPER: EdgeThresholds = EdgeThresholds::Absolute {
        low: 4.0,
        high: 10.0,
    };

    /// Sets one parameter by name, for tools that take knobs as text:
    /// `low` or `high` (which make the thresholds absolute, the other one
    /// kept or taken from [`EdgeThresholds::PAPER`]), or one of the
    /// adaptive rule's (`noise_multiple`, `contrast_fraction`, `low_ratio`,
    /// which make it adaptive, the others kept or the defaults).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        let absolute = |t: EdgeThresholds| match t {
            EdgeThresholds::Absolute { low, high } => Some((low, high)),
            _ => None,
        };
        let adaptive = |t: EdgeThresholds| match t {
            EdgeThresholds::Adaptive {
                noise_multiple,
                contrast_fraction,
                low_ratio,
            } => Some((noise_multiple, contrast_fraction, low_ratio)),
            _ => None,
        };
        let (mut low, mut high) = absolute(*self)
            .or(absolute(EdgeThresholds::PAPER))
            .expect("EdgeThresholds::PAPER is absolute");
        let (mut noise, mut contrast, mut ratio) = adaptive(*self)
            .or(adaptive(EdgeThresholds::ADAPTIVE))
            .expect("EdgeThresholds::ADAPTIVE is adaptive");
        *self = match name {
            "low" | "high" => {
                *(if name == "low" { &mut low } else { &mut high }) = value;
                EdgeThresholds::Absolute { low, high }
            }
            "noise_multiple" | "contrast_fraction" | "low_ratio" => {
                match name {
                    "noise_multiple" => noise = value,
                    "contrast_fraction" => contrast = value,
                    _ => ratio = value,
                }
                EdgeThresholds::Adaptive {
                    noise_multiple: noise,
                    contrast_fraction: contrast,
                    low_ratio: ratio,
                }
            }
            _ => return Err(format!("no edge-threshold parameter {name}")),
        };
        Ok(())
    }
}

/// The thresholds one image was run with (grey levels per pixel): with
/// them as [`EdgeThresholds::Absolute`], the run repeats exactly.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct EdgeThresholdsUsed {
    pub low: f64,
    pub high: f64,
    /// The estimated noise level σ̂ of a gradient component, where the rule
    /// is adaptive.
    pub noise_level: Option<f64>,
}

impl Default for CannyConfig {
    fn default() -> Self {
        CannyConfig {
            sigma: 1.0,
            thresholds: EdgeThresholds::ADAPTIVE,
        }
    }
}

/// The detector's configuration. `Default` is the project's tuned choice;
/// [`DetectorConfig::paper`] is the paper's literal method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectorConfig {
    /// Mask half-size `n`: masks are `(2n+1)²`.
    pub half_size: usize,
    /// The cone's exponential constant `z` (Eq. 6).
    pub z: f64,
    /// Reference half-axis of one-quadrant cones:
    /// [`ConeReference::Symmetric`]'s twelve masks are closed under the
    /// eight symmetries of the grid, so a mirrored image gives mirrored
    /// corners ([`crate::Symmetry`]); [`ConeReference::Paper`] reproduces
    /// Fig. 5.
    pub cone_reference: ConeReference,
    /// Subtract each mask's mean, so flat regions respond 0 however bright
    /// they are. The paper's masks are not zero-mean.
    pub zero_mean: bool,
    /// Candidates need `S ≥ threshold_relative · max S` (paper §7 step 2),
    /// `S` the score (the cornerness `C` when
    /// [`evidence_weight`](Self::evidence_weight) is 0). A fraction in
    /// `[0, 1]`; `None` is
    /// [`THRESHOLD_RELATIVE_DEFAULT`] (the paper's 0.5 is for `C`), or
    /// [`THRESHOLD_RELATIVE_WITH_MAX_CORNERS`] where
    /// [`max_corners`](Self::max_corners) is set: as in OpenCV's
    /// `goodFeaturesToTrack`, the relative threshold is then a floor far
    /// below the best and `max_corners` cuts the list, so that asking for
    /// N gives the N strongest where the image holds N (see
    /// [`relative_threshold`](Self::relative_threshold)).
    pub threshold_relative: Option<f64>,
    /// Candidates also need `C ≥ threshold_absolute`, in response units
    /// (grey levels × mask weight); 0 is off.
    pub threshold_absolute: f64,
    pub canny: CannyConfig,
    /// A candidate must have a Canny edge pixel within this Chebyshev radius,
    /// in pixels (0: be one, as in the paper).
    pub edge_radius: u32,
    /// Gradient-angle gating (paper §7 step 4): a candidate is dropped when two
    /// or more edge pixels in its neighbourhood (the edge gate's window, at
    /// least 3×3 as in the paper) have a gradient direction within this many
    /// degrees of its own.
    pub angle_tolerance_degrees: f64,
    /// The edge gate (paper §7 step 3): a candidate needs a Canny edge pixel
    /// within [`edge_radius`](Self::edge_radius). The evidence score
    /// ([`evidence_weight`](Self::evidence_weight)) is its soft form.
    pub edge_gate: bool,
    /// The angle gate (paper §7 step 4, with
    /// [`angle_tolerance_degrees`](Self::angle_tolerance_degrees)).
    pub angle_gate: bool,
    /// Corner evidence in the score, a fraction `w` in `[0, 1]`: candidates
    /// are ranked by `S = C₊^(1−w) · √λ₂^w`, with `C₊` the cornerness
    /// (negative as 0) and `λ₂` the smaller eigenvalue of the structure
    /// tensor of the Canny gradient under a Gaussian window of
    /// [`evidence_sigma`](Self::evidence_sigma) (see
    /// [`crate::reference::evidence`]). The thresholds and the suppression
    /// apply to `S`; 0 is the cornerness alone (the paper's).
    pub evidence_weight: f64,
    /// The structure tensor's Gaussian window σ, pixels (with
    /// `evidence_weight` > 0).
    pub evidence_sigma: f64,
    /// With `evidence_weight` > 0, candidates also need `√λ₂ ≥ K·σ̂`, σ̂ the
    /// image's gradient noise level (the pixel noise from Immerkær's mask
    /// in the gradient's units, as the adaptive Canny thresholds estimate
    /// it: see [`EdgeThresholds::Adaptive`]); 0 is off.
    pub evidence_noise_multiple: f64,
    /// With `evidence_weight` > 0, candidates also need `√(λ₂/λ₁) ≥ R`, the
    /// structure tensor's eigenvalues `λ₁ ≥ λ₂`: a contrast-free test that
    /// both gradient directions are there. It is 0.02–0.04 on a straight
    /// anti-aliased edge, which the noise floor cannot drop in a noise-free
    /// image, about 0.09 at a 165° corner and 0.64 at a right angle; 0 is
    /// off.
    pub evidence_min_ratio: f64,
    /// Non-maximum suppression of the cornerness over a disc of this radius,
    /// in pixels (0: none, as in the paper), and, unless
    /// [`min_distance`](Self::min_distance) is set, the spacing of the list.
    pub nms_radius: u32,
    /// The spacing of the list, in pixels: a corner that refinement left
    /// within this distance of a stronger corner still listed is dropped,
    /// so no two listed corners are closer unless their responses tie
    /// (OpenCV's `minDistance` rule). Unlike the suppression, a corner only
    /// counts against others once it is itself listed. `None`:
    /// [`nms_radius`](Self::nms_radius).
    pub min_distance: Option<f64>,
    /// Corners closer than this many pixels to the image border are dropped.
    /// Filters read replicated border pixels, so an edge that leaves the
    /// image at a slant bends there into a false corner; 0 keeps
    /// everything, as in the paper.
    pub border_margin: u32,
    /// Sub-pixel refinement: each corner moves to where the edges in a
    /// round window of this radius (pixels, the pixels within radius + ½)
    /// meet, in least squares, each edge pixel weighted by how near its line
    /// passes (see [`crate::reference::refine`]); the
    /// opening angle reads the square of this radius. 0 keeps whole-pixel
    /// maxima, as in the paper.
    pub refine_radius: u32,
    /// Spread: divide the image into square cells of this many pixels a
    /// side (from the top-left corner) and keep at most
    /// [`max_per_cell`](Self::max_per_cell) corners in each, strongest
    /// first, as trackers do before optical flow; `None`: no grid.
    pub cell_size: Option<u32>,
    /// Spread: at most this many corners per cell.
    pub max_per_cell: u32,
    /// Keep at most this many corners, strongest first (after the spread):
    /// the N strongest that pass every test, where the image holds N (with
    /// [`threshold_relative`](Self::threshold_relative) unset the relative
    /// threshold is then 0.01); `None`: all.
    pub max_corners: Option<usize>,
    /// GPU backend only: process the image in tiles of this many pixels a
    /// side (plus an apron wide enough for every filter), with the same
    /// result as in one piece; `None`: tiles only for images larger than
    /// the adapter can bind (128 MiB a buffer on lavapipe: about
    /// 4000×4000).
    pub tile_size: Option<u32>,
}

/// [`DetectorConfig::threshold_relative`] when it and `max_corners` are
/// unset.
pub const THRESHOLD_RELATIVE_DEFAULT: f64 = 0.3;
/// [`DetectorConfig::threshold_relative`] when it is unset and
/// `max_corners` is set: OpenCV's customary quality level.
pub const THRESHOLD_RELATIVE_WITH_MAX_CORNERS: f64 = 0.01;

impl Default for DetectorConfig {
    fn default() -> Self {
        DetectorConfig {
            // As good as the paper's 4 on the quality benchmark, and better
            // in strong noise (BENCHMARKS.md, Headline).
            half_size: 2,
            z: PAPER_Z,
            cone_reference: ConeReference::Symmetric,
            zero_mean: true,
            threshold_relative: None,
            threshold_absolute: 0.0,
            canny: CannyConfig::default(),
            // Canny breaks edges at corners.
            edge_radius: 2,
            angle_tolerance_degrees: 10.0,
            // Binary gates flip under slight resampling, which costs
            // repeatability; the evidence score is their soft form
            // (BENCHMARKS.md, issue 9). With it, the ranking hardly depends
            // on the corner's orientation.
            edge_gate: false,
            angle_gate: false,
            evidence_weight: 0.9,
            evidence_sigma: 1.5,
            evidence_noise_multiple: 2.0,
            evidence_min_ratio: 0.05,
            nms_radius: 3,
            min_distance: None,
            border_margin: 4,
            // Wider than the paper's mask half-size: acute corners peak up
            // to that far inside their apex, and blurred ones farther.
            refine_radius: 5,
            cell_size: None,
            max_per_cell: 1,
            max_corners: None,
            tile_size: None,
        }
    }
}

impl DetectorConfig {
    /// The paper's literal method: raw (not zero-mean) masks, candidates that
    /// are themselves edge pixels, no non-maximum suppression.
    pub fn paper() -> DetectorConfig {
        DetectorConfig {
            half_size: PAPER_HALF_SIZE,
            cone_reference: ConeReference::Paper,
            zero_mean: false,
            threshold_relative: Some(0.5),
            edge_radius: 0,
            edge_gate: true,
            angle_gate: true,
            evidence_weight: 0.0,
            evidence_noise_multiple: 0.0,
            evidence_min_ratio: 0.0,
            nms_radius: 0,
            border_margin: 0,
            refine_radius: 0,
            canny: CannyConfig {
                thresholds: EdgeThresholds::PAPER,
                ..CannyConfig::default()
            },
            ..DetectorConfig::default()
        }
    }

    /// The radius of the list's spacing: [`min_distance`](Self::min_distance)
    /// where set, else [`nms_radius`](Self::nms_radius).
    pub fn list_spacing(&self) -> f64 {
        self.min_distance
            .unwrap_or_else(|| f64::from(self.nms_radius))
    }

    /// Whether a gate reads Canny's edge classes. Without one, neither
    /// Canny's non-maximum suppression nor hysteresis runs: nothing else
    /// reads the classes.
    pub fn gates_read_edges(&self) -> bool {
        self.edge_gate || self.angle_gate
    }

    /// How far any corner decision reaches, in pixels: a tile needs an apron
    /// this wide for its core to match an untiled run (hysteresis aside,
    /// which the tiled run makes global separately).
    pub fn reach(&self) -> u32 {
        let gaussian = (3.0 * self.canny.sigma).ceil() as u32;
        let window = self.edge_radius.max(1);
        let refine = self.refine_radius + gaussian + 1;
        let evidence = if self.evidence_weight > 0.0 {
            evidence_window_radius(self.evidence_sigma) + gaussian + 1
        } else {
            0
        };
        self.nms_radius
            + (self.half_size as u32)
                .max(window + gaussian + 1)
                .max(refine)
                .max(evidence)
    }

    /// The relative threshold a run uses: [`threshold_relative`] where it
    /// is set, else [`THRESHOLD_RELATIVE_WITH_MAX_CORNERS`] where
    /// [`max_corners`] is, else [`THRESHOLD_RELATIVE_DEFAULT`].
    ///
    /// [`threshold_relative`]: Self::threshold_relative
    /// [`max_corners`]: Self::max_corners
    pub fn relative_threshold(&self) -> f64 {
        match (self.threshold_relative, self.max_corners) {
            (Some(t), _) => t,
            (None, Some(_)) => THRESHOLD_RELATIVE_WITH_MAX_CORNERS,
            (None, None) => THRESHOLD_RELATIVE_DEFAULT,
        }
    }

    /// The 1-D Gaussian kernel for Canny's smoothing: radius `ceil(3σ)`,
    /// weights summing to 1; element `radius` is the centre.
    pub fn gaussian_kernel(&self) -> Vec<f64> {
        let sigma = self.canny.sigma;
        gaussian_weights(sigma, (3.0 * sigma).ceil() as u32)
    }

    /// The σ of one component of Canny's gradient (Gaussian smoothing,
    /// then Sobel / 8) over white noise of unit σ: the 2-D kernel's L2
    /// norm. It is separable, `s ⊗ d` with `s` the Gaussian convolved with
    /// `[1, 2, 1] / 4` and `d` with `[-1, 0, 1] / 2`, so the norm is
    /// `‖s‖ · ‖d‖`. It turns the pixel noise into the noise level the
    /// Canny rule and the evidence floor read (borders aside, where the
    /// clamped pixels repeat).
    pub fn gradient_noise_gain(&self) -> f64 {
        let gaussian = self.gaussian_kernel();
        let norm = |taps: [f64; 3]| {
            let mut out = vec![0.0; gaussian.len() + 2];
            for (i, g) in gaussian.iter().enumerate() {
                for (j, t) in taps.iter().enumerate() {
                    out[i + j] += g * t;
                }
            }
            out.iter().map(|v| v * v).sum::<f64>().sqrt()
        };
        norm([0.25, 0.5, 0.25]) * norm([-0.5, 0.0, 0.5])
    }

    /// The 1-D window of the corner evidence's structure tensor (see
    /// [`crate::reference::structure_tensor`]): σ
    /// [`evidence_sigma`](Self::evidence_sigma), radius
    /// [`evidence_window_radius`], weights summing to 1.
    pub fn evidence_window(&self) -> Vec<f64> {
        let sigma = self.evidence_sigma;
        gaussian_weights(sigma, evidence_window_radius(sigma))
    }
}

/// The truncation radius of the evidence window of σ `sigma`.
pub fn evidence_window_radius(sigma: f64) -> u32 {
    (2.5 * sigma).ceil() as u32
}

/// Gaussian weights of σ `sigma` at `-radius..=radius`, summing to 1.
pub fn gaussian_weights(sigma: f64, radius: u32) -> Vec<f64> {
    let radius = radius as i64;
    let raw: Vec<f64> = (-radius..=radius)
        .map(|j| (-(j * j) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let total: f64 = raw.iter().sum();
    raw.iter().map(|v| v / total).collect()
}

/// The gates' parameters (paper §7 steps 2–5), as both backends use them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GateParams {
    pub threshold_relative: f64,
    pub threshold_absolute: f64,
    pub edge_radius: u32,
    /// `cos²` of the angle tolerance.
    pub angle_cos2: f64,
    pub nms_radius: u32,
    pub border_margin: u32,
    /// [`DetectorConfig::edge_gate`].
    pub edge_gate: bool,
    /// [`DetectorConfig::angle_gate`].
    pub angle_gate: bool,
}

impl GateParams {
    pub fn new(config: &DetectorConfig) -> GateParams {
        let cos = config.angle_tolerance_degrees.to_radians().cos();
        GateParams {
            threshold_relative: config.relative_threshold(),
            threshold_absolute: config.threshold_absolute,
            edge_radius: config.edge_radius,
            angle_cos2: cos * cos,
            nms_radius: config.nms_radius,
            border_margin: config.border_margin,
            edge_gate: config.edge_gate,
            angle_gate: config.angle_gate,
        }
    }
}
