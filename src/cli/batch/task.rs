//! What a batch is given: its tasks, one an input, and the settings they
//! all share.

use std::collections::HashSet;
use std::path::PathBuf;

use crate::cli::decode::MaskImage;
use crate::cli::inputs::Input;
use crate::cli::output::Format;
use crate::cli::params::Parameters;

/// One input and the files it produces (canonical path, path as shown).
pub struct Task {
    pub input: Input,
    pub shown: String,
    pub record: Option<(PathBuf, PathBuf)>,
    pub overlay: Option<(PathBuf, PathBuf)>,
    /// This image's own region of interest (`--mask-dir`).
    pub mask: Option<PathBuf>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Verbosity {
    Quiet,
    Normal,
    Verbose,
}

pub struct Settings {
    pub format: Format,
    pub max_pixels: u64,
    pub jobs: usize,
    pub verbosity: Verbosity,
    pub progress: bool,
    pub parameters: Parameters,
    pub protected: HashSet<PathBuf>,
    /// The region of interest of every image (`--mask`), as shown, and read.
    pub mask: Option<(String, MaskImage)>,
}
