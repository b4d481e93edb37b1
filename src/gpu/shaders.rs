//! The WGSL sources, one file a stage (each stage names its own, and
//! `stages::every_shader` lists them), compiled into the binary. Each
//! stage's source is the prelude, then the stage's file: the prelude is
//! the contract with the reference backend (its constants written here
//! from [`crate::shared`], then `shaders/contract.wgsl`), then
//! `shaders/params.wgsl` (the uniform every stage reads).

use crate::shared::canny_codes::{BINS, KEY_SHIFT, NOT_EDGE, STRONG_EDGE, WEAK_EDGE};
use crate::shared::lists::LIST_GROUP;
use crate::shared::tie::TIE_TOLERANCE;

/// One stage's shader: its file under `shaders/`, and the file's text.
#[derive(Clone, Copy, Debug)]
pub struct Shader {
    pub file: &'static str,
    pub body: &'static str,
}

impl Shader {
    /// The source to compile: the prelude, then the stage's file.
    pub fn source(&self) -> String {
        format!("{}{}", prelude(), self.body)
    }
}

/// The [`Shader`] of a file under `shaders/`, compiled in: each stage
/// names its own.
macro_rules! shader {
    ($file:literal) => {
        $crate::gpu::shaders::Shader {
            file: $file,
            body: include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/", $file)),
        }
    };
}
pub(crate) use shader;

/// The code of the contract: the tie rule, which reads the constants that
/// [`prelude`] writes ahead of it.
pub const CONTRACT: &str = include_str!("../../shaders/contract.wgsl");
/// The uniform every stage reads.
pub const PARAMS: &str = include_str!("../../shaders/params.wgsl");

/// What every stage's source starts with: the constants the stages share
/// with the reference backend, each from its one Rust declaration, then
/// [`CONTRACT`] and [`PARAMS`].
pub fn prelude() -> String {
    let constants = [
        format!("const NOT_EDGE: u32 = {NOT_EDGE}u;"),
        format!("const WEAK_EDGE: u32 = {WEAK_EDGE}u;"),
        format!("const STRONG_EDGE: u32 = {STRONG_EDGE}u;"),
        format!("const KEY_SHIFT: u32 = {KEY_SHIFT}u;"),
        format!("const BINS: u32 = {BINS}u;"),
        format!("const LIST_GROUP: u32 = {LIST_GROUP}u;"),
        format!(
            "const TIE_TOLERANCE: f32 = {};",
            float(TIE_TOLERANCE as f32)
        ),
    ];
    format!("{}\n{CONTRACT}{PARAMS}", constants.join("\n"))
}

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
