//! Corner evidence: the structure tensor of the gradient under the window,
//! in one pass that keeps the rows' sums in registers (see
//! `shaders/evidence.wgsl`), its smaller eigenvalue, and the score in place
//! of the cornerness. Twin: `reference::evidence::evidence`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{Buffers, EdgeStatistics};
use super::super::shaders;
use crate::config::DetectorConfig;

/// Rows of the strip each invocation walks down: each strip also sums the
/// 2r rows around it that the window reaches, so longer strips waste less,
/// and at 64 a 1080p image still has 136 workgroups.
const STRIP_ROWS: u32 = 64;
/// Invocations per workgroup, side by side along a row
/// (`@workgroup_size` in the shader).
const WORKGROUP_COLUMNS: u32 = 64;

pub(in crate::gpu) struct Evidence {
    pipeline: wgpu::ComputePipeline,
}

/// The source with the configuration's window written in.
fn with_window(source: &str, config: &DetectorConfig) -> String {
    let window = config.evidence_window();
    let weights: Vec<String> = window.iter().map(|&w| shaders::float(w as f32)).collect();
    let source = shaders::with_const_array(source, "WINDOW", "f32", &weights);
    shaders::with_const_u32(&source, "RADIUS", (window.len() / 2) as u32)
}

impl Evidence {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Evidence {
        let source = with_window(shaders::EVIDENCE, config);
        let source = shaders::with_const_u32(&source, "STRIP", STRIP_ROWS);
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
            &b.gradient,
            &statistics.thresholds,
            &b.cornerness,
        ];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        e.dispatch(
            &self.pipeline,
            group,
            at.quads().div_ceil(WORKGROUP_COLUMNS),
            at.height.div_ceil(STRIP_ROWS),
        );
    }
}
