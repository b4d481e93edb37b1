//! `optcorner._optcorner`: the Rust half of the Python package.
//!
//! The Python half (`python/optcorner/__init__.py`) checks and normalises
//! the arguments (dtype, shape) and builds the structured arrays; this half
//! turns keyword knobs into a [`DetectorConfig`] with the CLI's semantics,
//! copies the pixels (any strides) into an owned grey image, converts colour
//! with the CLI's own conversion, and runs the detector with the GIL
//! released; and reads image files with the CLI's own reader
//! (`optcorner::image_file`, for `optcorner.imread`). Panics are caught
//! here, so none reaches Python.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use image::{DynamicImage, ImageBuffer};
use numpy::ndarray::ArrayViewD;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

use optcorner::folder::{Entry, FolderWalk};
use optcorner::image_file::{DecodeError, DecodeErrorKind};
use optcorner::knobs::{KnobKind, KNOBS};
use optcorner::{
    AsGrayInput, Backend, Corner, CornerType, Detection, Detector, DetectorConfig,
    EdgeThresholdsUsed, Gray, Knob, KnobValue, ListCounts, Request, Roi,
};

pyo3::create_exception!(
    optcorner,
    NoAdapterError,
    PyRuntimeError,
    "No GPU adapter (hardware or software Vulkan) was found. On Debian/Ubuntu \
     `apt-get install mesa-vulkan-drivers` gives a software one (lavapipe); \
     backend=\"reference\" needs none."
);

/// Bytes per corner record: x, y, response (f32), type (i32), opening
/// angle, bisector (f32, NaN where absent), native byte order.
const RECORD_BYTES: usize = 24;

fn value_error(message: String) -> PyErr {
    PyValueError::new_err(message)
}

fn type_error(message: String) -> PyErr {
    PyTypeError::new_err(message)
}

fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// A Python value as `knob` takes it: `TypeError` for the wrong type (a
/// `bool` is not a number, a `float` not a whole number); the library
/// checks the range. `None`, or the word for it, unsets a knob that can be.
fn knob_value(knob: &Knob, value: &Bound<'_, PyAny>) -> PyResult<KnobValue> {
    let name = knob.name;
    if value.is_none()
        || value
            .extract::<String>()
            .is_ok_and(|s| knob.is_unset_word(&s))
    {
        return Ok(KnobValue::Unset);
    }
    // `bool` and `numpy.bool_` are truth values, not numbers.
    let is_bool = value.extract::<bool>().is_ok();
    let wrong_type =
        |what: &str| type_error(format!("{name} must be {what}, got {}", type_name(value)));
    let out_of_range = |shown: String| {
        value_error(format!(
            "invalid {name}: must be {}, got {shown}",
            knob.kind
        ))
    };
    match knob.kind {
        KnobKind::Whole { .. } => {
            let index = (!is_bool)
                .then(|| value.call_method0("__index__").ok())
                .flatten()
                .ok_or_else(|| wrong_type("an int"))?;
            index
                .extract::<u64>()
                .map(KnobValue::Whole)
                .map_err(|_| out_of_range(index.to_string()))
        }
        KnobKind::Number { .. } => {
            if is_bool || value.is_instance_of::<PyString>() {
                return Err(wrong_type("a number"));
            }
            match value.extract::<f64>() {
                Ok(number) => Ok(KnobValue::Number(number)),
                // An int too large for a float.
                Err(_) if value.call_method0("__index__").is_ok() => {
                    Err(out_of_range(value.to_string()))
                }
                Err(_) => Err(wrong_type("a number")),
            }
        }
        KnobKind::Bool if is_bool => Ok(KnobValue::Bool(value.extract()?)),
        KnobKind::Bool => Err(wrong_type("a bool")),
        KnobKind::Choice(_) => value
            .extract::<String>()
            .map(KnobValue::Text)
            .map_err(|_| wrong_type(&knob.kind.to_string())),
    }
}

/// `name` as Python's `repr` writes a string (single quotes).
fn py_repr(name: &str) -> String {
    if name.contains('\'') && !name.contains('"') {
        format!("{name:?}")
    } else {
        format!("'{}'", name.replace('\\', "\\\\").replace('\'', "\\'"))
    }
}

