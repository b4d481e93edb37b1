//! One detect call, as every backend takes it: the image, a region of
//! interest if any, and whether to time the stages; and what every backend
//! gives back for it. Each backend writes its detect once, over a
//! [`Request`]; the other detect methods are thin wrappers that build one.
//!
//! ```
//! use optcorner::{Backend, Detector, DetectorConfig, Request, Roi};
//!
//! let image = image::GrayImage::from_fn(64, 64, |x, y| {
//!     let inside = (20..=44).contains(&x) && (20..=44).contains(&y);
//!     image::Luma([if inside { 200 } else { 50 }])
//! });
//! // Corners only in the left half.
//! let left = image::GrayImage::from_fn(64, 64, |x, _| image::Luma([(x < 32) as u8]));
//! let roi = Roi::from(&left);
//! let detector = Detector::new(DetectorConfig::default(), Backend::Reference)?;
//! let found = detector.detect_request(&Request::of(&image).within(&roi))?;
//! assert_eq!(found.corners.len(), 2);
//! assert!(found.corners.iter().all(|c| c.x < 32.0));
//! assert_eq!(found.counts.listed, 2);
//! # Ok::<(), optcorner::Error>(())
//! ```

use crate::config::EdgeThresholdsUsed;
use crate::corner::{Corner, ListCounts};
use crate::error::Error;
use crate::input::{AsGrayInput, GrayInput};
use crate::roi::Roi;

/// What one detect call asks for.
#[derive(Clone, Copy, Debug)]
pub struct Request<'a> {
    image: GrayInput<'a>,
    roi: Option<&'a Roi<'a>>,
    timed: bool,
}

impl<'a> Request<'a> {
    /// The corners of `image`, untimed, over the whole image.
    pub fn new(image: GrayInput<'a>) -> Request<'a> {
        Request {
            image,
            roi: None,
            timed: false,
        }
    }

    /// [`new`](Self::new) from any grey image (`u8`, `u16` or `f32`).
    pub fn of(image: &'a impl AsGrayInput) -> Request<'a> {
        Request::new(image.as_gray_input())
    }

    /// Within a region of interest of the image's size: no corner is
    /// reported where it is 0, the relative threshold's maximum is taken
    /// over allowed pixels, and masked pixels do not suppress allowed ones
    /// (as OpenCV's `goodFeaturesToTrack` treats its mask).
    pub fn within(self, roi: &'a Roi<'a>) -> Request<'a> {
        Request {
            roi: Some(roi),
            ..self
        }
    }

    /// [`within`](Self::within) where a region is given.
    pub fn within_if(self, roi: Option<&'a Roi<'a>>) -> Request<'a> {
        Request { roi, ..self }
    }

    /// With each GPU stage submitted on its own and timed
    /// ([`Detection::timings`]): slower, for profiling.
    pub fn timed(self) -> Request<'a> {
        Request {
            timed: true,
            ..self
        }
    }

    pub fn image(&self) -> &GrayInput<'a> {
        &self.image
    }

    pub fn roi(&self) -> Option<&'a Roi<'a>> {
        self.roi
    }

    pub fn is_timed(&self) -> bool {
        self.timed
    }

    /// What every backend refuses before it starts: an empty image
    /// ([`Error::EmptyImage`]), a region of another size
    /// ([`Error::RoiSize`]).
    pub(crate) fn check(&self) -> Result<(), Error> {
        let (width, height) = (self.image.width, self.image.height);
        if width == 0 || height == 0 {
            return Err(Error::EmptyImage { width, height });
        }
        if let Some(roi) = self.roi {
            roi.check_size(width, height)?;
        }
        Ok(())
    }
}

/// What one detect call found, and what it used and counted on the way.
#[derive(Clone, Debug)]
pub struct Detection {
    /// Strongest first, at most `max_corners`.
    pub corners: Vec<Corner>,
    /// How the image was laid out.
    pub stats: RunStats,
    /// The edge thresholds the image ran with.
    pub thresholds: EdgeThresholdsUsed,
    /// How many corners each of the list's last cuts kept.
    pub counts: ListCounts,
    /// For a [timed](Request::timed) request on the GPU of an image that
    /// runs in one piece, each stage's time; empty otherwise.
    pub timings: Vec<StageTiming>,
}

/// How a detect call laid an image out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunStats {
    /// The tiles the image ran in; 1 when it ran in one piece.
    pub tiles: usize,
    /// The side of the tiles' cores in pixels, when it ran in tiles.
    pub tile_core: Option<u32>,
}

impl RunStats {
    /// An image that ran in one piece.
    pub const WHOLE: RunStats = RunStats {
        tiles: 1,
        tile_core: None,
    };
}

/// The time of one stage in a timed run.
#[derive(Clone, Debug)]
pub struct StageTiming {
    pub stage: &'static str,
    /// Wall time around the stage's submit and wait, in milliseconds.
    pub wall_ms: f64,
    /// GPU time from the first pass's start to the last pass's end, where the
    /// adapter has timestamp queries. A stage of several submits (hysteresis)
    /// includes the gaps between them.
    pub gpu_ms: Option<f64>,
}
