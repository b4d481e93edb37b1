//! Corner evidence, second half: the window along columns, the smaller
//! eigenvalue of the structure tensor, and the score in place of the
//! cornerness. Twin: `reference::evidence::evidence`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers, EdgeStatistics};
use super::super::shaders;
use super::structure_tensor::with_window;
use crate::config::DetectorConfig;

/// Rows each invocation writes (`OUTPUTS` in the shader).
const OUTPUTS: u32 = 4;

pub(in crate::gpu) struct Evidence {
    pipeline: wgpu::ComputePipeline,
}

impl Evidence {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Evidence {
        let source = with_window(shaders::EVIDENCE, config, OUTPUTS);
        let constants = [
            ("WEIGHT", config.evidence_weight),
            ("FLOOR_MULTIPLE", config.evidence_noise_multiple),
            ("MIN_RATIO", config.evidence_min_ratio),
        ];
        Evidence {
            pipeline: c.compute_pipeline("evidence", &source, &constants),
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
            &b.tensor_rows,
            &statistics.thresholds,
            &b.cornerness,
        ];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        e.dispatch(
            &self.pipeline,
            group,
            groups(at.width),
            groups(at.height.div_ceil(OUTPUTS)),
        );
    }
}