/// The message for a knob name that is none: the names there are.
fn unknown_knob(name: &str) -> String {
    let names: Vec<&str> = KNOBS.iter().map(|k| k.name).collect();
    format!(
        "unknown knob {}; the knobs are {} (see help(optcorner) or optcorner.KNOBS)",
        py_repr(name),
        names.join(", ")
    )
}

/// `None`, and what unsetting `knob` means where it says (`None
/// (adaptive)`, from the table's `adaptive` or `none (adaptive)`).
fn py_none(knob: &Knob) -> String {
    match knob
        .unset
        .map(|u| u.strip_prefix("none").unwrap_or(u).trim())
    {
        None | Some("") => "None".into(),
        Some(meaning) if meaning.starts_with('(') => format!("None {meaning}"),
        Some(meaning) => format!("None ({meaning})"),
    }
}

/// A knob's range in Python's words: `True or False` for a bool, words as
/// strings (`"auto"`), and `None` for the value that unsets a knob, with
/// what unsetting means.
fn py_range(knob: &Knob) -> String {
    let kind = match knob.kind {
        KnobKind::Bool => "True or False".to_string(),
        KnobKind::Choice(words) => {
            let words: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
            format!("one of {}", words.join(", "))
        }
        kind => kind.to_string(),
    };
    match knob.unset {
        Some(_) => format!("{kind}, or {}", py_none(knob)),
        None => kind,
    }
}

/// A knob's value in `config` as its keyword takes it, written as Python
/// writes it (`True`, `"symmetric"`, `None (all)`).
fn py_value(knob: &Knob, config: &DetectorConfig) -> String {
    match knob.get(config) {
        KnobValue::Unset => py_none(knob),
        KnobValue::Bool(b) => if b { "True" } else { "False" }.into(),
        KnobValue::Text(t) => format!("\"{t}\""),
        v => v.to_string(),
    }
}

/// The preset with every given knob applied, as `optcorner detect
/// --preset P --flag value ...` builds it, validated.
fn build_config(preset: &str, knobs: Option<&Bound<'_, PyDict>>) -> PyResult<DetectorConfig> {
    let mut config = match preset {
        "default" => DetectorConfig::default(),
        "paper" => DetectorConfig::paper(),
        other => {
            return Err(value_error(format!(
                "preset must be \"default\" or \"paper\", got {other:?}"
            )))
        }
    };
    let mut settings = Vec::new();
    for (key, value) in knobs.iter().flat_map(|d| d.iter()) {
        let name: String = key
            .extract()
            .map_err(|_| type_error("knob names must be strings".into()))?;
        let Some(knob) = KNOBS.iter().find(|k| k.name == name) else {
            return Err(type_error(unknown_knob(&name)));
        };
        settings.push((knob.name, knob_value(knob, &value)?));
    }
    config
        .apply(settings)
        .map_err(|e| value_error(e.to_string()))?;
    Ok(config)
}

/// A knob's value written as text, as the CLI's flag takes it (`"3"`,
/// `"auto"`, `"false"`), in the Python type its keyword takes.
#[pyfunction]
fn parse_knob<'py>(py: Python<'py>, name: &str, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let knob = optcorner::knobs::find(name).ok_or_else(|| value_error(unknown_knob(name)))?;
    let value = knob.parse(text).map_err(|e| value_error(e.to_string()))?;
    Ok(match value {
        KnobValue::Unset => py.None().into_bound(py),
        KnobValue::Bool(b) => PyBool::new(py, b).to_owned().into_any(),
        KnobValue::Whole(n) => n.into_pyobject(py)?.into_any(),
        KnobValue::Number(v) => v.into_pyobject(py)?.into_any(),
        KnobValue::Text(s) => PyString::new(py, &s).into_any(),
    })
}

/// A knob's row of the library's table in the CLI's words, for the Dask
/// example's flags: (name, doc, range, unit, default, paper preset's
/// value, older flag spellings).
type KnobRow = (
    &'static str,
    &'static str,
    String,
    &'static str,
    String,
    String,
    Vec<&'static str>,
);

fn knob_table() -> Vec<KnobRow> {
    KNOBS
        .iter()
        .map(|k| {
            let range = match k.unset {
                Some(u) => format!("{}, or {u}", k.kind),
                None => k.kind.to_string(),
            };
            (
                k.name,
                k.doc,
                range,
                k.unit,
                k.show(&DetectorConfig::default()),
                k.show(&DetectorConfig::paper()),
                k.aliases.to_vec(),
            )
        })
        .collect()
}

