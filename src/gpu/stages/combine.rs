//! Paper §6–7: the twelve type responses from the sub-mask sums, their
//! maximum (the cornerness) and its type. Twin:
//! `reference::submask::{type_responses, combine}`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;
use crate::config::DetectorConfig;
use crate::submask::CombineTable;

pub(in crate::gpu) struct Combine {
    pipeline: wgpu::ComputePipeline,
}

impl Combine {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Combine {
        let table = CombineTable::new(
            config.half_size,
            config.z,
            config.cone_reference,
            config.zero_mean,
        );
        let weights: Vec<String> = table.to_gpu().into_iter().map(shaders::vec4).collect();
        let source = shaders::with_const_array(shaders::COMBINE, "WEIGHTS", "vec4<f32>", &weights);
        let half_size = [("HALF_SIZE", config.half_size as f64)];
        Combine {
            pipeline: c.compute_pipeline("combine", &source, &half_size),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        let planes = [&b.params, &b.plane_a, &b.plane_b, &b.cornerness, &b.types];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        e.dispatch(&self.pipeline, group, groups(at.width), groups(at.height));
    }
}
