//! The WGSL sources, one file a stage, compiled into the binary.

pub const DECODE: &str = include_str!("../../shaders/decode.wgsl");
pub const SUBMASK_HORIZONTAL: &str = include_str!("../../shaders/submask_horizontal.wgsl");
pub const SUBMASK_VERTICAL: &str = include_str!("../../shaders/submask_vertical.wgsl");
pub const COMBINE: &str = include_str!("../../shaders/combine.wgsl");
pub const REDUCE_MAX: &str = include_str!("../../shaders/reduce_max.wgsl");
pub const GAUSSIAN: &str = include_str!("../../shaders/gaussian.wgsl");
pub const SOBEL: &str = include_str!("../../shaders/sobel.wgsl");
pub const GRADIENT_HISTOGRAM: &str = include_str!("../../shaders/gradient_histogram.wgsl");
pub const EDGE_THRESHOLDS: &str = include_str!("../../shaders/edge_thresholds.wgsl");
pub const CANNY_NMS: &str = include_str!("../../shaders/canny_nms.wgsl");
pub const HYSTERESIS_SEED: &str = include_str!("../../shaders/hysteresis_seed.wgsl");
pub const HYSTERESIS: &str = include_str!("../../shaders/hysteresis.wgsl");
pub const CANDIDATES: &str = include_str!("../../shaders/candidates.wgsl");
pub const GATE: &str = include_str!("../../shaders/gate.wgsl");
pub const SELECT: &str = include_str!("../../shaders/select.wgsl");
pub const REFINE: &str = include_str!("../../shaders/refine.wgsl");
pub const LIST_DISPATCH: &str = include_str!("../../shaders/list_dispatch.wgsl");

/// Replaces the one-line declaration `const NAME ...;` in `source` by
/// `const NAME = array<TYPE, len>(values);`. WGSL has no override arrays, so
/// the configuration's weight tables are written into the source this way
/// (each file carries the paper's defaults, and validates alone); on lavapipe
/// constant weights make the passes several times faster than weights read
/// from a buffer.
///
/// # Panics
/// If `source` has no such declaration: a mismatch between a shader and the
/// host, which the stage tests catch.
pub fn with_const_array(source: &str, name: &str, element: &str, values: &[String]) -> String {
    let prefix = format!("const {name} ");
    let line = source
        .lines()
        .find(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("shader has no `{prefix}` declaration"));
    let declaration = format!(
        "const {name} = array<{element}, {}>({});",
        values.len(),
        values.join(", ")
    );
    source.replacen(line, &declaration, 1)
}

/// A float as a WGSL literal that round-trips exactly.
pub fn float(v: f32) -> String {
    format!("{v:?}")
}

/// A vec4 of floats as a WGSL literal.
pub fn vec4(v: [f32; 4]) -> String {
    format!(
        "vec4<f32>({}, {}, {}, {})",
        float(v[0]),
        float(v[1]),
        float(v[2]),
        float(v[3])
    )
}

/// Every shader with its file name, for validation.
pub const ALL: [(&str, &str); 17] = [
    ("decode.wgsl", DECODE),
    ("submask_horizontal.wgsl", SUBMASK_HORIZONTAL),
    ("submask_vertical.wgsl", SUBMASK_VERTICAL),
    ("combine.wgsl", COMBINE),
    ("reduce_max.wgsl", REDUCE_MAX),
    ("gaussian.wgsl", GAUSSIAN),
    ("sobel.wgsl", SOBEL),
    ("gradient_histogram.wgsl", GRADIENT_HISTOGRAM),
    ("edge_thresholds.wgsl", EDGE_THRESHOLDS),
    ("canny_nms.wgsl", CANNY_NMS),
    ("hysteresis_seed.wgsl", HYSTERESIS_SEED),
    ("hysteresis.wgsl", HYSTERESIS),
    ("candidates.wgsl", CANDIDATES),
    ("gate.wgsl", GATE),
    ("select.wgsl", SELECT),
    ("refine.wgsl", REFINE),
    ("list_dispatch.wgsl", LIST_DISPATCH),
];
