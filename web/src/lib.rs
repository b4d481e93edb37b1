//! optcorner in the browser: a thin wasm-bindgen layer over the library's
//! one awaited detect call ([`optcorner::Detector::detect_async`]). The
//! knobs are the knob table's, read from a plain object by the library's
//! own JSON reader; corners come back as the CLI's JSON records; errors are
//! JavaScript `Error`s in the page's words.

use std::cell::Cell;

use image::{DynamicImage, GrayImage, ImageBuffer};
use js_sys::{Reflect, Uint8Array, Uint8ClampedArray};
use optcorner::corner_record::{CornerOut, CountsOut};
use optcorner::knobs::{KnobKind, KNOBS};
use optcorner::{Backend, DetectorConfig, Error, Gray, Roi};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// The option beside the knobs that picks where the detector runs.
const BACKEND_OPTION: &str = "backend";

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &str = r#"
/** The knobs of the knob table by name (see `Detector.knobs()`), and where it runs. */
export interface Options {
  [knob: string]: number | boolean | string | null | undefined;
  backend?: "gpu" | "reference";
}
/** One grey byte a pixel, row by row. */
export interface GreyImage {
  width: number;
  height: number;
  data: Uint8Array | Uint8ClampedArray | number[];
}
/** A corner, as the CLI's JSON record. */
export interface Corner {
  x: number;
  y: number;
  response: number;
  /** 1 to 12: the bright side's quadrants (see `type_name`). */
  type: number;
  type_name: string;
  /** Degrees between the two edges, through the bright side; null where not measured. */
  opening_angle: number | null;
  /** Degrees, counter-clockwise from +x with y up, into the bright side. */
  bisector: number | null;
}
/** How long the list was before each of its last cuts, and what ended it. */
export interface Counts {
  passed: number;
  spaced: number;
  spread: number;
  listed: number;
  max_corners: number | null;
  threshold_relative: number;
  limit: string;
}
/** A row of the knob table. */
export interface KnobInfo {
  name: string;
  doc: string;
  unit: string;
  kind: "whole" | "number" | "bool" | "choice";
  range: string;
  min?: number | null;
  max?: number | null;
  choices?: string[];
  unset: string | null;
  default: number | boolean | string | null;
}
"#;

/// A corner detector built once from its knobs and used for many images
/// (every buffer and pipeline is made once and reused frame after frame).
#[wasm_bindgen]
pub struct Detector {
    inner: optcorner::Detector,
    adapter: String,
    /// A detect call in flight: the detector's buffers serve one image at
    /// a time, and the browser has one thread to wait on.
    busy: Cell<bool>,
}

#[wasm_bindgen]
impl Detector {
    /// `await Detector.create({ max_corners: 500, ... })`: the knobs of the
    /// knob table by the same names (unknown or out-of-range knobs reject,
    /// naming the knob), and `backend: "gpu"` (default, WebGPU) or
    /// `"reference"` (the f64 CPU twin, in WebAssembly).
    pub async fn create(
        #[wasm_bindgen(unchecked_param_type = "Options")] options: JsValue,
    ) -> Result<Detector, JsError> {
        let (config, backend) = options_of(&options)?;
        if backend == Backend::Gpu && !has_webgpu() {
            return Err(JsError::new(NO_WEBGPU));
        }
        let inner = optcorner::Detector::new_async(config, backend)
            .await
            .map_err(in_page_words)?;
        let adapter = match inner.adapter() {
            None => "reference (CPU)".to_string(),
            // Browsers may keep the adapter's name to themselves.
            Some(a) if a.name.is_empty() => format!("WebGPU adapter, unnamed ({})", a.device_type),
            Some(a) => a.name.clone(),
        };
        Ok(Detector {
            inner,
            adapter,
            busy: Cell::new(false),
        })
    }

