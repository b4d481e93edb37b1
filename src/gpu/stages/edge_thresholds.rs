//! Canny's adaptive thresholds, second half: the rule, from the histograms
//! to `(low, high, noise level)`. With absolute thresholds the host writes
//! low and high, and this runs only for the evidence floor's noise level.
//! Twin: `reference::edge_thresholds::edge_thresholds`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::EdgeStatistics;
use super::super::shaders;
use crate::config::{DetectorConfig, EdgeThresholds};
use crate::reference;

pub(in crate::gpu) struct EdgeThresholdRule {
    pipeline: wgpu::ComputePipeline,
}

impl EdgeThresholdRule {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> EdgeThresholdRule {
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
            pipeline: c.compute_pipeline(
                "edge_thresholds",
                &shaders::EDGE_THRESHOLDS.source(),
                &rule,
            ),
        }
    }

    /// It reads no uniform: its bindings start at 1.
    pub fn bind(&self, c: &GpuContext, statistics: &EdgeStatistics) -> wgpu::BindGroup {
        let planes = [&statistics.histogram, &statistics.thresholds];
        c.bind_group_from(&self.pipeline, 1, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup) {
        e.dispatch(&self.pipeline, group, 1, 1);
    }
}