/// A knob's row for `help(optcorner)`, in Python's words (its keyword's
/// values): (name, doc, range, unit, default, paper preset's value).
type KnobHelp = (
    &'static str,
    &'static str,
    String,
    &'static str,
    String,
    String,
);

fn knob_help() -> Vec<KnobHelp> {
    KNOBS
        .iter()
        .map(|k| {
            (
                k.name,
                k.doc,
                py_range(k),
                k.unit,
                py_value(k, &DetectorConfig::default()),
                py_value(k, &DetectorConfig::paper()),
            )
        })
        .collect()
}

/// Row-major pixels of a view of any strides.
fn to_vec<T: Copy>(view: &ArrayViewD<'_, T>) -> Vec<T> {
    match view.as_slice() {
        Some(s) => s.to_vec(),
        None => view.iter().copied().collect(),
    }
}

/// The pixel types, and their colour-to-grey conversion: the CLI's own
/// ([`Gray::from_dynamic`] of the decoded RGB or RGBA image: the `image`
/// crate's Rec. 709 luma on the stored values, alpha ignored).
trait Channel: numpy::Element + Copy {
    /// Row-major pixels of 1 (grey), 3 (RGB) or 4 (RGBA) interleaved
    /// channels as a grey image; `None` if too large.
    fn gray(v: Vec<Self>, width: u32, height: u32, channels: usize) -> Option<Gray>;
}

macro_rules! channel {
    ($t:ty, $variant:ident, $rgb:ident, $rgba:ident) => {
        impl Channel for $t {
            fn gray(v: Vec<$t>, width: u32, height: u32, channels: usize) -> Option<Gray> {
                Some(match channels {
                    1 => Gray::$variant(ImageBuffer::from_raw(width, height, v)?),
                    3 => Gray::from_dynamic(&DynamicImage::$rgb(ImageBuffer::from_raw(
                        width, height, v,
                    )?)),
                    _ => Gray::from_dynamic(&DynamicImage::$rgba(ImageBuffer::from_raw(
                        width, height, v,
                    )?)),
                })
            }
        }
    };
}

channel!(u8, U8, ImageRgb8, ImageRgba8);
channel!(u16, U16, ImageRgb16, ImageRgba16);
channel!(f32, F32, ImageRgb32F, ImageRgba32F);

/// One image from an array of 2 dimensions, or 3 with 1, 3 or 4 channels
/// last, copied in row-major order whatever its strides.
fn image_of<T: Channel>(array: &Bound<'_, PyArrayDyn<T>>) -> PyResult<Gray> {
    let readonly = array.try_readonly().map_err(|e| {
        value_error(format!(
            "the image array is being written elsewhere and cannot be read: {e}"
        ))
    })?;
    let view = readonly.as_array();
    let shape = view.shape().to_vec();
    let (height, width, channels) = match shape.as_slice() {
        [h, w] => (*h, *w, 1),
        [h, w, c] if [1, 3, 4].contains(c) => (*h, *w, *c),
        _ => {
            return Err(value_error(format!(
                "image must be 2-D (H, W) or 3-D (H, W, 1|3|4), got shape {shape:?}"
            )))
        }
    };
    if width == 0 || height == 0 {
        return Err(value_error(format!(
            "image is empty (shape {shape:?}): it needs at least one pixel"
        )));
    }
    let (Ok(w), Ok(h)) = (u32::try_from(width), u32::try_from(height)) else {
        return Err(value_error(format!(
            "image of shape {shape:?} is too large (at most {} a side)",
            u32::MAX
        )));
    };
    T::gray(to_vec(&view), w, h, channels)
        .ok_or_else(|| value_error(format!("image of shape {shape:?} is too large")))
}

fn image_from_any(value: &Bound<'_, PyAny>) -> PyResult<Gray> {
    if let Ok(a) = value.cast::<PyArrayDyn<u8>>() {
        image_of(a)
    } else if let Ok(a) = value.cast::<PyArrayDyn<u16>>() {
        image_of(a)
    } else if let Ok(a) = value.cast::<PyArrayDyn<f32>>() {
        image_of(a)
    } else {
        Err(type_error(format!(
            "image must be a numpy array of uint8, uint16 or float32 (native byte \
             order), got {}",
            type_name(value)
        )))
    }
}

