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
//! | §6 sub-mask passes | [`shared::submask`] | `submask.wgsl` (both passes and the combination, in one) |
//! | §6–7 combine, maximum | [`shared::submask::CombineTable`], [`reference::reduce_max`] | `submask.wgsl`, `reduce_max.wgsl` |
//! | §7 Canny | [`reference::gaussian`], [`reference::sobel`], [`reference::canny_nms`], [`reference::hysteresis`] | `gaussian`, `sobel`, `canny_nms`, `hysteresis.wgsl` |
//! | §7 gating, selection | [`reference::candidates`], [`reference::gate`], [`reference::select`] | `candidates.wgsl`, `gate.wgsl`, `select.wgsl` |
//! | beyond: `max_corners` looks at the strongest only | [`shared::strongest`], [`reference::strongest`] | `strongest.wgsl`, `candidates.wgsl` |
//! | beyond: sub-pixel position, angle | [`reference::refine`], [`reference::angle`] | `refine.wgsl` |
//! | beyond: mirrors and rotations | [`symmetry`] | — |
//! | beyond: a region of interest | [`roi`] | `reduce_max.wgsl`, `gate.wgsl` |
//!
//! The GPU side: [`gpu::GpuDetector`] runs the stages in order; images beyond
//! one GPU buffer run in tiles with the same result.
//!
//! ```
//! use optcorner::{Backend, CornerType, Detector, DetectorConfig};
//!
//! // A bright square on a dark ground: four corners, one of each quadrant type.
//! let image = image::GrayImage::from_fn(64, 64, |x, y| {
//!     let inside = (20..=44).contains(&x) && (20..=44).contains(&y);
//!     image::Luma([if inside { 200 } else { 50 }])
//! });
//! // Backend::Gpu runs the same on the GPU; the reference needs none.
//! let detector = Detector::new(DetectorConfig::default(), Backend::Reference)?;
//! let corners = detector.detect(&image)?;
//! assert_eq!(corners.len(), 4);
//! let top_left = corners.iter().find(|c| c.x < 32.0 && c.y < 32.0).unwrap();
//! assert_eq!(top_left.corner_type, CornerType::QuadrantIV); // bright side right and down
//! # Ok::<(), optcorner::Error>(())
//! ```

pub mod config;
pub mod corner;
pub mod corner_record;
pub mod error;
pub mod folder;
pub mod gpu;
pub mod image_file;
pub mod input;
pub mod knobs;
pub mod masks;
pub mod plane;
pub mod reference;
pub mod request;
pub mod roi;
pub mod shared;
pub mod symmetry;

// The shared modules keep their paths at the crate root (`optcorner::submask`
// and the others), which the API has always offered.
pub use shared::{canny_codes, refinement, submask};

/// The `image` crate that [`Detector::detect`] takes buffers of: a buffer of
/// another `image` version is another type, so callers use this one (or
/// depend on the same version).
pub use image;

pub use config::{CannyConfig, DetectorConfig, EdgeThresholds, EdgeThresholdsUsed};
pub use corner::{Corner, CornerAngle, ListCounts};
pub use error::{Error, NoAdapter};
pub use input::{AsGrayInput, Gray, GrayInput, Pixels};
pub use knobs::{Knob, KnobValue};
pub use masks::{ConeReference, CornerType};
pub use roi::Roi;
pub use symmetry::Symmetry;

// README's examples compile as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

pub use request::{Detection, Request, RunStats, StageTiming};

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
    Reference(Box<ReferenceDetector>),
}

/// A corner detector built once from a configuration and used for many images.
pub struct Detector {
    engine: Engine,
}

