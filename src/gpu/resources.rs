//! The buffers of a run, for planes up to a capacity size, reused from run
//! to run (the stages' bind groups over them are the stages' own, in
//! `stages::SizedResources`). The one uniform
//! (`shaders/params.wgsl`) is rewritten before each run, so one set of
//! buffers serves any plane that fits: a whole image or a tile.

use bytemuck::{Pod, Zeroable};

use super::context::GpuContext;
use super::params::{padded_width, Params};
use crate::config::DetectorConfig;
use crate::shared::canny_codes::BINS;

/// Invocations per workgroup side of the 2-D shaders.
pub(super) const TILE: u32 = 16;

pub(super) fn groups(n: u32) -> u32 {
    n.div_ceil(TILE)
}

/// Canny's thresholds for one image, kept across the tiles of an image
/// (resized resources would lose them): the histograms of `|g|²` and of
/// Immerkær's `(N * I)²` that `gradient_histogram.wgsl` adds up and the `(low, high, noise, 0)` that
/// `edge_thresholds.wgsl` (or the host, for absolute thresholds) writes.
pub(super) struct EdgeStatistics {
    pub histogram: wgpu::Buffer,
    pub thresholds: wgpu::Buffer,
}

impl EdgeStatistics {
    pub fn new(c: &GpuContext) -> EdgeStatistics {
        EdgeStatistics {
            histogram: c.storage("gradient and noise histograms", 2 * BINS as u64 * 4),
            thresholds: c.storage("edge thresholds", 16),
        }
    }
}

/// A listed corner as `select.wgsl` writes it.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct CornerRecord {
    pub x: f32,
    pub y: f32,
    pub response: f32,
    pub corner_type: u32,
}

/// Workgroup counts that `list_dispatch.wgsl` writes for the stages over a
/// list, read by `dispatch_workgroups_indirect`.
pub(super) struct ListDispatches {
    pub weak: wgpu::Buffer,
    pub candidates: wgpu::Buffer,
    pub corners: wgpu::Buffer,
}

/// Every buffer of a run, by what it holds.
pub(super) struct Buffers {
    pub params: wgpu::Buffer,
    pub words: wgpu::Buffer,
    pub image: wgpu::Buffer,
    pub cornerness: wgpu::Buffer,
    pub types: wgpu::Buffer,
    pub maximum: wgpu::Buffer,
    pub gradient: wgpu::Buffer,
    pub edges: wgpu::Buffer,
    pub survivors: wgpu::Buffer,
    /// The region of interest over the plane, a byte a pixel (read only
    /// when the uniform says the run is masked).
    pub roi: wgpu::Buffer,
    pub changed: wgpu::Buffer,
    /// A copy of `changed` taken before each hysteresis pass.
    pub go: wgpu::Buffer,
    pub weak_count: wgpu::Buffer,
    /// Hysteresis's weak pixels, then the gate's candidates: one list of
    /// pixel indices, since hysteresis is over when the candidates are
    /// listed.
    pub pixel_list: wgpu::Buffer,
    pub candidate_count: wgpu::Buffer,
    pub dispatches: ListDispatches,
    /// With `max_corners`: the candidates' responses by key
    /// (`candidates.wgsl`, counting), and the cut found from them
    /// (`strongest.wgsl`), below which no candidate is listed (0: none).
    pub response_histogram: wgpu::Buffer,
    pub cut: wgpu::Buffer,
    pub count: wgpu::Buffer,
    pub corners: wgpu::Buffer,
    /// Per corner: (opening, bisector) degrees, opening −1 where unknown.
    pub angles: wgpu::Buffer,
    /// Where a run's results are copied for the host (see
    /// [`ReadBackLayout`]). Made once.
    pub read_back: wgpu::Buffer,
}

/// Buffers for planes of up to `capacity_width × capacity_height` pixels.
pub(super) struct SizedBuffers {
    pub capacity_width: u32,
    pub capacity_height: u32,
    /// Entries in `corners`.
    pub corner_capacity: u32,
    pub buffers: Buffers,
}

impl std::ops::Deref for SizedBuffers {
    type Target = Buffers;

    fn deref(&self) -> &Buffers {
        &self.buffers
    }
}