fn detect_error(e: optcorner::Error) -> PyErr {
    match e {
        // The library's text names `Backend::Reference`; say it in Python's.
        optcorner::Error::NoAdapter(found) => NoAdapterError::new_err(format!(
            "no GPU adapter found ({found}). {}; backend=\"reference\" needs no GPU",
            found.advice()
        )),
        optcorner::Error::Config { .. }
        | optcorner::Error::EmptyImage { .. }
        | optcorner::Error::ImageTooLarge { .. }
        | optcorner::Error::RoiSize { .. }
        | optcorner::Error::RoiData { .. } => value_error(e.to_string()),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// A region of interest owned by Rust (so the GIL can be released), from a
/// 2-D uint8 array (the Python half has checked its shape and turned bool
/// into uint8); nonzero allows corners.
struct OwnedRoi {
    width: u32,
    height: u32,
    data: Vec<u8>,
}

impl OwnedRoi {
    fn from_any(value: &Bound<'_, PyAny>) -> PyResult<OwnedRoi> {
        let array = value.cast::<PyArray2<u8>>().map_err(|_| {
            type_error(format!(
                "mask must be a 2-D numpy array of bool or uint8, got {}",
                type_name(value)
            ))
        })?;
        let readonly = array.try_readonly().map_err(|e| {
            value_error(format!(
                "the mask array is being written elsewhere and cannot be read: {e}"
            ))
        })?;
        let view = readonly.as_array();
        let (height, width) = view.dim();
        let (Ok(width), Ok(height)) = (u32::try_from(width), u32::try_from(height)) else {
            return Err(value_error(format!(
                "mask of shape {:?} is too large",
                view.shape()
            )));
        };
        let data = match view.as_slice() {
            Some(s) => s.to_vec(),
            None => view.iter().copied().collect(),
        };
        Ok(OwnedRoi {
            width,
            height,
            data,
        })
    }

    fn roi(&self) -> Result<Roi<'_>, optcorner::Error> {
        Roi::new(self.width, self.height, &self.data)
    }
}

/// `detect_counted`'s result: the corners' records, the thresholds used and
/// the counts of the list's last cuts.
type CountedRecords<'py> = (
    Bound<'py, PyArray1<u8>>,
    Bound<'py, PyDict>,
    Bound<'py, PyDict>,
);

/// The CLI's `"counts"` object as a dict (see `ListCounts`).
fn counts_dict<'py>(
    py: Python<'py>,
    counts: &ListCounts,
    config: &DetectorConfig,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("passed", counts.passed)?;
    d.set_item("spaced", counts.spaced)?;
    d.set_item("spread", counts.spread)?;
    d.set_item("listed", counts.listed)?;
    d.set_item("max_corners", config.max_corners)?;
    d.set_item("threshold_relative", config.relative_threshold())?;
    d.set_item("limit", counts.limit)?;
    Ok(d)
}

/// Runs `f`, turning a panic into an error (so none crosses into Python).
fn guarded<T>(f: impl FnOnce() -> Result<T, optcorner::Error>) -> Result<T, PyErr> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result.map_err(detect_error),
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!(
                "optcorner internal error (a bug, please report it): {what}"
            )))
        }
    }
}

/// The corners as packed records (see [`RECORD_BYTES`]).
fn records<'py>(py: Python<'py>, corners: &[Corner]) -> Bound<'py, PyArray1<u8>> {
    let mut bytes = Vec::with_capacity(corners.len() * RECORD_BYTES);
    for c in corners {
        let (opening, bisector) = c.angle.map_or((f32::NAN, f32::NAN), |a| {
            (a.opening_degrees, a.bisector_degrees)
        });
        bytes.extend_from_slice(&c.x.to_ne_bytes());
        bytes.extend_from_slice(&c.y.to_ne_bytes());
        bytes.extend_from_slice(&c.response.to_ne_bytes());
        bytes.extend_from_slice(&(c.corner_type.number() as i32).to_ne_bytes());
        bytes.extend_from_slice(&opening.to_ne_bytes());
        bytes.extend_from_slice(&bisector.to_ne_bytes());
    }
    PyArray1::from_vec(py, bytes)
}

