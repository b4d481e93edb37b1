//! The GPU detector: its public calls, each one request
//! ([`GpuDetector::detect_request_async`]) run in one piece
//! ([`super::run`]: decode → sub-mask passes and their combination (§6–7) →
//! Canny's gradient and thresholds → corner evidence → maximum → Canny's
//! suppression and hysteresis → candidates, gating, selection (§7) →
//! refinement, in one submit) or, where the image is larger than one
//! plane, in tiles ([`super::tiling`]), then cut by the list's spacing and
//! `max_corners` on the host.

use super::context::GpuContext;
use super::resources::too_large;
use super::run::{RunMode, Runner};
#[cfg(feature = "stage-snapshots")]
use super::snapshot::GpuStages;
use super::tiling;
use crate::config::DetectorConfig;
use crate::corner::keep_strongest;
use crate::error::Error;
use crate::input::GrayInput;
use crate::request::{Detection, Request, RunStats};
use crate::roi::Roi;
// What only the blocking calls name (the browser has none).
#[cfg(not(target_arch = "wasm32"))]
use crate::config::EdgeThresholdsUsed;
#[cfg(not(target_arch = "wasm32"))]
use crate::corner::Corner;
#[cfg(not(target_arch = "wasm32"))]
use crate::request::StageTiming;

/// The detector on a GPU. Pipelines are built once; buffers are kept and
/// reused for every image (or tile) that fits them.
pub struct GpuDetector {
    runner: Runner,
}

impl GpuDetector {
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new(config: DetectorConfig) -> Result<GpuDetector, Error> {
        Self::with_context(GpuContext::new()?, config)
    }

    /// [`new`](Self::new), awaited (the browser's way).
    pub async fn new_async(config: DetectorConfig) -> Result<GpuDetector, Error> {
        Self::with_context(GpuContext::new_async().await?, config)
    }

    pub fn with_context(context: GpuContext, config: DetectorConfig) -> Result<GpuDetector, Error> {
        let runner = Runner::new(context, config)?;
        Ok(GpuDetector { runner })
    }

    pub fn config(&self) -> &DetectorConfig {
        self.runner.config()
    }

    pub fn context(&self) -> &GpuContext {
        self.runner.context()
    }

    /// Whether this detector's device was lost: every call now fails with
    /// [`Error::DeviceLost`], and only a new detector runs again.
    pub fn is_device_lost(&self) -> bool {
        self.context().is_lost()
    }

    /// Whether a `width × height` image runs in tiles: when `tile_size` is
    /// set, or when its planes exceed what the adapter binds.
    pub fn runs_in_tiles(&self, width: u32, height: u32) -> bool {
        let config = self.config();
        config.tile_size.is_some() || too_large(self.context(), config, width, height).is_some()
    }
}

/// The blocking calls, each [`GpuDetector::detect_request`] for the
/// request they make, cut to what it asks (the browser has only the
/// awaited one).
#[cfg(not(target_arch = "wasm32"))]
impl GpuDetector {
    /// Corners of `input`, strongest first, at most `max_corners`. Images
    /// larger than the adapter can bind (or than `tile_size`) run in tiles,
    /// with the same result.
    pub fn detect(&self, input: &GrayInput) -> Result<Vec<Corner>, Error> {
        Ok(self.detect_request(&Request::new(*input))?.corners)
    }

    /// Like [`detect`](Self::detect), also saying how the image was laid out.
    pub fn detect_with_stats(&self, input: &GrayInput) -> Result<(Vec<Corner>, RunStats), Error> {
        let d = self.detect_request(&Request::new(*input))?;
        Ok((d.corners, d.stats))
    }

    /// Like [`detect`](Self::detect), also giving the edge thresholds the
    /// image was run with.
    pub fn detect_with_thresholds(
        &self,
        input: &GrayInput<'_>,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed), Error> {
        let d = self.detect_request(&Request::new(*input))?;
        Ok((d.corners, d.thresholds))
    }

    /// [`detect`](Self::detect) within a region of interest of the image's
    /// size (see [`Request::within`]): no corner where it is 0.
    pub fn detect_masked(&self, input: &GrayInput<'_>, roi: &Roi) -> Result<Vec<Corner>, Error> {
        Ok(self
            .detect_request(&Request::new(*input).within(roi))?
            .corners)
    }

    /// [`detect_with_thresholds`](Self::detect_with_thresholds) within a
    /// region of interest, in tiles too.
    pub fn detect_masked_with_thresholds(
        &self,
        input: &GrayInput<'_>,
        roi: &Roi,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed), Error> {
        let d = self.detect_request(&Request::new(*input).within(roi))?;
        Ok((d.corners, d.thresholds))
    }

