//! The knob table: every setting of [`DetectorConfig`], declared once with
//! its name, unit, doc line, valid range and how it is read and set.
//!
//! Every interface reads it: the CLI's flags and `--help`, the JSON
//! `"parameters"` object (and `--config FILE.json`, which reads one back),
//! the Python keyword arguments and the bench examples' `--set`. A knob's
//! default and paper value are read off [`DetectorConfig::default`] and
//! [`DetectorConfig::paper`], so they are written nowhere else.
//!
//! ```
//! use optcorner::{knobs, DetectorConfig, KnobValue};
//!
//! let mut config = DetectorConfig::default();
//! config.apply([("half_size", KnobValue::Whole(4)), ("canny_low", KnobValue::Number(3.0))])?;
//! assert_eq!(config.half_size, 4);
//! assert_eq!(knobs::find("canny_high").unwrap().get(&config), KnobValue::Number(10.0));
//!
//! // The JSON form is flat, keyed by the knob names.
//! let json = serde_json::to_value(&config).unwrap();
//! assert_eq!(json["half_size"], 4);
//! let back: DetectorConfig = serde_json::from_value(json).unwrap();
//! assert_eq!(back, config);
//! # Ok::<(), optcorner::Error>(())
//! ```

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::config::{DetectorConfig, EdgeThresholds, MAX_HALF_SIZE, MAX_RADIUS, MAX_SIGMA};
use crate::error::Error;
use crate::masks::ConeReference;

/// One knob's value, as every interface passes it. `Unset` is a knob's
/// "none" (`max_corners`: all; `tile_size`: auto), JSON's `null`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum KnobValue {
    Unset,
    Bool(bool),
    Whole(u64),
    Number(f64),
    Text(String),
}

/// What values a knob takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KnobKind {
    /// A whole number in `min..=max`.
    Whole {
        min: u64,
        max: u64,
    },
    /// A finite number between `min` and `max`, each end closed or open.
    Number {
        min: f64,
        max: f64,
        min_closed: bool,
        max_closed: bool,
    },
    Bool,
    /// One of these words.
    Choice(&'static [&'static str]),
}

/// One knob: a row of [`KNOBS`].
pub struct Knob {
    /// The knob's name: the JSON key, the Python keyword, `--set NAME=`;
    /// the CLI flag is the name with dashes (see [`Knob::flag`]).
    pub name: &'static str,
    /// Older CLI spellings, still accepted.
    pub aliases: &'static [&'static str],
    /// What `--help` shows as the flag's value (`PX`, `F`, ...).
    pub value_name: &'static str,
    /// Unit of the value, "" where it has none.
    pub unit: &'static str,
    /// One line of documentation.
    pub doc: &'static str,
    pub kind: KnobKind,
    /// What an unset value means, for knobs that may be unset.
    pub unset: Option<&'static str>,
    get: fn(&DetectorConfig) -> KnobValue,
    set: fn(&mut DetectorConfig, &KnobValue),
}

const FRACTION: KnobKind = KnobKind::Number {
    min: 0.0,
    max: 1.0,
    min_closed: true,
    max_closed: true,
};
const NON_NEGATIVE: KnobKind = KnobKind::Number {
    min: 0.0,
    max: f64::INFINITY,
    min_closed: true,
    max_closed: false,
};
const RADIUS: KnobKind = KnobKind::Whole {
    min: 0,
    max: MAX_RADIUS as u64,
};

/// The adaptive rule's three knobs, with the thresholds' rule switched to
/// adaptive when one is set.
fn adaptive_field(c: &DetectorConfig, index: usize) -> KnobValue {
    match c.canny.thresholds {
        EdgeThresholds::Adaptive {
            noise_multiple,
            contrast_fraction,
            low_ratio,
        } => KnobValue::Number([noise_multiple, contrast_fraction, low_ratio][index]),
        EdgeThresholds::Absolute { .. } => KnobValue::Unset,
    }
}

/// Unsetting a knob of one rule picks the other rule (with its defaults,
/// unless it is already the rule).
fn set_adaptive_field(c: &mut DetectorConfig, index: usize, v: &KnobValue) {
    match v.number() {
        Some(value) => {
            let names = ["noise_multiple", "contrast_fraction", "low_ratio"];
            // `set` knows every name in `names`.
            let _ = c.canny.thresholds.set(names[index], value);
        }
        None => {
            if matches!(c.canny.thresholds, EdgeThresholds::Adaptive { .. }) {
                c.canny.thresholds = EdgeThresholds::PAPER;
            }
        }
    }
}

fn absolute_field(c: &DetectorConfig, high: bool) -> KnobValue {
    match c.canny.thresholds {
        EdgeThresholds::Absolute { low, high: h } => KnobValue::Number(if high { h } else { low }),
        EdgeThresholds::Adaptive { .. } => KnobValue::Unset,
    }
}

