//! Canny, steps 1 and 2: the separable Gaussian, along rows then along
//! columns, and the Sobel gradient of the smoothed image, in one pass that
//! keeps the smoothed rows in registers (see `shaders/sobel.wgsl`). Twin:
//! `reference::sobel::smoothed_gradient`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{self, shader, Shader};
use super::{Bindings, GpuStage, Run, StripGeometry, StripShape};
use crate::config::DetectorConfig;

/// Its strip walk (the shader's layout is for eight columns on both).
const STRIPS: StripGeometry = StripGeometry::columns(8, 8);

pub(in crate::gpu) struct Sobel {
    pipeline: wgpu::ComputePipeline,
    strip: StripShape,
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
        let strip = STRIPS.on(c.summary.geometry);
        let source = strip.written_into(&source, true);
        Sobel {
            pipeline: c.compute_pipeline("sobel", &source, &[]),
            strip,
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        b.context
            .bind_group(&self.pipeline, &[&p.params, &p.image, &p.gradient])
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let at = run.at;
        let walks = at.width.div_ceil(self.strip.columns);
        let (columns, strips) = self.strip.workgroups(walks, at);
        e.dispatch(&self.pipeline, group, columns, strips);
    }
}
