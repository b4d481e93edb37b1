//! The WGSL sources, one file a stage, compiled into the binary, each after
//! `shaders/params.wgsl` (the uniform they share).

/// A stage's file after the shared prelude.
macro_rules! stage_source {
    ($file:literal) => {
        concat!(
            include_str!("../../shaders/params.wgsl"),
            include_str!(concat!("../../shaders/", $file))
        )
    };
}

/// The uniform every stage reads, prepended to each of the sources below.
pub const PARAMS: &str = include_str!("../../shaders/params.wgsl");

pub const DECODE: &str = stage_source!("decode.wgsl");
pub const SUBMASK: &str = stage_source!("submask.wgsl");
pub const REDUCE_MAX: &str = stage_source!("reduce_max.wgsl");
pub const SOBEL: &str = stage_source!("sobel.wgsl");
pub const GRADIENT_HISTOGRAM: &str = stage_source!("gradient_histogram.wgsl");
pub const EDGE_THRESHOLDS: &str = stage_source!("edge_thresholds.wgsl");
pub const EVIDENCE: &str = stage_source!("evidence.wgsl");
pub const CANNY_NMS: &str = stage_source!("canny_nms.wgsl");
pub const HYSTERESIS: &str = stage_source!("hysteresis.wgsl");
pub const CANDIDATES: &str = stage_source!("candidates.wgsl");
pub const GATE: &str = stage_source!("gate.wgsl");
pub const SELECT: &str = stage_source!("select.wgsl");
pub const REFINE: &str = stage_source!("refine.wgsl");
pub const LIST_DISPATCH: &str = stage_source!("list_dispatch.wgsl");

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
    let declaration = format!(
        "const {name} = array<{element}, {}>({});",
        values.len(),
        values.join(", ")
    );
    with_declaration(source, name, &declaration)
}

/// Replaces the one-line declaration `const NAME: u32 = ...;` in `source` by
/// `const NAME: u32 = value;`, for sizes that arrays depend on (which an
/// `override` cannot set).
pub fn with_const_u32(source: &str, name: &str, value: u32) -> String {
    with_declaration(source, name, &format!("const {name}: u32 = {value}u;"))
}

/// `source` with the line that declares `const NAME` replaced by
/// `declaration`.
fn with_declaration(source: &str, name: &str, declaration: &str) -> String {
    let line = source
        .lines()
        .find(|l| {
            l.strip_prefix("const ")
                .and_then(|rest| rest.strip_prefix(name))
                .is_some_and(|rest| rest.starts_with([' ', ':']))
        })
        .unwrap_or_else(|| panic!("shader has no `const {name}` declaration"));
    source.replacen(line, declaration, 1)
}

/// Replaces the function `fn NAME(` … its closing `}` at the start of a line
/// in `source` by `function`: for code the host writes from the
/// configuration.
///
/// # Panics
/// If `source` has no such function: a mismatch between a shader and the
/// host, which the stage tests catch.
pub fn with_function(source: &str, name: &str, function: &str) -> String {
    let start = source
        .find(&format!("\nfn {name}("))
        .unwrap_or_else(|| panic!("shader has no `fn {name}`"))
        + 1;
    let end = start
        + source[start..]
            .find("\n}")
            .unwrap_or_else(|| panic!("`fn {name}` has no closing brace"))
        + 2;
    format!("{}{function}{}", &source[..start], &source[end..])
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
pub const ALL: [(&str, &str); 14] = [
    ("decode.wgsl", DECODE),
    ("submask.wgsl", SUBMASK),
    ("reduce_max.wgsl", REDUCE_MAX),
    ("sobel.wgsl", SOBEL),
    ("gradient_histogram.wgsl", GRADIENT_HISTOGRAM),
    ("edge_thresholds.wgsl", EDGE_THRESHOLDS),
    ("evidence.wgsl", EVIDENCE),
    ("canny_nms.wgsl", CANNY_NMS),
    ("hysteresis.wgsl", HYSTERESIS),
    ("candidates.wgsl", CANDIDATES),
    ("gate.wgsl", GATE),
    ("select.wgsl", SELECT),
    ("refine.wgsl", REFINE),
    ("list_dispatch.wgsl", LIST_DISPATCH),
];
