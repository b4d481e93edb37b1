//! Sub-pixel positions and opening angles of the listed corners. Twin:
//! `reference::refine::refine` (with `reference::angle`).

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders;
use super::list_dispatch::ListDispatch;

pub(in crate::gpu) struct Refine {
    pipeline: wgpu::ComputePipeline,
}

pub(in crate::gpu) struct RefineGroups {
    corners: wgpu::BindGroup,
    workgroups: wgpu::BindGroup,
}

impl Refine {
    pub fn new(c: &GpuContext) -> Refine {
        let constants = crate::shared::refinement::shader_constants();
        Refine {
            pipeline: c.compute_pipeline("refine", &shaders::REFINE.source(), &constants),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers, lists: &ListDispatch) -> RefineGroups {
        let planes = [&b.params, &b.gradient, &b.count, &b.corners, &b.angles];
        RefineGroups {
            corners: c.bind_group(&self.pipeline, &planes),
            workgroups: lists.bind(c, &b.count, &b.dispatches.corners),
        }
    }

    pub fn record(
        &self,
        e: &mut StageEncoder,
        g: &RefineGroups,
        b: &Buffers,
        lists: &ListDispatch,
    ) {
        lists.record(e, &g.workgroups);
        e.dispatch_indirect(&self.pipeline, &g.corners, &b.dispatches.corners);
    }
}