impl Detector {
    /// Validates `config` and, for [`Backend::Gpu`], opens the adapter and
    /// builds every pipeline.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new(config: DetectorConfig, backend: Backend) -> Result<Detector, Error> {
        pollster::block_on(Self::new_async(config, backend))
    }

    /// [`new`](Self::new), awaited: the browser's way (it may not block).
    pub async fn new_async(config: DetectorConfig, backend: Backend) -> Result<Detector, Error> {
        let engine = match backend {
            Backend::Gpu => Engine::Gpu(Box::new(GpuDetector::new_async(config).await?)),
            Backend::Reference => Engine::Reference(Box::new(ReferenceDetector::new(config)?)),
        };
        Ok(Detector { engine })
    }

    /// The detector's one detect, awaited: the corners of the request's
    /// image (within its region, if any), strongest first, with the
    /// thresholds the image ran with, the list's counts, how it was laid
    /// out and, for a timed request on the GPU, each stage's time. The
    /// blocking calls below wait for it; the browser awaits it.
    pub async fn detect_request_async(&self, request: &Request<'_>) -> Result<Detection, Error> {
        match &self.engine {
            Engine::Gpu(g) => g.detect_request_async(request).await,
            Engine::Reference(r) => r.detect_request(request),
        }
    }

    /// [`detect_request_async`](Self::detect_request_async) of `image`
    /// within `roi`, if given (see [`Request::within`]).
    pub async fn detect_async(
        &self,
        image: &impl AsGrayInput,
        roi: Option<&Roi<'_>>,
    ) -> Result<Detection, Error> {
        let request = Request::of(image).within_if(roi);
        self.detect_request_async(&request).await
    }

    /// The GPU adapter the detector runs on; `None` for
    /// [`Backend::Reference`].
    pub fn adapter(&self) -> Option<&gpu::AdapterSummary> {
        match &self.engine {
            Engine::Gpu(g) => Some(&g.context().summary),
            Engine::Reference(_) => None,
        }
    }

    pub fn backend(&self) -> Backend {
        match self.engine {
            Engine::Gpu(_) => Backend::Gpu,
            Engine::Reference(_) => Backend::Reference,
        }
    }

    /// Whether this detector's GPU device was lost ([`Error::DeviceLost`]):
    /// it fails every call from then on, and a new detector is needed.
    /// Never for [`Backend::Reference`].
    pub fn is_device_lost(&self) -> bool {
        match &self.engine {
            Engine::Gpu(g) => g.is_device_lost(),
            Engine::Reference(_) => false,
        }
    }

    /// Destroys the GPU device (`wgpu::Device::destroy`), so that the CLI's
    /// recovery tests meet wgpu's real device-loss path; nothing for the
    /// reference backend.
    #[cfg(feature = "test-hooks")]
    #[doc(hidden)]
    pub fn destroy_gpu_device_for_tests(&self) {
        if let Engine::Gpu(g) = &self.engine {
            g.context().device.destroy();
        }
    }

    pub fn config(&self) -> &DetectorConfig {
        match &self.engine {
            Engine::Gpu(g) => g.config(),
            Engine::Reference(r) => r.config(),
        }
    }
}

/// The blocking calls, each [`Detector::detect_request`] of the request it
/// names.
#[cfg(not(target_arch = "wasm32"))]
impl Detector {
    /// [`detect_request_async`](Self::detect_request_async), waited for.
    pub fn detect_request(&self, request: &Request<'_>) -> Result<Detection, Error> {
        pollster::block_on(self.detect_request_async(request))
    }

    /// The corners of a grayscale image (`u8`, `u16` or `f32`), strongest
    /// first, then top to bottom and left to right.
    pub fn detect(&self, image: &impl AsGrayInput) -> Result<Vec<Corner>, Error> {
        Ok(self.detect_request(&Request::of(image))?.corners)
    }

    /// [`detect`](Self::detect), and the Canny thresholds the image ran
    /// with: with them as [`EdgeThresholds::Absolute`] the run repeats.
    pub fn detect_with_thresholds(
        &self,
        image: &impl AsGrayInput,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed), Error> {
        let d = self.detect_request(&Request::of(image))?;
        Ok((d.corners, d.thresholds))
    }

    /// [`detect_with_thresholds`](Self::detect_with_thresholds), and how
    /// long the list was before each of its last cuts and what ended it
    /// (see [`ListCounts`]).
    pub fn detect_with_counts(
        &self,
        image: &impl AsGrayInput,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed, ListCounts), Error> {
        let d = self.detect_request(&Request::of(image))?;
        Ok((d.corners, d.thresholds, d.counts))
    }

    /// [`detect_with_counts`](Self::detect_with_counts) within a region of
    /// interest (see [`detect_masked`](Self::detect_masked)).
    pub fn detect_masked_with_counts<'m>(
        &self,
        image: &impl AsGrayInput,
        roi: impl Into<Roi<'m>>,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed, ListCounts), Error> {
        let roi = roi.into();
        let d = self.detect_request(&Request::of(image).within(&roi))?;
        Ok((d.corners, d.thresholds, d.counts))
    }

    /// [`detect`](Self::detect) within a region of interest of the image's
    /// size (a [`Roi`], or a `&GrayImage`; nonzero allows): see
    /// [`Request::within`]. A region of another size is
    /// [`Error::RoiSize`].
    pub fn detect_masked<'m>(
        &self,
        image: &impl AsGrayInput,
        roi: impl Into<Roi<'m>>,
    ) -> Result<Vec<Corner>, Error> {
        Ok(self.detect_masked_with_counts(image, roi)?.0)
    }

    /// [`detect_masked`](Self::detect_masked), and the Canny thresholds
    /// the image ran with (over the whole image: the region chooses where
    /// corners are reported, not which pixels make edges).
    pub fn detect_masked_with_thresholds<'m>(
        &self,
        image: &impl AsGrayInput,
        roi: impl Into<Roi<'m>>,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed), Error> {
        let (corners, used, _) = self.detect_masked_with_counts(image, roi)?;
        Ok((corners, used))
    }
}