fn thresholds_dict<'py>(
    py: Python<'py>,
    used: &EdgeThresholdsUsed,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("low", used.low)?;
    d.set_item("high", used.high)?;
    d.set_item("noise_level", used.noise_level)?;
    Ok(d)
}

/// One image's corners (packed records) and the thresholds it ran with.
type Detected<'py> = (Bound<'py, PyArray1<u8>>, Bound<'py, PyDict>);

/// The detector, built once. Use `optcorner.Detector`, which wraps it.
#[pyclass(frozen, module = "optcorner._optcorner")]
struct RawDetector {
    detector: Detector,
}

#[pymethods]
impl RawDetector {
    #[new]
    #[pyo3(signature = (backend, preset, knobs=None))]
    fn new(
        py: Python<'_>,
        backend: &str,
        preset: &str,
        knobs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let backend = match backend {
            "gpu" => Backend::Gpu,
            "reference" => Backend::Reference,
            other => {
                return Err(value_error(format!(
                    "backend must be \"gpu\" or \"reference\", got {other:?}"
                )))
            }
        };
        let config = build_config(preset, knobs)?;
        let detector = py.detach(|| guarded(|| Detector::new(config, backend)))?;
        Ok(RawDetector { detector })
    }

    #[getter]
    fn backend(&self) -> &'static str {
        match self.detector.backend() {
            Backend::Gpu => "gpu",
            Backend::Reference => "reference",
        }
    }

    /// The knob values as JSON: the CLI's `"parameters"` object, from
    /// the same serializer.
    fn config_json(&self) -> PyResult<String> {
        serde_json::to_string(self.detector.config())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// The corners of one image (packed records) and the Canny thresholds
    /// it ran with; within `mask` (nonzero allowed) if given.
    #[pyo3(signature = (image, mask=None))]
    fn detect<'py>(
        &self,
        py: Python<'py>,
        image: &Bound<'py, PyAny>,
        mask: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Detected<'py>> {
        let (records, thresholds, _) = self.detect_counted(py, image, mask)?;
        Ok((records, thresholds))
    }

    /// [`detect`](Self::detect), and the counts of the list's last cuts.
    #[pyo3(signature = (image, mask=None))]
    fn detect_counted<'py>(
        &self,
        py: Python<'py>,
        image: &Bound<'py, PyAny>,
        mask: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<CountedRecords<'py>> {
        let (_, found) = self.counted(py, image, mask)?;
        Ok((
            records(py, &found.corners),
            thresholds_dict(py, &found.thresholds)?,
            counts_dict(py, &found.counts, self.detector.config())?,
        ))
    }

    /// The CLI's JSON record of one image (its `--format jsonl` line,
    /// without the newline): `name` as its `"image"`, `orientation` as the
    /// EXIF orientation applied before (1: none).
    #[pyo3(signature = (image, name, orientation=1, mask=None))]
    fn detect_record(
        &self,
        py: Python<'_>,
        image: &Bound<'_, PyAny>,
        name: &str,
        orientation: u8,
        mask: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<String> {
        use optcorner::corner_record::{ImageOut, Parameters};
        let (image, found) = self.counted(py, image, mask)?;
        let gray = image.as_gray_input();
        let record = ImageOut::new(
            name,
            (gray.width, gray.height),
            orientation,
            &found.corners,
            &found.counts,
            &found.thresholds,
            &Parameters::from(self.detector.config()),
        );
        serde_json::to_string(&record).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// [`detect`](Self::detect), and the seconds spent in the library's
    /// `detect_with_thresholds` alone (for the overhead benchmark,
    /// bench/speed_python.py).
    fn detect_timed<'py>(
        &self,
        py: Python<'py>,
        image: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<u8>>, Bound<'py, PyDict>, f64)> {
        let image = image_from_any(image)?;
        let detector = &self.detector;
        let (corners, used, seconds) = py.detach(|| {
            let start = std::time::Instant::now();
            let result = guarded(|| detector.detect_with_thresholds(&image.as_gray_input()));
            result.map(|(c, u)| (c, u, start.elapsed().as_secs_f64()))
        })?;
        Ok((records(py, &corners), thresholds_dict(py, &used)?, seconds))
    }

    /// The corners of each image, one detector, the GIL released for the
    /// whole batch. The first failing image raises, naming its index.
    fn detect_many<'py>(
        &self,
        py: Python<'py>,
        images: Vec<Bound<'py, PyAny>>,
    ) -> PyResult<Vec<Detected<'py>>> {
        let owned: Vec<Gray> = images
            .iter()
            .enumerate()
            .map(|(i, a)| {
                image_from_any(a).map_err(|e| {
                    let err = e.value(py).to_string();
                    if e.is_instance_of::<PyTypeError>(py) {
                        type_error(format!("image {i}: {err}"))
                    } else {
                        value_error(format!("image {i}: {err}"))
                    }
                })
            })
            .collect::<PyResult<_>>()?;
        let detector = &self.detector;
        let results = py.detach(|| {
            owned
                .iter()
                .enumerate()
                .map(|(i, image)| {
                    guarded(|| detector.detect_with_thresholds(&image.as_gray_input()))
                        .map_err(|e| (i, e))
                })
                .collect::<Result<Vec<_>, _>>()
        });
        let results = results.map_err(|(i, e)| {
            let message = format!("image {i}: {}", e.value(py));
            match e.get_type(py).call1((message,)) {
                Ok(instance) => PyErr::from_value(instance),
                Err(_) => e,
            }
        })?;
        results
            .iter()
            .map(|(corners, used)| Ok((records(py, corners), thresholds_dict(py, used)?)))
            .collect()
    }
}

