//! What runs the stages over one plane (the whole image, or a tile of it):
//! the device, the configuration, the built stages, the edge statistics kept
//! across runs and the kept buffers. A whole-image run records the stages of
//! [`Stage::ORDER`] into one submit and reads its results back once;
//! [`super::tiling`] records the same stages in phases through the same
//! calls, and [`super::detector`] chooses between the two.

use std::sync::Mutex;

use super::context::GpuContext;
use super::params::{InputFormat, Params, Placement};
use super::recorder::{Recorder, StageEncoder};
use super::resources::{too_large, CornerRecord, EdgeStatistics, ReadBackLayout};
#[cfg(feature = "stage-snapshots")]
use super::snapshot::GpuStages;
use super::snapshot::Snapshots;
use super::stages::{SizedResources, Stage, Stages};
use crate::config::{DetectorConfig, EdgeThresholds, EdgeThresholdsUsed};
use crate::corner::{merge_and_sort, Corner, CornerAngle};
use crate::error::Error;
use crate::input::{GrayInput, Pixels};
use crate::masks::CornerType;
#[cfg(feature = "stage-snapshots")]
use crate::request::Request;
use crate::request::StageTiming;
use crate::roi::Roi;

/// Hysteresis passes recorded ahead in a run's one submit; those after the
/// fixed point do next to nothing. A run whose last pass still changed
/// something goes on from the host (and repeats the stages after
/// hysteresis). The astronaut and brick photographs at 1920×1080, and the
/// camera at 512×512, reach it in 3 passes and a fourth that changes
/// nothing; 12 is what three batches of four passes were before.
const HYSTERESIS_PASSES_AHEAD: usize = 12;

/// The stages built for one configuration on one device, and the buffers
/// they run on, kept and reused for every plane that fits them.
pub(super) struct Runner {
    context: GpuContext,
    config: DetectorConfig,
    stages: Stages,
    statistics: EdgeStatistics,
    sized: Mutex<Option<SizedResources>>,
}

#[derive(Clone, Copy, Default)]
pub(super) struct RunMode<'a> {
    pub profile: bool,
    /// For the stage tests: poison the intermediate buffers first, and keep
    /// the planes later stages overwrite (without the `stage-snapshots`
    /// feature no value of it exists).
    pub snapshots: Option<&'a Snapshots>,
}

/// Which candidates a run lists: all that pass (tiles), or, with
/// `max_corners`, those at or above the cut of `shared::strongest`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Selection {
    All,
    Strongest,
}

impl Runner {
    /// Builds every stage this configuration runs (pipelines once, from the
    /// pipeline cache where the device keeps one).
    pub(super) fn new(context: GpuContext, config: DetectorConfig) -> Result<Runner, Error> {
        config.validate()?;
        let stages = Stages::new(&context, &config);
        context.save_pipeline_cache();
        let statistics = EdgeStatistics::new(&context);
        context.take_error()?;
        Ok(Runner {
            context,
            config,
            stages,
            statistics,
            sized: Mutex::new(None),
        })
    }

    pub(super) fn context(&self) -> &GpuContext {
        &self.context
    }

    pub(super) fn config(&self) -> &DetectorConfig {
        &self.config
    }

