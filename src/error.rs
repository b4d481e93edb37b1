//! The library's errors.

/// Everything the detector can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// No GPU adapter (hardware or software Vulkan) could be found.
    #[error(
        "no GPU adapter found ({0}). For software Vulkan run \
         `apt-get install mesa-vulkan-drivers` (Debian/Ubuntu); \
         Backend::Reference (`--backend reference`) needs no GPU"
    )]
    NoAdapter(String),
    /// The adapter was found but a device could not be opened on it.
    #[error("could not open a GPU device on {adapter}: {reason}")]
    Device { adapter: String, reason: String },
    /// A knob is unknown, out of range, or at odds with another; `field`
    /// is its name in [`crate::knobs::KNOBS`].
    #[error("invalid {field}: {reason}")]
    Config { field: String, reason: String },
    /// An image with no pixels.
    #[error("image has no pixels ({width}×{height})")]
    EmptyImage { width: u32, height: u32 },
    /// An image whose planes exceed what this adapter can bind or dispatch.
    #[error("image {width}×{height} is too large for this GPU: {reason}")]
    ImageTooLarge {
        width: u32,
        height: u32,
        reason: String,
    },
    /// The GPU reported an error while running the detector.
    #[error("GPU error: {0}")]
    Gpu(String),
}