fn set_absolute_field(c: &mut DetectorConfig, high: bool, v: &KnobValue) {
    match v.number() {
        Some(value) => {
            let _ = c
                .canny
                .thresholds
                .set(if high { "high" } else { "low" }, value);
        }
        None => {
            if matches!(c.canny.thresholds, EdgeThresholds::Absolute { .. }) {
                c.canny.thresholds = EdgeThresholds::ADAPTIVE;
            }
        }
    }
}

fn whole(v: &KnobValue) -> u64 {
    match v {
        KnobValue::Whole(n) => *n,
        _ => 0,
    }
}

fn whole_u32(v: &KnobValue) -> u32 {
    u32::try_from(whole(v)).unwrap_or(u32::MAX)
}

/// Every knob, in the order `--help` lists them and JSON writes them.
pub static KNOBS: &[Knob] = &[
    Knob {
        name: "half_size",
        aliases: &[],
        value_name: "N",
        unit: "px",
        doc: "Mask half-size n; masks are (2n+1)×(2n+1) (paper §5).",
        kind: KnobKind::Whole {
            min: 1,
            max: MAX_HALF_SIZE as u64,
        },
        unset: None,
        get: |c| KnobValue::Whole(c.half_size as u64),
        set: |c, v| c.half_size = usize::try_from(whole(v)).unwrap_or(usize::MAX),
    },
    Knob {
        name: "z",
        aliases: &[],
        value_name: "Z",
        unit: "",
        doc: "The cone's exponential constant z (paper Eq. 6).",
        kind: KnobKind::Number {
            min: 0.0,
            max: 10.0,
            min_closed: false,
            max_closed: true,
        },
        unset: None,
        get: |c| KnobValue::Number(c.z),
        set: |c, v| c.z = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "cone_reference",
        aliases: &[],
        value_name: "REF",
        unit: "",
        doc: "Reference half-axis of one-quadrant cones: `paper` reproduces Fig. 5, \
              `symmetric` (the mean of both half-axes) gives masks closed under mirrors.",
        kind: KnobKind::Choice(&["paper", "symmetric"]),
        unset: None,
        get: |c| {
            KnobValue::Text(
                match c.cone_reference {
                    ConeReference::Paper => "paper",
                    ConeReference::Symmetric => "symmetric",
                }
                .into(),
            )
        },
        set: |c, v| {
            c.cone_reference = match v.text() {
                Some("paper") => ConeReference::Paper,
                _ => ConeReference::Symmetric,
            }
        },
    },
    Knob {
        name: "zero_mean",
        aliases: &[],
        value_name: "BOOL",
        unit: "",
        doc: "Subtract each mask's mean, so flat regions respond 0.",
        kind: KnobKind::Bool,
        unset: None,
        get: |c| KnobValue::Bool(c.zero_mean),
        set: |c, v| c.zero_mean = matches!(v, KnobValue::Bool(true)),
    },
    Knob {
        name: "threshold_relative",
        aliases: &["threshold-rel"],
        value_name: "F",
        unit: "",
        doc: "Candidates need S ≥ F·max S, S the score: the cornerness C unless \
              evidence_weight (paper §7 step 2). Unset: 0.3, or 0.01 where max_corners \
              is set (OpenCV's rule: F a floor, max_corners the cut).",
        kind: FRACTION,
        unset: Some("auto"),
        get: |c| {
            c.threshold_relative
                .map_or(KnobValue::Unset, KnobValue::Number)
        },
        set: |c, v| c.threshold_relative = v.is_set().then(|| v.number().unwrap_or(f64::NAN)),
    },
    Knob {
        name: "threshold_absolute",
        aliases: &["threshold-abs"],
        value_name: "T",
        unit: "response units",
        doc: "Candidates also need S ≥ T.",
        kind: KnobKind::Number {
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            min_closed: false,
            max_closed: false,
        },
        unset: None,
        get: |c| KnobValue::Number(c.threshold_absolute),
        set: |c, v| c.threshold_absolute = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "canny_sigma",
        aliases: &[],
        value_name: "SIGMA",
        unit: "px",
        doc: "Canny: Gaussian σ before Sobel.",
        kind: KnobKind::Number {
            min: 0.0,
            max: MAX_SIGMA,
            min_closed: false,
            max_closed: true,
        },
        unset: None,
        get: |c| KnobValue::Number(c.canny.sigma),
        set: |c, v| c.canny.sigma = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "canny_thresholds",
        aliases: &[],
        value_name: "RULE",
        unit: "",
        doc: "Canny's hysteresis thresholds: `adaptive` (from the image's own gradients) \
              or `absolute` (canny_low, canny_high). Setting any of those knobs picks its rule.",
        kind: KnobKind::Choice(&["adaptive", "absolute"]),
        unset: None,
        get: |c| {
            KnobValue::Text(
                match c.canny.thresholds {
                    EdgeThresholds::Adaptive { .. } => "adaptive",
                    EdgeThresholds::Absolute { .. } => "absolute",
                }
                .into(),
            )
        },
        set: |c, v| {
            let adaptive = matches!(c.canny.thresholds, EdgeThresholds::Adaptive { .. });
            match (v.text(), adaptive) {
                (Some("adaptive"), false) => c.canny.thresholds = EdgeThresholds::ADAPTIVE,
                (Some("absolute"), true) => c.canny.thresholds = EdgeThresholds::PAPER,
                _ => {}
            }
        },
    },
    Knob {
        name: "canny_low",
        aliases: &[],
        value_name: "G",
        unit: "grey levels/px",
        doc: "Canny: absolute hysteresis low threshold (the high one, unless given, is then 10).",
        kind: NON_NEGATIVE,
        unset: Some("adaptive"),
        get: |c| absolute_field(c, false),
        set: |c, v| set_absolute_field(c, false, v),
    },
    Knob {
        name: "canny_high",
        aliases: &[],
        value_name: "G",
        unit: "grey levels/px",
        doc: "Canny: absolute hysteresis high threshold (the low one, unless given, is then 4).",
        kind: NON_NEGATIVE,
        unset: Some("adaptive"),
        get: |c| absolute_field(c, true),
        set: |c, v| set_absolute_field(c, true, v),
    },
    Knob {
        name: "canny_noise_multiple",
        aliases: &[],
        value_name: "K",
        unit: "",
        doc: "Canny, adaptive thresholds: high ≥ K × the image's gradient noise level \
              (pixel noise median |N∗I| / (6·0.6745), N Immerkær's 3×3 mask, × the \
              Gaussian+Sobel kernels' L2 norm).",
        kind: NON_NEGATIVE,
        unset: Some("none (absolute)"),
        get: |c| adaptive_field(c, 0),
        set: |c, v| set_adaptive_field(c, 0, v),
    },
    Knob {
        name: "canny_contrast_fraction",
        aliases: &[],
        value_name: "F",
        unit: "",
        doc: "Canny, adaptive thresholds: high ≥ F × the image's 99th percentile of |g|.",
        kind: FRACTION,
        unset: Some("none (absolute)"),
        get: |c| adaptive_field(c, 1),
        set: |c, v| set_adaptive_field(c, 1, v),
    },
    Knob {
        name: "canny_low_ratio",
        aliases: &[],
        value_name: "R",
        unit: "",
        doc: "Canny, adaptive thresholds: low = R × high.",
        kind: FRACTION,
        unset: Some("none (absolute)"),
        get: |c| adaptive_field(c, 2),
        set: |c, v| set_adaptive_field(c, 2, v),
    },
    Knob {
        name: "edge_radius",
        aliases: &[],
        value_name: "PX",
        unit: "px",
        doc: "A candidate needs a Canny edge pixel within this Chebyshev radius.",
        kind: RADIUS,
        unset: None,
        get: |c| KnobValue::Whole(c.edge_radius.into()),
        set: |c, v| c.edge_radius = whole_u32(v),
    },
    Knob {
        name: "angle_tolerance_degrees",
        aliases: &["angle-tolerance"],
        value_name: "DEG",
        unit: "degrees",
        doc: "Gradient-angle gating tolerance (paper §7 step 4).",
        kind: KnobKind::Number {
            min: 0.0,
            max: 90.0,
            min_closed: true,
            max_closed: false,
        },
        unset: None,
        get: |c| KnobValue::Number(c.angle_tolerance_degrees),
        set: |c, v| c.angle_tolerance_degrees = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "edge_gate",
        aliases: &[],
        value_name: "BOOL",
        unit: "",
        doc: "The edge gate: a candidate needs a Canny edge pixel within edge_radius \
              (paper §7 step 3).",
        kind: KnobKind::Bool,
        unset: None,
        get: |c| KnobValue::Bool(c.edge_gate),
        set: |c, v| c.edge_gate = matches!(v, KnobValue::Bool(true)),
    },
    Knob {
        name: "angle_gate",
        aliases: &[],
        value_name: "BOOL",
        unit: "",
        doc: "The angle gate with angle_tolerance_degrees (paper §7 step 4).",
        kind: KnobKind::Bool,
        unset: None,
        get: |c| KnobValue::Bool(c.angle_gate),
        set: |c, v| c.angle_gate = matches!(v, KnobValue::Bool(true)),
    },
    Knob {
        name: "evidence_weight",
        aliases: &[],
        value_name: "W",
        unit: "",
        doc: "Rank by S = C^(1−W)·√λ₂^W, λ₂ the structure tensor's smaller eigenvalue \
              (0: the cornerness C alone).",
        kind: FRACTION,
        unset: None,
        get: |c| KnobValue::Number(c.evidence_weight),
        set: |c, v| c.evidence_weight = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "evidence_sigma",
        aliases: &[],
        value_name: "SIGMA",
        unit: "px",
        doc: "The structure tensor's Gaussian window σ (with evidence_weight > 0).",
        kind: KnobKind::Number {
            min: 0.0,
            max: MAX_SIGMA,
            min_closed: false,
            max_closed: true,
        },
        unset: None,
        get: |c| KnobValue::Number(c.evidence_sigma),
        set: |c, v| c.evidence_sigma = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "evidence_noise_multiple",
        aliases: &[],
        value_name: "K",
        unit: "",
        doc: "With evidence_weight > 0, candidates need √λ₂ ≥ K × the image's gradient \
              noise level (as for canny_noise_multiple).",
        kind: NON_NEGATIVE,
        unset: None,
        get: |c| KnobValue::Number(c.evidence_noise_multiple),
        set: |c, v| c.evidence_noise_multiple = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "evidence_min_ratio",
        aliases: &[],
        value_name: "R",
        unit: "",
        doc: "With evidence_weight > 0, candidates need √(λ₂/λ₁) ≥ R: both of the \
              structure tensor's directions (0 on a straight edge, 1 at a right angle).",
        kind: FRACTION,
        unset: None,
        get: |c| KnobValue::Number(c.evidence_min_ratio),
        set: |c, v| c.evidence_min_ratio = v.number().unwrap_or(f64::NAN),
    },
    Knob {
        name: "nms_radius",
        aliases: &[],
        value_name: "PX",
        unit: "px",
        doc: "Non-maximum suppression radius among survivors, a disc, and the list's spacing \
              after refinement unless min_distance is set (0: none).",
        kind: RADIUS,
        unset: None,
        get: |c| KnobValue::Whole(c.nms_radius.into()),
        set: |c, v| c.nms_radius = whole_u32(v),
    },
    Knob {
        name: "min_distance",
        aliases: &[],
        value_name: "PX",
        unit: "px",
        doc: "The list's spacing after refinement: a corner within this distance of a \
              stronger corner still listed is dropped (OpenCV's minDistance). Unset: \
              nms_radius.",
        kind: NON_NEGATIVE,
        unset: Some("auto"),
        get: |c| c.min_distance.map_or(KnobValue::Unset, KnobValue::Number),
        set: |c, v| c.min_distance = v.is_set().then(|| v.number().unwrap_or(f64::NAN)),
    },
    Knob {
        name: "border_margin",
        aliases: &[],
        value_name: "PX",
        unit: "px",
        doc: "Drop corners closer than this to the image border.",
        kind: KnobKind::Whole {
            min: 0,
            max: 1 << 20,
        },
        unset: None,
        get: |c| KnobValue::Whole(c.border_margin.into()),
        set: |c, v| c.border_margin = whole_u32(v),
    },
    Knob {
        name: "refine_radius",
        aliases: &[],
        value_name: "PX",
        unit: "px",
        doc: "Sub-pixel refinement: the window's radius, the pixels within radius + ½ (the \
              opening angle reads the square of this radius; 0: whole-pixel maxima).",
        kind: RADIUS,
        unset: None,
        get: |c| KnobValue::Whole(c.refine_radius.into()),
        set: |c, v| c.refine_radius = whole_u32(v),
    },
    Knob {
        name: "cell_size",
        aliases: &[],
        value_name: "PX",
        unit: "px",
        doc: "Spread: a grid of cells this many pixels a side, each keeping at most \
              max_per_cell corners, strongest first.",
        kind: KnobKind::Whole {
            min: 1,
            max: 1 << 20,
        },
        unset: Some("none"),
        get: |c| {
            c.cell_size
                .map_or(KnobValue::Unset, |s| KnobValue::Whole(s.into()))
        },
        set: |c, v| c.cell_size = v.is_set().then(|| whole_u32(v)),
    },
    Knob {
        name: "max_per_cell",
        aliases: &[],
        value_name: "K",
        unit: "corners",
        doc: "Spread: at most K corners per grid cell (with cell_size).",
        kind: KnobKind::Whole {
            min: 1,
            max: u32::MAX as u64,
        },
        unset: None,
        get: |c| KnobValue::Whole(c.max_per_cell.into()),
        set: |c, v| c.max_per_cell = whole_u32(v),
    },
    Knob {
        name: "max_corners",
        aliases: &[],
        value_name: "N",
        unit: "corners",
        doc: "Keep at most N corners per image, strongest first: the N strongest of \
              those that pass every test, where the image holds N (see threshold_relative).",
        kind: KnobKind::Whole {
            min: 1,
            max: usize::MAX as u64,
        },
        unset: Some("all"),
        get: |c| {
            c.max_corners
                .map_or(KnobValue::Unset, |n| KnobValue::Whole(n as u64))
        },
        set: |c, v| {
            c.max_corners = v
                .is_set()
                .then(|| usize::try_from(whole(v)).unwrap_or(usize::MAX))
        },
    },
    Knob {
        name: "tile_size",
        aliases: &[],
        value_name: "PX",
        unit: "px",
        doc: "GPU only: process the image in tiles of this many pixels a side (same result \
              as in one piece); auto tiles only images too large for the adapter.",
        kind: KnobKind::Whole {
            min: 16,
            max: 1 << 15,
        },
        unset: Some("auto"),
        get: |c| {
            c.tile_size
                .map_or(KnobValue::Unset, |s| KnobValue::Whole(s.into()))
        },
        set: |c, v| c.tile_size = v.is_set().then(|| whole_u32(v)),
    },
];