    /// Buffers for a `width × height` plane, held until the guard goes: the
    /// kept ones if they fit, else new ones, grown to cover earlier sizes
    /// too when the adapter allows.
    pub(super) fn resources(&self, width: u32, height: u32) -> Result<Resources<'_>, Error> {
        if let Some(reason) = too_large(&self.context, &self.config, width, height) {
            return Err(Error::ImageTooLarge {
                width,
                height,
                reason,
            });
        }
        let mut guard = self.sized.lock().unwrap_or_else(|p| p.into_inner());
        if !guard.as_ref().is_some_and(|s| s.fits(width, height)) {
            let (mut w, mut h) = (width, height);
            if let Some(old) = guard.as_ref() {
                let (gw, gh) = (
                    old.capacity_width.max(width),
                    old.capacity_height.max(height),
                );
                if too_large(&self.context, &self.config, gw, gh).is_none() {
                    (w, h) = (gw, gh);
                }
            }
            *guard = None;
            *guard = Some(SizedResources::new(
                &self.context,
                &self.stages,
                &self.config,
                &self.statistics,
                w,
                h,
            )?);
        }
        Ok(Resources(guard))
    }

    pub(super) async fn run(
        &self,
        s: &SizedResources,
        input: &GrayInput<'_>,
        roi: Option<&Roi<'_>>,
        mode: RunMode<'_>,
    ) -> Result<RunOutput, Error> {
        if let Some(snapshots) = mode.snapshots {
            snapshots.poison(&self.context, s, &self.statistics);
        }
        let at = Placement::whole(input.width, input.height);
        let roi_data = roi.map(|r| r.data());
        let (pixels, scale) = (input.pixels, input.scale());
        self.upload(s, &at, pixels, scale, roi_data, Selection::Strongest);
        let mut rec = Recorder::new(&self.context, mode.profile);
        self.start_edge_statistics(&mut rec).await?;
        for stage in self.stages_where(|_| true) {
            self.stages
                .record(stage, &mut rec, s, &at, HYSTERESIS_PASSES_AHEAD)
                .await?;
            if let Some(snapshots) = mode.snapshots {
                snapshots.keep_after(stage, &mut rec, s, &at).await?;
            }
        }
        let mut results = self.read_results(&mut rec, s).await?;
        if results.hysteresis_changed {
            // Hysteresis needed more passes than were recorded: finish it,
            // then run again what comes after it.
            self.hysteresis_to_fixed_point(&mut rec, s, &at).await?;
            self.record_where(&mut rec, s, &at, |s| s.after(Stage::Hysteresis))
                .await?;
            results = self.read_results(&mut rec, s).await?;
        }
        Ok(RunOutput {
            corners: listed(results.corners, roi),
            thresholds: results.thresholds,
            timings: rec.finish().await?,
            strongest_only: results.cut > 0.0,
        })
    }

    /// After a [`run`](Self::run) of the same plane that listed only the
    /// strongest candidates: the stages after the cut again with the cut
    /// cleared, every candidate listed, gated, selected and refined (the
    /// fallback of `shared::strongest`). Its corners, as `run` gives them,
    /// and its timings.
    pub(super) async fn list_every_candidate(
        &self,
        s: &SizedResources,
        input: &GrayInput<'_>,
        roi: Option<&Roi<'_>>,
        profile: bool,
    ) -> Result<(Vec<Corner>, Vec<StageTiming>), Error> {
        let at = Placement::whole(input.width, input.height);
        self.clear_cut(s);
        let mut rec = Recorder::new(&self.context, profile);
        self.record_where(&mut rec, s, &at, |s| s.after(Stage::Strongest))
            .await?;
        let corners = listed(self.read_results(&mut rec, s).await?.corners, roi);
        Ok((corners, rec.finish().await?))
    }

    /// The stages this configuration runs that `keep` keeps, in their order.
    pub(super) fn stages_where<F: Fn(Stage) -> bool>(
        &self,
        keep: F,
    ) -> impl Iterator<Item = Stage> + use<'_, F> {
        Stage::ORDER
            .into_iter()
            .filter(move |&s| s.runs_with(&self.config) && keep(s))
    }

    /// Records the stages this configuration runs that `keep` keeps.
    pub(super) async fn record_where(
        &self,
        rec: &mut Recorder<'_>,
        s: &SizedResources,
        at: &Placement,
        keep: impl Fn(Stage) -> bool,
    ) -> Result<(), Error> {
        for stage in self.stages_where(keep) {
            self.stages.record(stage, rec, s, at, 0).await?;
        }
        Ok(())
    }

    /// Writes this run's uniform, the plane's pixels as they are stored,
    /// and its region of interest, if any (a byte a pixel, over the plane).
    pub(super) fn upload(
        &self,
        s: &SizedResources,
        at: &Placement,
        pixels: Pixels,
        scale: f64,
        roi: Option<&[u8]>,
        selection: Selection,
    ) {
        let (format, bytes): (u32, &[u8]) = match pixels {
            Pixels::U8(p) => (0, p),
            Pixels::U16(p) => (1, bytemuck::cast_slice(p)),
            Pixels::F32(p) => (2, bytemuck::cast_slice(p)),
        };
        let input = InputFormat {
            format,
            scale: scale as f32,
        };
        self.write_params(s, at, input, roi.is_some(), selection);
        let queue = &self.context.queue;
        write_padded(queue, &s.words, bytes);
        if let Some(roi) = roi {
            write_padded(queue, &s.roi, roi);
        }
    }

    pub(super) fn write_params(
        &self,
        s: &SizedResources,
        at: &Placement,
        input: InputFormat,
        masked: bool,
        selection: Selection,
    ) {
        let wanted = match selection {
            Selection::All => 0,
            Selection::Strongest => crate::shared::strongest::wanted(&self.config),
        };
        let params = Params::new(&self.config, at, input, masked, s.corner_capacity, wanted);
        s.write_params(&self.context.queue, &params);
        if wanted == 0 {
            // No strongest stage runs to write a cut.
            self.clear_cut(s);
        }
    }

    /// Candidates are listed whatever their response.
    fn clear_cut(&self, s: &SizedResources) {
        self.context
            .queue
            .write_buffer(&s.cut, 0, &0f32.to_le_bytes());
    }

    /// Canny's thresholds for an image start from an empty histogram (the
    /// adaptive rule, and the evidence floor), or are written by the host
    /// (absolute ones).
    pub(super) async fn start_edge_statistics(&self, rec: &mut Recorder<'_>) -> Result<(), Error> {
        if let EdgeThresholds::Absolute { low, high } = self.config.canny.thresholds {
            let values = [low as f32, high as f32, 0.0, 0.0];
            let bytes = bytemuck::cast_slice(&values);
            self.context
                .queue
                .write_buffer(&self.statistics.thresholds, 0, bytes);
        }
        if Stage::GradientHistogram.runs_with(&self.config) {
            rec.stage(Stage::GradientHistogram.name(), |e| {
                e.encoder.clear_buffer(&self.statistics.histogram, 0, None);
            })
            .await?;
        }
        Ok(())
    }

    /// Hysteresis to its fixed point, a few passes at a time, reading the
    /// `changed` flag after each few: for tiles, and for a run whose passes
    /// recorded ahead did not reach it. It lists the weak pixels again
    /// first: a tile's classes come from the host, and in a run the
    /// candidates have taken their list's place.
    pub(super) async fn hysteresis_to_fixed_point(
        &self,
        rec: &mut Recorder<'_>,
        s: &SizedResources,
        at: &Placement,
    ) -> Result<(), Error> {
        self.stages.record_hysteresis_from_edges(rec, s, at).await?;
        loop {
            rec.flush().await?;
            let changed: Vec<u32> = self.context.read(&s.changed, 0, 4).await?;
            if changed[0] == 0 {
                return Ok(());
            }
            self.stages.record_hysteresis_passes(rec, s).await?;
        }
    }

    /// Copies a run's results into the read-back buffer, submits all that
    /// is recorded and reads them: a run's one read-back.
    pub(super) async fn read_results(
        &self,
        rec: &mut Recorder<'_>,
        s: &SizedResources,
    ) -> Result<RunResults, Error> {
        let capacity = s.corner_capacity as u64;
        let with_angles = self.config.refine_radius > 0;
        rec.stage("read back", |e| {
            let copy = |e: &mut StageEncoder, from: &wgpu::Buffer, to: u64, bytes: u64| {
                e.encoder
                    .copy_buffer_to_buffer(from, 0, &s.read_back, to, bytes)
            };
            copy(e, &s.count, ReadBackLayout::COUNT, 4);
            copy(e, &s.changed, ReadBackLayout::CHANGED, 4);
            copy(e, &s.cut, ReadBackLayout::CUT, 4);
            copy(
                e,
                &self.statistics.thresholds,
                ReadBackLayout::THRESHOLDS,
                16,
            );
            copy(e, &s.corners, ReadBackLayout::CORNERS, capacity * 16);
            if with_angles {
                let angles = ReadBackLayout::angles(s.corner_capacity);
                copy(e, &s.angles, angles, capacity * 8);
            }
        })
        .await?;
        rec.flush().await?;
        let mapped = self
            .context
            .map_read_with(&s.read_back, s.read_back.size(), |bytes| {
                self.parse_results(bytes, s.corner_capacity)
            });
        rec.host("map read-back", async { mapped.await? }).await
    }

    /// A run's results from the read-back buffer, read where it is mapped
    /// (it holds the whole corner capacity; only the listed corners are
    /// read).
    fn parse_results(&self, bytes: &[u8], corner_capacity: u32) -> Result<RunResults, Error> {
        let with_angles = self.config.refine_radius > 0;
        let at = |offset: u64, len: u64| &bytes[offset as usize..(offset + len) as usize];
        let word = |offset: u64| u32::from_le_bytes(at(offset, 4).try_into().expect("4 bytes"));
        let kept = word(ReadBackLayout::COUNT).min(corner_capacity) as u64;
        let records: &[CornerRecord] = bytemuck::cast_slice(at(ReadBackLayout::CORNERS, kept * 16));
        let angles: &[[f32; 2]] = if with_angles {
            bytemuck::cast_slice(at(ReadBackLayout::angles(corner_capacity), kept * 8))
        } else {
            &[]
        };
        let corners = records
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let corner_type = CornerType::from_number(r.corner_type).ok_or_else(|| {
                    Error::Gpu(format!("corner type {} out of range", r.corner_type))
                })?;
                let angle = angles.get(i).filter(|a| a[0] >= 0.0).map(|a| CornerAngle {
                    opening_degrees: a[0],
                    bisector_degrees: a[1],
                });
                Ok(Corner {
                    x: r.x,
                    y: r.y,
                    response: r.response,
                    corner_type,
                    angle,
                })
            })
            .collect::<Result<Vec<Corner>, Error>>()?;
        let thresholds: &[f32] = bytemuck::cast_slice(at(ReadBackLayout::THRESHOLDS, 16));
        Ok(RunResults {
            corners,
            thresholds: self.thresholds_used(thresholds),
            hysteresis_changed: Stage::Hysteresis.runs_with(&self.config)
                && word(ReadBackLayout::CHANGED) != 0,
            cut: f32::from_bits(word(ReadBackLayout::CUT)),
        })
    }

    /// The thresholds this image ran with, as the GPU holds them.
    pub(super) async fn read_thresholds(&self) -> Result<EdgeThresholdsUsed, Error> {
        let t: Vec<f32> = self
            .context
            .read(&self.statistics.thresholds, 0, 16)
            .await?;
        Ok(self.thresholds_used(&t))
    }

    /// `(low, high, noise level, 0)` as `edge_thresholds.wgsl` writes them.
    fn thresholds_used(&self, t: &[f32]) -> EdgeThresholdsUsed {
        let adaptive = matches!(
            self.config.canny.thresholds,
            EdgeThresholds::Adaptive { .. }
        );
        EdgeThresholdsUsed {
            low: t[0] as f64,
            high: t[1] as f64,
            noise_level: adaptive.then_some(t[2] as f64),
        }
    }
}

