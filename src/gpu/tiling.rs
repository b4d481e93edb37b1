//! Images larger than one GPU buffer, in tiles, with the untiled result.
//!
//! Every stage but two is local: a corner decision at a pixel depends on the
//! image within [`DetectorConfig::reach`] of it. A tile therefore runs on its
//! core plus an apron that wide, and keeps only its core. The two global
//! steps are done across tiles:
//!
//! 1. each tile computes its core's Canny edge classes and cornerness
//!    maximum; the maxima reduce to the global one, and the classes go to
//!    one plane on the host (a byte a pixel);
//! 2. hysteresis runs tile by tile (core plus a one-pixel halo) on that plane
//!    until no tile changes: the same fixed point as in one piece (where no
//!    gate reads the edges, neither the classes nor hysteresis are
//!    computed);
//! 3. each tile recomputes its cornerness and gradient, takes its edges from
//!    the plane and the global maximum, and gates and selects its core, with
//!    ties broken by position in the whole image.
//!
//! A region of interest is cropped with the pixels: the maximum of step 1
//! is over each core's allowed pixels, step 3 gates with it, and the
//! refined corners it forbids are dropped from the merged list. The list's
//! spacing after refinement (`corner::keep_strongest`) is global too, and
//! runs on the host over the merged list, as it does over an untiled one;
//! with `max_corners` it is also the only cut: tiles list every candidate,
//! where a run in one piece lists only the strongest
//! (`shared::strongest`), whose cut would be the whole image's.
//!
//! [`DetectorConfig::reach`]: crate::DetectorConfig::reach

use super::params::{InputFormat, Placement};
use super::recorder::Recorder;
use super::resources::{largest_buffer, too_large};
use super::run::{listed, Resources, Runner, Selection};
use super::stages::Stage;
use crate::config::EdgeThresholdsUsed;
use crate::corner::Corner;
use crate::error::Error;
use crate::input::{AsGrayInput, GrayInput};
use crate::request::RunStats;
use crate::roi::Roi;

/// The largest tile core chosen automatically: on CPU drivers device memory
/// is host memory, and a plane costs about 50 bytes a pixel there (the
/// CLI's peak RSS on a 1920×1080 photograph, less that on a 320×240 one).
const MAX_AUTO_CORE: u32 = 1024;

/// A rectangle `[x0, x1) × [y0, y1)` of the image.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rect {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

impl Rect {
    fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Grown by `by` on every side, clipped to a `width × height` image.
    fn grown(&self, by: u32, width: u32, height: u32) -> Rect {
        Rect {
            x0: self.x0.saturating_sub(by),
            y0: self.y0.saturating_sub(by),
            x1: (self.x1 + by).min(width),
            y1: (self.y1 + by).min(height),
        }
    }

    /// Where a run over `self` sits, listing corners of `core` only.
    fn placement(&self, core: &Rect, width: u32, height: u32) -> Placement {
        Placement {
            width: self.width(),
            height: self.height(),
            origin_x: self.x0,
            origin_y: self.y0,
            image_width: width,
            image_height: height,
            core: [
                core.x0 - self.x0,
                core.y0 - self.y0,
                core.x1 - self.x0,
                core.y1 - self.y0,
            ],
        }
    }
}

/// The rectangle `r` of a row-major `width`-wide plane, row by row.
fn rows<T: Copy>(p: &[T], width: u32, r: &Rect) -> Vec<T> {
    let mut out = Vec::with_capacity((r.width() * r.height()) as usize);
    for y in r.y0..r.y1 {
        let start = (y as usize) * (width as usize) + r.x0 as usize;
        out.extend_from_slice(&p[start..start + r.width() as usize]);
    }
    out
}

/// The part of a region of interest over the rectangle `r`.
fn crop_roi(roi: Option<&Roi<'_>>, r: &Rect) -> Option<Vec<u8>> {
    roi.map(|m| rows(m.data(), m.width(), r))
}

/// The edge classes of the whole image, a byte a pixel.
struct ClassPlane {
    width: u32,
    classes: Vec<u8>,
}

impl ClassPlane {
    fn read(&self, r: &Rect) -> Vec<u32> {
        let mut out = Vec::with_capacity((r.width() * r.height()) as usize);
        for y in r.y0..r.y1 {
            let start = (y * self.width + r.x0) as usize;
            out.extend(
                self.classes[start..start + r.width() as usize]
                    .iter()
                    .map(|&c| c as u32),
            );
        }
        out
    }

    /// Stores the `core` part of `region`'s classes; whether any changed.
    fn write(&mut self, region: &Rect, core: &Rect, values: &[u32]) -> bool {
        let mut changed = false;
        for y in core.y0..core.y1 {
            for x in core.x0..core.x1 {
                let v = values[((y - region.y0) * region.width() + x - region.x0) as usize] as u8;
                let slot = &mut self.classes[(y * self.width + x) as usize];
                changed |= *slot != v;
                *slot = v;
            }
        }
        changed
    }
}