/// Keys the JSON `"parameters"` of one image's output carries beside the
/// knobs: what the image ran with, reported, and skipped when read back.
pub const REPORTED: &[&str] = &["canny_thresholds_used"];

/// The knob called `name`, or spelled so as a flag or one of its aliases
/// (with dashes or underscores).
pub fn find(name: &str) -> Option<&'static Knob> {
    let flag = name.replace('_', "-");
    KNOBS
        .iter()
        .find(|k| k.flag() == flag || k.aliases.contains(&flag.as_str()))
}

fn config_error(field: &str, reason: impl Into<String>) -> Error {
    Error::Config {
        field: field.to_string(),
        reason: reason.into(),
    }
}

impl KnobValue {
    fn number(&self) -> Option<f64> {
        match *self {
            KnobValue::Number(v) => Some(v),
            KnobValue::Whole(n) => Some(n as f64),
            _ => None,
        }
    }

    fn text(&self) -> Option<&str> {
        match self {
            KnobValue::Text(s) => Some(s),
            _ => None,
        }
    }

    fn is_set(&self) -> bool {
        *self != KnobValue::Unset
    }
}

impl fmt::Display for KnobValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KnobValue::Unset => f.write_str("none"),
            KnobValue::Bool(b) => write!(f, "{b}"),
            KnobValue::Whole(n) => write!(f, "{n}"),
            KnobValue::Number(v) => write!(f, "{v}"),
            KnobValue::Text(s) => f.write_str(s),
        }
    }
}

