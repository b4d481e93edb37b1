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
    /// A region of interest whose size is not the image's.
    #[error(
        "the region of interest is {roi_width}×{roi_height} but the image is \
         {image_width}×{image_height}; they must be the same size"
    )]
    RoiSize {
        roi_width: u32,
        roi_height: u32,
        image_width: u32,
        image_height: u32,
    },
    /// A region of interest whose bytes do not fill its size.
    #[error("a {width}×{height} region of interest needs {} bytes, got {len}", *width as u64 * *height as u64)]
    RoiData { width: u32, height: u32, len: usize },
    /// The GPU reported an error while running the detector.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// The GPU device was lost (a driver reset, a removed GPU, or
    /// `wgpu::Device::destroy`). The detector that met it fails every later
    /// call the same way; a new one opens a new device.
    #[error("GPU device lost: {0}")]
    DeviceLost(String),
}
