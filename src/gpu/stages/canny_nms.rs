//! Canny, step 3: non-maximum suppression across the edge and the double
//! threshold, into edge classes, listing the weak pixels for hysteresis.
//! Twin: `reference::canny_nms::non_maximum_suppression`.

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
        let planes = [
            &b.params,
            &b.gradient,
            &b.edges,
            &statistics.thresholds,
            &b.weak_count,
            &b.pixel_list,
        ];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(
        &self,
        e: &mut StageEncoder,
        group: &wgpu::BindGroup,
        b: &Buffers,
        at: &Placement,
    ) {
        e.encoder.clear_buffer(&b.weak_count, 0, None);
        // Four pixels of a row an invocation.
        let quads = at.width.div_ceil(4);
        e.dispatch(&self.pipeline, group, groups(quads), groups(at.height));
    }
}
