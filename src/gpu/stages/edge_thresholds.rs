//! Canny's adaptive thresholds, second half: the rule, from the histograms
//! to `(low, high, noise level)`. With absolute thresholds the host writes
//! low and high, and this runs only for the evidence floor's noise level.
//! Twin: `reference::edge_thresholds::edge_thresholds`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::{DetectorConfig, EdgeThresholds};
use crate::reference;

pub(in crate::gpu) struct EdgeThresholdRule {
    pipeline: wgpu::ComputePipeline,
}

impl GpuStage for EdgeThresholdRule {
    const NAME: &'static str = "edge thresholds";
    const SHADER: Shader = shader!("edge_thresholds.wgsl");
    const WHOLE_IMAGE: bool = true;
    type Groups = wgpu::BindGroup;

    fn runs_with(config: &DetectorConfig) -> bool {
        super::measures_edge_statistics(config)
    }

    fn new(c: &GpuContext, config: &DetectorConfig) -> EdgeThresholdRule {
        // Absolute thresholds use no rule; any values build it.
        let (adaptive, noise_multiple, contrast_fraction, low_ratio) = match config.canny.thresholds
        {
            EdgeThresholds::Adaptive {
                noise_multiple,
                contrast_fraction,
                low_ratio,
            } => (true, noise_multiple, contrast_fraction, low_ratio),
            EdgeThresholds::Absolute { .. } => (false, 0.0, 0.0, 0.0),
        };
        let rule = [
            ("ADAPTIVE", adaptive as u8 as f64),
            ("NOISE_MULTIPLE", noise_multiple),
            ("CONTRAST_FRACTION", contrast_fraction),
            ("LOW_RATIO", low_ratio),
            (
                "NOISE_SCALE",
                config.gradient_noise_gain() / reference::edge_thresholds::LAPLACIAN_MAD,
            ),
        ];
        EdgeThresholdRule {
            pipeline: c.compute_pipeline("edge_thresholds", &Self::SHADER.source(), &rule),
        }
    }

    /// It reads no uniform: its bindings start at 1.
    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let planes = [&b.statistics.histogram, &b.statistics.thresholds];
        b.context.bind_group_from(&self.pipeline, 1, &planes)
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, _: &Run) {
        e.dispatch(&self.pipeline, group, 1, 1);
    }
}