/// The entries of the corner list for a plane of this size: one per square
/// that holds at most one corner (see [`maximum_block`]).
fn corner_capacity(width: u32, height: u32, nms_radius: u32) -> u32 {
    let side = maximum_block(nms_radius);
    (width.div_ceil(side) as u64 * height.div_ceil(side) as u64).min(width as u64 * height as u64)
        as u32
}

/// The bytes of the read-back buffer for this many corners.
fn read_back_size(corner_capacity: u32) -> u64 {
    ReadBackLayout::angles(corner_capacity) + corner_capacity as u64 * 8
}

/// The largest buffer a plane of this size needs, in bytes: the gradient,
/// two floats a pixel, or, where suppression leaves up to a corner a pixel
/// (`nms_radius` 0 or 1), the read-back of the corner list.
pub(super) fn largest_buffer(width: u32, height: u32, nms_radius: u32) -> u64 {
    let gradient = width as u64 * height as u64 * 8;
    gradient.max(read_back_size(corner_capacity(width, height, nms_radius)))
}

/// Why a plane of this size cannot run on this adapter in one piece, if so.
pub(super) fn too_large(
    context: &GpuContext,
    config: &DetectorConfig,
    width: u32,
    height: u32,
) -> Option<String> {
    let s = &context.summary;
    let largest = largest_buffer(width, height, config.nms_radius);
    let limit = s.max_storage_buffer_binding_size.min(s.max_buffer_size);
    if largest > limit {
        return Some(format!(
            "its largest plane needs {largest} bytes, the adapter binds at most {limit}"
        ));
    }
    let max_groups = s.max_compute_workgroups_per_dimension;
    if groups(width) > max_groups || groups(height) > max_groups {
        return Some(format!("more than {max_groups} workgroups per dimension"));
    }
    None
}

impl SizedBuffers {
    pub fn new(
        c: &GpuContext,
        config: &DetectorConfig,
        capacity_width: u32,
        capacity_height: u32,
    ) -> SizedBuffers {
        let pixels = capacity_width as u64 * capacity_height as u64;
        // The planes laid out four pixels to a vec4.
        let padded_pixels = padded_width(capacity_width) as u64 * capacity_height as u64;
        let corner_capacity = corner_capacity(capacity_width, capacity_height, config.nms_radius);
        let buffers = Buffers {
            params: c.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("params"),
                size: std::mem::size_of::<Params>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            words: c.storage("input words", pixels * 4),
            image: c.storage("image", padded_pixels * 4),
            cornerness: c.storage("cornerness", pixels * 4),
            types: c.storage("types", pixels * 4),
            maximum: c.storage("maximum", 4),
            gradient: c.storage("gradient", pixels * 8),
            edges: c.storage("edges", pixels * 4),
            survivors: c.storage("survivors", pixels * 4),
            roi: c.storage("region of interest", pixels.div_ceil(4) * 4),
            changed: c.storage("changed", 4),
            go: c.storage("go", 4),
            weak_count: c.storage("weak count", 4),
            pixel_list: c.storage("pixel list", pixels * 4),
            candidate_count: c.storage("candidate count", 4),
            dispatches: ListDispatches {
                weak: c.indirect("weak pixels' workgroups"),
                candidates: c.indirect("candidates' workgroups"),
                corners: c.indirect("corners' workgroups"),
            },
            response_histogram: c.storage("response histogram", BINS as u64 * 4),
            cut: c.storage("strongest cut", 4),
            count: c.storage("count", 4),
            corners: c.storage("corners", corner_capacity as u64 * 16),
            angles: c.storage("corner angles", corner_capacity as u64 * 8),
            read_back: c.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("read-back"),
                size: read_back_size(corner_capacity),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
        };
        SizedBuffers {
            capacity_width,
            capacity_height,
            corner_capacity,
            buffers,
        }
    }

    pub fn fits(&self, width: u32, height: u32) -> bool {
        width <= self.capacity_width && height <= self.capacity_height
    }

