//! The workgroups of a stage that walks a list, from the list's length, on
//! the GPU (so that no count is read back in a run). Twin:
//! `reference::list_dispatch::list_dispatch`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{shader, Shader};

pub(in crate::gpu) struct ListDispatch {
    pipeline: wgpu::ComputePipeline,
}

impl ListDispatch {
    pub const SHADER: Shader = shader!("list_dispatch.wgsl");

    pub fn new(c: &GpuContext) -> ListDispatch {
        let max_groups = c.summary.max_compute_workgroups_per_dimension as f64;
        ListDispatch {
            pipeline: c.compute_pipeline(
                "list_dispatch",
                &Self::SHADER.source(),
                &[("MAX_GROUPS", max_groups)],
            ),
        }
    }

    /// Reads the list's length from `count`, writes the workgroup counts
    /// into `workgroups`. It reads no uniform: its bindings start at 1.
    pub fn bind(
        &self,
        c: &GpuContext,
        count: &wgpu::Buffer,
        workgroups: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        c.bind_group_from(&self.pipeline, 1, &[count, workgroups])
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup) {
        e.dispatch(&self.pipeline, group, 1, 1);
    }
}