impl fmt::Display for KnobKind {
    /// The valid range, as `--help` and the errors write it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            KnobKind::Whole { min, max } if max >= u32::MAX as u64 => {
                write!(f, "a whole number ≥ {min}")
            }
            KnobKind::Whole { min, max } => write!(f, "a whole number in {min}..={max}"),
            KnobKind::Number {
                min,
                max,
                min_closed,
                max_closed,
            } => match (min.is_finite(), max.is_finite()) {
                (false, false) => f.write_str("a finite number"),
                (true, false) => write!(f, "a number {} {min}", if min_closed { "≥" } else { ">" }),
                _ => write!(
                    f,
                    "a number in {}{min}, {max}{}",
                    if min_closed { "[" } else { "(" },
                    if max_closed { "]" } else { ")" }
                ),
            },
            KnobKind::Bool => f.write_str("true or false"),
            KnobKind::Choice(words) => write!(f, "one of {}", words.join(", ")),
        }
    }
}

impl Knob {
    /// The CLI flag, without its dashes: the name with `-` for `_`.
    pub fn flag(&self) -> String {
        self.name.replace('_', "-")
    }

    /// This knob's value in `config`.
    pub fn get(&self, config: &DetectorConfig) -> KnobValue {
        (self.get)(config)
    }

    /// This knob's value in `config` as `--help` writes it (`all`, `auto`
    /// and the like for an unset one).
    pub fn show(&self, config: &DetectorConfig) -> String {
        match self.get(config) {
            KnobValue::Unset => self.unset.unwrap_or("none").to_string(),
            v => v.to_string(),
        }
    }