    /// `await det.detect(image, mask?)`: the corners of an `ImageData`
    /// (RGBA, made grey as the CLI does) or of `{ width, height, data }`
    /// with one grey byte a pixel; strongest first, as plain objects with
    /// the CLI's JSON fields (`x`, `y`, `response`, `type`, `type_name`,
    /// `opening_angle`, `bisector`). `mask`, of the image's size in either
    /// form, allows corners where it is nonzero.
    #[wasm_bindgen(unchecked_return_type = "Corner[]")]
    pub async fn detect(
        &self,
        #[wasm_bindgen(unchecked_param_type = "ImageData | GreyImage")] image: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "ImageData | GreyImage")] mask: Option<
            JsValue,
        >,
    ) -> Result<JsValue, JsError> {
        let found = self.run(image, mask).await?;
        let corners: Vec<CornerOut> = found.corners.iter().map(CornerOut::from).collect();
        json_value(&corners)
    }

    /// `detect`, with how many corners passed and what ended the list:
    /// `{ corners, counts }`, `counts` as the CLI's JSON.
    #[wasm_bindgen(
        js_name = detectWithCounts,
        unchecked_return_type = "{ corners: Corner[]; counts: Counts }"
    )]
    pub async fn detect_with_counts(
        &self,
        #[wasm_bindgen(unchecked_param_type = "ImageData | GreyImage")] image: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "ImageData | GreyImage")] mask: Option<
            JsValue,
        >,
    ) -> Result<JsValue, JsError> {
        let found = self.run(image, mask).await?;
        let corners: Vec<CornerOut> = found.corners.iter().map(CornerOut::from).collect();
        let counts = CountsOut::new(&found.counts, self.inner.config());
        json_value(&serde_json::json!({ "corners": corners, "counts": counts }))
    }

    /// The adapter the detector runs on (`"reference (CPU)"` for the
    /// reference backend).
    #[wasm_bindgen(getter)]
    pub fn adapter(&self) -> String {
        self.adapter.clone()
    }

    /// Every knob's value in this detector, keyed by name (the CLI's
    /// `"parameters"` form).
    #[wasm_bindgen(unchecked_return_type = "Record<string, number | boolean | string | null>")]
    pub fn parameters(&self) -> Result<JsValue, JsError> {
        json_value(self.inner.config())
    }

    /// The knob table, for building controls: each knob's `name`, `doc`,
    /// `unit`, `kind` (`whole`, `number`, `bool`, `choice`), its range
    /// (`min`, `max`, `choices`), the word for unset (`unset`) and its
    /// `default`.
    #[wasm_bindgen(unchecked_return_type = "KnobInfo[]")]
    pub fn knobs() -> Result<JsValue, JsError> {
        let defaults = DetectorConfig::default();
        let rows: Vec<serde_json::Value> = KNOBS
            .iter()
            .map(|k| {
                let mut row = serde_json::json!({
                    "name": k.name,
                    "doc": k.doc,
                    "unit": k.unit,
                    "unset": k.unset,
                    "default": k.get(&defaults),
                    "range": k.kind.to_string(),
                });
                let kind = match k.kind {
                    KnobKind::Whole { min, max } => {
                        row["min"] = min.into();
                        row["max"] = (max.min(1 << 53) as f64).into();
                        "whole"
                    }
                    KnobKind::Number { min, max, .. } => {
                        row["min"] = finite_or_null(min);
                        row["max"] = finite_or_null(max);
                        "number"
                    }
                    KnobKind::Bool => "bool",
                    KnobKind::Choice(words) => {
                        row["choices"] = words.into();
                        "choice"
                    }
                };
                row["kind"] = kind.into();
                row
            })
            .collect();
        json_value(&rows)
    }
}