/// The runner's kept buffers, held for one run (or tile).
pub(super) struct Resources<'a>(std::sync::MutexGuard<'a, Option<SizedResources>>);

impl std::ops::Deref for Resources<'_> {
    type Target = SizedResources;

    fn deref(&self) -> &SizedResources {
        self.0
            .as_ref()
            .expect("resources are made before they are handed out")
    }
}

/// What a run reads back.
pub(super) struct RunResults {
    /// The compacted corner list, unsorted.
    pub corners: Vec<Corner>,
    pub thresholds: EdgeThresholdsUsed,
    /// Whether hysteresis's last pass still changed something.
    pub hysteresis_changed: bool,
    /// The cut below which candidates were not listed (0: none).
    pub cut: f32,
}

/// What a run gives: its corners, merged, sorted and within the region of
/// interest, before the list's last cut.
pub(super) struct RunOutput {
    pub corners: Vec<Corner>,
    pub thresholds: EdgeThresholdsUsed,
    pub timings: Vec<StageTiming>,
    /// Whether only the candidates at or above the strongest cut were
    /// listed (`shared::strongest`): the weaker ones were not counted.
    pub strongest_only: bool,
}

/// A run's corners (or a tiled image's, all its tiles') as both backends
/// list them: coincident ones merged, sorted, within the region of
/// interest.
pub(super) fn listed(mut corners: Vec<Corner>, roi: Option<&Roi<'_>>) -> Vec<Corner> {
    merge_and_sort(&mut corners);
    if let Some(roi) = roi {
        roi.retain_allowed(&mut corners);
    }
    corners
}

