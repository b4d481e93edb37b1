//! The library's errors.

/// Everything the detector can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// No GPU adapter (hardware or software Vulkan) could be found. The
    /// text is in Rust's words; bindings say it in theirs from the
    /// [`NoAdapter`] (its backends and its advice).
    #[error(
        "no GPU adapter found ({0}). {advice}; \
         Backend::Reference (`--backend reference`) needs no GPU",
        advice = .0.advice()
    )]
    NoAdapter(NoAdapter),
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

/// What the search for a GPU adapter found: one entry a graphics API that
/// this build can use on this host (`vulkan found no adapters`), leaving
/// out those it cannot (Metal on Linux, say).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NoAdapter {
    pub backends: Vec<String>,
}

impl NoAdapter {
    /// From wgpu's message, `No suitable graphics adapter found; noop not
    /// requested, vulkan found no adapters, metal support not compiled in,
    /// …`: the backends compiled in for this host.
    pub fn from_wgpu_message(message: &str) -> NoAdapter {
        let list = message.split_once("; ").map_or(message, |(_, l)| l);
        let backends: Vec<String> = list
            .split(", ")
            .filter(|b| !b.ends_with("support not compiled in") && !b.starts_with("noop "))
            .map(str::to_string)
            .collect();
        NoAdapter {
            backends: if backends.is_empty() {
                vec![message.to_string()]
            } else {
                backends
            },
        }
    }

    /// How to get an adapter on this host, as a sentence without its stop.
    pub fn advice(&self) -> &'static str {
        if cfg!(target_os = "linux") {
            "For software Vulkan run `apt-get install mesa-vulkan-drivers` (Debian/Ubuntu)"
        } else if cfg!(target_os = "macos") {
            "Metal needs a Mac with a Metal-capable GPU"
        } else if cfg!(windows) {
            "Install or update the GPU driver (DirectX 12 or Vulkan)"
        } else {
            "Install a Vulkan driver (Mesa's lavapipe is a software one)"
        }
    }
}

impl std::fmt::Display for NoAdapter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.backends.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_adapter_lists_only_the_apis_this_host_can_use() {
        let wgpu = "No suitable graphics adapter found; noop not explicitly enabled, \
                    vulkan found no adapters, metal support not compiled in, dx12 support \
                    not compiled in, gl support not compiled in, webgpu support not compiled in";
        let found = NoAdapter::from_wgpu_message(wgpu);
        assert_eq!(found.backends, ["vulkan found no adapters"]);
        let message = Error::NoAdapter(found).to_string();
        assert!(
            message.starts_with("no GPU adapter found (vulkan found no adapters). "),
            "{message}"
        );
        assert!(
            message.ends_with("; Backend::Reference (`--backend reference`) needs no GPU"),
            "{message}"
        );
        // A message of another shape is kept whole.
        let other = NoAdapter::from_wgpu_message("WGPU_ADAPTER_NAME not set");
        assert_eq!(other.backends, ["WGPU_ADAPTER_NAME not set"]);
    }
}