impl Detector {
    async fn run(
        &self,
        image: JsValue,
        mask: Option<JsValue>,
    ) -> Result<optcorner::Detection, JsError> {
        let gray = gray_of(&image, "image")?;
        let mask = match mask.filter(|m| !m.is_undefined() && !m.is_null()) {
            Some(m) => Some(mask_of(&m)?),
            None => None,
        };
        if self.busy.replace(true) {
            return Err(JsError::new(
                "this Detector is still detecting: await each detect() before the next \
                 (or make a Detector for each stream)",
            ));
        }
        let roi = mask.as_ref().map(Roi::from);
        let found = self.inner.detect_async(&gray, roi.as_ref()).await;
        self.busy.set(false);
        found.map_err(in_page_words)
    }
}

const NO_WEBGPU: &str = "WebGPU is not available here (navigator.gpu is missing): use a browser \
     with WebGPU (Chrome or Edge 113+, Safari 26+, Firefox 141+ on Windows) on a page served \
     over https or from localhost; Chromium on Linux needs --enable-unsafe-webgpu. \
     Detector.create({ backend: \"reference\" }) runs on the CPU instead.";

/// Whether this page's `navigator` has `gpu` (a secure context in a browser
/// with WebGPU).
fn has_webgpu() -> bool {
    let global = js_sys::global();
    Reflect::get(&global, &"navigator".into())
        .ok()
        .filter(|n| !n.is_undefined())
        .and_then(|n| Reflect::get(&n, &"gpu".into()).ok())
        .is_some_and(|gpu| !gpu.is_undefined() && !gpu.is_null())
}

/// The library's error in the page's words.
fn in_page_words(e: Error) -> JsError {
    let message = match e {
        Error::NoAdapter(_) => "WebGPU found no GPU adapter (navigator.gpu.requestAdapter() gave \
             none): the GPU may be blocked for this browser (see chrome://gpu); \
             Detector.create({ backend: \"reference\" }) runs on the CPU instead"
            .to_string(),
        Error::DeviceLost(why) => format!(
            "the GPU device was lost ({why}): this Detector cannot run again; \
             await Detector.create(...) for a new one"
        ),
        e => e.to_string(),
    };
    JsError::new(&message)
}

/// The knobs and the backend from `Detector.create`'s argument.
fn options_of(options: &JsValue) -> Result<(DetectorConfig, Backend), JsError> {
    let mut config = DetectorConfig::default();
    if options.is_undefined() || options.is_null() {
        return Ok((config, Backend::Gpu));
    }
    if !options.is_object() || js_sys::Array::is_array(options) {
        return Err(JsError::new(
            "Detector.create takes an object of knobs, e.g. { max_corners: 500 }",
        ));
    }
    let text = js_sys::JSON::stringify(options)
        .ok()
        .and_then(|s| s.as_string())
        .ok_or_else(|| JsError::new("Detector.create: the knobs could not be read as JSON"))?;
    let mut json: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| JsError::new(&e.to_string()))?;
    let backend = match json.as_object_mut().and_then(|o| o.remove(BACKEND_OPTION)) {
        None => Backend::Gpu,
        Some(serde_json::Value::String(s)) if s == "gpu" => Backend::Gpu,
        Some(serde_json::Value::String(s)) if s == "reference" => Backend::Reference,
        Some(other) => {
            return Err(JsError::new(&format!(
                "invalid backend: must be \"gpu\" or \"reference\", got {other}"
            )))
        }
    };
    config.apply_json(&json).map_err(in_page_words)?;
    Ok((config, backend))
}

/// An `ImageData` made grey as the CLI does, or `{ width, height, data }`
/// with a grey byte a pixel; `what` names the argument in errors.
fn gray_of(value: &JsValue, what: &str) -> Result<Gray, JsError> {
    if let Some(data) = value.dyn_ref::<web_sys::ImageData>() {
        return Ok(Gray::from_dynamic(&rgba_of(data, what)?));
    }
    let (width, height, bytes) = plain_image(value, what)?;
    Ok(Gray::U8(
        GrayImage::from_raw(width, height, bytes).expect("length checked"),
    ))
}

