//! Canny, step 3: non-maximum suppression across the edge and the double
//! threshold, into edge classes. Twin:
//! `reference::canny_nms::non_maximum_suppression`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers, EdgeStatistics};
use super::super::shaders;

pub(in crate::gpu) struct CannyNms {
    pipeline: wgpu::ComputePipeline,
}

impl CannyNms {
    pub fn new(c: &GpuContext) -> CannyNms {
        let tie = [("TIE_TOLERANCE", crate::symmetry::TIE_TOLERANCE)];
        CannyNms {
            pipeline: c.compute_pipeline("canny_nms", shaders::CANNY_NMS, &tie),
        }
    }

    pub fn bind(
        &self,
        c: &GpuContext,
        b: &Buffers,
        statistics: &EdgeStatistics,
    ) -> wgpu::BindGroup {
        let planes = [&b.params, &b.gradient, &b.edges, &statistics.thresholds];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        e.dispatch(&self.pipeline, group, groups(at.width), groups(at.height));
    }
}