/// A grey image as a 2-D numpy array (H, W) of its own pixel type.
fn gray_array(py: Python<'_>, gray: Gray) -> PyResult<Bound<'_, PyAny>> {
    let shape = [gray.height() as usize, gray.width() as usize];
    Ok(match gray {
        Gray::U8(i) => PyArray1::from_vec(py, i.into_raw())
            .reshape(shape)?
            .into_any(),
        Gray::U16(i) => PyArray1::from_vec(py, i.into_raw())
            .reshape(shape)?
            .into_any(),
        Gray::F32(i) => PyArray1::from_vec(py, i.into_raw())
            .reshape(shape)?
            .into_any(),
    })
}

/// A reading failure in Python's terms: `OSError` (with its errno, so
/// `FileNotFoundError` and the like) for a file that cannot be read,
/// `ValueError` for one that is not a readable image; both name `shown`
/// (bytes, with `shown` empty, are named by nothing).
fn read_error(shown: &str, e: DecodeError) -> PyErr {
    let named = |text: String| {
        if shown.is_empty() {
            text
        } else {
            format!("{shown}: {text}")
        }
    };
    match e.kind() {
        DecodeErrorKind::Read => match e.os_error() {
            Some(errno) => os_error(errno, shown),
            None => PyOSError::new_err(named(e.to_string())),
        },
        DecodeErrorKind::TooLarge {
            width,
            height,
            max_pixels,
        } => value_error(named(format!(
            "too large: {width}×{height} is more than max_pixels={max_pixels} pixels"
        ))),
        DecodeErrorKind::Decode | DecodeErrorKind::Unsupported => value_error(named(e.to_string())),
    }
}

/// `OSError(errno, strerror, filename)`, which Python raises as the
/// subclass for the errno (`FileNotFoundError`, `PermissionError`, ...).
fn os_error(errno: i32, filename: &str) -> PyErr {
    let text = std::io::Error::from_raw_os_error(errno).to_string();
    let strerror = text
        .strip_suffix(&format!(" (os error {errno})"))
        .unwrap_or(&text)
        .to_string();
    PyOSError::new_err((errno, strerror, filename.to_string()))
}

/// Reads an image file as `optcorner detect` reads it: (the grey pixels,
/// the EXIF orientation applied). The GIL is released while it decodes.
#[pyfunction]
fn imread(py: Python<'_>, path: PathBuf, max_pixels: u64) -> PyResult<(Bound<'_, PyAny>, u8)> {
    let shown = path.display().to_string();
    let decoded = py
        .detach(|| optcorner::image_file::read(&path, max_pixels, false))
        .map_err(|e| read_error(&shown, e))?;
    Ok((gray_array(py, decoded.gray)?, decoded.orientation))
}

/// [`imread`] of an image file's bytes.
#[pyfunction]
fn imdecode<'py>(
    py: Python<'py>,
    data: Vec<u8>,
    max_pixels: u64,
) -> PyResult<(Bound<'py, PyAny>, u8)> {
    let decoded = py
        .detach(|| optcorner::image_file::read_bytes(&data, max_pixels, false))
        .map_err(|e| read_error("", e))?;
    Ok((gray_array(py, decoded.gray)?, decoded.orientation))
}