/// A mask of either form; nonzero allows.
fn mask_of(value: &JsValue) -> Result<GrayImage, JsError> {
    if let Some(data) = value.dyn_ref::<web_sys::ImageData>() {
        return Ok(rgba_of(data, "mask")?.to_luma8());
    }
    let (width, height, bytes) = plain_image(value, "mask")?;
    Ok(GrayImage::from_raw(width, height, bytes).expect("length checked"))
}

fn rgba_of(data: &web_sys::ImageData, what: &str) -> Result<DynamicImage, JsError> {
    let (width, height) = (data.width(), data.height());
    ImageBuffer::from_raw(width, height, data.data().0)
        .map(DynamicImage::ImageRgba8)
        .ok_or_else(|| {
            JsError::new(&format!(
                "{what}: an ImageData whose data does not fill {width}×{height}"
            ))
        })
}

/// `{ width, height, data }` with `data` a `Uint8Array`,
/// `Uint8ClampedArray` or array of bytes, one a pixel.
fn plain_image(value: &JsValue, what: &str) -> Result<(u32, u32, Vec<u8>), JsError> {
    let shape = || {
        JsError::new(&format!(
            "{what} must be an ImageData or {{ width, height, data }} with one grey byte a \
             pixel (data a Uint8Array), got {}",
            describe(value)
        ))
    };
    if !value.is_object() {
        return Err(shape());
    }
    let side = |name: &str| -> Result<u32, JsError> {
        let v = Reflect::get(value, &name.into()).map_err(|_| shape())?;
        let n = v.as_f64().ok_or_else(shape)?;
        if n.fract() != 0.0 || !(0.0..=u32::MAX as f64).contains(&n) {
            return Err(JsError::new(&format!(
                "{what}.{name} must be a whole number ≥ 0, got {n}"
            )));
        }
        Ok(n as u32)
    };
    let (width, height) = (side("width")?, side("height")?);
    let data = Reflect::get(value, &"data".into()).map_err(|_| shape())?;
    let bytes = if let Some(a) = data.dyn_ref::<Uint8Array>() {
        a.to_vec()
    } else if let Some(a) = data.dyn_ref::<Uint8ClampedArray>() {
        a.to_vec()
    } else if js_sys::Array::is_array(&data) {
        Uint8Array::new(&data).to_vec()
    } else {
        return Err(shape());
    };
    let want = width as u64 * height as u64;
    if bytes.len() as u64 != want {
        let hint = if bytes.len() as u64 == 4 * want {
            " (that is RGBA: pass an ImageData, or one byte a pixel)"
        } else {
            ""
        };
        return Err(JsError::new(&format!(
            "{what}.data has {} bytes, but a {width}×{height} grey image needs {want} \
             (one a pixel){hint}",
            bytes.len()
        )));
    }
    Ok((width, height, bytes))
}

/// A JavaScript value, briefly, for an error message.
fn describe(value: &JsValue) -> String {
    if value.is_undefined() {
        "undefined".into()
    } else if value.is_null() {
        "null".into()
    } else if let Some(s) = value.as_string() {
        format!("the string {s:?}")
    } else if js_sys::Array::is_array(value) {
        "an array".into()
    } else {
        value
            .js_typeof()
            .as_string()
            .map_or_else(|| "a value".into(), |t| format!("a {t}"))
    }
}

fn finite_or_null(v: f64) -> serde_json::Value {
    if v.is_finite() {
        v.into()
    } else {
        serde_json::Value::Null
    }
}

/// A serializable value as a plain JavaScript one (through JSON, so the
/// objects are exactly the CLI's JSON records).
fn json_value<T: serde::Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    let text = serde_json::to_string(value).map_err(|e| JsError::new(&e.to_string()))?;
    js_sys::JSON::parse(&text).map_err(|_| JsError::new("could not hand the result to JavaScript"))
}
