//! Paper §7 step 5: non-maximum suppression among the survivors, over the
//! candidates' list, and compaction into the corner list. Twin:
//! `reference::select::select`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders;
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Select {
    pipeline: wgpu::ComputePipeline,
}

impl Select {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Select {
        let constants = [("NMS_RADIUS", config.nms_radius as f64)];
        Select {
            pipeline: c.compute_pipeline("select", &shaders::SELECT.source(), &constants),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        let planes = [
            &b.params,
            &b.survivors,
            &b.types,
            &b.candidate_count,
            &b.pixel_list,
            &b.count,
            &b.corners,
        ];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, b: &Buffers) {
        e.encoder.clear_buffer(&b.count, 0, None);
        e.dispatch_indirect(&self.pipeline, group, &b.dispatches.candidates);
    }
}
