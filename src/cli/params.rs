//! The detector's knobs as `detect` flags: `--preset` picks the base
//! configuration, every explicit flag overrides one field of it, and the
//! result is checked by [`DetectorConfig::validate`].
//!
//! The defaults shown in `--help` are read from the library at start-up
//! ([`annotate_help`]), so they cannot drift from `DetectorConfig`.

use clap::{ArgAction, Args, ValueEnum};
use optcorner::{CannyConfig, ConeReference, DetectorConfig, EdgeThresholds, EdgeThresholdsUsed};
use serde::Serialize;

#[derive(Args, Debug, Clone)]
pub struct ParamArgs {
    /// Base parameter set: `default` (zero-mean masks, NMS, border margin) or
    /// `paper` (the paper's literal method); the flags below override it.
    #[arg(long, value_enum, default_value_t = Preset::Default)]
    pub preset: Preset,

    /// Mask half-size n; masks are (2n+1)×(2n+1).
    #[arg(long = "half-size", value_name = "N", help_heading = "Detector")]
    pub half_size: Option<usize>,

    /// The cone's exponential constant z (paper Eq. 6).
    #[arg(long, value_name = "Z", value_parser = parse_finite, help_heading = "Detector")]
    pub z: Option<f64>,

    /// Reference half-axis of one-quadrant cones: `paper` reproduces Fig. 5,
    /// `symmetric` is the mean of both half-axes.
    #[arg(
        long = "cone-reference",
        value_enum,
        value_name = "REF",
        help_heading = "Detector"
    )]
    pub cone_reference: Option<ConeRefArg>,

    /// Subtract each mask's mean, so flat regions respond 0 (true|false).
    #[arg(long = "zero-mean", value_name = "BOOL", action = ArgAction::Set,
          value_parser = clap::value_parser!(bool), help_heading = "Detector")]
    pub zero_mean: Option<bool>,

    /// Relative threshold: candidates need C ≥ F·max C, F in [0, 1].
    #[arg(long = "threshold-rel", value_name = "F", value_parser = parse_fraction,
          help_heading = "Detector")]
    pub threshold_rel: Option<f64>,

    /// Absolute threshold: candidates need C ≥ T (response units).
    #[arg(long = "threshold-abs", value_name = "T", value_parser = parse_finite,
          help_heading = "Detector")]
    pub threshold_abs: Option<f64>,

    /// Canny: Gaussian σ in pixels before Sobel.
    #[arg(long = "canny-sigma", value_name = "SIGMA", value_parser = parse_finite,
          help_heading = "Detector")]
    pub canny_sigma: Option<f64>,

    /// Canny: absolute hysteresis low threshold, grey levels per pixel
    /// (the high one, unless given, is then 10).
    #[arg(long = "canny-low", value_name = "G", value_parser = parse_finite,
          help_heading = "Detector")]
    pub canny_low: Option<f64>,

    /// Canny: absolute hysteresis high threshold, grey levels per pixel
    /// (the low one, unless given, is then 4).
    #[arg(long = "canny-high", value_name = "G", value_parser = parse_finite,
          help_heading = "Detector")]
    pub canny_high: Option<f64>,

    /// Canny, adaptive thresholds: high ≥ K × the image's gradient noise
    /// level (median |g| / 1.1774).
    #[arg(long = "canny-noise-multiple", value_name = "K", value_parser = parse_finite,
          conflicts_with_all = ["canny_low", "canny_high"], help_heading = "Detector")]
    pub canny_noise_multiple: Option<f64>,

    /// Canny, adaptive thresholds: high ≥ F × the image's 99th percentile of |g|.
    #[arg(long = "canny-contrast-fraction", value_name = "F", value_parser = parse_fraction,
          conflicts_with_all = ["canny_low", "canny_high"], help_heading = "Detector")]
    pub canny_contrast_fraction: Option<f64>,

    /// Canny, adaptive thresholds: low = R × high.
    #[arg(long = "canny-low-ratio", value_name = "R", value_parser = parse_fraction,
          conflicts_with_all = ["canny_low", "canny_high"], help_heading = "Detector")]
    pub canny_low_ratio: Option<f64>,

    /// A candidate needs a Canny edge pixel within this Chebyshev radius (px).
    #[arg(long = "edge-radius", value_name = "PX", help_heading = "Detector")]
    pub edge_radius: Option<u32>,

    /// Gradient-angle gating tolerance, degrees in [0, 90).
    #[arg(long = "angle-tolerance", value_name = "DEG", value_parser = parse_finite,
          help_heading = "Detector")]
    pub angle_tolerance: Option<f64>,

    /// Non-maximum suppression radius among survivors (px; 0: none).
    #[arg(long = "nms-radius", value_name = "PX", help_heading = "Detector")]
    pub nms_radius: Option<u32>,

    /// Drop corners closer than this to the image border (px).
    #[arg(long = "border-margin", value_name = "PX", help_heading = "Detector")]
    pub border_margin: Option<u32>,

    /// Sub-pixel refinement window radius (px; 0: whole-pixel maxima).
    #[arg(long = "refine-radius", value_name = "PX", help_heading = "Detector")]
    pub refine_radius: Option<u32>,

    /// Keep at most N corners per image, strongest first.
    #[arg(long = "max-corners", value_name = "N",
          value_parser = clap::value_parser!(u64).range(1..), help_heading = "Detector")]
    pub max_corners: Option<u64>,

    /// GPU only: process the image in tiles of this many pixels a side
    /// (same result as in one piece); `auto` tiles only images too large
    /// for the adapter.
    #[arg(long = "tile-size", value_name = "PX", value_parser = parse_tile, help_heading = "Detector")]
    pub tile_size: Option<TileSize>,
}