/// The core side of the tiles: `tile_size`, or the largest whose tile
/// with apron fits the adapter.
fn tile_core(runner: &Runner, apron: u32) -> Result<u32, Error> {
    if let Some(t) = runner.config().tile_size {
        return Ok(t);
    }
    let s = &runner.context().summary;
    let limit = s.max_storage_buffer_binding_size.min(s.max_buffer_size);
    let bytes_a_pixel = largest_buffer(256, 256, runner.config().nms_radius).div_ceil(256 * 256);
    let mut core = (((limit / bytes_a_pixel) as f64).sqrt() as u32).min(MAX_AUTO_CORE + 2 * apron);
    core = core.saturating_sub(2 * apron);
    while core > 16 {
        let side = core + 2 * apron;
        if too_large(runner.context(), runner.config(), side, side).is_none() {
            return Ok(core);
        }
        core -= 16;
    }
    Err(Error::ImageTooLarge {
        width: 0,
        height: 0,
        reason: format!(
            "the adapter cannot bind even a small tile ({} bytes)",
            largest_buffer(16 + 2 * apron, 16 + 2 * apron, runner.config().nms_radius)
        ),
    })
}

/// A tile's buffers, held, with its pixels and region of interest
/// uploaded: its core grown by the apron, and where that lies in the image.
struct Uploaded<'r> {
    s: Resources<'r>,
    region: Rect,
    at: Placement,
}

/// Every phase's first step on a tile: the buffers for `core` grown by
/// `apron`, its pixels and its crop of `roi` written.
fn upload_tile<'r>(
    runner: &'r Runner,
    input: &GrayInput<'_>,
    roi: Option<&Roi<'_>>,
    core: &Rect,
    apron: u32,
) -> Result<Uploaded<'r>, Error> {
    let (width, height) = (input.width, input.height);
    let region = core.grown(apron, width, height);
    let at = region.placement(core, width, height);
    let pixels = input.crop(region.x0, region.y0, region.x1, region.y1);
    let region_roi = crop_roi(roi, &region);
    let s = runner.resources(region.width(), region.height())?;
    let (pixels, scale) = (pixels.as_gray_input().pixels, input.scale());
    runner.upload(
        &s,
        &at,
        pixels,
        scale,
        region_roi.as_deref(),
        Selection::All,
    );
    Ok(Uploaded { s, region, at })
}

pub(super) async fn detect_tiled(
    runner: &Runner,
    input: &GrayInput<'_>,
    roi: Option<&Roi<'_>>,
) -> Result<(Vec<Corner>, RunStats, EdgeThresholdsUsed), Error> {
    let (width, height) = (input.width, input.height);
    let apron = runner.config().reach();
    let side = tile_core(runner, apron)?;
    let mut cores = Vec::new();
    for y0 in (0..height).step_by(side as usize) {
        for x0 in (0..width).step_by(side as usize) {
            let (x1, y1) = ((x0 + side).min(width), (y0 + side).min(height));
            cores.push(Rect { x0, y0, x1, y1 });
        }
    }
    let used = edge_thresholds_over(runner, input, &cores, apron).await?;
    let (maximum, mut plane) = classes_and_maximum(runner, input, roi, &cores, apron).await?;
    if let Some(plane) = plane.as_mut() {
        tiled_hysteresis(runner, plane, &cores, side).await?;
    }
    let mut corners = Vec::new();
    for core in &cores {
        let Uploaded { s, region, at } = upload_tile(runner, input, roi, core, apron)?;
        let s = &*s;
        let edges = plane.as_ref().map(|p| p.read(&region));
        let queue = &runner.context().queue;
        if let Some(edges) = &edges {
            queue.write_buffer(&s.edges, 0, bytemuck::cast_slice(edges));
        }
        // The edges and the maximum are the whole image's (and a tile
        // wants no strongest cut): a tile runs the stages whose results
        // are its own. The maximum is written once the stages that take
        // one (reduce max, or the evidence) have run.
        let mut rec = Recorder::new(runner.context(), false);
        runner
            .record_where(&mut rec, s, &at, |s| {
                !s.after(Stage::ReduceMax) && !s.whole_image()
            })
            .await?;
        rec.flush().await?;
        queue.write_buffer(&s.maximum, 0, bytemuck::bytes_of(&maximum));
        runner
            .record_where(&mut rec, s, &at, |s| {
                s.after(Stage::ReduceMax) && !s.whole_image()
            })
            .await?;
        corners.extend(runner.read_results(&mut rec, s).await?.corners);
    }
    let stats = RunStats {
        tiles: cores.len(),
        tile_core: Some(side),
    };
    Ok((listed(corners, roi), stats, used))
}

