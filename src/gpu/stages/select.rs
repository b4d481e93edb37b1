//! Paper §7 step 5: non-maximum suppression among the survivors, over the
//! candidates' list, and compaction into the corner list. Twin:
//! `reference::select::select`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Select {
    pipeline: wgpu::ComputePipeline,
}

impl GpuStage for Select {
    const NAME: &'static str = "select";
    const SHADER: Shader = shader!("select.wgsl");
    type Groups = wgpu::BindGroup;

    fn new(c: &GpuContext, config: &DetectorConfig) -> Select {
        let constants = [("NMS_RADIUS", config.nms_radius as f64)];
        Select {
            pipeline: c.compute_pipeline("select", &Self::SHADER.source(), &constants),
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        let planes = [
            &p.params,
            &p.survivors,
            &p.types,
            &p.candidate_count,
            &p.pixel_list,
            &p.count,
            &p.corners,
        ];
        b.context.bind_group(&self.pipeline, &planes)
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let b = run.buffers;
        e.encoder.clear_buffer(&b.count, 0, None);
        e.dispatch_indirect(&self.pipeline, group, &b.dispatches.candidates);
    }
}
