//! # optcorner
//!
//! The Optimal Corner Detector of Rangarajan, Shah and Van Brackle (1989) on
//! the GPU through wgpu compute shaders, with an f64 CPU reference.
//!
//! Where the paper's sections live:
//!
//! | paper | module | shaders |
//! |---|---|---|
//! | §4–5 masks, 12 types | [`masks`] | — |
//! | §6 sub-mask passes | [`submask`] | `submask_horizontal.wgsl`, `submask_vertical.wgsl` |
//! | §6–7 combine, maximum | [`submask::CombineTable`] | `combine.wgsl`, `reduce_max.wgsl` |
//! | §7 Canny, gating | [`reference::canny`], [`reference::gating`] | `gaussian`, `sobel`, `canny_nms`, `hysteresis`, `gate.wgsl` |
//!
//! ```no_run
//! use optcorner::{Backend, Detector, DetectorConfig};
//!
//! let image = image::open("examples/data/blocks.png")?.to_luma8();
//! let detector = Detector::new(DetectorConfig::default(), Backend::Gpu)?;
//! for corner in detector.detect(&image)? {
//!     println!("({}, {}) type {} response {}", corner.x, corner.y,
//!              corner.corner_type.number(), corner.response);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod config;
pub mod corner;
pub mod error;
pub mod gpu;
pub mod input;
pub mod masks;
pub mod plane;
pub mod reference;
pub mod submask;

pub use config::{CannyConfig, DetectorConfig};
pub use corner::Corner;
pub use error::Error;
pub use input::{AsGrayInput, GrayInput, Pixels};
pub use masks::{ConeReference, CornerType};

use gpu::GpuDetector;
use reference::ReferenceDetector;

/// Where the detector runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// WGSL compute shaders on the first GPU adapter wgpu finds (software
    /// Vulkan such as Mesa's lavapipe counts).
    Gpu,
    /// The f64 CPU reference: slower, needs no GPU.
    Reference,
}

enum Engine {
    Gpu(Box<GpuDetector>),
    Reference(ReferenceDetector),
}

/// A corner detector built once from a configuration and used for many images.
pub struct Detector {
    engine: Engine,
}

impl Detector {
    /// Validates `config` and, for [`Backend::Gpu`], opens the adapter and
    /// builds every pipeline.
    pub fn new(config: DetectorConfig, backend: Backend) -> Result<Detector, Error> {
        let engine = match backend {
            Backend::Gpu => Engine::Gpu(Box::new(GpuDetector::new(config)?)),
            Backend::Reference => Engine::Reference(ReferenceDetector::new(config)?),
        };
        Ok(Detector { engine })
    }

    pub fn backend(&self) -> Backend {
        match self.engine {
            Engine::Gpu(_) => Backend::Gpu,
            Engine::Reference(_) => Backend::Reference,
        }
    }

    pub fn config(&self) -> &DetectorConfig {
        match &self.engine {
            Engine::Gpu(g) => g.config(),
            Engine::Reference(r) => r.config(),
        }
    }

    /// The corners of a grayscale image (`u8`, `u16` or `f32`), strongest
    /// first, then top to bottom and left to right.
    pub fn detect(&self, image: &impl AsGrayInput) -> Result<Vec<Corner>, Error> {
        let input = image.as_gray_input();
        match &self.engine {
            Engine::Gpu(g) => g.detect(&input),
            Engine::Reference(r) => r.detect(&input),
        }
    }
}