    /// Whether `text` unsets this knob: its own word for that, or `none`.
    pub fn is_unset_word(&self, text: &str) -> bool {
        self.unset.is_some_and(|u| text == u || text == "none")
    }

    /// Reads a value written as text (a CLI flag, `--set NAME=VALUE`).
    pub fn parse(&self, text: &str) -> Result<KnobValue, Error> {
        let text = text.trim();
        if self.is_unset_word(text) {
            return Ok(KnobValue::Unset);
        }
        let bad = || config_error(self.name, format!("must be {}, got `{text}`", self.kind));
        let value = match self.kind {
            KnobKind::Whole { .. } => KnobValue::Whole(text.parse().map_err(|_| bad())?),
            KnobKind::Number { .. } => KnobValue::Number(text.parse().map_err(|_| bad())?),
            KnobKind::Bool => KnobValue::Bool(text.parse().map_err(|_| bad())?),
            KnobKind::Choice(_) => KnobValue::Text(text.to_string()),
        };
        self.check(&value)?;
        Ok(value)
    }

    /// Whether `value` is of this knob's kind and in its range.
    pub fn check(&self, value: &KnobValue) -> Result<(), Error> {
        let bad =
            |got: String| config_error(self.name, format!("must be {}, got {got}", self.kind));
        match (self.kind, value) {
            (_, KnobValue::Unset) if self.unset.is_some() => Ok(()),
            (KnobKind::Whole { min, max }, KnobValue::Whole(n)) => {
                if (min..=max).contains(n) {
                    Ok(())
                } else {
                    Err(bad(n.to_string()))
                }
            }
            (
                KnobKind::Number {
                    min,
                    max,
                    min_closed,
                    max_closed,
                },
                KnobValue::Number(_) | KnobValue::Whole(_),
            ) => {
                let v = value.number().unwrap_or(f64::NAN);
                let above = if min_closed { v >= min } else { v > min };
                let below = if max_closed { v <= max } else { v < max };
                if v.is_finite() && above && below {
                    Ok(())
                } else {
                    Err(bad(v.to_string()))
                }
            }
            (KnobKind::Bool, KnobValue::Bool(_)) => Ok(()),
            (KnobKind::Choice(words), KnobValue::Text(s)) if words.contains(&s.as_str()) => Ok(()),
            (_, KnobValue::Unset) => Err(bad("none".into())),
            (_, KnobValue::Text(s)) => Err(bad(format!("{s:?}"))),
            (_, KnobValue::Number(v)) => Err(bad(format!("{v:?}"))),
            (_, v) => Err(bad(v.to_string())),
        }
    }
}