/// `--tile-size`: a side in pixels, or `auto` (the library's `None`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileSize(pub Option<u32>);

fn parse_tile(s: &str) -> Result<TileSize, String> {
    if s == "auto" {
        return Ok(TileSize(None));
    }
    s.parse::<u32>()
        .map(|t| TileSize(Some(t)))
        .map_err(|_| format!("`{s}` is neither a whole number nor `auto`"))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// The project's tuned configuration.
    Default,
    /// The paper's literal method (raw masks, no NMS, no border margin).
    Paper,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ConeRefArg {
    Paper,
    Symmetric,
}

/// A rejected configuration: the flag to blame and the library's reason.
#[derive(Debug)]
pub struct ConfigError {
    pub flag: &'static str,
    pub reason: String,
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "invalid value for '{}': {}", self.flag, self.reason)
    }
}

impl ParamArgs {
    /// The preset with every explicit flag applied, validated.
    pub fn config(&self) -> Result<DetectorConfig, ConfigError> {
        let mut c = match self.preset {
            Preset::Default => DetectorConfig::default(),
            Preset::Paper => DetectorConfig::paper(),
        };
        set(&mut c.half_size, self.half_size);
        set(&mut c.z, self.z);
        set(
            &mut c.cone_reference,
            self.cone_reference.map(|r| match r {
                ConeRefArg::Paper => ConeReference::Paper,
                ConeRefArg::Symmetric => ConeReference::Symmetric,
            }),
        );
        set(&mut c.zero_mean, self.zero_mean);
        set(&mut c.threshold_relative, self.threshold_rel);
        set(&mut c.threshold_absolute, self.threshold_abs);
        set(&mut c.canny.sigma, self.canny_sigma);
        for (name, value) in [
            ("low", self.canny_low),
            ("high", self.canny_high),
            ("noise_multiple", self.canny_noise_multiple),
            ("contrast_fraction", self.canny_contrast_fraction),
            ("low_ratio", self.canny_low_ratio),
        ] {
            if let Some(v) = value {
                c.canny
                    .thresholds
                    .set(name, v)
                    .map_err(|reason| ConfigError {
                        flag: "--canny-low",
                        reason,
                    })?;
            }
        }
        set(&mut c.edge_radius, self.edge_radius);
        set(&mut c.angle_tolerance_degrees, self.angle_tolerance);
        set(&mut c.nms_radius, self.nms_radius);
        set(&mut c.border_margin, self.border_margin);
        set(&mut c.refine_radius, self.refine_radius);
        if let Some(n) = self.max_corners {
            c.max_corners = Some(usize::try_from(n).unwrap_or(usize::MAX));
        }
        if let Some(TileSize(t)) = self.tile_size {
            c.tile_size = t;
        }
        c.validate().map_err(|e| ConfigError {
            flag: self.blame(&e.to_string()),
            reason: e.to_string(),
        })?;
        Ok(c)
    }