    /// [`detect_with_stats`](Self::detect_with_stats) within a region of
    /// interest.
    pub fn detect_masked_with_stats(
        &self,
        input: &GrayInput<'_>,
        roi: &Roi,
    ) -> Result<(Vec<Corner>, RunStats), Error> {
        let d = self.detect_request(&Request::new(*input).within(roi))?;
        Ok((d.corners, d.stats))
    }

    /// [`detect_with_thresholds`](Self::detect_with_thresholds) within a
    /// region of interest if given, and how many corners each of the
    /// list's last cuts kept.
    pub fn detect_counted(
        &self,
        input: &GrayInput<'_>,
        roi: Option<&Roi<'_>>,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed, crate::corner::ListCounts), Error> {
        let d = self.detect_request(&Request::new(*input).within_if(roi))?;
        Ok((d.corners, d.thresholds, d.counts))
    }

    /// Like [`detect`](Self::detect), with each stage submitted on its own
    /// and timed where the image runs in one piece (a
    /// [timed](Request::timed) request).
    pub fn detect_profiled(
        &self,
        input: &GrayInput<'_>,
    ) -> Result<(Vec<Corner>, Vec<StageTiming>), Error> {
        let d = self.detect_request(&Request::new(*input).timed())?;
        Ok((d.corners, d.timings))
    }

    /// [`detect_request_async`](Self::detect_request_async), waited for.
    pub fn detect_request(&self, request: &Request<'_>) -> Result<Detection, Error> {
        pollster::block_on(self.detect_request_async(request))
    }
}

impl GpuDetector {
    /// The detector's one detect: the corners of the request's image
    /// (within its region, if any), strongest first, at most
    /// `max_corners`, with what the run used and counted. The blocking
    /// calls wait for this; the browser awaits it.
    pub async fn detect_request_async(&self, request: &Request<'_>) -> Result<Detection, Error> {
        self.context().check_lost()?;
        request.check()?;
        let (runner, config) = (&self.runner, self.config());
        let (input, roi) = (request.image(), request.roi());
        if self.runs_in_tiles(input.width, input.height) {
            let (mut corners, stats, thresholds) = tiling::detect_tiled(runner, input, roi).await?;
            let counts = keep_strongest(&mut corners, config);
            return Ok(Detection {
                corners,
                stats,
                thresholds,
                counts,
                timings: Vec::new(),
            });
        }
        let s = runner.resources(input.width, input.height)?;
        let mode = RunMode {
            profile: request.is_timed(),
            ..RunMode::default()
        };
        let ran = runner.run(&s, input, roi, mode).await?;
        let (mut corners, mut timings) = (ran.corners, ran.timings);
        let mut counts = keep_strongest(&mut corners, config);
        if ran.strongest_only {
            if config
                .max_corners
                .is_some_and(|asked| counts.listed < asked)
            {
                // The strongest candidates left fewer corners than asked
                // for after the list's cut: list, gate, select and refine
                // them all.
                let (all, more) = runner
                    .list_every_candidate(&s, input, roi, mode.profile)
                    .await?;
                corners = all;
                counts = keep_strongest(&mut corners, config);
                timings.extend(more);
            } else {
                // Weaker candidates were left out, so `max_corners` ended
                // the list even where all those counted were listed.
                counts.limit = "max_corners";
            }
        }
        Ok(Detection {
            corners,
            stats: RunStats::WHOLE,
            thresholds: ran.thresholds,
            counts,
            timings,
        })
    }

    /// [`detect_request_async`](Self::detect_request_async) of `input`
    /// within `roi` if given.
    pub async fn detect_async(
        &self,
        input: &GrayInput<'_>,
        roi: Option<&Roi<'_>>,
    ) -> Result<Detection, Error> {
        self.detect_request_async(&Request::new(*input).within_if(roi))
            .await
    }
}

/// The stage tests' runs.
#[cfg(feature = "stage-snapshots")]
impl GpuDetector {
    /// Runs every stage on an image that fits in one piece, with all
    /// intermediate buffers first filled with `0xFFFFFFFF` (NaN as f32), then
    /// reads every one back.
    pub fn run_stages(&self, input: &GrayInput) -> Result<GpuStages, Error> {
        self.runner.run_stages(input, None)
    }

    /// [`run_stages`](Self::run_stages) within a region of interest; the
    /// corners are those the region keeps.
    pub fn run_stages_masked(&self, input: &GrayInput, roi: &Roi) -> Result<GpuStages, Error> {
        self.runner.run_stages(input, Some(roi))
    }
}
