//! Corner evidence, first half: the gradient's products under the window
//! along rows. Twin: `reference::structure_tensor::structure_tensor_rows`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;
use crate::config::DetectorConfig;

/// Pixels each invocation writes along its row (`OUTPUTS` in the shader).
const OUTPUTS: u32 = 4;

pub(in crate::gpu) struct StructureTensor {
    pipeline: wgpu::ComputePipeline,
}

/// A pass of the window with the configuration's weights, and the pixels
/// each invocation writes, written in.
pub(super) fn with_window(source: &str, config: &DetectorConfig, outputs: u32) -> String {
    let window = config.evidence_window();
    let weights: Vec<String> = window.iter().map(|&w| shaders::float(w as f32)).collect();
    let source = shaders::with_const_array(source, "WINDOW", "f32", &weights);
    let source = shaders::with_const_u32(&source, "RADIUS", (window.len() / 2) as u32);
    shaders::with_const_u32(&source, "OUTPUTS", outputs)
}

impl StructureTensor {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> StructureTensor {
        let source = with_window(shaders::STRUCTURE_TENSOR, config, OUTPUTS);
        StructureTensor {
            pipeline: c.compute_pipeline("structure tensor", &source, &[]),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        c.bind_group(&self.pipeline, &[&b.params, &b.gradient, &b.tensor_rows])
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        e.dispatch(
            &self.pipeline,
            group,
            groups(at.width.div_ceil(OUTPUTS)),
            groups(at.height),
        );
    }
}