/// Step 0: Canny's thresholds for the whole image, before any tile's
/// edges: every core's gradient goes into one histogram, which the rule
/// then reads once (the runner keeps both across resized resources).
async fn edge_thresholds_over(
    runner: &Runner,
    input: &GrayInput<'_>,
    cores: &[Rect],
    apron: u32,
) -> Result<EdgeThresholdsUsed, Error> {
    let mut rec = Recorder::new(runner.context(), false);
    runner.start_edge_statistics(&mut rec).await?;
    rec.flush().await?;
    if !Stage::EdgeThresholds.runs_with(runner.config()) {
        return runner.read_thresholds().await;
    }
    for core in cores {
        let Uploaded { s, at, .. } = upload_tile(runner, input, None, core, apron)?;
        let s = &*s;
        let mut rec = Recorder::new(runner.context(), false);
        runner
            .record_where(&mut rec, s, &at, |s| {
                !s.after(Stage::GradientHistogram) && s != Stage::ReduceMax
            })
            .await?;
        rec.flush().await?;
    }
    {
        let s = &*runner.resources(16, 16)?;
        let mut rec = Recorder::new(runner.context(), false);
        let at = Placement::whole(16, 16);
        runner
            .record_where(&mut rec, s, &at, |s| s == Stage::EdgeThresholds)
            .await?;
        rec.flush().await?;
    }
    runner.read_thresholds().await
}

/// Step 1: every core's edge classes (before hysteresis) into one plane,
/// where a gate reads them, and the score's maximum over all cores, as
/// `ordered` encodes it (reduce max, or the evidence stage, takes it).
async fn classes_and_maximum(
    runner: &Runner,
    input: &GrayInput<'_>,
    roi: Option<&Roi<'_>>,
    cores: &[Rect],
    apron: u32,
) -> Result<(u32, Option<ClassPlane>), Error> {
    let (width, height) = (input.width, input.height);
    let edges = Stage::CannyNms.runs_with(runner.config());
    let mut plane = edges.then(|| ClassPlane {
        width,
        classes: vec![0; width as usize * height as usize],
    });
    let mut maximum = 0u32;
    for core in cores {
        let uploaded = upload_tile(runner, input, roi, core, apron)?;
        let (region, at) = (uploaded.region, uploaded.at);
        let (tile_maximum, classes) = {
            let s = &*uploaded.s;
            let mut rec = Recorder::new(runner.context(), false);
            runner
                .record_where(&mut rec, s, &at, |s| {
                    !s.after(Stage::CannyNms)
                        && !matches!(s, Stage::GradientHistogram | Stage::EdgeThresholds)
                })
                .await?;
            rec.flush().await?;
            let m: Vec<u32> = runner.context().read(&s.maximum, 0, 4).await?;
            let pixels = region.width() as u64 * region.height() as u64;
            let classes: Option<Vec<u32>> = if edges {
                Some(runner.context().read(&s.edges, 0, pixels * 4).await?)
            } else {
                None
            };
            (m[0], classes)
        };
        // The encoding preserves order, so the largest code is the maximum.
        maximum = maximum.max(tile_maximum);
        if let (Some(plane), Some(classes)) = (plane.as_mut(), classes) {
            plane.write(&region, core, &classes);
        }
    }
    Ok((maximum, plane))
}

/// Step 2: hysteresis on each core with a one-pixel halo, again on the
/// neighbours of any core that changed, until none does.
async fn tiled_hysteresis(
    runner: &Runner,
    plane: &mut ClassPlane,
    cores: &[Rect],
    side: u32,
) -> Result<(), Error> {
    let height = plane.classes.len() as u32 / plane.width.max(1);
    let width = plane.width;
    let columns = width.div_ceil(side) as usize;
    let mut dirty = vec![true; cores.len()];
    while dirty.iter().any(|&d| d) {
        for i in 0..cores.len() {
            if !std::mem::take(&mut dirty[i]) {
                continue;
            }
            let core = &cores[i];
            let region = core.grown(1, width, height);
            let at = region.placement(core, width, height);
            let classes = plane.read(&region);
            let after = {
                let s = &*runner.resources(region.width(), region.height())?;
                let unused = InputFormat {
                    format: 0,
                    scale: 1.0,
                };
                runner.write_params(s, &at, unused, false, Selection::All);
                runner
                    .context()
                    .queue
                    .write_buffer(&s.edges, 0, bytemuck::cast_slice(&classes));
                let mut rec = Recorder::new(runner.context(), false);
                runner.hysteresis_to_fixed_point(&mut rec, s, &at).await?;
                runner
                    .context()
                    .read::<u32>(&s.edges, 0, classes.len() as u64 * 4)
                    .await?
            };
            if plane.write(&region, core, &after) {
                let (row, column) = ((i / columns) as i64, (i % columns) as i64);
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let (r, c) = (row + dy, column + dx);
                        let rows = cores.len().div_ceil(columns) as i64;
                        if (dx, dy) != (0, 0) && r >= 0 && c >= 0 && r < rows && c < columns as i64
                        {
                            dirty[(r as usize) * columns + c as usize] = true;
                        }
                    }
                }
            }
        }
    }
    Ok(())
}