    /// Writes the uniform for a run, and resets hysteresis's flag so that
    /// its first batch runs (see `hysteresis.wgsl`).
    pub fn write_params(&self, queue: &wgpu::Queue, params: &Params) {
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(params));
        queue.write_buffer(&self.changed, 0, bytemuck::bytes_of(&1u32));
    }

    /// Every buffer a stage writes, for poisoning before a test run.
    #[cfg(feature = "stage-snapshots")]
    pub fn intermediates(&self) -> [&wgpu::Buffer; 8] {
        [
            &self.image,
            &self.cornerness,
            &self.types,
            &self.gradient,
            &self.edges,
            &self.survivors,
            &self.pixel_list,
            &self.corners,
        ]
    }
}

/// Where the read-back buffer holds each part of a run's results: a
/// header (the corner count, hysteresis's `changed` flag, the strongest
/// cut, a spare word,
/// the four edge-threshold floats), the corners, their angles.
pub(super) struct ReadBackLayout;

impl ReadBackLayout {
    pub const COUNT: u64 = 0;
    pub const CHANGED: u64 = 4;
    pub const CUT: u64 = 8;
    pub const THRESHOLDS: u64 = 16;
    pub const CORNERS: u64 = 32;

    pub fn angles(corner_capacity: u32) -> u64 {
        Self::CORNERS + corner_capacity as u64 * 16
    }
}

/// The side of the squares that hold at most one corner each when
/// suppression runs over a disc of `radius`: any two pixels of a square of
/// side `k + 1` with `2k² ≤ radius²` lie within the disc of each other, so
/// one beats the other (equal responses, which suppress nothing, can exceed
/// it, as they could with any shape).
fn maximum_block(radius: u32) -> u32 {
    let mut k = 0;
    while 2 * (k + 1) * (k + 1) <= radius * radius {
        k += 1;
    }
    k + 1
}

#[cfg(test)]
mod tests {
    use super::{largest_buffer, maximum_block};
    use crate::plane::Plane;
    use crate::reference::select::select;

    /// Where suppression keeps up to a corner a pixel, the read-back (a
    /// 32-byte header, then 16 bytes of corner and 8 of angles each) is the
    /// largest buffer; from radius 2 on, the gradient's 8 bytes a pixel is.
    #[test]
    fn the_largest_buffer_is_the_read_back_at_small_radii() {
        for radius in [0, 1] {
            assert_eq!(largest_buffer(100, 100, radius), 32 + 24 * 10_000);
        }
        for radius in [2, 3, 8] {
            assert_eq!(largest_buffer(100, 100, radius), 8 * 10_000);
        }
    }

    /// What the capacity relies on, through the suppression itself: on
    /// planes of random responses no two of which tie (each a distinct
    /// power of 1.001, farther apart than the tie tolerance), no block of
    /// that side holds two corners, at every radius.
    #[test]
    fn suppression_leaves_at_most_one_corner_a_block() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for radius in 0..=8u32 {
            let (w, h) = (37, 29);
            let mut order: Vec<usize> = (0..w * h).collect();
            for i in (1..order.len()).rev() {
                order.swap(i, (next() % (i as u64 + 1)) as usize);
            }
            let responses = order.iter().map(|&k| 1.001f64.powi(k as i32)).collect();
            let survivors = Plane::new(w, h, responses);
            let types = Plane::new(w, h, vec![1; w * h]);
            let side = maximum_block(radius) as usize;
            let mut per_block = std::collections::HashMap::new();
            for c in select(&survivors, &types, radius) {
                let block = (c.x as usize / side, c.y as usize / side);
                *per_block.entry(block).or_insert(0) += 1;
            }
            assert!(
                per_block.values().all(|&n| n == 1),
                "radius {radius}, side {side}: {per_block:?}"
            );
        }
    }

    #[test]
    fn a_block_of_that_side_lies_within_the_disc_and_a_larger_one_does_not() {
        for radius in 0..=16i64 {
            let side = maximum_block(radius as u32) as i64;
            let reach = |s: i64| 2 * (s - 1) * (s - 1);
            // The farthest two pixels of the block, its diagonal.
            assert!(
                reach(side) <= radius * radius,
                "radius {radius}, side {side}"
            );
            assert!(
                reach(side + 1) > radius * radius,
                "radius {radius}, side {side}"
            );
        }
    }
}
