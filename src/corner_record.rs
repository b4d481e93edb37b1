//! A corner, a list's counts and an image's record as every output writes
//! them: the CLI's JSON, JSON lines and CSV, the Python package's records
//! (and the Dask example's rows), and the browser package's objects. One
//! list of fields, so they all carry the same ones by the same names.

use serde::Serialize;

use crate::config::{DetectorConfig, EdgeThresholdsUsed};
use crate::corner::{Corner, ListCounts};

/// One image's result: the CLI's JSON object and JSON-lines line.
#[derive(Serialize)]
pub struct ImageOut<'a> {
    pub image: &'a str,
    /// Displayed size: after the EXIF orientation.
    pub width: u32,
    pub height: u32,
    /// The EXIF orientation applied before detection (1: none; 6: the
    /// stored pixels were turned 90° clockwise, …). Corners are in the
    /// displayed orientation.
    pub orientation: u8,
    pub corners: Vec<CornerOut>,
    /// How many corners passed and what ended the list.
    pub counts: CountsOut,
    pub parameters: Parameters,
}

impl<'a> ImageOut<'a> {
    /// The record of one image's corners, `image` as the output names it:
    /// its displayed `(width, height)`, the EXIF orientation applied, the
    /// list's counts, and `parameters` (a run's) with the edge thresholds
    /// this image ran with.
    pub fn new(
        image: &'a str,
        (width, height): (u32, u32),
        orientation: u8,
        corners: &[Corner],
        counts: &ListCounts,
        thresholds: &EdgeThresholdsUsed,
        parameters: &Parameters,
    ) -> ImageOut<'a> {
        ImageOut {
            image,
            width,
            height,
            orientation,
            corners: corners.iter().map(CornerOut::from).collect(),
            counts: CountsOut::new(counts, &parameters.config),
            parameters: parameters.with_thresholds(thresholds),
        }
    }
}

/// Each output's `"parameters"`: the configuration's JSON form (the knob
/// table's names; the CLI's `--config` reads it back), and for one image's
/// output the Canny thresholds it ran with, so that `--canny-low L
/// --canny-high H` repeats that run.
#[derive(Serialize, Debug, Clone)]
pub struct Parameters {
    #[serde(flatten)]
    pub config: DetectorConfig,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canny_thresholds_used: Option<EdgeThresholdsUsed>,
}

impl Parameters {
    /// These parameters with the thresholds one image ran with.
    pub fn with_thresholds(&self, used: &EdgeThresholdsUsed) -> Parameters {
        Parameters {
            config: self.config,
            canny_thresholds_used: Some(*used),
        }
    }
}

impl From<&DetectorConfig> for Parameters {
    fn from(config: &DetectorConfig) -> Self {
        Parameters {
            config: *config,
            canny_thresholds_used: None,
        }
    }
}

/// An image's `"counts"`: how long the list was before each of its last
/// cuts (see [`ListCounts`]), the relative threshold the run used (which
/// `threshold_relative`'s "auto" resolves to) and `max_corners`.
#[derive(Serialize)]
pub struct CountsOut {
    pub passed: usize,
    pub spaced: usize,
    pub spread: usize,
    pub listed: usize,
    pub max_corners: Option<usize>,
    pub threshold_relative: f64,
    pub limit: &'static str,
}

impl CountsOut {
    pub fn new(counts: &ListCounts, config: &DetectorConfig) -> CountsOut {
        CountsOut {
            passed: counts.passed,
            spaced: counts.spaced,
            spread: counts.spread,
            listed: counts.listed,
            max_corners: config.max_corners,
            threshold_relative: config.relative_threshold(),
            limit: counts.limit,
        }
    }
}

/// One value of a corner's field, as every format writes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FieldValue {
    Number(f32),
    Integer(u32),
    Text(&'static str),
    /// Not known for this corner: `null` in JSON, an empty CSV cell.
    Absent,
}

/// A corner's field: its name (JSON key, CSV column) and how to read it.
pub struct CornerField {
    pub name: &'static str,
    pub value: fn(&Corner) -> FieldValue,
}

/// A measured value, or [`FieldValue::Absent`] where there is none (or it
/// is not finite, which JSON cannot hold).
fn measured(v: Option<f32>) -> FieldValue {
    match v {
        Some(v) if v.is_finite() => FieldValue::Number(v),
        _ => FieldValue::Absent,
    }
}

/// The one description of a corner's fields, in output order. JSON, JSON
/// lines and CSV are all written from it, so they carry the same fields.
pub const CORNER_FIELDS: [CornerField; 7] = [
    CornerField {
        name: "x",
        value: |c| FieldValue::Number(c.x),
    },
    CornerField {
        name: "y",
        value: |c| FieldValue::Number(c.y),
    },
    CornerField {
        name: "response",
        value: |c| FieldValue::Number(c.response),
    },
    CornerField {
        name: "type",
        value: |c| FieldValue::Integer(c.corner_type.number()),
    },
    CornerField {
        name: "type_name",
        value: |c| FieldValue::Text(c.corner_type.name()),
    },
    // Degrees between the two edges, through the bright side.
    CornerField {
        name: "opening_angle",
        value: |c| measured(c.angle.map(|a| a.opening_degrees)),
    },
    // Degrees, counter-clockwise from +x with y up, into the bright side.
    CornerField {
        name: "bisector",
        value: |c| measured(c.angle.map(|a| a.bisector_degrees)),
    },
];

/// A corner as JSON: an object with [`CORNER_FIELDS`] in order.
pub struct CornerOut(pub Corner);

impl From<&Corner> for CornerOut {
    fn from(c: &Corner) -> Self {
        CornerOut(*c)
    }
}

impl Serialize for CornerOut {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(CORNER_FIELDS.len()))?;
        for field in &CORNER_FIELDS {
            match (field.value)(&self.0) {
                FieldValue::Number(v) => map.serialize_entry(field.name, &v)?,
                FieldValue::Integer(v) => map.serialize_entry(field.name, &v)?,
                FieldValue::Text(v) => map.serialize_entry(field.name, v)?,
                FieldValue::Absent => map.serialize_entry(field.name, &None::<f32>)?,
            }
        }
        map.end()
    }
}
