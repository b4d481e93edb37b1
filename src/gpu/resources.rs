//! Buffers, uniforms and bind groups for images up to a capacity size,
//! reused from run to run. Every uniform is rewritten before a run, so one
//! set of buffers serves any plane that fits: a whole image or a tile.

use bytemuck::{Pod, Zeroable};

use super::context::GpuContext;
use super::pipelines::Pipelines;
use crate::config::DetectorConfig;
use crate::reference::gating::GateParams;
use crate::reference::thresholds::BINS;
use crate::Error;

/// Invocations per workgroup side of the 2-D shaders.
pub(super) const TILE: u32 = 16;

pub(super) fn groups(n: u32) -> u32 {
    n.div_ceil(TILE)
}

/// Bytes of the read-back's header: the corner count, hysteresis's
/// `changed` flag, two spare words, then the four edge-threshold floats.
const READ_BACK_HEADER: u64 = 32;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct DecodeParams {
    pub width: u32,
    pub height: u32,
    pub format: u32,
    pub scale: f32,
}

/// Canny's thresholds for one image, kept across the tiles of an image
/// (resized resources would lose them): the histogram of `|g|²` that
/// `gradient_histogram.wgsl` adds up and the `(low, high, noise, 0)` that
/// `edge_thresholds.wgsl` (or the host, for absolute thresholds) writes.
pub(super) struct EdgeStatistics {
    pub histogram: wgpu::Buffer,
    pub thresholds: wgpu::Buffer,
}

