//! Canny's adaptive thresholds and the noise level, first half: adds the
//! placement's core to the histograms of `|g|²` keys and of Immerkær's
//! `(N * I)²` keys (which tiles add up), at the pixels of even image
//! coordinates (the mask's at multiples of 4). Twin:
//! `reference::gradient_histogram::histogram`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers, EdgeStatistics};
use super::super::shaders;

pub(in crate::gpu) struct GradientHistogram {
    pipeline: wgpu::ComputePipeline,
}

impl GradientHistogram {
    pub fn new(c: &GpuContext) -> GradientHistogram {
        GradientHistogram {
            pipeline: c.compute_pipeline(
                "gradient_histogram",
                &shaders::GRADIENT_HISTOGRAM.source(),
                &[],
            ),
        }
    }

    pub fn bind(
        &self,
        c: &GpuContext,
        b: &Buffers,
        statistics: &EdgeStatistics,
    ) -> wgpu::BindGroup {
        let planes = [&b.params, &b.image, &b.gradient, &statistics.histogram];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        // Every other pixel along rows and down columns.
        let (columns, rows) = (at.width.div_ceil(2), at.height.div_ceil(2));
        e.dispatch(&self.pipeline, group, groups(columns), groups(rows));
    }
}