/// The knobs of the thresholds' adaptive rule, and those of absolute ones.
const ADAPTIVE_KNOBS: [&str; 3] = [
    "canny_noise_multiple",
    "canny_contrast_fraction",
    "canny_low_ratio",
];
const ABSOLUTE_KNOBS: [&str; 2] = ["canny_low", "canny_high"];

/// One [`DetectorConfig::apply`] asks for one rule of the thresholds, or
/// leaves it: the error names a knob that asked for the other.
fn check_one_rule(given: &BTreeMap<&'static str, KnobValue>) -> Result<(), Error> {
    let mut adaptive = Vec::new();
    let mut absolute = Vec::new();
    for (&name, value) in given {
        let side = match (name, value) {
            ("canny_thresholds", KnobValue::Text(rule)) if rule == "adaptive" => &mut adaptive,
            ("canny_thresholds", _) => &mut absolute,
            (n, KnobValue::Unset) if ABSOLUTE_KNOBS.contains(&n) => &mut adaptive,
            (n, _) if ABSOLUTE_KNOBS.contains(&n) => &mut absolute,
            (n, KnobValue::Unset) if ADAPTIVE_KNOBS.contains(&n) => &mut absolute,
            (n, _) if ADAPTIVE_KNOBS.contains(&n) => &mut adaptive,
            _ => continue,
        };
        side.push(name);
    }
    if adaptive.is_empty() || absolute.is_empty() {
        return Ok(());
    }
    // Blame a knob rather than the rule's own name where one was given.
    let not_rule =
        |names: &[&'static str]| names.iter().copied().find(|n| *n != "canny_thresholds");
    let (blamed, other, rule) = match (not_rule(&adaptive), not_rule(&absolute)) {
        (Some(a), _) => (a, absolute[0], "adaptive"),
        (None, Some(b)) => (b, adaptive[0], "absolute"),
        (None, None) => (adaptive[0], absolute[0], "adaptive"),
    };
    Err(config_error(
        blamed,
        format!("asks for {rule} thresholds, and {other} for the other rule"),
    ))
}

impl DetectorConfig {
    /// Sets knobs by name (as [`KNOBS`] names them), then validates the
    /// whole configuration. The knobs are applied in the table's order,
    /// whatever order they come in; an error names the knob and leaves
    /// the configuration as it was.
    ///
    /// The thresholds' rule is asked for by `canny_thresholds`, by a
    /// number for a knob of one rule, or by unsetting a knob of the other
    /// (so an adaptive configuration's JSON, with `canny_low: null`, reads
    /// back adaptive); one call cannot ask for both rules.
    pub fn apply<'a>(
        &mut self,
        settings: impl IntoIterator<Item = (&'a str, KnobValue)>,
    ) -> Result<(), Error> {
        let mut given: BTreeMap<&'static str, KnobValue> = BTreeMap::new();
        for (name, value) in settings {
            let knob = KNOBS.iter().find(|k| k.name == name).ok_or_else(|| {
                let names: Vec<&str> = KNOBS.iter().map(|k| k.name).collect();
                config_error(
                    name,
                    format!("no such knob; the knobs are: {}", names.join(", ")),
                )
            })?;
            knob.check(&value)?;
            given.insert(knob.name, value);
        }
        check_one_rule(&given)?;
        let mut next = *self;
        for knob in KNOBS {
            if let Some(value) = given.get(knob.name) {
                (knob.set)(&mut next, value);
            }
        }
        // A clash of the two thresholds is blamed on the one given.
        next.validate().map_err(|e| match e {
            Error::Config { field, reason }
                if field == "canny_low"
                    && !given.contains_key("canny_low")
                    && given.contains_key("canny_high") =>
            {
                config_error(
                    "canny_high",
                    format!(
                        "{reason} (canny_low, not given, is {})",
                        match next.canny.thresholds {
                            EdgeThresholds::Absolute { low, .. } => low,
                            _ => f64::NAN,
                        }
                    ),
                )
            }
            e => e,
        })?;
        *self = next;
        Ok(())
    }

    /// Sets one knob from text, as tools that take `NAME=VALUE` do
    /// (`name` as [`find`] takes it), then validates.
    pub fn set_knob(&mut self, name: &str, text: &str) -> Result<(), Error> {
        let knob = find(name).ok_or_else(|| {
            let names: Vec<&str> = KNOBS.iter().map(|k| k.name).collect();
            config_error(
                name,
                format!("no such knob; the knobs are: {}", names.join(", ")),
            )
        })?;
        self.apply([(knob.name, knob.parse(text)?)])
    }

    /// Checks every knob against its range, then what ties knobs together,
    /// naming the knob at fault.
    pub fn validate(&self) -> Result<(), Error> {
        for knob in KNOBS {
            knob.check(&knob.get(self))?;
        }
        if let EdgeThresholds::Absolute { low, high } = self.canny.thresholds {
            if low > high {
                return Err(config_error(
                    "canny_low",
                    format!("canny_low {low} must be ≤ canny_high {high}"),
                ));
            }
        }
        Ok(())
    }
}

/// A configuration's JSON form: one key per knob, in the table's order.
impl Serialize for DetectorConfig {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(KNOBS.len()))?;
        for knob in KNOBS {
            map.serialize_entry(knob.name, &knob.get(self))?;
        }
        map.end()
    }
}

