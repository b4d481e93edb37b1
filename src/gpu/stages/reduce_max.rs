//! Paper §7 step 2: the maximum cornerness over the placement's core (and
//! the region of interest), for the relative threshold. Twin:
//! `reference::reduce_max::max_response_within`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders;

/// Pixels each workgroup of 256 reduces, at least.
const PIXELS_PER_GROUP: u64 = 256 * 64;

pub(in crate::gpu) struct ReduceMax {
    pipeline: wgpu::ComputePipeline,
    max_groups: u64,
}

impl ReduceMax {
    pub fn new(c: &GpuContext) -> ReduceMax {
        ReduceMax {
            pipeline: c.compute_pipeline("reduce_max", &shaders::REDUCE_MAX.source(), &[]),
            max_groups: c.summary.max_compute_workgroups_per_dimension as u64,
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        let planes = [&b.params, &b.cornerness, &b.maximum, &b.roi];
        c.bind_group(&self.pipeline, &planes)
    }

    /// `capacity`: the pixels the buffers hold (the groups stride over the
    /// core, whatever its size).
    pub fn record(
        &self,
        e: &mut StageEncoder,
        group: &wgpu::BindGroup,
        b: &Buffers,
        capacity: u64,
    ) {
        let count = capacity
            .div_ceil(PIXELS_PER_GROUP)
            .clamp(1, self.max_groups) as u32;
        e.encoder.clear_buffer(&b.maximum, 0, None);
        e.dispatch(&self.pipeline, group, count, 1);
    }
}
