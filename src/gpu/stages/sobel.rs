//! Canny, steps 1 and 2: the separable Gaussian, along rows then along
//! columns, and the Sobel gradient of the smoothed image, in one pass that
//! keeps the smoothed rows in registers (see `shaders/sobel.wgsl`). Twin:
//! `reference::sobel::smoothed_gradient`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{self, shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

/// The columns each invocation walks (`COLUMNS` in the shader, whose
/// layout is for eight).
const COLUMNS: u32 = 8;

pub(in crate::gpu) struct Sobel {
    pipeline: wgpu::ComputePipeline,
}

impl GpuStage for Sobel {
    const NAME: &'static str = "sobel";
    const SHADER: Shader = shader!("sobel.wgsl");
    type Groups = wgpu::BindGroup;

    fn new(c: &GpuContext, config: &DetectorConfig) -> Sobel {
        let kernel = config.gaussian_kernel();
        let taps: Vec<String> = kernel.iter().map(|&k| shaders::float(k as f32)).collect();
        let source = shaders::with_const_array(&Self::SHADER.source(), "KERNEL", "f32", &taps);
        let source = shaders::with_const_u32(&source, "RADIUS", (kernel.len() / 2) as u32);
        let source = super::with_strip(&source);
        let source = shaders::with_const_u32(&source, "COLUMNS", COLUMNS);
        Sobel {
            pipeline: c.compute_pipeline("sobel", &source, &[]),
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        b.context
            .bind_group(&self.pipeline, &[&p.params, &p.image, &p.gradient])
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let at = run.at;
        let (columns, strips) = super::strip_groups(at.width.div_ceil(COLUMNS), at);
        e.dispatch(&self.pipeline, group, columns, strips);
    }
}