/// A folder's image files as `optcorner detect` lists them
/// (`optcorner::folder`); an unreadable folder raises `OSError` naming it.
#[pyfunction]
fn list_images(
    py: Python<'_>,
    folder: PathBuf,
    recursive: bool,
    also: Vec<String>,
) -> PyResult<Vec<PathBuf>> {
    let also: Vec<&str> = also.iter().map(String::as_str).collect();
    let walk = FolderWalk {
        recursive,
        skip: None,
        also: &also,
    };
    let listing = py.detach(|| walk.list(&folder));
    let mut images = Vec::with_capacity(listing.entries.len());
    for entry in listing.entries {
        match entry {
            Entry::Image(path) => images.push(path),
            Entry::Unreadable { folder, error } => return Err(folder_error(&folder, &error)),
        }
    }
    Ok(images)
}

/// `picks` of [`FolderWalk`]: whether a folder listing takes a file so named.
#[pyfunction]
fn is_image_name(name: std::ffi::OsString, also: Vec<String>) -> bool {
    let also: Vec<&str> = also.iter().map(String::as_str).collect();
    let walk = FolderWalk {
        also: &also,
        ..FolderWalk::default()
    };
    walk.picks(&name)
}

/// An unreadable folder as the `OSError` for its errno, the folder as its
/// filename.
fn folder_error(folder: &std::path::Path, error: &std::io::Error) -> PyErr {
    let shown = folder.display().to_string();
    match error.raw_os_error() {
        Some(errno) => os_error(errno, &shown),
        None => PyOSError::new_err(format!("{shown}: cannot list the folder: {error}")),
    }
}

/// Number and name of each corner type, in number order.
fn corner_types() -> Vec<(u32, &'static str)> {
    CornerType::ALL
        .iter()
        .map(|t| (t.number(), t.name()))
        .collect()
}

impl RawDetector {
    /// The image as the detector takes it, its corners within `mask` if
    /// given, the thresholds used and the list's counts, the GIL released.
    fn counted(
        &self,
        py: Python<'_>,
        image: &Bound<'_, PyAny>,
        mask: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(Gray, Detection)> {
        let image = image_from_any(image)?;
        let roi = mask.map(OwnedRoi::from_any).transpose()?;
        let detector = &self.detector;
        let found = py.detach(|| {
            guarded(|| {
                let roi = roi.as_ref().map(OwnedRoi::roi).transpose()?;
                detector.detect_request(&Request::of(&image).within_if(roi.as_ref()))
            })
        })?;
        Ok((image, found))
    }
}

#[pymodule]
fn _optcorner(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<RawDetector>()?;
    m.add_function(wrap_pyfunction!(parse_knob, m)?)?;
    m.add_function(wrap_pyfunction!(imread, m)?)?;
    m.add_function(wrap_pyfunction!(imdecode, m)?)?;
    m.add_function(wrap_pyfunction!(list_images, m)?)?;
    m.add_function(wrap_pyfunction!(is_image_name, m)?)?;
    m.add("NoAdapterError", m.py().get_type::<NoAdapterError>())?;
    m.add("KNOBS", KNOBS.iter().map(|k| k.name).collect::<Vec<_>>())?;
    m.add("KNOB_TABLE", knob_table())?;
    m.add("KNOB_HELP", knob_help())?;
    m.add("CORNER_TYPES", corner_types())?;
    m.add(
        "IMAGE_EXTENSIONS",
        optcorner::image_file::IMAGE_EXTENSIONS.to_vec(),
    )?;
    m.add("OVERLAY_SUFFIX", optcorner::image_file::OVERLAY_SUFFIX)?;
    m.add(
        "DEFAULT_MAX_PIXELS",
        optcorner::image_file::DEFAULT_MAX_PIXELS,
    )?;
    m.add("RECORD_BYTES", RECORD_BYTES)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