impl EdgeStatistics {
    pub fn new(c: &GpuContext) -> EdgeStatistics {
        EdgeStatistics {
            histogram: c.storage("gradient histogram", BINS as u64 * 4),
            thresholds: c.storage("edge thresholds", 16),
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GateUniform {
    width: u32,
    height: u32,
    origin_x: u32,
    origin_y: u32,
    image_width: u32,
    image_height: u32,
    border_margin: u32,
    masked: u32,
    threshold_relative: f32,
    threshold_absolute: f32,
    angle_cos2: f32,
    _pad1: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct SelectUniform {
    width: u32,
    height: u32,
    origin_x: u32,
    origin_y: u32,
    image_width: u32,
    capacity: u32,
    core: [u32; 4],
    _pad: [u32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct CornerRecord {
    pub x: f32,
    pub y: f32,
    pub response: f32,
    pub corner_type: u32,
}

/// Where this run's plane lies in the whole image, and which part of it
/// (the core) counts: for the maximum and for the listed corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Placement {
    pub width: u32,
    pub height: u32,
    pub origin_x: u32,
    pub origin_y: u32,
    pub image_width: u32,
    pub image_height: u32,
    /// `[x0, y0, x1, y1)` in the plane's coordinates.
    pub core: [u32; 4],
}

impl Placement {
    /// The whole image as one plane.
    pub fn whole(width: u32, height: u32) -> Placement {
        Placement {
            width,
            height,
            origin_x: 0,
            origin_y: 0,
            image_width: width,
            image_height: height,
            core: [0, 0, width, height],
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct RefineUniform {
    width: u32,
    height: u32,
    origin_x: u32,
    origin_y: u32,
    capacity: u32,
    radius: u32,
    _pad: [u32; 2],
}

struct Uniforms {
    refine: wgpu::Buffer,
    decode: wgpu::Buffer,
    size: wgpu::Buffer,
    reduce: wgpu::Buffer,
    gaussian_rows: wgpu::Buffer,
    gaussian_columns: wgpu::Buffer,
    histogram: wgpu::Buffer,
    hysteresis_forward: wgpu::Buffer,
    hysteresis_backward: wgpu::Buffer,
    gate: wgpu::Buffer,
    select: wgpu::Buffer,
}

pub(super) struct BindGroups {
    pub decode: wgpu::BindGroup,
    pub horizontal: wgpu::BindGroup,
    pub vertical: wgpu::BindGroup,
    pub combine: wgpu::BindGroup,
    pub reduce_max: wgpu::BindGroup,
    pub gaussian_rows: wgpu::BindGroup,
    pub gaussian_columns: wgpu::BindGroup,
    pub sobel: wgpu::BindGroup,
    pub gradient_histogram: wgpu::BindGroup,
    pub edge_thresholds: wgpu::BindGroup,
    pub canny_nms: wgpu::BindGroup,
    pub hysteresis_seed: wgpu::BindGroup,
    /// Forward and backward through the list of weak pixels.
    pub hysteresis: [wgpu::BindGroup; 2],
    pub candidates: wgpu::BindGroup,
    pub gate: wgpu::BindGroup,
    pub select: wgpu::BindGroup,
    pub refine: wgpu::BindGroup,
    /// `list_dispatch.wgsl` for the weak pixels, the candidates and the
    /// corners.
    pub weak_dispatch: wgpu::BindGroup,
    pub candidate_dispatch: wgpu::BindGroup,
    pub corner_dispatch: wgpu::BindGroup,
}

/// Workgroup counts that `list_dispatch.wgsl` writes for the stages over a
/// list, read by `dispatch_workgroups_indirect`.
pub(super) struct ListDispatches {
    pub weak: wgpu::Buffer,
    pub candidates: wgpu::Buffer,
    pub corners: wgpu::Buffer,
}

/// Buffers for planes of up to `capacity_width × capacity_height` pixels.
pub(super) struct SizedResources {
    pub capacity_width: u32,
    pub capacity_height: u32,
    uniforms: Uniforms,
    pub words: wgpu::Buffer,
    pub image: wgpu::Buffer,
    pub horizontal: wgpu::Buffer,
    pub plane_a: wgpu::Buffer,
    pub plane_b: wgpu::Buffer,
    pub cornerness: wgpu::Buffer,
    pub types: wgpu::Buffer,
    pub maximum: wgpu::Buffer,
    pub smoothed_rows: wgpu::Buffer,
    pub smoothed: wgpu::Buffer,
    pub gradient: wgpu::Buffer,
    pub edges: wgpu::Buffer,
    pub survivors: wgpu::Buffer,
    /// The region of interest over the plane, a byte a pixel (read only
    /// when the uniforms say the run is masked).
    pub roi: wgpu::Buffer,
    pub changed: wgpu::Buffer,
    /// A copy of `changed` taken before each hysteresis batch.
    pub go: wgpu::Buffer,
    pub weak_count: wgpu::Buffer,
    /// Hysteresis's weak pixels, then the gate's candidates.
    pub pixel_list: wgpu::Buffer,
    pub candidate_count: wgpu::Buffer,
    pub dispatches: ListDispatches,
    pub count: wgpu::Buffer,
    pub corners: wgpu::Buffer,
    /// Per corner: (opening, bisector) degrees, opening −1 where unknown.
    pub angles: wgpu::Buffer,
    /// Entries in `corners`.
    pub corner_capacity: u32,
    /// Where a run's results are copied for the host: the header (see
    /// `READ_BACK_HEADER`), the corners, their angles. Made once.
    pub read_back: wgpu::Buffer,
    pub groups: BindGroups,
}

/// The largest buffer a plane of this size needs, in bytes.
pub(super) fn largest_buffer(config: &DetectorConfig, width: u32, height: u32) -> u64 {
    let w = config.half_size as u64 + 1;
    (width as u64 + w) * (height as u64 + w) * 16
}

/// Why a plane of this size cannot run on this adapter in one piece, if so.
pub(super) fn too_large(
    context: &GpuContext,
    config: &DetectorConfig,
    width: u32,
    height: u32,
) -> Option<String> {
    let s = &context.summary;
    let largest = largest_buffer(config, width, height);
    let limit = s.max_storage_buffer_binding_size.min(s.max_buffer_size);
    if largest > limit {
        return Some(format!(
            "its largest plane needs {largest} bytes, the adapter binds at most {limit}"
        ));
    }
    let w = config.half_size as u32 + 1;
    let max_groups = s.max_compute_workgroups_per_dimension;
    if groups(width.saturating_add(w)) > max_groups || groups(height.saturating_add(w)) > max_groups
    {
        return Some(format!("more than {max_groups} workgroups per dimension"));
    }
    None
}

impl SizedResources {
    pub fn new(
        c: &GpuContext,
        p: &Pipelines,
        config: &DetectorConfig,
        statistics: &EdgeStatistics,
        capacity_width: u32,
        capacity_height: u32,
    ) -> Result<SizedResources, Error> {
        let w = config.half_size as u64 + 1;
        let pixels = capacity_width as u64 * capacity_height as u64;
        let extended_rows = (capacity_width as u64 + w) * capacity_height as u64;
        let extended = (capacity_width as u64 + w) * (capacity_height as u64 + w);
        let r = config.nms_radius + 1;
        let corner_capacity = (capacity_width.div_ceil(r) as u64
            * capacity_height.div_ceil(r) as u64)
            .min(pixels) as u32;

        let uniform = |label: &str, size: usize| {
            c.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let u = Uniforms {
            refine: uniform("refine params", std::mem::size_of::<RefineUniform>()),
            decode: uniform("decode params", 16),
            size: uniform("size params", 16),
            reduce: uniform("reduce params", 32),
            gaussian_rows: uniform("gaussian rows", 16),
            gaussian_columns: uniform("gaussian columns", 16),
            histogram: uniform("histogram params", 32),
            hysteresis_forward: uniform("hysteresis forward", 16),
            hysteresis_backward: uniform("hysteresis backward", 16),
            gate: uniform("gate params", std::mem::size_of::<GateUniform>()),
            select: uniform("select params", std::mem::size_of::<SelectUniform>()),
        };
        let words = c.storage("input words", pixels * 4);
        let image = c.storage("image", pixels * 4);
        let horizontal = c.storage("horizontal pass", extended_rows * 16);
        let plane_a = c.storage("plane A", extended * 16);
        let plane_b = c.storage("plane B", extended * 16);
        let cornerness = c.storage("cornerness", pixels * 4);
        let types = c.storage("types", pixels * 4);
        let maximum = c.storage("maximum", 4);
        let smoothed_rows = c.storage("smoothed rows", pixels * 4);
        let smoothed = c.storage("smoothed", pixels * 4);
        let gradient = c.storage("gradient", pixels * 8);
        let edges = c.storage("edges", pixels * 4);
        let survivors = c.storage("survivors", pixels * 4);
        let roi = c.storage("region of interest", pixels.div_ceil(4) * 4);
        let changed = c.storage("changed", 4);
        let go = c.storage("go", 4);
        let weak_count = c.storage("weak count", 4);
        // Hysteresis's weak pixels, then the gate's candidates: one list of
        // pixel indices, since hysteresis is over when the candidates are
        // listed.
        let pixel_list = c.storage("pixel list", pixels * 4);
        let candidate_count = c.storage("candidate count", 4);
        let dispatches = ListDispatches {
            weak: c.indirect("weak pixels' workgroups"),
            candidates: c.indirect("candidates' workgroups"),
            corners: c.indirect("corners' workgroups"),
        };
        let count = c.storage("count", 4);
        let corners = c.storage("corners", corner_capacity as u64 * 16);
        let angles = c.storage("corner angles", corner_capacity as u64 * 8);
        let read_back = c.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("read-back"),
            size: READ_BACK_HEADER + corner_capacity as u64 * 24,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });

        let groups = BindGroups {
            decode: c.bind_group(&p.decode, &[&u.decode, &words, &image]),
            horizontal: c.bind_group(&p.horizontal, &[&u.size, &image, &horizontal]),
            vertical: c.bind_group(
                &p.vertical,
                &[&u.size, &horizontal, &image, &plane_a, &plane_b],
            ),
            combine: c.bind_group(
                &p.combine,
                &[&u.size, &plane_a, &plane_b, &cornerness, &types],
            ),
            reduce_max: c.bind_group(&p.reduce_max, &[&u.reduce, &cornerness, &maximum, &roi]),
            gaussian_rows: c.bind_group(&p.gaussian, &[&u.gaussian_rows, &image, &smoothed_rows]),
            gaussian_columns: c.bind_group(
                &p.gaussian,
                &[&u.gaussian_columns, &smoothed_rows, &smoothed],
            ),
            sobel: c.bind_group(&p.sobel, &[&u.size, &smoothed, &gradient]),
            gradient_histogram: c.bind_group(
                &p.gradient_histogram,
                &[&u.histogram, &gradient, &statistics.histogram],
            ),
            edge_thresholds: c.bind_group(
                &p.edge_thresholds,
                &[&statistics.histogram, &statistics.thresholds],
            ),
            canny_nms: c.bind_group(
                &p.canny_nms,
                &[&u.size, &gradient, &edges, &statistics.thresholds],
            ),
            hysteresis_seed: c.bind_group(
                &p.hysteresis_seed,
                &[&u.size, &edges, &weak_count, &pixel_list],
            ),
            hysteresis: [&u.hysteresis_forward, &u.hysteresis_backward].map(|direction| {
                c.bind_group(
                    &p.hysteresis,
                    &[direction, &edges, &weak_count, &pixel_list, &changed, &go],
                )
            }),
            candidates: c.bind_group(
                &p.candidates,
                &[
                    &u.gate,
                    &cornerness,
                    &maximum,
                    &roi,
                    &survivors,
                    &candidate_count,
                    &pixel_list,
                ],
            ),
            gate: c.bind_group(
                &p.gate,
                &[
                    &u.gate,
                    &cornerness,
                    &gradient,
                    &edges,
                    &candidate_count,
                    &pixel_list,
                    &survivors,
                ],
            ),
            select: c.bind_group(
                &p.select,
                &[
                    &u.select,
                    &survivors,
                    &types,
                    &candidate_count,
                    &pixel_list,
                    &count,
                    &corners,
                ],
            ),
            refine: c.bind_group(
                &p.refine,
                &[&u.refine, &gradient, &count, &corners, &angles],
            ),
            weak_dispatch: c.bind_group(&p.list_dispatch, &[&weak_count, &dispatches.weak]),
            candidate_dispatch: c.bind_group(
                &p.list_dispatch,
                &[&candidate_count, &dispatches.candidates],
            ),
            corner_dispatch: c.bind_group(&p.list_dispatch, &[&count, &dispatches.corners]),
        };
        c.take_error()?;
        Ok(SizedResources {
            capacity_width,
            capacity_height,
            uniforms: u,
            words,
            image,
            horizontal,
            plane_a,
            plane_b,
            cornerness,
            types,
            maximum,
            smoothed_rows,
            smoothed,
            gradient,
            edges,
            survivors,
            roi,
            changed,
            go,
            weak_count,
            pixel_list,
            candidate_count,
            dispatches,
            count,
            corners,
            angles,
            corner_capacity,
            read_back,
            groups,
        })
    }

    pub fn fits(&self, width: u32, height: u32) -> bool {
        width <= self.capacity_width && height <= self.capacity_height
    }

    /// Writes every uniform for a run over the plane `at` describes;
    /// `masked`: whether `roi` holds a region of interest for it.
    pub fn write_params(
        &self,
        queue: &wgpu::Queue,
        config: &DetectorConfig,
        at: &Placement,
        decode: DecodeParams,
        masked: bool,
    ) {
        let u = &self.uniforms;
        let (w, h) = (at.width, at.height);
        let write = |buffer: &wgpu::Buffer, bytes: &[u8]| queue.write_buffer(buffer, 0, bytes);
        write(&u.decode, bytemuck::bytes_of(&decode));
        write(&u.size, bytemuck::cast_slice(&[w, h, 0, 0]));
        let [x0, y0, x1, y1] = at.core;
        write(
            &u.reduce,
            bytemuck::cast_slice(&[w, x0, y0, x1 - x0, y1 - y0, masked as u32, 0, 0]),
        );
        write(&u.gaussian_rows, bytemuck::cast_slice(&[w, h, 0, 0]));
        write(&u.gaussian_columns, bytemuck::cast_slice(&[w, h, 0, 1]));
        write(
            &u.histogram,
            bytemuck::cast_slice(&[w, h, x0, y0, x1, y1, 0, 0]),
        );
        write(&u.hysteresis_forward, bytemuck::cast_slice(&[w, h, 0, 0]));
        write(&u.hysteresis_backward, bytemuck::cast_slice(&[w, h, 1, 0]));
        // Hysteresis's first batch runs (see hysteresis.wgsl).
        write(&self.changed, bytemuck::bytes_of(&1u32));
        let gate = GateParams::new(config);
        let gate = GateUniform {
            width: w,
            height: h,
            origin_x: at.origin_x,
            origin_y: at.origin_y,
            image_width: at.image_width,
            image_height: at.image_height,
            border_margin: gate.border_margin,
            masked: masked as u32,
            threshold_relative: gate.threshold_relative as f32,
            threshold_absolute: gate.threshold_absolute as f32,
            angle_cos2: gate.angle_cos2 as f32,
            _pad1: 0,
        };
        write(&u.gate, bytemuck::bytes_of(&gate));
        let select = SelectUniform {
            width: w,
            height: h,
            origin_x: at.origin_x,
            origin_y: at.origin_y,
            image_width: at.image_width,
            capacity: self.corner_capacity,
            core: at.core,
            _pad: [0; 2],
        };
        write(&u.select, bytemuck::bytes_of(&select));
        let refine = RefineUniform {
            width: w,
            height: h,
            origin_x: at.origin_x,
            origin_y: at.origin_y,
            capacity: self.corner_capacity,
            radius: config.refine_radius,
            _pad: [0; 2],
        };
        write(&u.refine, bytemuck::bytes_of(&refine));
    }

    /// Every buffer a stage writes, for poisoning before a test run.
    pub fn intermediates(&self) -> [&wgpu::Buffer; 13] {
        [
            &self.image,
            &self.horizontal,
            &self.plane_a,
            &self.plane_b,
            &self.cornerness,
            &self.types,
            &self.smoothed_rows,
            &self.smoothed,
            &self.gradient,
            &self.edges,
            &self.survivors,
            &self.pixel_list,
            &self.corners,
        ]
    }
}

/// Where the read-back buffer holds each part of a run's results.
pub(super) struct ReadBackLayout;

impl ReadBackLayout {
    pub const COUNT: u64 = 0;
    pub const CHANGED: u64 = 4;
    pub const THRESHOLDS: u64 = 16;
    pub const CORNERS: u64 = READ_BACK_HEADER;

    pub fn angles(corner_capacity: u32) -> u64 {
        READ_BACK_HEADER + corner_capacity as u64 * 16
    }
}