    /// The flag a `validate()` message is about. The library names fields;
    /// where a message covers several, the flag given explicitly is blamed.
    fn blame(&self, message: &str) -> &'static str {
        let m = message.to_lowercase();
        let candidates: &[(&str, &[(&'static str, bool)])] = &[
            ("tile_size", &[("--tile-size", true)]),
            ("edge_radius", &[("--edge-radius", true)]),
            ("nms_radius", &[("--nms-radius", true)]),
            ("refine_radius", &[("--refine-radius", true)]),
            ("border_margin", &[("--border-margin", true)]),
            ("half_size", &[("--half-size", true)]),
            ("threshold_relative", &[("--threshold-rel", true)]),
            ("threshold_absolute", &[("--threshold-abs", true)]),
            ("sigma", &[("--canny-sigma", true)]),
            ("noise_multiple", &[("--canny-noise-multiple", true)]),
            ("contrast_fraction", &[("--canny-contrast-fraction", true)]),
            ("low_ratio", &[("--canny-low-ratio", true)]),
            (
                "thresholds",
                &[
                    ("--canny-low", self.canny_low.is_some()),
                    ("--canny-high", self.canny_high.is_some()),
                    ("--canny-low", true),
                ],
            ),
            (
                "radius",
                &[
                    ("--edge-radius", self.edge_radius.is_some()),
                    ("--nms-radius", self.nms_radius.is_some()),
                    ("--border-margin", self.border_margin.is_some()),
                    ("--edge-radius", true),
                ],
            ),
            ("angle", &[("--angle-tolerance", true)]),
            ("z must", &[("--z", true)]),
        ];
        for (needle, flags) in candidates {
            if m.contains(needle) {
                if let Some(&(flag, _)) = flags.iter().find(|(_, given)| *given) {
                    return flag;
                }
            }
        }
        "--preset"
    }
}

fn set<T>(field: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *field = v;
    }
}

/// Appends each knob's default (and the paper preset's, where it differs)
/// to its help text, read from the library.
pub fn annotate_help(detect: clap::Command) -> clap::Command {
    let d = describe(&DetectorConfig::default());
    let p = describe(&DetectorConfig::paper());
    let mut cmd = detect;
    for ((id, dv), (_, pv)) in d.into_iter().zip(p) {
        let note = if dv == pv {
            format!("[default: {dv}]")
        } else {
            format!("[default: {dv}; with --preset paper: {pv}]")
        };
        cmd = cmd.mut_arg(id, |a| {
            let help = a.get_help().map(|h| h.to_string()).unwrap_or_default();
            a.help(format!("{help} {note}"))
        });
    }
    cmd
}

/// Each knob's argument id and its value in `c`, as the flags spell it.
fn describe(c: &DetectorConfig) -> Vec<(&'static str, String)> {
    let params = Parameters::from(c);
    vec![
        ("half_size", params.half_size.to_string()),
        ("z", params.z.to_string()),
        ("cone_reference", params.cone_reference.to_string()),
        ("zero_mean", params.zero_mean.to_string()),
        ("threshold_rel", params.threshold_relative.to_string()),
        ("threshold_abs", params.threshold_absolute.to_string()),
        ("canny_sigma", params.canny.sigma.to_string()),
        ("canny_low", or_rule(params.canny.low_threshold, "adaptive")),
        (
            "canny_high",
            or_rule(params.canny.high_threshold, "adaptive"),
        ),
        (
            "canny_noise_multiple",
            or_rule(params.canny.noise_multiple, "none (absolute)"),
        ),
        (
            "canny_contrast_fraction",
            or_rule(params.canny.contrast_fraction, "none (absolute)"),
        ),
        (
            "canny_low_ratio",
            or_rule(params.canny.low_ratio, "none (absolute)"),
        ),
        ("edge_radius", params.edge_radius.to_string()),
        (
            "angle_tolerance",
            params.angle_tolerance_degrees.to_string(),
        ),
        ("nms_radius", params.nms_radius.to_string()),
        ("border_margin", params.border_margin.to_string()),
        ("refine_radius", params.refine_radius.to_string()),
        (
            "max_corners",
            params
                .max_corners
                .map_or_else(|| "all".to_string(), |n| n.to_string()),
        ),
        (
            "tile_size",
            params
                .tile_size
                .map_or_else(|| "auto".to_string(), |n| n.to_string()),
        ),
    ]
}

fn or_rule(value: Option<f64>, otherwise: &str) -> String {
    value.map_or_else(|| otherwise.to_string(), |v| v.to_string())
}

/// Every [`DetectorConfig`] field, as written in each output's `"parameters"`.
#[derive(Serialize, Debug, Clone)]
pub struct Parameters {
    pub half_size: usize,
    pub z: f64,
    pub cone_reference: &'static str,
    pub zero_mean: bool,
    pub threshold_relative: f64,
    pub threshold_absolute: f64,
    pub canny: CannyParameters,
    pub edge_radius: u32,
    pub angle_tolerance_degrees: f64,
    pub nms_radius: u32,
    pub border_margin: u32,
    pub refine_radius: u32,
    pub max_corners: Option<usize>,
    pub tile_size: Option<u32>,
}

/// Canny's settings. For adaptive thresholds each image's output fills in
/// the thresholds it ran with (and the noise level they came from), so
/// that `--canny-low L --canny-high H` repeats that image's run.
#[derive(Serialize, Debug, Clone)]
pub struct CannyParameters {
    pub sigma: f64,
    /// `"adaptive"` or `"absolute"`.
    pub thresholds: &'static str,
    pub low_threshold: Option<f64>,
    pub high_threshold: Option<f64>,
    pub noise_level: Option<f64>,
    pub noise_multiple: Option<f64>,
    pub contrast_fraction: Option<f64>,
    pub low_ratio: Option<f64>,
}

impl Parameters {
    /// These parameters with the thresholds one image ran with.
    pub fn with_thresholds(&self, used: &EdgeThresholdsUsed) -> Parameters {
        let mut out = self.clone();
        out.canny.low_threshold = Some(used.low);
        out.canny.high_threshold = Some(used.high);
        out.canny.noise_level = used.noise_level;
        out
    }
}

impl From<&DetectorConfig> for Parameters {
    fn from(c: &DetectorConfig) -> Self {
        // A field added to DetectorConfig must be added here too; the CLI
        // tests compare these keys with the fields `DetectorConfig`'s Debug
        // output lists.
        let DetectorConfig {
            half_size,
            z,
            cone_reference,
            zero_mean,
            threshold_relative,
            threshold_absolute,
            canny,
            edge_radius,
            angle_tolerance_degrees,
            nms_radius,
            border_margin,
            refine_radius,
            max_corners,
            tile_size,
        } = *c;
        let CannyConfig { sigma, thresholds } = canny;
        let (low, high, rule) = match thresholds {
            EdgeThresholds::Absolute { low, high } => (Some(low), Some(high), None),
            EdgeThresholds::Adaptive {
                noise_multiple,
                contrast_fraction,
                low_ratio,
            } => (
                None,
                None,
                Some((noise_multiple, contrast_fraction, low_ratio)),
            ),
        };
        Parameters {
            half_size,
            z,
            cone_reference: match cone_reference {
                ConeReference::Paper => "paper",
                ConeReference::Symmetric => "symmetric",
            },
            zero_mean,
            threshold_relative,
            threshold_absolute,
            canny: CannyParameters {
                sigma,
                thresholds: if rule.is_some() {
                    "adaptive"
                } else {
                    "absolute"
                },
                low_threshold: low,
                high_threshold: high,
                noise_level: None,
                noise_multiple: rule.map(|r| r.0),
                contrast_fraction: rule.map(|r| r.1),
                low_ratio: rule.map(|r| r.2),
            },
            edge_radius,
            angle_tolerance_degrees,
            nms_radius,
            border_margin,
            refine_radius,
            max_corners,
            tile_size,
        }
    }
}

pub fn parse_finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{s}` is not a finite number")),
    }
}

fn parse_fraction(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        Ok(v) => Err(format!("must be a fraction in [0, 1], got {v}")),
        Err(_) => Err(format!("`{s}` is not a number")),
    }
}
