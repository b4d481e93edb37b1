//! The one place that builds the GPU pipeline of stages and runs it:
//! decode → sub-mask passes (§6) → combine (§6–7) → maximum → Canny →
//! gating, selection and compaction (§7).

use std::sync::Mutex;

use bytemuck::{Pod, Zeroable};

use super::context::GpuContext;
use super::recorder::{Recorder, StageTiming};
use super::shaders;
use crate::config::DetectorConfig;
use crate::corner::{sort_corners, Corner};
use crate::input::{GrayInput, Pixels};
use crate::masks::CornerType;
use crate::plane::Plane;
use crate::reference::gating::GateParams;
use crate::submask::{CombineTable, SubMaskProfiles};
use crate::Error;

const TILE: u32 = 16;
/// Hysteresis passes per check of the `changed` flag.
const HYSTERESIS_BATCH: usize = 8;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct DecodeParams {
    width: u32,
    height: u32,
    format: u32,
    scale: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ThresholdParams {
    width: u32,
    height: u32,
    low_squared: f32,
    high_squared: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GateUniform {
    width: u32,
    height: u32,
    edge_radius: u32,
    border_margin: u32,
    threshold_relative: f32,
    threshold_absolute: f32,
    angle_cos2: f32,
    _pad1: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct CornerRecord {
    x: u32,
    y: u32,
    response: f32,
    corner_type: u32,
}

struct Pipelines {
    decode: wgpu::ComputePipeline,
    horizontal: wgpu::ComputePipeline,
    vertical: wgpu::ComputePipeline,
    combine: wgpu::ComputePipeline,
    reduce_max: wgpu::ComputePipeline,
    gaussian: wgpu::ComputePipeline,
    sobel: wgpu::ComputePipeline,
    canny_nms: wgpu::ComputePipeline,
    hysteresis_seed: wgpu::ComputePipeline,
    hysteresis: wgpu::ComputePipeline,
    gate: wgpu::ComputePipeline,
    select: wgpu::ComputePipeline,
}

/// The shaders whose weight tables depend on the configuration, with the
/// configuration's tables written in.
struct SpecializedSources {
    horizontal: String,
    vertical: String,
    combine: String,
    gaussian: String,
    gaussian_radius: usize,
}

impl SpecializedSources {
    fn new(config: &DetectorConfig) -> SpecializedSources {
        let profiles = SubMaskProfiles::new(config.half_size, config.z);
        let floats =
            |v: &[f64]| -> Vec<String> { v.iter().map(|&x| shaders::float(x as f32)).collect() };
        let with_profiles = |source: &str| {
            let s = shaders::with_const_array(source, "SINE", "f32", &floats(&profiles.sine));
            let s = shaders::with_const_array(&s, "CONE", "f32", &floats(&profiles.cone));
            shaders::with_const_array(&s, "CONE_REVERSED", "f32", &floats(&profiles.cone_reversed))
        };
        let table = CombineTable::new(
            config.half_size,
            config.z,
            config.cone_reference,
            config.zero_mean,
        );
        let weights: Vec<String> = table.to_gpu().into_iter().map(shaders::vec4).collect();
        let kernel = config.gaussian_kernel();
        SpecializedSources {
            horizontal: with_profiles(shaders::SUBMASK_HORIZONTAL),
            vertical: with_profiles(shaders::SUBMASK_VERTICAL),
            combine: shaders::with_const_array(shaders::COMBINE, "WEIGHTS", "vec4<f32>", &weights),
            gaussian: shaders::with_const_array(
                shaders::GAUSSIAN,
                "KERNEL",
                "f32",
                &floats(&kernel),
            ),
            gaussian_radius: kernel.len() / 2,
        }
    }
}

/// Buffers and bind groups for one image size, reused while the size stays.
struct SizedResources {
    width: u32,
    height: u32,
    decode_params: wgpu::Buffer,
    words: wgpu::Buffer,
    image: wgpu::Buffer,
    horizontal: wgpu::Buffer,
    plane_a: wgpu::Buffer,
    plane_b: wgpu::Buffer,
    cornerness: wgpu::Buffer,
    types: wgpu::Buffer,
    maximum: wgpu::Buffer,
    smoothed_rows: wgpu::Buffer,
    smoothed: wgpu::Buffer,
    gradient: wgpu::Buffer,
    edges: wgpu::Buffer,
    nms_snapshot: wgpu::Buffer,
    survivors: wgpu::Buffer,
    changed: wgpu::Buffer,
    weak_count: wgpu::Buffer,
    count: wgpu::Buffer,
    corners: wgpu::Buffer,
    capacity: u32,
    groups: BindGroups,
}

struct BindGroups {
    decode: wgpu::BindGroup,
    horizontal: wgpu::BindGroup,
    vertical: wgpu::BindGroup,
    combine: wgpu::BindGroup,
    reduce_max: wgpu::BindGroup,
    gaussian_rows: wgpu::BindGroup,
    gaussian_columns: wgpu::BindGroup,
    sobel: wgpu::BindGroup,
    canny_nms: wgpu::BindGroup,
    hysteresis_seed: wgpu::BindGroup,
    /// Forward and backward through the list of weak pixels.
    hysteresis: [wgpu::BindGroup; 2],
    gate: wgpu::BindGroup,
    select: wgpu::BindGroup,
}

/// Every intermediate plane of one GPU run, read back for the stage tests.
/// Extended planes start at column and row `−W` (see [`crate::submask`]).
pub struct GpuStages {
    pub image: Plane<f32>,
    pub horizontal: Plane<[f32; 4]>,
    pub plane_a: Plane<[f32; 4]>,
    pub plane_b: Plane<[f32; 4]>,
    pub cornerness: Plane<f32>,
    pub types: Plane<u32>,
    /// The reduction's result, decoded (`None` when it wrote nothing).
    pub maximum: Option<f32>,
    pub smoothed_rows: Plane<f32>,
    pub smoothed: Plane<f32>,
    pub gradient: Plane<[f32; 2]>,
    /// Edge classes after non-maximum suppression, before hysteresis.
    pub nms_classes: Plane<u32>,
    /// Edge classes after hysteresis.
    pub edges: Plane<u32>,
    /// The gate's output: the cornerness where a pixel survives, else 0.
    pub survivors: Plane<f32>,
    /// The gated corners, sorted, before `max_corners`.
    pub corners: Vec<Corner>,
}

/// The detector on a GPU. Pipelines are built once; buffers once per image size.
pub struct GpuDetector {
    context: GpuContext,
    config: DetectorConfig,
    pipelines: Pipelines,
    sized: Mutex<Option<SizedResources>>,
}

#[derive(Clone, Copy, Default)]
struct RunMode {
    poison: bool,
    profile: bool,
}

fn groups(n: u32) -> u32 {
    n.div_ceil(TILE)
}

impl GpuDetector {
    pub fn new(config: DetectorConfig) -> Result<GpuDetector, Error> {
        Self::with_context(GpuContext::new()?, config)
    }

    pub fn with_context(context: GpuContext, config: DetectorConfig) -> Result<GpuDetector, Error> {
        config.validate()?;
        let c = &context;
        let sources = SpecializedSources::new(&config);
        let half_size = [("HALF_SIZE", config.half_size as f64)];
        let radius = [("RADIUS", sources.gaussian_radius as f64)];
        let pipelines = Pipelines {
            decode: c.compute_pipeline("decode", shaders::DECODE, &[]),
            horizontal: c.compute_pipeline("submask_horizontal", &sources.horizontal, &half_size),
            vertical: c.compute_pipeline("submask_vertical", &sources.vertical, &half_size),
            combine: c.compute_pipeline("combine", &sources.combine, &half_size),
            reduce_max: c.compute_pipeline("reduce_max", shaders::REDUCE_MAX, &[]),
            gaussian: c.compute_pipeline("gaussian", &sources.gaussian, &radius),
            sobel: c.compute_pipeline("sobel", shaders::SOBEL, &[]),
            canny_nms: c.compute_pipeline("canny_nms", shaders::CANNY_NMS, &[]),
            hysteresis_seed: c.compute_pipeline("hysteresis_seed", shaders::HYSTERESIS_SEED, &[]),
            hysteresis: c.compute_pipeline("hysteresis", shaders::HYSTERESIS, &[]),
            gate: c.compute_pipeline(
                "gate",
                shaders::GATE,
                &[("EDGE_RADIUS", config.edge_radius as f64)],
            ),
            select: c.compute_pipeline(
                "select",
                shaders::SELECT,
                &[("NMS_RADIUS", config.nms_radius as f64)],
            ),
        };
        context.take_error()?;
        Ok(GpuDetector {
            context,
            config,
            pipelines,
            sized: Mutex::new(None),
        })
    }

    pub fn config(&self) -> &DetectorConfig {
        &self.config
    }

    pub fn context(&self) -> &GpuContext {
        &self.context
    }

    /// Corners of `input`, strongest first, at most `max_corners`.
    pub fn detect(&self, input: &GrayInput) -> Result<Vec<Corner>, Error> {
        let mut corners = self
            .with_resources(input, |s| self.run(s, input, RunMode::default()))?
            .0;
        if let Some(k) = self.config.max_corners {
            corners.truncate(k);
        }
        Ok(corners)
    }

    /// Like [`detect`](Self::detect), with each stage submitted on its own and
    /// timed by the wall clock around its submit.
    pub fn detect_profiled(
        &self,
        input: &GrayInput,
    ) -> Result<(Vec<Corner>, Vec<StageTiming>), Error> {
        let mode = RunMode {
            profile: true,
            ..RunMode::default()
        };
        self.with_resources(input, |s| self.run(s, input, mode))
    }

    /// Runs every stage with all intermediate buffers first filled with
    /// `0xFFFFFFFF` (NaN as f32), then reads every one back.
    pub fn run_stages(&self, input: &GrayInput) -> Result<GpuStages, Error> {
        let mode = RunMode {
            poison: true,
            ..RunMode::default()
        };
        self.with_resources(input, |s| {
            let (corners, _) = self.run(s, input, mode)?;
            self.read_stages(s, corners)
        })
    }

    fn with_resources<T>(
        &self,
        input: &GrayInput,
        f: impl FnOnce(&SizedResources) -> Result<T, Error>,
    ) -> Result<T, Error> {
        if input.width == 0 || input.height == 0 {
            return Err(Error::EmptyImage {
                width: input.width,
                height: input.height,
            });
        }
        let mut guard = self.sized.lock().unwrap_or_else(|p| p.into_inner());
        let reuse =
            matches!(&*guard, Some(s) if s.width == input.width && s.height == input.height);
        if !reuse {
            *guard = None;
            *guard = Some(self.create_sized(input.width, input.height)?);
        }
        f(guard.as_ref().expect("resources were just created"))
    }

    fn check_size(&self, width: u32, height: u32) -> Result<(), Error> {
        let s = &self.context.summary;
        let w = self.config.half_size as u64 + 1;
        let extended = (width as u64 + w) * (height as u64 + w) * 16;
        let largest = extended.max(width as u64 * height as u64 * 16);
        let limit = s.max_storage_buffer_binding_size.min(s.max_buffer_size);
        let too_large = |reason: String| {
            Err(Error::ImageTooLarge {
                width,
                height,
                reason,
            })
        };
        if largest > limit {
            return too_large(format!(
                "its largest plane needs {largest} bytes, the adapter binds at most {limit}"
            ));
        }
        let max_groups = s.max_compute_workgroups_per_dimension;
        if groups(width + w as u32) > max_groups || groups(height + w as u32) > max_groups {
            return too_large(format!("more than {max_groups} workgroups per dimension"));
        }
        Ok(())
    }

    fn create_sized(&self, width: u32, height: u32) -> Result<SizedResources, Error> {
        self.check_size(width, height)?;
        let c = &self.context;
        let cfg = &self.config;
        let n = cfg.half_size as u32;
        let w = n + 1;
        let pixels = width as u64 * height as u64;
        let extended_h = (width + w) as u64 * height as u64;
        let extended = (width + w) as u64 * (height + w) as u64;
        let r = cfg.nms_radius + 1;
        let capacity = (width.div_ceil(r) as u64 * height.div_ceil(r) as u64).min(pixels) as u32;

        let decode_params = c.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("decode params"),
            size: std::mem::size_of::<DecodeParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let size_params = c.uniform("size params", &[width, height, n, 0u32]);
        let reduce_params = c.uniform("reduce params", &[(pixels as u32), 0u32, 0, 0]);
        let rows_params = c.uniform("gaussian rows", &[width, height, 0u32, 0u32]);
        let columns_params = c.uniform("gaussian columns", &[width, height, 0u32, 1u32]);
        let (low, high) = (
            cfg.canny.low_threshold as f32,
            cfg.canny.high_threshold as f32,
        );
        let nms_params = c.uniform(
            "canny params",
            &[ThresholdParams {
                width,
                height,
                low_squared: low * low,
                high_squared: high * high,
            }],
        );
        let gate = GateParams::new(cfg);
        let gate_params = c.uniform(
            "gate params",
            &[GateUniform {
                width,
                height,
                edge_radius: gate.edge_radius,
                border_margin: gate.border_margin,
                threshold_relative: gate.threshold_relative as f32,
                threshold_absolute: gate.threshold_absolute as f32,
                angle_cos2: gate.angle_cos2 as f32,
                _pad1: 0,
            }],
        );
        let select_params = c.uniform("select params", &[width, height, gate.nms_radius, capacity]);

        let words = c.storage("input words", pixels * 4);
        let image = c.storage("image", pixels * 4);
        let horizontal = c.storage("horizontal pass", extended_h * 16);
        let plane_a = c.storage("plane A", extended * 16);
        let plane_b = c.storage("plane B", extended * 16);
        let cornerness = c.storage("cornerness", pixels * 4);
        let types = c.storage("types", pixels * 4);
        let maximum = c.storage("maximum", 4);
        let smoothed_rows = c.storage("smoothed rows", pixels * 4);
        let smoothed = c.storage("smoothed", pixels * 4);
        let gradient = c.storage("gradient", pixels * 8);
        let edges = c.storage("edges", pixels * 4);
        let nms_snapshot = c.storage("nms snapshot", pixels * 4);
        let changed = c.storage("changed", 4);
        let weak_count = c.storage("weak count", 4);
        let weak_pixels = c.storage("weak pixels", pixels * 4);
        let forward = c.uniform("hysteresis forward", &[width, height, 0u32, 0u32]);
        let backward = c.uniform("hysteresis backward", &[width, height, 1u32, 0u32]);
        let survivors = c.storage("survivors", pixels * 4);
        let count = c.storage("count", 4);
        let corners = c.storage("corners", capacity as u64 * 16);

        let p = &self.pipelines;
        let groups = BindGroups {
            decode: c.bind_group(&p.decode, &[&decode_params, &words, &image]),
            horizontal: c.bind_group(&p.horizontal, &[&size_params, &image, &horizontal]),
            vertical: c.bind_group(
                &p.vertical,
                &[&size_params, &horizontal, &image, &plane_a, &plane_b],
            ),
            combine: c.bind_group(
                &p.combine,
                &[&size_params, &plane_a, &plane_b, &cornerness, &types],
            ),
            reduce_max: c.bind_group(&p.reduce_max, &[&reduce_params, &cornerness, &maximum]),
            gaussian_rows: c.bind_group(&p.gaussian, &[&rows_params, &image, &smoothed_rows]),
            gaussian_columns: c
                .bind_group(&p.gaussian, &[&columns_params, &smoothed_rows, &smoothed]),
            sobel: c.bind_group(&p.sobel, &[&size_params, &smoothed, &gradient]),
            canny_nms: c.bind_group(&p.canny_nms, &[&nms_params, &gradient, &edges]),
            hysteresis_seed: c.bind_group(
                &p.hysteresis_seed,
                &[&size_params, &edges, &weak_count, &weak_pixels],
            ),
            hysteresis: [&forward, &backward].map(|direction| {
                c.bind_group(
                    &p.hysteresis,
                    &[direction, &edges, &weak_count, &weak_pixels, &changed],
                )
            }),
            gate: c.bind_group(
                &p.gate,
                &[
                    &gate_params,
                    &cornerness,
                    &maximum,
                    &gradient,
                    &edges,
                    &survivors,
                ],
            ),
            select: c.bind_group(
                &p.select,
                &[&select_params, &survivors, &types, &count, &corners],
            ),
        };
        c.take_error()?;
        Ok(SizedResources {
            width,
            height,
            decode_params,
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
            nms_snapshot,
            survivors,
            changed,
            weak_count,
            count,
            corners,
            capacity,
            groups,
        })
    }

    fn upload(&self, s: &SizedResources, input: &GrayInput) {
        let (format, bytes): (u32, &[u8]) = match input.pixels {
            Pixels::U8(p) => (0, p),
            Pixels::U16(p) => (1, bytemuck::cast_slice(p)),
            Pixels::F32(p) => (2, bytemuck::cast_slice(p)),
        };
        let params = DecodeParams {
            width: s.width,
            height: s.height,
            format,
            scale: input.scale() as f32,
        };
        self.context
            .queue
            .write_buffer(&s.decode_params, 0, bytemuck::bytes_of(&params));
        // Buffer writes must be a multiple of 4 bytes.
        let whole = bytes.len() / 4 * 4;
        if whole > 0 {
            self.context
                .queue
                .write_buffer(&s.words, 0, &bytes[..whole]);
        }
        if whole < bytes.len() {
            let mut tail = [0u8; 4];
            tail[..bytes.len() - whole].copy_from_slice(&bytes[whole..]);
            self.context
                .queue
                .write_buffer(&s.words, whole as u64, &tail);
        }
    }

    fn poison(&self, s: &SizedResources) {
        for b in [
            &s.image,
            &s.horizontal,
            &s.plane_a,
            &s.plane_b,
            &s.cornerness,
            &s.types,
            &s.smoothed_rows,
            &s.smoothed,
            &s.gradient,
            &s.edges,
            &s.survivors,
            &s.corners,
        ] {
            let poison = vec![0xFFu8; b.size() as usize];
            self.context.queue.write_buffer(b, 0, &poison);
        }
    }

    fn run(
        &self,
        s: &SizedResources,
        input: &GrayInput,
        mode: RunMode,
    ) -> Result<(Vec<Corner>, Vec<StageTiming>), Error> {
        if mode.poison {
            self.poison(s);
        }
        self.upload(s, input);
        let p = &self.pipelines;
        let g = &s.groups;
        let w = self.config.half_size as u32 + 1;
        let (width, height) = (s.width, s.height);
        let mut rec = Recorder::new(&self.context, mode.profile);

        rec.stage("decode", |e| {
            e.dispatch(&p.decode, &g.decode, groups(width), groups(height))
        })?;
        rec.stage("submask horizontal", |e| {
            e.dispatch(
                &p.horizontal,
                &g.horizontal,
                groups(width + w),
                groups(height),
            )
        })?;
        rec.stage("submask vertical", |e| {
            e.dispatch(
                &p.vertical,
                &g.vertical,
                groups(width + w),
                groups(height + w),
            )
        })?;
        rec.stage("combine", |e| {
            e.dispatch(&p.combine, &g.combine, groups(width), groups(height))
        })?;
        rec.stage("reduce max", |e| {
            e.encoder.clear_buffer(&s.maximum, 0, None);
            let pixels = width as u64 * height as u64;
            let limit = self.context.summary.max_compute_workgroups_per_dimension as u64;
            let count = pixels.div_ceil(256 * 64).clamp(1, limit) as u32;
            e.dispatch(&p.reduce_max, &g.reduce_max, count, 1)
        })?;
        rec.stage("gaussian", |e| {
            e.dispatch(&p.gaussian, &g.gaussian_rows, groups(width), groups(height));
            e.dispatch(
                &p.gaussian,
                &g.gaussian_columns,
                groups(width),
                groups(height),
            );
        })?;
        rec.stage("sobel", |e| {
            e.dispatch(&p.sobel, &g.sobel, groups(width), groups(height))
        })?;
        rec.stage("canny nms", |e| {
            e.dispatch(&p.canny_nms, &g.canny_nms, groups(width), groups(height));
            if mode.poison {
                // Keep the classes before hysteresis overwrites them in place.
                e.encoder
                    .copy_buffer_to_buffer(&s.edges, 0, &s.nms_snapshot, 0, s.edges.size());
            }
        })?;
        rec.stage("hysteresis", |e| {
            e.encoder.clear_buffer(&s.weak_count, 0, None);
            e.dispatch(
                &p.hysteresis_seed,
                &g.hysteresis_seed,
                groups(width),
                groups(height),
            );
        })?;
        self.propagate_hysteresis(s, &mut rec)?;
        rec.stage("gate", |e| {
            e.dispatch(&p.gate, &g.gate, groups(width), groups(height))
        })?;
        rec.stage("select", |e| {
            e.encoder.clear_buffer(&s.count, 0, None);
            e.dispatch(&p.select, &g.select, groups(width), groups(height));
        })?;
        rec.flush()?;
        let records: Vec<CornerRecord> = rec.host("read back", || {
            let count: Vec<u32> = self.context.read(&s.count, 0, 4)?;
            let kept = count[0].min(s.capacity) as u64;
            self.context.read(&s.corners, 0, kept * 16)
        })?;
        let mut corners: Vec<Corner> = records
            .iter()
            .map(|r| {
                let corner_type = CornerType::from_number(r.corner_type).ok_or_else(|| {
                    Error::Gpu(format!("corner type {} out of range", r.corner_type))
                })?;
                Ok(Corner {
                    x: r.x as f32,
                    y: r.y as f32,
                    response: r.response,
                    corner_type,
                })
            })
            .collect::<Result<_, Error>>()?;
        sort_corners(&mut corners);
        Ok((corners, rec.finish()?))
    }

    /// Repeats hysteresis passes over the listed weak pixels, alternating
    /// direction, until a batch's last pass changes nothing.
    fn propagate_hysteresis(&self, s: &SizedResources, rec: &mut Recorder) -> Result<(), Error> {
        rec.flush()?;
        let weak: Vec<u32> = self.context.read(&s.weak_count, 0, 4)?;
        if weak[0] == 0 {
            return Ok(());
        }
        let limit = self.context.summary.max_compute_workgroups_per_dimension;
        let list_groups = weak[0].div_ceil(256).clamp(1, limit);
        let (p, g) = (&self.pipelines, &s.groups);
        loop {
            rec.stage("hysteresis", |e| {
                for i in 0..HYSTERESIS_BATCH {
                    if i + 1 == HYSTERESIS_BATCH {
                        e.encoder.clear_buffer(&s.changed, 0, None);
                    }
                    e.dispatch(&p.hysteresis, &g.hysteresis[i % 2], list_groups, 1);
                }
            })?;
            rec.flush()?;
            let changed: Vec<u32> = self.context.read(&s.changed, 0, 4)?;
            if changed[0] == 0 {
                return Ok(());
            }
        }
    }

    fn read_stages(&self, s: &SizedResources, corners: Vec<Corner>) -> Result<GpuStages, Error> {
        let c = &self.context;
        let (width, height) = (s.width as usize, s.height as usize);
        let w = self.config.half_size as i64 + 1;
        let wu = w as usize;
        let vec4 = |raw: Vec<f32>| -> Vec<[f32; 4]> {
            raw.chunks(4).map(|v| [v[0], v[1], v[2], v[3]]).collect()
        };
        let maximum: Vec<u32> = c.read_all(&s.maximum)?;
        let maximum = match maximum[0] {
            0 => None,
            e if e & 0x8000_0000 != 0 => Some(f32::from_bits(e & 0x7fff_ffff)),
            e => Some(f32::from_bits(!e)),
        };
        let gradient: Vec<f32> = c.read_all(&s.gradient)?;
        Ok(GpuStages {
            image: Plane::new(width, height, c.read_all(&s.image)?),
            horizontal: Plane::with_origin(
                -w,
                0,
                width + wu,
                height,
                vec4(c.read_all(&s.horizontal)?),
            ),
            plane_a: Plane::with_origin(
                -w,
                -w,
                width + wu,
                height + wu,
                vec4(c.read_all(&s.plane_a)?),
            ),
            plane_b: Plane::with_origin(
                -w,
                -w,
                width + wu,
                height + wu,
                vec4(c.read_all(&s.plane_b)?),
            ),
            cornerness: Plane::new(width, height, c.read_all(&s.cornerness)?),
            types: Plane::new(width, height, c.read_all(&s.types)?),
            maximum,
            smoothed_rows: Plane::new(width, height, c.read_all(&s.smoothed_rows)?),
            smoothed: Plane::new(width, height, c.read_all(&s.smoothed)?),
            gradient: Plane::new(
                width,
                height,
                gradient.chunks(2).map(|g| [g[0], g[1]]).collect(),
            ),
            nms_classes: Plane::new(width, height, c.read_all(&s.nms_snapshot)?),
            edges: Plane::new(width, height, c.read_all(&s.edges)?),
            survivors: Plane::new(width, height, c.read_all(&s.survivors)?),
            corners,
        })
    }
}
