//! Paper §7 step 2: the maximum cornerness over the placement's core (and
//! the region of interest), for the relative threshold. Twin:
//! `reference::reduce_max::max_response_within`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{shader, Shader};
use super::evidence::Evidence;
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

/// Pixels each workgroup of 256 reduces, at least.
const PIXELS_PER_GROUP: u64 = 256 * 64;

pub(in crate::gpu) struct ReduceMax {
    pipeline: wgpu::ComputePipeline,
    max_groups: u64,
}

impl GpuStage for ReduceMax {
    const NAME: &'static str = "reduce max";
    const SHADER: Shader = shader!("reduce_max.wgsl");
    const WHOLE_IMAGE: bool = true;
    type Groups = wgpu::BindGroup;

    /// The evidence stage takes the maximum of its score in its place.
    fn runs_with(config: &DetectorConfig) -> bool {
        !Evidence::runs_with(config)
    }

    fn new(c: &GpuContext, _: &DetectorConfig) -> ReduceMax {
        ReduceMax {
            pipeline: c.compute_pipeline("reduce_max", &Self::SHADER.source(), &[]),
            max_groups: c.summary.max_compute_workgroups_per_dimension as u64,
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        let planes = [&p.params, &p.cornerness, &p.maximum, &p.roi];
        b.context.bind_group(&self.pipeline, &planes)
    }

    /// As many groups as the pixels the buffers hold need (the groups
    /// stride over the core, whatever its size).
    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let count = run
            .capacity
            .div_ceil(PIXELS_PER_GROUP)
            .clamp(1, self.max_groups) as u32;
        e.encoder.clear_buffer(&run.buffers.maximum, 0, None);
        e.dispatch(&self.pipeline, group, count, 1);
    }
}
