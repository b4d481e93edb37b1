//! Sub-pixel positions and opening angles of the listed corners. Twin:
//! `reference::refine::refine` (with `reference::angle`).

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Refine {
    pipeline: wgpu::ComputePipeline,
}

pub(in crate::gpu) struct RefineGroups {
    corners: wgpu::BindGroup,
    workgroups: wgpu::BindGroup,
}

impl GpuStage for Refine {
    const NAME: &'static str = "refine";
    const SHADER: Shader = shader!("refine.wgsl");
    type Groups = RefineGroups;

    fn runs_with(config: &DetectorConfig) -> bool {
        config.refine_radius > 0
    }

    fn new(c: &GpuContext, _: &DetectorConfig) -> Refine {
        let constants = crate::shared::refinement::shader_constants();
        Refine {
            pipeline: c.compute_pipeline("refine", &Self::SHADER.source(), &constants),
        }
    }

    fn bind(&self, b: &Bindings) -> RefineGroups {
        let (c, p) = (b.context, b.buffers);
        let planes = [&p.params, &p.gradient, &p.count, &p.corners, &p.angles];
        RefineGroups {
            corners: c.bind_group(&self.pipeline, &planes),
            workgroups: b.lists.bind(c, &p.count, &p.dispatches.corners),
        }
    }

    fn record(&self, e: &mut StageEncoder, g: &RefineGroups, run: &Run) {
        run.lists.record(e, &g.workgroups);
        let dispatches = &run.buffers.dispatches;
        e.dispatch_indirect(&self.pipeline, &g.corners, &dispatches.corners);
    }
}