/// Reads the JSON form: knobs missing from it keep their defaults.
impl<'de> Deserialize<'de> for DetectorConfig {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let json = serde_json::Value::deserialize(deserializer)?;
        let mut config = DetectorConfig::default();
        config.apply_json(&json).map_err(serde::de::Error::custom)?;
        Ok(config)
    }
}

impl DetectorConfig {
    /// Sets the knobs of a JSON object keyed by knob name, as
    /// [`apply`](Self::apply) does (an output's `"parameters"` reads back:
    /// its [`REPORTED`] keys are skipped).
    pub fn apply_json(&mut self, json: &serde_json::Value) -> Result<(), Error> {
        let object = json.as_object().ok_or_else(|| {
            config_error("configuration", "must be a JSON object keyed by knob name")
        })?;
        let mut settings = Vec::new();
        for (name, value) in object {
            if REPORTED.contains(&name.as_str()) {
                continue;
            }
            let value = KnobValue::deserialize(value).map_err(|_| match find(name) {
                Some(knob) => config_error(name, format!("must be {}, got {value}", knob.kind)),
                None => config_error(
                    name,
                    format!("no such knob, and {value} is no knob's value"),
                ),
            })?;
            settings.push((name.as_str(), value));
        }
        self.apply(settings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_round_trips_through_json() {
        for config in [DetectorConfig::default(), DetectorConfig::paper()] {
            let json = serde_json::to_string(&config).unwrap();
            let back: DetectorConfig = serde_json::from_str(&json).unwrap();
            assert_eq!(back, config, "{json}");
        }
    }

    /// The top-level field names in a `{:?}` of a struct.
    fn debug_field_names(debug: &str) -> Vec<String> {
        let inner = &debug[debug.find('{').unwrap() + 1..debug.rfind('}').unwrap()];
        let (mut depth, mut names, mut current) = (0i32, Vec::new(), String::new());
        let mut in_name = true;
        for ch in inner.chars() {
            match ch {
                '{' | '(' | '[' => depth += 1,
                '}' | ')' | ']' => depth -= 1,
                ':' if depth == 0 && in_name => {
                    names.push(current.trim().to_string());
                    current.clear();
                    in_name = false;
                }
                ',' if depth == 0 => in_name = true,
                c if depth == 0 && in_name => current.push(c),
                _ => {}
            }
        }
        names
    }

    #[test]
    fn every_config_field_has_a_knob() {
        let config = DetectorConfig::default();
        let canny = debug_field_names(&format!("{:?}", config.canny));
        assert_eq!(canny, ["sigma", "thresholds"]);
        for field in debug_field_names(&format!("{config:?}")) {
            let names: Vec<String> = if field == "canny" {
                canny.iter().map(|f| format!("canny_{f}")).collect()
            } else {
                vec![field]
            };
            for name in names {
                assert!(KNOBS.iter().any(|k| k.name == name), "no knob for {name}");
            }
        }
    }

    /// Values of `knob` other than its value in `config`, in its range.
    fn other_values(knob: &Knob, config: &DetectorConfig) -> Vec<KnobValue> {
        let now = knob.get(config);
        let candidates = match knob.kind {
            KnobKind::Whole { min, .. } => {
                let n = match now {
                    KnobValue::Whole(n) => n,
                    _ => min,
                };
                vec![n + 1, n.saturating_sub(1), min + 40, min]
                    .into_iter()
                    .map(KnobValue::Whole)
                    .collect()
            }
            KnobKind::Number { .. } => {
                let v = now.number().unwrap_or(0.5);
                [v * 0.5, v + 0.25, 0.3, 1.5, v + 20.0]
                    .into_iter()
                    .map(KnobValue::Number)
                    .collect()
            }
            KnobKind::Bool => vec![KnobValue::Bool(now != KnobValue::Bool(true))],
            KnobKind::Choice(words) => words
                .iter()
                .map(|w| KnobValue::Text(w.to_string()))
                .collect(),
        };
        candidates
            .into_iter()
            .filter(|v| *v != now && knob.check(v).is_ok())
            .collect()
    }

    #[test]
    fn every_knob_sets_what_it_reads_and_survives_json() {
        for base in [DetectorConfig::default(), DetectorConfig::paper()] {
            for knob in KNOBS {
                // The first that the other knobs allow (canny_high ≥ canny_low).
                let (value, config) = other_values(knob, &base)
                    .into_iter()
                    .find_map(|value| {
                        let mut config = base;
                        config.apply([(knob.name, value.clone())]).ok()?;
                        Some((value, config))
                    })
                    .unwrap_or_else(|| panic!("no other value for {}", knob.name));
                assert_eq!(knob.get(&config), value, "{}", knob.name);
                assert_ne!(config, base, "{} changed nothing", knob.name);
                // Only the thresholds' knobs move together.
                let family = |name: &str| name.starts_with("canny_") && name != "canny_sigma";
                for other in KNOBS.iter().filter(|o| o.name != knob.name) {
                    if !(family(knob.name) && family(other.name)) {
                        assert_eq!(
                            other.get(&config),
                            other.get(&base),
                            "{} moved {}",
                            knob.name,
                            other.name
                        );
                    }
                }
                let json = serde_json::to_string(&config).unwrap();
                let back: DetectorConfig = serde_json::from_str(&json).unwrap();
                assert_eq!(back, config, "{json}");
                assert_eq!(knob.parse(&value.to_string()).unwrap(), value);
            }
        }
    }

    #[test]
    fn errors_name_the_knob() {
        let cases: &[(&[(&str, KnobValue)], &str)] = &[
            (&[("half_size", KnobValue::Whole(0))], "half_size"),
            (&[("half_size", KnobValue::Number(2.5))], "half_size"),
            (&[("z", KnobValue::Number(f64::NAN))], "z"),
            (&[("zero_mean", KnobValue::Whole(1))], "zero_mean"),
            (
                &[("cone_reference", KnobValue::Text("round".into()))],
                "cone_reference",
            ),
            (&[("max_corners", KnobValue::Whole(0))], "max_corners"),
            (&[("half_size", KnobValue::Unset)], "half_size"),
            (&[("canny_high", KnobValue::Number(1.0))], "canny_high"),
            (
                &[
                    ("canny_low", KnobValue::Number(20.0)),
                    ("canny_high", KnobValue::Number(10.0)),
                ],
                "canny_low",
            ),
            (
                &[
                    ("canny_low", KnobValue::Number(2.0)),
                    ("canny_low_ratio", KnobValue::Number(0.5)),
                ],
                "canny_low_ratio",
            ),
            (
                &[
                    ("canny_thresholds", KnobValue::Text("adaptive".into())),
                    ("canny_high", KnobValue::Number(9.0)),
                ],
                "canny_high",
            ),
            (
                &[
                    ("canny_low", KnobValue::Unset),
                    ("canny_high", KnobValue::Number(9.0)),
                ],
                "canny_low",
            ),
            (&[("nonsense", KnobValue::Whole(1))], "nonsense"),
        ];
        for (settings, field) in cases {
            let mut config = DetectorConfig::paper();
            let error = config.apply(settings.iter().cloned()).unwrap_err();
            match error {
                Error::Config { field: f, .. } => assert_eq!(f, *field, "{settings:?}"),
                e => panic!("{e}"),
            }
            assert_eq!(config, DetectorConfig::paper(), "a failed apply changed it");
        }
    }

    #[test]
    fn unsetting_one_rules_knob_picks_the_other_rule() {
        let mut config = DetectorConfig::paper();
        config.apply([("canny_low", KnobValue::Unset)]).unwrap();
        assert_eq!(config.canny.thresholds, EdgeThresholds::ADAPTIVE);
        config
            .apply([("canny_noise_multiple", KnobValue::Unset)])
            .unwrap();
        assert_eq!(config.canny.thresholds, EdgeThresholds::PAPER);
    }

    #[test]
    fn names_are_unique_as_names_flags_and_aliases() {
        let mut seen = std::collections::HashSet::new();
        for k in KNOBS {
            let mut spellings: Vec<String> = vec![k.name.to_string(), k.flag()];
            spellings.extend(k.aliases.iter().map(|a| a.to_string()));
            spellings.sort();
            spellings.dedup();
            for spelling in spellings {
                assert!(seen.insert(spelling.clone()), "{spelling} is two knobs'");
            }
        }
    }
}
