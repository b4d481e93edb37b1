//! Canny's adaptive thresholds and the noise level, first half: adds the
//! placement's core to the histograms of `|g|²` keys and of Immerkær's
//! `(N * I)²` keys (which tiles add up), at the pixels of even image
//! coordinates (the mask's at multiples of 4). Twin:
//! `reference::gradient_histogram::histogram`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::groups;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct GradientHistogram {
    pipeline: wgpu::ComputePipeline,
}

impl GpuStage for GradientHistogram {
    const NAME: &'static str = "gradient histogram";
    const SHADER: Shader = shader!("gradient_histogram.wgsl");
    const WHOLE_IMAGE: bool = true;
    type Groups = wgpu::BindGroup;

    fn runs_with(config: &DetectorConfig) -> bool {
        super::measures_edge_statistics(config)
    }

    fn new(c: &GpuContext, _: &DetectorConfig) -> GradientHistogram {
        GradientHistogram {
            pipeline: c.compute_pipeline("gradient_histogram", &Self::SHADER.source(), &[]),
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        let planes = [&p.params, &p.image, &p.gradient, &b.statistics.histogram];
        b.context.bind_group(&self.pipeline, &planes)
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let at = run.at;
        // Every other pixel along rows and down columns.
        let (columns, rows) = (at.width.div_ceil(2), at.height.div_ceil(2));
        e.dispatch(&self.pipeline, group, groups(columns), groups(rows));
    }
}
