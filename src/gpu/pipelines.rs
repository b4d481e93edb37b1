//! Every compute pipeline, built once per detector from the shaders and the
//! configuration.

use super::context::GpuContext;
use super::shaders;
use crate::config::{DetectorConfig, EdgeThresholds};
use crate::submask::{CombineTable, SubMaskProfiles};

/// A pipeline to build: its label, WGSL source and `override` constants.
type PipelineJob<'a> = (&'a str, &'a str, &'a [(&'a str, f64)]);

pub(super) struct Pipelines {
    pub decode: wgpu::ComputePipeline,
    pub horizontal: wgpu::ComputePipeline,
    pub vertical: wgpu::ComputePipeline,
    pub combine: wgpu::ComputePipeline,
    pub reduce_max: wgpu::ComputePipeline,
    pub gaussian: wgpu::ComputePipeline,
    pub sobel: wgpu::ComputePipeline,
    pub gradient_histogram: wgpu::ComputePipeline,
    pub edge_thresholds: wgpu::ComputePipeline,
    pub canny_nms: wgpu::ComputePipeline,
    pub hysteresis_seed: wgpu::ComputePipeline,
    pub hysteresis: wgpu::ComputePipeline,
    pub candidates: wgpu::ComputePipeline,
    pub gate: wgpu::ComputePipeline,
    pub select: wgpu::ComputePipeline,
    pub refine: wgpu::ComputePipeline,
    pub list_dispatch: wgpu::ComputePipeline,
}

impl Pipelines {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Pipelines {
        let sources = SpecializedSources::new(config);
        let half_size = [("HALF_SIZE", config.half_size as f64)];
        let radius = [("RADIUS", sources.gaussian_radius as f64)];
        let tie = ("TIE_TOLERANCE", crate::symmetry::TIE_TOLERANCE);
        let edge_radius = [("EDGE_RADIUS", config.edge_radius as f64), tie];
        let nms_radius = [("NMS_RADIUS", config.nms_radius as f64), tie];
        // Absolute thresholds never run the shader; any values build it.
        let (noise_multiple, contrast_fraction, low_ratio) = match config.canny.thresholds {
            EdgeThresholds::Adaptive {
                noise_multiple,
                contrast_fraction,
                low_ratio,
            } => (noise_multiple, contrast_fraction, low_ratio),
            EdgeThresholds::Absolute { .. } => (0.0, 0.0, 0.0),
        };
        let rule = [
            ("NOISE_MULTIPLE", noise_multiple),
            ("CONTRAST_FRACTION", contrast_fraction),
            ("LOW_RATIO", low_ratio),
        ];
        let max_groups = [(
            "MAX_GROUPS",
            c.summary.max_compute_workgroups_per_dimension as f64,
        )];
        let jobs: [PipelineJob; 17] = [
            ("decode", shaders::DECODE, &[]),
            ("submask_horizontal", &sources.horizontal, &half_size),
            ("submask_vertical", &sources.vertical, &half_size),
            ("combine", &sources.combine, &half_size),
            ("reduce_max", shaders::REDUCE_MAX, &[]),
            ("gaussian", &sources.gaussian, &radius),
            ("sobel", shaders::SOBEL, &[]),
            ("gradient_histogram", shaders::GRADIENT_HISTOGRAM, &[]),
            ("edge_thresholds", shaders::EDGE_THRESHOLDS, &rule),
            ("canny_nms", shaders::CANNY_NMS, &[tie]),
            ("hysteresis_seed", shaders::HYSTERESIS_SEED, &[]),
            ("hysteresis", shaders::HYSTERESIS, &[]),
            ("candidates", shaders::CANDIDATES, &[]),
            ("gate", shaders::GATE, &edge_radius),
            ("select", shaders::SELECT, &nms_radius),
            ("refine", shaders::REFINE, &[tie]),
            ("list_dispatch", shaders::LIST_DISPATCH, &max_groups),
        ];
        // Compiling the shaders is most of a detector's start-up (on
        // lavapipe: 220-300 ms of about 350 at 320x240), and each compiles
        // on its own, so they compile on threads of their own.
        let built: Vec<wgpu::ComputePipeline> = std::thread::scope(|scope| {
            let handles: Vec<_> = jobs
                .iter()
                .map(|&(label, source, constants)| {
                    scope.spawn(move || c.compute_pipeline(label, source, constants))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join()
                        .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
                })
                .collect()
        });
        let Ok(
            [decode, horizontal, vertical, combine, reduce_max, gaussian, sobel, gradient_histogram, edge_thresholds, canny_nms, hysteresis_seed, hysteresis, candidates, gate, select, refine, list_dispatch],
        ) = <[wgpu::ComputePipeline; 17]>::try_from(built)
        else {
            unreachable!("one pipeline per job")
        };
        Pipelines {
            decode,
            horizontal,
            vertical,
            combine,
            reduce_max,
            gaussian,
            sobel,
            gradient_histogram,
            edge_thresholds,
            canny_nms,
            hysteresis_seed,
            hysteresis,
            candidates,
            gate,
            select,
            refine,
            list_dispatch,
        }
    }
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