/// Writes `bytes` at the start of `buffer`, the last word padded with 0:
/// buffer writes must be a multiple of 4 bytes.
fn write_padded(queue: &wgpu::Queue, buffer: &wgpu::Buffer, bytes: &[u8]) {
    let whole = bytes.len() / 4 * 4;
    if whole > 0 {
        queue.write_buffer(buffer, 0, &bytes[..whole]);
    }
    if whole < bytes.len() {
        let mut tail = [0u8; 4];
        tail[..bytes.len() - whole].copy_from_slice(&bytes[whole..]);
        queue.write_buffer(buffer, whole as u64, &tail);
    }
}

/// The stage tests' run (the snapshots are in `snapshot.rs`).
#[cfg(feature = "stage-snapshots")]
impl Runner {
    /// Runs every stage on an image that fits in one piece, with all
    /// intermediate buffers first filled with `0xFFFFFFFF` (NaN as f32), then
    /// reads every one back; the corners are those the region keeps.
    pub(super) fn run_stages(
        &self,
        input: &GrayInput,
        roi: Option<&Roi>,
    ) -> Result<GpuStages, Error> {
        self.context.check_lost()?;
        Request::new(*input).within_if(roi).check()?;
        let s = &*self.resources(input.width, input.height)?;
        let snapshots = Snapshots::new(&self.context, s);
        let mode = RunMode {
            snapshots: Some(&snapshots),
            ..RunMode::default()
        };
        let ran = pollster::block_on(self.run(s, input, roi, mode))?;
        let (corners, used) = (ran.corners, ran.thresholds);
        let size = (input.width as usize, input.height as usize);
        let histogram = if Stage::GradientHistogram.runs_with(&self.config) {
            pollster::block_on(self.context.read(
                &self.statistics.histogram,
                0,
                self.statistics.histogram.size(),
            ))?
        } else {
            Vec::new()
        };
        GpuStages::read(
            &self.context,
            s,
            &snapshots,
            size,
            corners,
            (histogram, used),
        )
    }
}
